// Common saturation and the discrete connectivity guard across processes: a lockstep
// `swarm run` of shipped scenarios in the saturation study's modes (cli/src/report_command.cpp)
// writes the same log.csv as `swarm sim`, byte for byte, and a summary.json with the same
// values for every measure `swarm sim` reports (the coordinator publishes the step factor in
// Connectivity(k), the agents apply it, the recorder counts it). Each case also checks that it
// exercises what it is about: saturated ticks, the guard's shortenings, a predicted D.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "support/files.hpp"
#include "support/process.hpp"

namespace swarm {
namespace {

namespace fs = std::filesystem;
using testing::ReadText;

struct StepCase {
  std::string name;      ///< The test's name for the case.
  std::string scenario;  ///< scenarios/NAME.yaml.
  std::string limits;    ///< Replaces the file's `limits:` line; "" drops it (no limits).
  std::string guard;     ///< The `guard:` map, or "" for none.
  int domain;
  std::string must_count;  ///< A summary counter this case must make positive.
  friend void PrintTo(const StepCase& c, std::ostream* os) { *os << c.name; }
};

/// The shipped file with its limits line replaced (or dropped) and the guard appended.
std::string Variant(const StepCase& c) {
  std::istringstream in(
      ReadText(std::string(SWARM_SOURCE_DIR) + "/scenarios/" + c.scenario + ".yaml"));
  std::string out;
  bool replaced = false;
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("limits:", 0) == 0) {
      replaced = true;
      if (c.limits.empty()) continue;
      line = c.limits;
    }
    out += line + '\n';
  }
  EXPECT_TRUE(replaced) << c.scenario << " has no limits line";
  if (!c.guard.empty()) out += "guard: " + c.guard + '\n';
  return out;
}

class LockstepStepScale : public ::testing::TestWithParam<StepCase> {};

TEST_P(LockstepStepScale, SameLogAndMeasuresAsSwarmSim) {
  const StepCase& c = GetParam();
  const fs::path dir = testing::TestDir("lockstep_step_" + c.name);
  const fs::path file = dir / (c.scenario + ".yaml");
  std::ofstream(file) << Variant(c);

  const auto sim = testing::RunCommand(testing::Program("swarm") + " sim " + file.string() +
                                       " --out " + (dir / "sim").string() + " --quiet");
  ASSERT_EQ(sim.exit_code, 0) << sim.output;
  const auto run = testing::RunCommand(testing::Program("swarm") + " run " + file.string() +
                                       " --out " + (dir / "run").string() +
                                       " --lockstep --domain " + std::to_string(c.domain));
  ASSERT_EQ(run.exit_code, 0) << run.output;

  const std::string sim_log = ReadText(dir / "sim" / "log.csv");
  const std::string run_log = ReadText(dir / "run" / "log.csv");
  ASSERT_FALSE(sim_log.empty());
  EXPECT_TRUE(run_log == sim_log) << "log.csv differs from swarm sim's (" << run_log.size()
                                  << " vs " << sim_log.size() << " bytes)";

  const auto sim_summary = nlohmann::json::parse(ReadText(dir / "sim" / "summary.json"));
  const auto run_summary = nlohmann::json::parse(ReadText(dir / "run" / "summary.json"));
  for (const auto& [key, value] : sim_summary.items()) {
    ASSERT_TRUE(run_summary.contains(key)) << key;
    EXPECT_EQ(run_summary[key], value) << key;
  }
  EXPECT_GT(sim_summary[c.must_count].get<int>(), 0) << c.must_count;
  EXPECT_EQ(sim_summary["disconnected_ticks"], 0);
  fs::remove_all(dir);
}

INSTANTIATE_TEST_SUITE_P(
    StudyModes, LockstepStepScale,
    ::testing::Values(
        // Single integrators, far goals: saturated all the way, the descent condition halves.
        StepCase{"remark2_common_descent", "remark2_offset",
                 "limits: {v_max: 0.5, saturation: common}", "{descent: true}", 168,
                 "guard_shortenings"},
        // Unicycles: common saturation of v and omega, the guard on with a margin.
        StepCase{"experiment2_common_guard", "experiment2",
                 "limits: {v_max: 0.5, omega_max: 3.9, saturation: common}", "{margin: 0.001}", 169,
                 "saturated_ticks"},
        // No limits: a predicted D at the barrier shortens the step (single integrators).
        StepCase{"disconnected_goals_unlimited_guard", "disconnected_goals", "", "{}", 174,
                 "guard_connectivity_ticks"},
        // ... and for unicycles (the arc of (v, omega)).
        StepCase{"experiment3_unlimited_guard", "experiment3", "", "{}", 175,
                 "guard_connectivity_ticks"}),
    [](const auto& info) { return info.param.name; });

// Real time: the same modes run as a user runs them (no lockstep), 2 s each. The coordinator's
// factor reaches the recorder (its measures are counted from the Connectivity samples) and the
// run ends cleanly. Real time holds a late command for another tick, so the guard's prediction is
// not the world's there: disconnected ticks are recorded, not asserted.
class RealTimeStepScale : public ::testing::TestWithParam<StepCase> {};

TEST_P(RealTimeStepScale, RunsAndCountsTheFactor) {
  const StepCase& c = GetParam();
  const fs::path dir = testing::TestDir("realtime_step_" + c.name);
  const fs::path file = dir / (c.scenario + ".yaml");
  std::istringstream in(Variant(c));
  std::ofstream yaml(file);
  for (std::string line; std::getline(in, line);)
    yaml << (line.rfind("duration:", 0) == 0 ? "duration: 2" : line) << '\n';
  yaml.close();
  const auto run =
      testing::RunCommand(testing::Program("swarm") + " run " + file.string() + " --out " +
                          (dir / "run").string() + " --domain " + std::to_string(c.domain));
  ASSERT_EQ(run.exit_code, 0) << run.output;
  const auto summary = nlohmann::json::parse(ReadText(dir / "run" / "summary.json"));
  EXPECT_GT(summary[c.must_count].get<int>(), 0) << c.must_count << "\n" << summary.dump(2);
  EXPECT_GT(summary["ticks"].get<int>(), 0);
  RecordProperty("disconnected_ticks", summary["disconnected_ticks"].dump());
  fs::remove_all(dir);
}

INSTANTIATE_TEST_SUITE_P(
    StudyModes, RealTimeStepScale,
    ::testing::Values(StepCase{"experiment2_common_guard", "experiment2",
                               "limits: {v_max: 0.5, omega_max: 3.9, saturation: common}",
                               "{margin: 0.001}", 183, "saturated_ticks"},
                      StepCase{"disconnected_goals_unlimited_guard", "disconnected_goals", "", "{}",
                               184, "guard_shortened_ticks"}),
    [](const auto& info) { return info.param.name; });

}  // namespace
}  // namespace swarm
