#pragma once
/// @file The driver's safety rules as a pure class (no DDS, no serial port, no clock of its
/// own): which command, if any, may reach the wheels now.
///
/// A command answers PoseFrame k (its tick). The gate passes the newest command through only
///   - while it is younger than command_timeout (reception time), and
///   - when this driver received PoseFrame k with this robot's pose valid, and only while that
///     reception is at most pose_timeout ago;
/// otherwise it gives zero. A zero command passes at once, whatever its frame: stopping is
/// always safe.
///
/// Ordering: a command may arrive before its frame (two topics, no common order). The gate
/// then defers it, keeping the previous output (itself valid by these rules) meanwhile, until
/// frame k arrives or pose_timeout has passed since the command arrived (then it is dropped).
/// It keeps the frames of the last pose_timeout (frames older than that cannot make a command
/// usable anyway); a command for a tick at or before the newest frame's that it does not hold
/// is dropped at once, since DDS delivers one writer's frames in order.
///
/// Times are one host's monotonic clock (runtime::MonotonicNs), never compared across hosts;
/// every call's time must be at least the previous call's.

#include <cstdint>
#include <deque>
#include <optional>

#include "swarm/core/types.hpp"

namespace swarm::driver {

/// What the gate's output is, and why it is zero when it is.
enum class GateStatus {
  kMoving,         ///< The newest command passes and is not zero.
  kCommandedZero,  ///< The newest command is zero.
  kNoCommand,      ///< No command has arrived yet.
  kStaleCommand,   ///< The newest command is older than command_timeout, or its frame is older
                   ///< than pose_timeout while newer frames arrived (commands stopped, poses not).
  kInvalidPose,    ///< The newest command's frame had this robot's pose invalid or missing.
  kStalePose,      ///< The newest command's frame is older than pose_timeout with no newer one,
                   ///< never came, or was skipped.
  // Set by the driver over the gate's output (swarm/estop), never by the gate:
  kEmergencyStop,  ///< An emergency stop covers this robot; commands are ignored.
  kNoStopHolder,   ///< No process has answered on swarm/estop yet: a stop may be latched.
};

/// A short text for logs ("stale command", ...).
const char* Describe(GateStatus status);

/// What to apply now.
struct GateOutput {
  Command command;         ///< Zero unless status is kMoving.
  double heading_rad = 0;  ///< With kMoving: this robot's heading in the newest frame where
                           ///< its pose is valid (for world -> body frame rotations).
  GateStatus status = GateStatus::kNoCommand;
  bool fresh = false;  ///< With kMoving or kCommandedZero: the command was accepted in this
                       ///< call (the first output of it).
};

/// Commands counted by what became of them. A non-zero command is counted once: accepted when
/// it first passes, then possibly dropped later (it expired), or dropped without ever passing.
struct GateCounts {
  std::int64_t accepted = 0;       ///< Non-zero commands that passed.
  std::int64_t zero = 0;           ///< Zero commands (always pass).
  std::int64_t stale_command = 0;  ///< Passed, then expired with no newer command (kStaleCommand).
  std::int64_t invalid_pose = 0;   ///< Their frame had this robot invalid.
  std::int64_t stale_pose = 0;     ///< Their frame was too old, never came, or was skipped.
};

/// The gate. Feed it frames and this robot's commands as they arrive; ask it at any time.
class CommandGate {
 public:
  CommandGate(double command_timeout_s, double pose_timeout_s);

  /// PoseFrame `tick`, received at `received_ns`. `own_valid`: this robot's entry was present,
  /// finite and valid; `heading_rad`: its heading then (used only when valid).
  void OnFrame(std::uint64_t tick, bool own_valid, double heading_rad, std::int64_t received_ns);
  /// This robot's command for `tick` (finite), received at `received_ns`.
  void OnCommand(std::uint64_t tick, const Command& command, std::int64_t received_ns);
  /// The command to apply at `now_ns`.
  GateOutput Evaluate(std::int64_t now_ns);
  /// Forgets the held and deferred commands (counts and frames stay): nothing received before
  /// this call can pass after it (an emergency stop).
  void ClearCommands();

  const GateCounts& counts() const noexcept { return counts_; }

 private:
  struct Frame {
    std::uint64_t tick;
    bool own_valid;
    double heading_rad;
    std::int64_t received_ns;
  };
  struct Held {
    std::uint64_t tick;
    Command command;
    std::int64_t received_ns;
    std::int64_t frame_received_ns = 0;  ///< Set when it passes (non-zero commands),
    double heading_rad = 0;              ///< with its frame's heading.
  };

  void Advance(std::int64_t now_ns);
  void Prune(std::int64_t now_ns);
  const Frame* Find(std::uint64_t tick) const;
  /// Judges the deferred command against the frames held at `now_ns`.
  void JudgePending(std::int64_t now_ns);
  /// Counts a dropped command and makes `reason` the status of a zero output.
  void Count(GateStatus reason);

  std::int64_t command_timeout_ns_;
  std::int64_t pose_timeout_ns_;
  std::deque<Frame> frames_;                  ///< Arrival order, the last pose_timeout.
  std::optional<std::uint64_t> newest_tick_;  ///< Tick of the last frame received.
  std::optional<Held> active_;                ///< The command that passes now.
  std::optional<Held> pending_;               ///< The newest command, waiting for its frame.
  GateStatus idle_status_ = GateStatus::kNoCommand;
  bool fresh_ = false;
  std::int64_t last_ns_ = 0;
  GateCounts counts_;
};

}  // namespace swarm::driver
