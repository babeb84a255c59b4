#pragma once
// Commands from a test that plays every agent: one writer in every robot's command partition.

#include <numeric>
#include <vector>

#include "swarm/runtime/topics.hpp"

namespace swarm::testing {

/// The robot ids a test's scenarios use (0..63).
inline constexpr int kTestRobotIdLimit = 64;

/// A command writer's QoS in the partitions of robots 0..kTestRobotIdLimit-1, so the world's
/// partition check accepts its commands for any of them (runtime/command_origin.hpp).
inline dds::Qos EveryAgentCommandQos() {
  std::vector<int> ids(kTestRobotIdLimit);
  std::iota(ids.begin(), ids.end(), 0);
  return runtime::topics::CommandWriterQos(ids);
}

}  // namespace swarm::testing
