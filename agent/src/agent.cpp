#include "agent.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cassert>
#include <chrono>
#include <string>

#include "swarm/config/robot_ids.hpp"
#include "swarm/msg/messages.hpp"
#include "swarm/runtime/clock.hpp"
#include "swarm/runtime/exit_codes.hpp"
#include "swarm/runtime/topics.hpp"

namespace swarm::agent {

namespace t = runtime::topics;

namespace {

/// Longest wait: before the run (a match wakes it at once, and readiness is re-announced about
/// every kReannounceNs) and once the listeners answer the ticks (estop, run end, updates wake it
/// at once). Polling at 10 ms until the world started woke each waiting agent's main thread 97
/// times a second (bench/participants_bench.sh), which many agents on one host pay together.
constexpr auto kIdleTimeout = std::chrono::milliseconds(100);

/// How long an exit waits for its last commands to be acknowledged, for all robots together.
constexpr auto kAckWait = std::chrono::milliseconds(500);

std::string MissingIds(const Scenario& scenario, const runtime::FrameReading& r) {
  std::string out;
  for (std::size_t k = 0; k < r.present.size(); ++k) {
    if (r.present[k]) continue;
    if (!out.empty()) out += ",";
    out += std::to_string(scenario.robots[k].id);
  }
  return out;
}

std::vector<int> IdsOf(const Scenario& scenario, const std::vector<int>& indices) {
  std::vector<int> ids;
  for (int index : indices) ids.push_back(scenario.robots[index].id);
  return ids;
}

std::vector<runtime::ReadyKey> ReadyKeys(const std::vector<int>& ids) {
  std::vector<runtime::ReadyKey> keys;
  for (int id : ids) keys.push_back({runtime::kRoleAgent, id});
  return keys;
}

std::string Who(const std::vector<int>& ids) {
  return (ids.size() == 1 ? "robot " : "robots ") + config::DescribeRobotIds(ids);
}

}  // namespace

Agent::Agent(runtime::Bus& bus, const Scenario& scenario, const std::vector<int>& indices,
             const AgentOptions& options, const runtime::StopSignals& stop,
             const runtime::PeerWatch* peers)
    : scenario_(scenario),
      live_(scenario),
      ids_(scenario),
      who_(Who(IdsOf(scenario, indices))),
      options_(options),
      stop_(stop),
      poses_(bus, scenario, 1, options.lockstep, peers),
      connectivity_reader_(bus.connectivity(), t::ConnectivityQos(1)),
      run_end_(bus),
      ready_(bus, ReadyKeys(IdsOf(scenario, indices))),
      estop_(bus, "agent " + config::DescribeRobotIds(IdsOf(scenario, indices))),
      updates_(bus, "agent " + config::DescribeRobotIds(IdsOf(scenario, indices))),
      waitset_(bus.participant()) {
  assert(!indices.empty());
  robots_.reserve(indices.size());
  for (int index : indices) {
    const int id = scenario.robots[index].id;
    robots_.push_back(
        {index, id, dds::Writer<swarm_msg_Command>(bus.command(), t::CommandWriterQos(id))});
  }
  // Poses and connectivity are the listeners' (Run()), not the waitset's.
  waitset_.attach(run_end_.reader());
  waitset_.attach(estop_.reader());
  waitset_.attach(updates_.reader());
  waitset_.attach(stop_.guard());
  waitset_.attach_matched(poses_.reader());  // readiness follows the matches (OnWake)
  waitset_.attach_matched(connectivity_reader_);
}

std::uint64_t Agent::LastKnownTick() const {
  // The last tick answered (a zero for it supersedes that answer); before any answer, the
  // newest frame's tick.
  if (last_answered_) return *last_answered_;
  return frame_ ? frame_->reading.tick : 0;
}

std::int64_t Agent::NextTick() const {
  return last_answered_ ? static_cast<std::int64_t>(*last_answered_) + 1 : 0;
}

void Agent::Publish(Robot& robot, std::uint64_t tick, const Command& command) {
  robot.command_writer.write(runtime::MakeCommand(robot.id, tick, command));
}

void Agent::PublishZeros(std::uint64_t tick) {
  for (Robot& robot : robots_) Publish(robot, tick, Command{});
}

void Agent::WaitForAcks() {
  // One bound for all the writers: a reader that is gone must not hold an exit K times 500 ms.
  const auto deadline = std::chrono::steady_clock::now() + kAckWait;
  for (const Robot& robot : robots_) {
    const auto left = std::max(std::chrono::steady_clock::duration::zero(),
                               deadline - std::chrono::steady_clock::now());
    dds_wait_for_acks(robot.command_writer.handle(),
                      std::chrono::duration_cast<std::chrono::nanoseconds>(left).count());
  }
}

void Agent::TakePoses(std::int64_t now_ns) {
  poses_.Take(now_ns, [&](runtime::FrameReading&& r) {
    ready_.Settle();
    if (r.HadBadEntries()) {
      if (const auto n = dropped_entries_.Count(
              now_ns, static_cast<std::uint64_t>(r.dropped_nonfinite + r.dropped_unknown_id))) {
        spdlog::warn(
            "dropped pose entries: {} since the last warning, non-finite, out of the arena or "
            "of an unknown id (frame {}: {} non-finite, {} unknown id; {} in total)",
            n, r.tick, r.dropped_nonfinite, r.dropped_unknown_id, dropped_entries_.total());
      }
    }
    frame_ = HeldFrame{std::move(r), now_ns};
  });
}

void Agent::TakeConnectivity(std::int64_t now_ns) {
  connectivity_reader_.take([&](const swarm_msg_Connectivity& w, const dds_sample_info_t&) {
    const msg::Connectivity sample = msg::FromWire(w);
    auto reading = runtime::ReadConnectivity(ids_, sample);
    if (!reading) {
      if (const auto n = bad_connectivity_.Count(now_ns)) {
        spdlog::warn("dropped {} connectivity sample(s) that fail validation (tick {})", n,
                     sample.tick);
      }
      return;
    }
    connectivity_ = HeldConnectivity{sample.tick, std::move(*reading), now_ns};
  });
}

// Every wake: reading both matched statuses is also what un-triggers them (attach_matched).
void Agent::LogMatches() {
  const std::uint32_t pose = poses_.matched();
  const std::uint32_t conn = connectivity_reader_.matched_publications();
  // The robot with the fewest: each writer matches the same readers, one by one.
  std::uint32_t cmd = robots_.front().command_writer.matched_subscriptions();
  for (const Robot& robot : robots_)
    cmd = std::min(cmd, robot.command_writer.matched_subscriptions());
  if (pose != pose_matched_) spdlog::info("pose publications matched: {}", pose);
  if (conn != connectivity_matched_) spdlog::info("connectivity publications matched: {}", conn);
  if (cmd != command_matched_) spdlog::info("command subscriptions matched: {}", cmd);
  pose_matched_ = pose;
  connectivity_matched_ = conn;
  command_matched_ = cmd;
}

void Agent::CheckStaleness(std::int64_t now_ns) {
  if (options_.lockstep || !frame_ || !connectivity_) return;
  const std::int64_t age_ns =
      std::max(now_ns - frame_->received_ns, now_ns - connectivity_->received_ns);
  const auto limit_ns = static_cast<std::int64_t>(options_.stale_after_s * 1e9);
  if (age_ns > limit_ns) {
    if (!stale_zeroed_) {
      PublishZeros(LastKnownTick());
      stale_zeroed_ = true;
      spdlog::warn("stale pose/connectivity data (age {:.1f} ms): commanding zero velocity",
                   static_cast<double>(age_ns) / 1e6);
    }
  } else if (stale_zeroed_) {
    stale_zeroed_ = false;
    spdlog::info("data fresh again: resuming");
  }
}

void Agent::TakeStop() {
  std::vector<bool> was;
  for (const Robot& robot : robots_) was.push_back(estop_.Stops(robot.id));
  if (!estop_.Poll()) return;
  std::vector<int> stopped;
  for (std::size_t k = 0; k < robots_.size(); ++k) {
    if (was[k] || !estop_.Stops(robots_[k].id)) continue;
    Publish(robots_[k], LastKnownTick(), Command{});
    stopped.push_back(robots_[k].id);
  }
  if (stopped.empty()) return;
  if (robots_.size() == 1) {
    spdlog::warn("emergency stop: commanding zero velocity until it is released");
  } else {
    spdlog::warn("emergency stop of {}: commanding zero velocity until it is released",
                 Who(stopped));
  }
}

void Agent::AnswerIfReady(std::int64_t now_ns) {
  if (stale_zeroed_ || !frame_ || !connectivity_) return;
  const std::uint64_t k = frame_->reading.tick;
  if (connectivity_->tick != k) return;
  if (last_answered_ && k <= *last_answered_) return;
  last_answered_ = k;
  ++answered_;
  const runtime::FrameReading& r = frame_->reading;
  if (std::all_of(robots_.begin(), robots_.end(),
                  [&](const Robot& robot) { return estop_.Stops(robot.id); })) {
    PublishZeros(k);
    return;
  }
  if (!r.Complete()) {
    if (const auto n = incomplete_.Count(now_ns)) {
      spdlog::warn(
          "frame {} incomplete (no usable pose for robot(s) {}): commanding zero "
          "velocity ({} incomplete frame(s) since the last report)",
          k, MissingIds(scenario_, r), n);
    }
    PublishZeros(k);
    return;
  }
  // Scaled exactly as the in-process runner scales it (1: the raw command bit for bit), with
  // the goals and gains of tick k.
  const Scenario& scenario = live_.Advance(static_cast<std::int64_t>(k));
  const Positions positions = PositionsOf(r.poses);
  for (Robot& robot : robots_) {
    if (estop_.Stops(robot.id)) {
      Publish(robot, k, Command{});
      continue;
    }
    const Command cmd = ScaleCommand(
        scenario, robot.index,
        RobotCommand(scenario, robot.index, r.poses, positions, connectivity_->reading.terms),
        connectivity_->reading.step.Factor());
    Publish(robot, k, cmd);
    spdlog::debug("tick {}: robot {}: vx {} vy {} v {} omega {}", k, robot.id, cmd.vx_mps,
                  cmd.vy_mps, cmd.v_mps, cmd.omega_radps);
  }
}

void Agent::OnData() {
  const std::lock_guard lock(mu_);
  const std::int64_t now_ns = runtime::MonotonicNs();
  // An update due at the tick about to be answered must be in first (a look at its reader).
  updates_.Poll(live_, NextTick());
  TakePoses(now_ns);
  TakeConnectivity(now_ns);
  CheckStaleness(runtime::MonotonicNs());
  AnswerIfReady(now_ns);
}

std::optional<runtime::RunEnd> Agent::OnWake() {
  const std::lock_guard lock(mu_);
  TakeStop();
  LogMatches();
  if (const auto end = run_end_.Poll()) return end;
  const std::int64_t now_ns = runtime::MonotonicNs();
  ready_.Poll(now_ns, pose_matched_ > 0 && connectivity_matched_ > 0);
  updates_.Poll(live_, NextTick());
  CheckStaleness(now_ns);
  return std::nullopt;
}

dds::Duration Agent::WaitTimeout(std::int64_t now_ns) const {
  const std::lock_guard lock(mu_);
  if (!frame_ || !connectivity_ || options_.lockstep || stale_zeroed_) return kIdleTimeout;
  // Stale once the older of the two is stale_after old: wake just after that.
  const std::int64_t stale_at = std::min(frame_->received_ns, connectivity_->received_ns) +
                                static_cast<std::int64_t>(options_.stale_after_s * 1e9);
  const dds::Duration until =
      std::chrono::nanoseconds(stale_at - now_ns) + std::chrono::milliseconds(1);
  return std::clamp<dds::Duration>(until, std::chrono::milliseconds(1), kIdleTimeout);
}

void Agent::StopListening() {
  pose_listener_.reset();
  connectivity_listener_.reset();
}

int Agent::Run() {
  const std::string where =
      robots_.size() == 1 ? " (index " + std::to_string(robots_.front().index) + ")" : "";
  spdlog::info("agent for {}{} of '{}' started: {} robots, {}, stale after {} s{}", who_, where,
               scenario_.name, scenario_.robots.size(),
               scenario_.model == RobotModel::kUnicycle ? "unicycle" : "single integrator",
               options_.stale_after_s, options_.lockstep ? " (lockstep: staleness off)" : "");
  pose_listener_.emplace(poses_.reader(), [this] { OnData(); });
  connectivity_listener_.emplace(connectivity_reader_, [this] { OnData(); });
  pose_listener_->Drain();  // what arrived before the listeners
  for (;;) {
    if (stop_.Requested()) {
      StopListening();  // no answer may follow the zero
      const std::lock_guard lock(mu_);
      const std::uint64_t tick = LastKnownTick();
      PublishZeros(tick);
      // Let the zero commands reach the matched readers before the writers go away.
      WaitForAcks();
      spdlog::info("stop signal {}: published zero command{} (tick {}), exiting",
                   stop_.signal_number(), robots_.size() == 1 ? "" : "s", tick);
      return runtime::kExitOk;
    }
    waitset_.wait(WaitTimeout(runtime::MonotonicNs()));
    pose_listener_->Rethrow();
    connectivity_listener_->Rethrow();
    if (const auto end = OnWake()) {
      StopListening();
      spdlog::info("run {} at tick {}: exiting ({} ticks answered)", end->Describe(), end->tick,
                   answered_.load());
      // The world has the last commands, but the recorder may not yet: deliver them first.
      WaitForAcks();
      return runtime::kExitOk;
    }
  }
}

}  // namespace swarm::agent
