#pragma once
/// @file Getting the scenario: from a file, or from the latched swarm/scenario topic (so
/// processes on other hosts need no copy of the file); and which robot a process controls.

#include <optional>
#include <string>
#include <vector>

#include "swarm/core/scenario.hpp"
#include "swarm/msg/messages.hpp"
#include "swarm/runtime/bus.hpp"
#include "swarm/runtime/signals.hpp"

namespace swarm::runtime {

/// A scenario and the document it came from (what a world publishes on swarm/scenario).
struct LoadedScenario {
  Scenario scenario;
  msg::ScenarioDoc doc;  ///< name: the file's stem (or the topic's name); yaml: its whole text.
};

/// Loads and checks a scenario file. Throws config::ConfigError (ScenarioError) on bad input.
LoadedScenario LoadScenarioDoc(const std::string& path);

/// Waits up to `wait_s` for a document on swarm/scenario and checks it. Returns nullopt on a
/// stop or a timeout (logged, naming the domain); throws ScenarioError on a bad document.
std::optional<LoadedScenario> ReceiveScenario(Bus& bus, double wait_s, const StopSignals& stop);

/// The scenario index of robot `id`, for a process that controls that robot (an agent, a
/// driver), or why it cannot: `id` is not a robot of the scenario, or the robot is scripted
/// (`scripted_reason` completes that message). Either is bad input (kExitBadInput).
struct RobotIndex {
  std::optional<int> index;
  std::string error;
};
RobotIndex ControlledRobotIndex(const Scenario& scenario, int id,
                                const std::string& scripted_reason);

/// ControlledRobotIndex for each of `ids`, in order: all their indices, or the first error (an
/// id listed twice is one).
struct RobotIndices {
  std::vector<int> indices;
  std::string error;
};
RobotIndices ControlledRobotIndices(const Scenario& scenario, const std::vector<int>& ids,
                                    const std::string& scripted_reason);

}  // namespace swarm::runtime
