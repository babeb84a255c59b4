#pragma once
/// @file Conversions between the controller library's types (scenario order, robot indices) and
/// the wire types of idl/swarm.idl (robot ids). Every sample from the wire is checked here:
/// entries that must never reach a controller are dropped and counted, never thrown.

#include <cstdint>
#include <vector>

#include "swarm/core/scenario.hpp"
#include "swarm/msg/messages.hpp"

namespace swarm::runtime {

/// Largest |x| or |y| a pose may have, metres: beyond any arena, and far below where squared
/// distances lose precision or overflow. A pose outside is treated like a non-finite one.
inline constexpr double kArenaLimitM = 1e6;

/// A pose frame read into scenario order.
struct FrameReading {
  std::uint64_t tick = 0;
  std::int64_t stamp_ns = 0;
  std::vector<Pose2> poses;    ///< Scenario order; meaningful where present[k].
  std::vector<bool> present;   ///< Robot k had a finite, valid pose in this frame.
  int dropped_nonfinite = 0;   ///< Entries with NaN/inf or outside kArenaLimitM, dropped.
  int dropped_unknown_id = 0;  ///< Entries for ids the scenario does not have, dropped.
  int marked_invalid = 0;      ///< Entries flagged valid = false (stale or lost body).
  /// True when every robot has a pose.
  bool Complete() const;
  /// True when anything was dropped.
  bool HadBadEntries() const { return dropped_nonfinite > 0 || dropped_unknown_id > 0; }
};

/// The frame for tick `tick`: one entry per robot, by id, in scenario order, all valid.
msg::PoseFrame MakePoseFrame(const Scenario& scenario, std::uint64_t tick, std::int64_t stamp_ns,
                             const std::vector<Pose2>& poses);

/// Reads a frame: NaN/inf entries, entries outside the arena and unknown ids are dropped and
/// counted. `ids` is the scenario's.
FrameReading ReadPoseFrame(const Scenario& scenario, const IdIndex& ids,
                           const msg::PoseFrame& frame);

/// The coordinator's sample for tick `tick`: its terms, lambda2 and the step factor `step` it
/// computed for the tick (ComputeStepScale). Edge factors carry robot ids.
msg::Connectivity MakeConnectivity(const Scenario& scenario, std::uint64_t tick,
                                   std::int64_t pose_stamp_ns, const ConnectivityTerms& terms,
                                   double lambda2, const StepScale& step);

/// A connectivity sample in scenario indices.
struct ConnectivityReading {
  ConnectivityTerms terms;
  StepScale step;  ///< Agents send ScaleCommand(..., step.Factor()).
};

/// The terms and step factor of a connectivity sample; nullopt when it names an unknown robot,
/// carries a non-finite factor, or a step outside its range (saturation or guard not in [0, 1],
/// shortenings < 0 or fewer than its connectivity shortenings): a sample from another scenario
/// or a corrupt writer.
std::optional<ConnectivityReading> ReadConnectivity(const IdIndex& ids,
                                                    const msg::Connectivity& sample);

/// Robot `robot_id`'s command for tick `tick`.
swarm_msg_Command MakeCommand(int robot_id, std::uint64_t tick, const Command& command);

/// The command of a wire sample; nullopt when any field is non-finite.
std::optional<Command> ReadCommand(const swarm_msg_Command& sample);

}  // namespace swarm::runtime
