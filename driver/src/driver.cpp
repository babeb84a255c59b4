#include "swarm/driver/driver.hpp"

#include <spdlog/spdlog.h>

#include <chrono>

#include "swarm/msg/messages.hpp"
#include "swarm/runtime/clock.hpp"
#include "swarm/runtime/exit_codes.hpp"
#include "swarm/runtime/topics.hpp"
#include "swarm/runtime/wire.hpp"

namespace swarm::driver {

namespace t = runtime::topics;

namespace {

/// Staleness is judged at least this often, data or not.
constexpr auto kWaitTimeout = std::chrono::milliseconds(10);

}  // namespace

std::string CheckModel(const Scenario& scenario, const DriverConfig& config) {
  if (scenario.model == RobotModel::kSingleIntegrator &&
      std::holds_alternative<CreateOiConfig>(config.robot)) {
    return "scenario '" + scenario.name +
           "' is a single-integrator scenario: its (vx, vy) commands cannot drive an iRobot "
           "Create (a unicycle); use a unicycle scenario, or kind: ros2_cmd_vel for a holonomic "
           "base";
  }
  return "";
}

Driver::Driver(runtime::Bus& bus, const Scenario& scenario, int index, const DriverConfig& config,
               Actuator& actuator, const runtime::StopSignals& stop,
               const runtime::PeerWatch* peers)
    : scenario_(scenario),
      index_(index),
      id_(scenario.robots[index].id),
      config_(config),
      actuator_(actuator),
      stop_(stop),
      gate_(config.command_timeout_s, config.pose_timeout_s),
      // Every frame, not only the newest: the gate matches commands with recent frames.
      poses_(bus, scenario, t::kTickWriterDepth, /*lockstep=*/false, peers),
      command_reader_(bus.command(), t::CommandReaderQos(1, id_)),
      command_origin_(command_reader_.handle()),
      run_end_(bus),
      estop_(bus, "driver " + std::to_string(id_)),
      waitset_(bus.participant()) {
  waitset_.attach(poses_.reader());
  waitset_.attach(command_reader_);
  waitset_.attach(run_end_.reader());
  waitset_.attach(estop_.reader());
  waitset_.attach(stop_.guard());
}

void Driver::TakePoses(std::int64_t now_ns) {
  poses_.Take(now_ns, [&](runtime::FrameReading&& r) {
    const auto k = static_cast<std::size_t>(index_);
    gate_.OnFrame(r.tick, r.present[k], r.poses[k].theta_rad, now_ns);
    ++frames_;
  });
}

void Driver::TakeCommands(std::int64_t now_ns) {
  command_reader_.take([&](const swarm_msg_Command& s, const dds_sample_info_t& info) {
    if (!command_origin_.Accept(s, info, now_ns)) return;  // logs itself
    if (s.robot_id != id_) return;
    if (stopped_) {
      if (const auto n = ignored_while_stopped_.Count(now_ns)) {
        spdlog::warn("ignored {} command(s) under the emergency stop ({} in total)", n,
                     ignored_while_stopped_.total());
      }
      return;
    }
    const auto command = runtime::ReadCommand(s);
    if (!command) {
      if (nonfinite_commands_.Count(now_ns) > 0) {
        spdlog::warn("dropped a non-finite command (tick {}; {} in total)", s.tick,
                     nonfinite_commands_.total());
      }
      return;
    }
    gate_.OnCommand(s.tick, *command, now_ns);
  });
}

bool Driver::TakeStop() {
  if (!estop_.Poll()) return false;
  const bool was = stopped_;
  stopped_ = estop_.Stops(id_);
  if (stopped_ && !was) {
    gate_.ClearCommands();  // nothing received before the stop may pass after its release
    spdlog::warn("emergency stop: zeroing robot {} and ignoring its commands", id_);
  } else if (!stopped_ && was) {
    spdlog::info(
        "emergency stop released for robot {}: new commands pass ({} ignored while "
        "stopped)",
        id_, ignored_while_stopped_.total());
  }
  return stopped_ && !was;
}

GateOutput Driver::Output(std::int64_t now_ns, bool just_stopped) {
  // Not asked meanwhile, so a command's first output (fresh) is not lost while it is held.
  if (!stopped_ && estop_.heard_other()) return gate_.Evaluate(now_ns);
  GateOutput out;
  out.status = stopped_ ? GateStatus::kEmergencyStop : GateStatus::kNoStopHolder;
  out.fresh = just_stopped;
  return out;
}

void Driver::LogMatches() {
  const std::uint32_t pose = poses_.matched();
  const std::uint32_t command = command_reader_.matched_publications();
  if (pose != pose_matched_) spdlog::info("pose publications matched: {}", pose);
  if (command != command_matched_) spdlog::info("command publications matched: {}", command);
  pose_matched_ = pose;
  command_matched_ = command;
}

void Driver::LogTransition(const GateOutput& out) {
  const bool moving = out.status == GateStatus::kMoving;
  if (moving && !moving_) spdlog::info("moving: commands pass");
  if (!moving && moving_) spdlog::warn("stopped: {}", Describe(out.status));
  moving_ = moving;
}

void Driver::LogTotals() const {
  const GateCounts& c = gate_.counts();
  spdlog::info(
      "totals: {} frames; commands: {} accepted, {} zero; dropped: {} stale command, "
      "{} invalid pose, {} stale or missing frame, {} non-finite; {} ignored under an emergency "
      "stop",
      frames_, c.accepted, c.zero, c.stale_command, c.invalid_pose, c.stale_pose,
      nonfinite_commands_.total(), ignored_while_stopped_.total());
}

int Driver::Run() {
  spdlog::info(
      "driver for robot {} (index {}) of '{}' started: {}, command timeout {} s, pose "
      "timeout {} s",
      id_, index_, scenario_.name,
      scenario_.model == RobotModel::kUnicycle ? "unicycle" : "single integrator",
      config_.command_timeout_s, config_.pose_timeout_s);
  for (;;) {
    if (stop_.Requested()) {
      spdlog::info("stop signal {}: stopping the robot", stop_.signal_number());
      break;
    }
    waitset_.wait(kWaitTimeout);
    LogMatches();
    if (const auto end = run_end_.Poll()) {
      spdlog::info("run {} at tick {}: stopping the robot", end->Describe(), end->tick);
      break;
    }
    const std::int64_t now_ns = runtime::MonotonicNs();
    TakePoses(now_ns);
    TakeCommands(now_ns);
    // After the commands: those that came before a release are still ignored, and those that
    // came with a stop are cleared by it.
    const bool just_stopped = TakeStop();
    const std::int64_t eval_ns = runtime::MonotonicNs();
    const GateOutput out = Output(eval_ns, just_stopped);
    LogTransition(out);
    actuator_.Apply(out, eval_ns);
  }
  actuator_.Shutdown();
  LogTotals();
  return runtime::kExitOk;
}

}  // namespace swarm::driver
