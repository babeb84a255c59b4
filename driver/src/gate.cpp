#include "swarm/driver/gate.hpp"

#include <cassert>
#include <cmath>

namespace swarm::driver {
namespace {

/// Frames held at most, whatever pose_timeout is (10 s at 100 Hz): bounds the memory.
constexpr std::size_t kMaxFrames = 1024;

std::int64_t Ns(double s) {
  assert(s > 0 && std::isfinite(s));
  return static_cast<std::int64_t>(std::llround(s * 1e9));
}

bool IsZero(const Command& c) {
  return c.vx_mps == 0.0 && c.vy_mps == 0.0 && c.v_mps == 0.0 && c.omega_radps == 0.0;
}

}  // namespace

const char* Describe(GateStatus status) {
  switch (status) {
    case GateStatus::kMoving:
      return "moving";
    case GateStatus::kCommandedZero:
      return "commanded zero";
    case GateStatus::kNoCommand:
      return "no command yet";
    case GateStatus::kStaleCommand:
      return "stale command (none within command_timeout, or none for the recent frames)";
    case GateStatus::kInvalidPose:
      return "invalid pose (own pose not valid in the command's frame)";
    case GateStatus::kStalePose:
      return "stale pose (no frame within pose_timeout for the command)";
    case GateStatus::kEmergencyStop:
      return "emergency stop (swarm/estop)";
    case GateStatus::kNoStopHolder:
      return "no answer on swarm/estop yet (a stop may be latched)";
  }
  return "?";
}

CommandGate::CommandGate(double command_timeout_s, double pose_timeout_s)
    : command_timeout_ns_(Ns(command_timeout_s)), pose_timeout_ns_(Ns(pose_timeout_s)) {}

void CommandGate::Advance(std::int64_t now_ns) {
  assert(now_ns >= last_ns_);
  last_ns_ = now_ns;
}

void CommandGate::Prune(std::int64_t now_ns) {
  while (!frames_.empty() &&
         (now_ns - frames_.front().received_ns > pose_timeout_ns_ || frames_.size() > kMaxFrames)) {
    frames_.pop_front();
  }
}

const CommandGate::Frame* CommandGate::Find(std::uint64_t tick) const {
  for (auto it = frames_.rbegin(); it != frames_.rend(); ++it) {
    if (it->tick == tick) return &*it;
  }
  return nullptr;
}

void CommandGate::Count(GateStatus reason) {
  switch (reason) {
    case GateStatus::kStaleCommand:
      ++counts_.stale_command;
      break;
    case GateStatus::kInvalidPose:
      ++counts_.invalid_pose;
      break;
    case GateStatus::kStalePose:
      ++counts_.stale_pose;
      break;
    default:
      assert(false && "not a drop reason");
  }
  idle_status_ = reason;
}

void CommandGate::OnFrame(std::uint64_t tick, bool own_valid, double heading_rad,
                          std::int64_t received_ns) {
  Advance(received_ns);
  frames_.push_back({tick, own_valid, heading_rad, received_ns});
  newest_tick_ = tick;
  Prune(received_ns);
}

void CommandGate::OnCommand(std::uint64_t tick, const Command& command, std::int64_t received_ns) {
  Advance(received_ns);
  if (IsZero(command)) {
    pending_.reset();
    active_ = Held{tick, command, received_ns};
    fresh_ = true;
    ++counts_.zero;
    return;
  }
  JudgePending(received_ns);
  // Still waiting: its frame did not come before the next command, which replaces it.
  if (pending_) Count(GateStatus::kStalePose);
  pending_ = Held{tick, command, received_ns};
}

void CommandGate::JudgePending(std::int64_t now_ns) {
  if (!pending_) return;
  if (const Frame* f = Find(pending_->tick)) {
    if (!f->own_valid) {
      Count(GateStatus::kInvalidPose);
      active_.reset();
    } else if (now_ns - f->received_ns > pose_timeout_ns_) {
      Count(GateStatus::kStalePose);
      active_.reset();
    } else {
      active_ = *pending_;
      active_->frame_received_ns = f->received_ns;
      active_->heading_rad = f->heading_rad;
      fresh_ = true;
      ++counts_.accepted;
    }
    pending_.reset();
    return;
  }
  const bool skipped = newest_tick_ && pending_->tick <= *newest_tick_;
  if (skipped || now_ns - pending_->received_ns > pose_timeout_ns_) {
    Count(GateStatus::kStalePose);
    active_.reset();
    pending_.reset();
  }
}

void CommandGate::ClearCommands() {
  active_.reset();
  pending_.reset();
  fresh_ = false;
  idle_status_ = GateStatus::kNoCommand;
}

GateOutput CommandGate::Evaluate(std::int64_t now_ns) {
  Advance(now_ns);
  Prune(now_ns);
  JudgePending(now_ns);
  GateOutput out;
  if (active_ && now_ns - active_->received_ns > command_timeout_ns_) {
    if (IsZero(active_->command)) {
      idle_status_ = GateStatus::kStaleCommand;  // a zero expiring drops nothing
    } else {
      Count(GateStatus::kStaleCommand);
    }
    active_.reset();
  }
  if (active_ && !IsZero(active_->command) &&
      now_ns - active_->frame_received_ns > pose_timeout_ns_) {
    // Frames held now are all newer than the command's: when there are any, poses still flow
    // and it is the commands that stopped.
    Count(frames_.empty() ? GateStatus::kStalePose : GateStatus::kStaleCommand);
    active_.reset();
  }
  if (!active_) {
    out.status = idle_status_;
  } else if (IsZero(active_->command)) {
    out.status = GateStatus::kCommandedZero;
  } else {
    out.status = GateStatus::kMoving;
    out.command = active_->command;
    out.heading_rad = active_->heading_rad;
    for (auto it = frames_.rbegin(); it != frames_.rend(); ++it) {
      if (it->own_valid) {
        out.heading_rad = it->heading_rad;
        break;
      }
    }
  }
  out.fresh = fresh_ && active_.has_value();
  fresh_ = false;
  return out;
}

}  // namespace swarm::driver
