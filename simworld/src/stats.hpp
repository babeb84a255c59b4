#pragma once
/// @file The world's counters, readable from another thread while it runs.

#include <atomic>
#include <cstdint>

namespace swarm::simworld {

struct WorldStats {
  std::atomic<std::uint64_t> frames_published{0};
  std::atomic<std::uint64_t> commands_accepted{0};
  std::atomic<std::uint64_t> dropped_nonfinite{0};   ///< ReadCommand failed (NaN/inf).
  std::atomic<std::uint64_t> dropped_unknown_id{0};  ///< robot_id not in the scenario.
  std::atomic<std::uint64_t> ignored_scripted{0};    ///< Commands for a scripted robot.
  /// robot_id not the robot of its writer's partition (runtime::CommandOrigin).
  std::atomic<std::uint64_t> dropped_misrouted{0};
  std::atomic<std::uint64_t> timeouts{0};  ///< Real time: robots stopped (transitions).
  /// Real time: robot-steps whose recent command answered a frame too old (zero applied).
  std::atomic<std::uint64_t> old_commands{0};
  std::atomic<std::uint64_t> recorder_waits{0};  ///< Lockstep: ticks held back for the recorder.
};

}  // namespace swarm::simworld
