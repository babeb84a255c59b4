#pragma once
// Loading shipped scenarios and collecting a reference run's records, for the property tests.

#include <string>
#include <vector>

#include "swarm/core/scenario.hpp"
#include "swarm/scenario/load.hpp"
#include "swarm/sim/runner.hpp"

namespace swarm::sim::testing {

/// A shipped scenario, scenarios/NAME.yaml.
inline Scenario Shipped(const std::string& name) {
  return LoadScenarioFile(std::string(SWARM_SOURCE_DIR) + "/scenarios/" + name + ".yaml");
}

/// The same scenario with the other kinematic model (unicycle gains from the file or defaults).
inline Scenario WithModel(Scenario s, RobotModel model) {
  s.model = model;
  return s;
}

/// Every record and the summary of one reference run.
struct Run {
  std::vector<TickRecord> records;
  Summary summary;
};

inline Run RunAll(const Scenario& s) {
  Run run;
  run.summary = RunReference(s, [&](const TickRecord& r) { run.records.push_back(r); });
  return run;
}

/// The scenario's goals as positions; requires every robot to have one.
inline Positions Goals(const Scenario& s) {
  Positions g(2, static_cast<Eigen::Index>(s.robots.size()));
  for (std::size_t k = 0; k < s.robots.size(); ++k)
    g.col(static_cast<Eigen::Index>(k)) = *s.robots[k].goal_m;
  return g;
}

inline const std::vector<std::string>& ShippedNames() {
  static const std::vector<std::string> names{
      "motivating_lambda2", "motivating_bounded", "experiment1", "experiment2",
      "experiment3",        "experiment4",        "crossing",    "disconnected_goals",
      "remark2_offset",     "far_goals"};
  return names;
}

}  // namespace swarm::sim::testing
