#include "stepping.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <cmath>

#include "swarm/runtime/clock.hpp"

namespace swarm::simworld {
namespace {

std::string JoinIds(const std::vector<int>& ids) {
  std::string s;
  for (int id : ids) s += (s.empty() ? "" : ", ") + std::to_string(id);
  return s;
}

std::string Seconds(double s) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", s);
  return buf;
}

const runtime::ReadyKey kRecorder{runtime::kRoleRecorder, -1};

}  // namespace

// ---------------------------------------------------------------------------------------------
LockstepStepper::LockstepStepper(const StepContext& context, runtime::ReadyBoard& ready,
                                 bool recorder, double timeout_s)
    : c_(context), ready_(ready), recorder_(recorder), timeout_s_(timeout_s) {}

bool LockstepStepper::WaitFor(const std::function<bool()>& done) {
  const auto deadline = std::chrono::steady_clock::now() +
                        std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                            std::chrono::duration<double>(timeout_s_));
  for (;;) {
    // swarm/ready stays attached (the recorder's progress comes on it), so every wake-up takes
    // it: a sample left unread (an agent's late re-announcement, the recorder's progress while
    // commands are awaited) keeps data-available set and turns each wait into a busy loop (seen:
    // 4x the CPU and 0.6x the ticks/s at N = 16, docs/refactor-figures.md, (e)).
    ready_.Take();
    if (done()) return true;
    if (c_.stopping()) return false;
    const auto now = std::chrono::steady_clock::now();
    if (now >= deadline) return false;
    c_.waitset.wait(std::min<dds::Duration>(deadline - now, std::chrono::milliseconds(100)));
  }
}

bool LockstepStepper::RecorderThrough(std::int64_t tick) const {
  return ready_.ThroughTick(kRecorder) >= tick;
}

bool LockstepStepper::Next(std::int64_t k, std::vector<Command>& commands) {
  const auto tick = static_cast<std::uint64_t>(k);
  if (!WaitFor([&] {
        c_.inbox.Drain();
        return c_.inbox.AllFor(tick);
      })) {
    if (!c_.stopping()) {
      error_ = "lockstep: no command for tick " + std::to_string(k) + " within " +
               Seconds(timeout_s_) + " s from robot(s) " + JoinIds(c_.inbox.MissingFor(tick));
    }
    return false;
  }
  // Frame k + 1 may be written once the recorder has every row up to k + 1 - window.
  const std::int64_t needed = k + 1 - kRecorderWindow;
  if (recorder_ && needed >= 0 && !RecorderThrough(needed)) {
    ++c_.stats.recorder_waits;
    if (!WaitFor([&] { return RecorderThrough(needed); })) {
      if (!c_.stopping()) {
        error_ = "lockstep: the recorder has not recorded tick " + std::to_string(needed) +
                 " within " + Seconds(timeout_s_) +
                 " s (its last: " + std::to_string(ready_.ThroughTick(kRecorder)) + ")";
      }
      return false;
    }
  }
  for (std::size_t i = 0; i < commands.size(); ++i) {
    if (!c_.scenario.robots[i].script) commands[i] = c_.inbox.latest(i).command;
  }
  return true;
}

void LockstepStepper::Finish(std::int64_t last_tick) {
  const auto tick = static_cast<std::uint64_t>(last_tick);
  // The last frame is not stepped, but its commands belong to the record.
  if (!WaitFor([&] {
        c_.inbox.Drain();
        return c_.inbox.AllFor(tick);
      }) &&
      !c_.stopping()) {
    spdlog::warn("lockstep: no command for the last tick {} from robot(s) {}", last_tick,
                 JoinIds(c_.inbox.MissingFor(tick)));
  }
  if (recorder_ && !WaitFor([&] { return RecorderThrough(last_tick); }) && !c_.stopping()) {
    spdlog::error("lockstep: the recorder has recorded only through tick {} of {} after {} s",
                  ready_.ThroughTick(kRecorder), last_tick, timeout_s_);
  }
}

// ---------------------------------------------------------------------------------------------
RealTimeStepper::RealTimeStepper(const StepContext& context, double command_timeout_s,
                                 double command_max_age_s)
    : c_(context),
      timeout_ns_(static_cast<std::int64_t>(command_timeout_s * 1e9)),
      max_age_ticks_(static_cast<std::uint64_t>(
          std::max(1.0, std::round(command_max_age_s * context.scenario.tick_rate_hz)))),
      fresh_(context.scenario.robots.size(), false) {}

bool RealTimeStepper::Next(std::int64_t k, std::vector<Command>& commands) {
  const auto period_ns = static_cast<std::int64_t>(std::llround(c_.scenario.TickPeriod() * 1e9));
  const std::int64_t start = runtime::MonotonicNs();
  next_ns_ = next_ns_ == 0 ? start + period_ns : next_ns_ + period_ns;
  if (start > next_ns_ + period_ns) {
    spdlog::debug("tick {}: {:.1f} ms behind the wall clock, resynchronising", k,
                  static_cast<double>(start - next_ns_) / 1e6);
    next_ns_ = start;
  }
  for (;;) {
    c_.inbox.Drain();
    if (c_.stopping()) return false;
    const std::int64_t now = runtime::MonotonicNs();
    if (now >= next_ns_) break;
    c_.waitset.wait(dds::Duration(next_ns_ - now));
  }
  const std::int64_t now = runtime::MonotonicNs();
  for (std::size_t i = 0; i < commands.size(); ++i) {
    const RobotSpec& robot = c_.scenario.robots[i];
    if (robot.script) continue;
    const CommandInbox::Latest& l = c_.inbox.latest(i);
    const bool recent = l.have && now - l.received_ns <= timeout_ns_;
    // A tick beyond k was never published: as stale as one far behind.
    const auto tick = static_cast<std::uint64_t>(k);
    const bool current = l.have && l.tick <= tick && tick - l.tick <= max_age_ticks_;
    const bool fresh = recent && current;
    if (recent && !current) ++c_.stats.old_commands;
    if (fresh && !fresh_[i]) {
      spdlog::info("robot {}: commands arriving", robot.id);
    } else if (!fresh && fresh_[i]) {
      ++c_.stats.timeouts;
      if (!recent) {
        spdlog::warn("robot {}: no command for {} s, stopping it", robot.id,
                     static_cast<double>(timeout_ns_) / 1e9);
      } else {
        spdlog::warn(
            "robot {}: no command for the last {} s of frames (its newest answers frame {}, the "
            "world is at frame {}), stopping it",
            robot.id, static_cast<double>(max_age_ticks_) * c_.scenario.TickPeriod(), l.tick, k);
      }
    }
    fresh_[i] = fresh;
    commands[i] = fresh ? l.command : Command{};
  }
  return true;
}

}  // namespace swarm::simworld
