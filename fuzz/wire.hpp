#pragma once
// The wire harnesses' common ground: the scenario their samples are read against (ids that are
// not 0..N-1, so id/index mix-ups show) and Cyclone's decoding of the sample (cdr.hpp).

#include "cdr.hpp"
#include "swarm/core/scenario.hpp"

namespace swarm::fuzz {

/// Five robots with ids 3, 1, 4, 15, 9 (scenario order), 2 m apart on a line.
inline const Scenario& WireScenario() {
  static const Scenario scenario = [] {
    Scenario s;
    s.name = "fuzz";
    for (int id : {3, 1, 4, 15, 9}) {
      s.robots.push_back({id, {2.0 * static_cast<double>(s.robots.size()), 0.0, 0.0}, {}, {}});
    }
    return s;
  }();
  return scenario;
}

/// WireScenario's id table, as the processes build it once per run.
inline const IdIndex& WireIds() {
  static const IdIndex ids(WireScenario());
  return ids;
}

}  // namespace swarm::fuzz
