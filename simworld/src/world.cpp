#include "world.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "stepping.hpp"
#include "swarm/runtime/clock.hpp"
#include "swarm/runtime/exit_codes.hpp"
#include "swarm/runtime/wire.hpp"

namespace swarm::simworld {

World::World(runtime::Bus& bus, Scenario scenario, msg::ScenarioDoc doc, WorldOptions options,
             const runtime::StopSignals* stop)
    : bus_(bus),
      scenario_(std::move(scenario)),
      options_(options),
      stop_(stop),
      expected_(runtime::ExpectedReady(scenario_, options_.expect_recorder)),
      controlled_(
          static_cast<std::size_t>(std::count_if(scenario_.robots.begin(), scenario_.robots.end(),
                                                 [](const RobotSpec& r) { return !r.script; }))),
      guard_(bus.participant()),
      link_(bus, doc),
      latency_(scenario_.robots.size(), controlled_, options_.keep_latency_per_tick),
      inbox_(bus, scenario_, latency_, stats_),
      estop_(bus, "simworld"),
      waitset_(bus.participant()),
      state_(InitialState(scenario_)) {
  waitset_.attach(inbox_.reader());
  waitset_.attach(link_.ready().reader());
  waitset_.attach(guard_);
  if (stop_ != nullptr) waitset_.attach(stop_->guard());
}

void World::RequestStop() {
  stop_requested_ = true;
  guard_.trigger();
}

bool World::Stopping() const {
  return stop_requested_.load() || (stop_ != nullptr && stop_->Requested());
}

bool World::WaitUntilReady() {
  const auto want_readers = static_cast<std::uint32_t>(
      options_.pose_readers >= 0 ? options_.pose_readers : static_cast<int>(expected_.size()));
  const auto want_writers = static_cast<std::uint32_t>(
      options_.command_writers >= 0 ? options_.command_writers : static_cast<int>(controlled_));
  spdlog::info("waiting up to {} s for {} to be ready ({} pose reader(s), {} command writer(s))",
               options_.wait_peers_s, runtime::DescribeKeys(expected_), want_readers, want_writers);
  const runtime::ReadyWait wait = link_.WaitUntilReady(
      expected_, want_readers, options_.wait_peers_s, [&] { return Stopping(); },
      [&] { return inbox_.reader().matched_publications() >= want_writers; });
  pose_readers_seen_ = wait.pose_readers;
  if (wait.complete) {
    spdlog::info("peers matched and ready: {} pose reader(s), {} command writer(s)",
                 wait.pose_readers, inbox_.reader().matched_publications());
    return true;
  }
  if (wait.stopped) return false;
  // Lockstep cannot start without every peer; real time starts and late peers join.
  spdlog::log(options_.lockstep ? spdlog::level::err : spdlog::level::warn,
              "peers did not match within {} s: {} of {} pose readers, {} of {} command writers "
              "(agents); not ready: {}{}",
              options_.wait_peers_s, wait.pose_readers, want_readers,
              inbox_.reader().matched_publications(), want_writers,
              wait.missing.empty() ? "none" : runtime::DescribeKeys(wait.missing),
              options_.lockstep ? "" : "; starting anyway");
  return false;
}

void World::PublishFrame(std::int64_t k) {
  // Stamps (idl/swarm.idl): simulated ns since the start in lockstep, wall clock in real time.
  const std::int64_t stamp =
      options_.lockstep ? std::llround(static_cast<double>(k) * scenario_.TickPeriod() * 1e9)
                        : runtime::WallClockNs();
  const msg::PoseFrame frame =
      runtime::MakePoseFrame(scenario_, static_cast<std::uint64_t>(k), stamp, state_.poses);
  latency_.OnPublish(static_cast<std::uint64_t>(k), runtime::MonotonicNs());
  published_upto_ = k;
  link_.Publish(frame);
  ++stats_.frames_published;
  if (!options_.lockstep) {
    const std::uint32_t readers = link_.pose_writer().matched_subscriptions();
    if (readers != pose_readers_seen_) {
      spdlog::info("pose readers matched: {}", readers);
      pose_readers_seen_ = readers;
    }
  }
  const auto every = std::max<std::int64_t>(1, std::llround(10.0 * scenario_.tick_rate_hz));
  if (k > 0 && k % every == 0) {
    spdlog::debug("t = {:.1f} s (tick {}/{})", static_cast<double>(k) * scenario_.TickPeriod(), k,
                  scenario_.TickCount());
  }
}

int World::Run() {
  const std::int64_t total = scenario_.TickCount();
  spdlog::info("scenario '{}': {} robots ({} controlled), {} Hz, {} ticks, {} mode, domain {}",
               scenario_.name, scenario_.robots.size(), controlled_, scenario_.tick_rate_hz, total,
               options_.lockstep ? "lockstep" : "real-time", bus_.participant().domain_id());
  if (!WaitUntilReady() && (options_.lockstep || Stopping())) {
    link_.End(0, runtime::RunState::kAborted, options_.linger_s);
    return Stopping() ? runtime::kExitOk : runtime::kExitFailure;
  }

  const StepContext context{scenario_, inbox_, waitset_, [this] { return Stopping(); }, stats_};
  std::unique_ptr<Stepper> stepper;
  if (options_.lockstep) {
    stepper = std::make_unique<LockstepStepper>(context, link_.ready(), options_.expect_recorder,
                                                options_.lockstep_timeout_s);
  } else {
    // Real time reads swarm/ready no more: a re-announcement arriving later would leave the
    // reader's data-available set and turn every wait into a busy loop (seen: 8.7 ms of CPU
    // per 10 ms tick, bench/tick_profile.sh).
    waitset_.detach(link_.ready().reader());
    stepper = std::make_unique<RealTimeStepper>(context, options_.command_timeout_s,
                                                options_.command_max_age_s);
  }
  std::vector<Command> commands(scenario_.robots.size());
  const ConnectivityTerms no_terms;  // scripts do not use them
  loop_start_ns_ = runtime::MonotonicNs();
  std::int64_t k = 0;
  for (; k <= total; ++k) {
    if (Stopping()) break;
    PublishFrame(k);
    if (k == total) {
      stepper->Finish(k);
      break;
    }
    if (!stepper->Next(k, commands)) {
      if (Stopping()) break;
      spdlog::error("{}", stepper->error());
      loop_end_ns_ = runtime::MonotonicNs();
      link_.End(static_cast<std::uint64_t>(k), runtime::RunState::kAborted, options_.linger_s);
      return runtime::kExitFailure;
    }
    const Positions x = PositionsOf(state_.poses);
    for (std::size_t i = 0; i < commands.size(); ++i) {
      if (scenario_.robots[i].script) {
        commands[i] = RobotCommand(scenario_, static_cast<int>(i), state_.poses, x, no_terms);
      }
    }
    estop_.Poll();
    for (std::size_t i = 0; i < commands.size(); ++i) {
      if (estop_.Stops(scenario_.robots[i].id)) commands[i] = Command{};
    }
    StepWorld(scenario_, commands, state_);
  }

  loop_end_ns_ = runtime::MonotonicNs();
  if (Stopping()) {
    const std::int64_t at = std::min(k, total);
    spdlog::info("stop requested: aborting at tick {}; {}", at, latency_.Text());
    link_.End(static_cast<std::uint64_t>(at), runtime::RunState::kAborted, options_.linger_s);
    return runtime::kExitOk;
  }
  spdlog::info(
      "finished: {} frames published, {} commands accepted, dropped {} non-finite, {} "
      "unknown id, {} for scripted robots, {} not of their partition's robot; {} frames in {:.3f} "
      "s ({:.0f} ticks/s){}; {}",
      stats_.frames_published.load(), stats_.commands_accepted.load(),
      stats_.dropped_nonfinite.load(), stats_.dropped_unknown_id.load(),
      stats_.ignored_scripted.load(), stats_.dropped_misrouted.load(), published_upto_ + 1,
      LoopWallSeconds(),
      LoopWallSeconds() > 0 ? static_cast<double>(published_upto_ + 1) / LoopWallSeconds() : 0.0,
      stats_.recorder_waits.load() > 0
          ? ", " + std::to_string(stats_.recorder_waits.load()) + " tick(s) held for the recorder"
          : std::string(),
      latency_.Text());
  link_.End(static_cast<std::uint64_t>(total), runtime::RunState::kFinished, options_.linger_s);
  return runtime::kExitOk;
}

double World::LoopWallSeconds() const {
  const std::int64_t end = loop_end_ns_ > 0 ? loop_end_ns_ : runtime::MonotonicNs();
  return loop_start_ns_ > 0 ? static_cast<double>(end - loop_start_ns_) / 1e9 : 0.0;
}

void World::WriteLatencyJson(const std::string& path) const {
  const LatencySummary l = latency_.Summary();
  nlohmann::json per_tick = nlohmann::json::array();
  for (const std::int64_t x : latency_.PerTick()) {
    per_tick.push_back(x < 0 ? nlohmann::json(nullptr) : nlohmann::json(x));
  }
  const nlohmann::json j = {{"mode", options_.lockstep ? "lockstep" : "real-time"},
                            {"robots", scenario_.robots.size()},
                            {"controlled", controlled_},
                            {"rate_hz", scenario_.tick_rate_hz},
                            {"ticks_published", published_upto_ + 1},
                            {"loop_wall_s", LoopWallSeconds()},
                            {"unit", "ns"},
                            {"count", l.count},
                            {"missed", l.missed},
                            {"first_complete_tick", l.first_complete_tick},
                            {"p50", l.p50_ns},
                            {"p90", l.p90_ns},
                            {"p99", l.p99_ns},
                            {"max", l.max_ns},
                            {"min", l.min_ns},
                            {"mean", std::llround(l.mean_ns)},
                            {"latency_ns", per_tick}};
  std::ofstream out(path, std::ios::trunc);
  out << j.dump() << '\n';
  if (!out) throw std::runtime_error("cannot write latency file " + path);
}

}  // namespace swarm::simworld
