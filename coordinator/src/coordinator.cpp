#include "coordinator.hpp"

#include <spdlog/spdlog.h>

#include <chrono>
#include <cmath>

#include "rivals.hpp"
#include "swarm/core/controller.hpp"
#include "swarm/core/step_scale.hpp"
#include "swarm/runtime/clock.hpp"
#include "swarm/runtime/exit_codes.hpp"
#include "swarm/runtime/topics.hpp"
#include "swarm/runtime/wire.hpp"

namespace swarm::coordinator {

namespace t = runtime::topics;

namespace {

dds::Qos WriterQos(std::int32_t strength) {
  dds::Qos q = t::ConnectivityQos(t::kTickWriterDepth);
  q.ownership_strength(strength);
  return q;
}

}  // namespace

Coordinator::Coordinator(runtime::Bus& bus, Scenario scenario, CoordinatorOptions options,
                         const runtime::StopSignals* stop, const runtime::PeerWatch* peers)
    : bus_(bus),
      scenario_(std::move(scenario)),
      live_(scenario_),
      options_(options),
      stop_(stop),
      peers_(peers),
      guard_(bus.participant()),
      poses_(bus, scenario_, options.lockstep ? t::kTickWriterDepth : 1, options.lockstep, peers),
      run_end_(bus),
      writer_(bus.connectivity(), WriterQos(options.strength)),
      rivals_(std::make_unique<RivalWatch>(bus.participant(), writer_.handle(), peers)),
      rivals_until_ns_(runtime::MonotonicNs() +
                       static_cast<std::int64_t>(options.rival_wait_s * 1e9)),
      ready_(bus, {runtime::kRoleCoordinator, -1}),
      waitset_(bus.participant()),
      arbiter_(std::make_unique<runtime::UpdateArbiter>(bus)) {
  // The pose reader is the listener's (Run()), not the waitset's.
  waitset_.attach(run_end_.reader());
  waitset_.attach(guard_);
  if (stop_ != nullptr) waitset_.attach(stop_->guard());
}

Coordinator::~Coordinator() = default;

void Coordinator::RequestStop() {
  stop_requested_ = true;
  guard_.trigger();
}

bool Coordinator::Stopping() const {
  return stop_requested_.load() || (stop_ != nullptr && stop_->Requested());
}

bool Coordinator::CheckRivals(bool end_window) {
  if (!rivals_) return true;
  const std::vector<Rival> seen = rivals_->Current();
  for (const Rival& r : seen) {
    if (r.strength != options_.strength) continue;
    spdlog::error(
        "another coordinator ({}) publishes swarm/connectivity with strength {} too: agents "
        "would hear either at random. Stop it, or run this one as a standby with a lower "
        "--strength",
        r.identity.empty() ? "identity unknown" : r.identity, r.strength);
    return false;
  }
  if (!end_window || runtime::MonotonicNs() < rivals_until_ns_) return true;
  for (const Rival& r : seen) {
    standby_ = standby_ || r.strength > options_.strength;
    spdlog::info("{} coordinator ({}) with strength {}; this one has {}",
                 r.strength > options_.strength ? "primary" : "standby",
                 r.identity.empty() ? "identity unknown" : r.identity, r.strength,
                 options_.strength);
  }
  spdlog::info("rival check done: no other coordinator with strength {}", options_.strength);
  // Deleted by Run() once mu_ is released: dds_delete waits for the pose listener's call in
  // progress, and that call waits for mu_ (a deadlock seen 1 run in 4 in lockstep).
  retired_.rivals = std::move(rivals_);
  if (standby_) retired_.arbiter = std::move(arbiter_);
  return true;
}

void Coordinator::OnPoses() {
  const std::lock_guard lock(mu_);
  if (refused_) return;
  // A standby follows the primary's updates: one due at this frame's tick must be in first.
  if (follower_)
    follower_->Poll(live_, last_tick_ ? static_cast<std::int64_t>(*last_tick_) + 1 : 0);
  poses_.Take(runtime::MonotonicNs(), [&](runtime::FrameReading&& f) {
    if (refused_) return;
    if (!CheckRivals(false)) {  // within the first rival_wait_s: before every sample published
      refused_ = true;
      guard_.trigger();
      return;
    }
    ready_.Settle();
    OnFrame(f);
  });
}

void Coordinator::OnFrame(const runtime::FrameReading& frame) {
  ++stats_.frames;
  const bool complete = frame.Complete();
  if (!complete) ++stats_.incomplete;
  if (!complete || frame.HadBadEntries()) {
    if (const auto n = bad_frames_.Count(runtime::MonotonicNs())) {
      int missing = 0;
      for (bool p : frame.present) missing += p ? 0 : 1;
      spdlog::warn(
          "pose frame {}: {} robot(s) without a usable pose ({} non-finite or out of the arena, "
          "{} unknown id, {} marked invalid){}; {} bad frame(s) since the last warning ({} "
          "skipped in total)",
          frame.tick, missing, frame.dropped_nonfinite, frame.dropped_unknown_id,
          frame.marked_invalid, complete ? "" : ", no connectivity for this tick", n,
          stats_.incomplete.load());
    }
    if (!complete) return;
  }

  last_tick_ = frame.tick;
  // The goals and gains of this tick (the scenario's schedule applied), as every agent uses them.
  const Scenario& scenario = live_.Advance(static_cast<std::int64_t>(frame.tick));
  const Positions x = PositionsOf(frame.poses);
  const CoordinatorTerms computed = ComputeCoordinatorTerms(x, scenario.controller, lambda2_state_);
  const ConnectivityTerms& terms = computed.terms;
  const double lambda2 = computed.lambda2;
  // The runner's decision for this tick, from the same poses and terms (docs/runtime.md).
  const StepScale step = ComputeStepScale(scenario, frame.poses, terms);
  const msg::Connectivity sample =
      runtime::MakeConnectivity(scenario, frame.tick, frame.stamp_ns, terms, lambda2, step);
  writer_.write(msg::WireView(sample));
  ++stats_.published;
  CountStep(frame.tick, step);

  // D <= alpha: the barrier failed (log D = -inf when disconnected, so alpha = 0 works too).
  const bool lost =
      !terms.connected || terms.log_det_m <= std::log(scenario.controller.connectivity.alpha);
  if (!have_state_ || lost != lost_) {
    if (lost) {
      spdlog::warn("tick {}: connectivity lost (D = {:.3g} <= alpha = {}, lambda2 = {:.3g})",
                   frame.tick, std::exp(terms.log_det_m), scenario.controller.connectivity.alpha,
                   lambda2);
    } else if (have_state_) {
      spdlog::info("tick {}: connectivity restored (D = {:.3g}, lambda2 = {:.3g})", frame.tick,
                   std::exp(terms.log_det_m), lambda2);
    }
    have_state_ = true;
    lost_ = lost;
  }
}

void Coordinator::CountStep(std::uint64_t tick, const StepScale& step) {
  if (step.saturation < 1.0) ++stats_.saturated;
  if (step.shortenings > 0) {
    ++stats_.shortened;
    stats_.shortenings += static_cast<std::uint64_t>(step.shortenings);
    spdlog::debug("tick {}: guard shortened the step {} time(s) ({} for connectivity): s = {}",
                  tick, step.shortenings, step.connectivity_shortenings, step.Factor());
  }
  if (!step.feasible) {
    ++stats_.infeasible;
    if (const auto n = infeasible_steps_.Count(runtime::MonotonicNs())) {
      spdlog::warn(
          "tick {}: not even a zero step keeps D above the guard's floor (scripted robots "
          "drive the swarm across it); {} such tick(s) since the last warning",
          tick, n);
    }
  }
}

void Coordinator::TakeUpdates() {
  if (rivals_) return;  // not yet known whether this one is the primary
  if (!updates_attached_) {
    if (arbiter_) {
      waitset_.attach(arbiter_->reader());
    } else {
      waitset_.attach(follower_.emplace(bus_, "standby coordinator").reader());
    }
    updates_attached_ = true;
  }
  const std::int64_t next = last_tick_ ? static_cast<std::int64_t>(*last_tick_) + 1 : 0;
  if (follower_) follower_->Poll(live_, next);
  if (arbiter_) arbiter_->Poll(live_, next + options_.update_lead_ticks);
}

void Coordinator::LogMatches() {
  const std::uint32_t writers = poses_.matched();
  if (writers != pose_writers_) {
    spdlog::info("pose publishers matched: {}", writers);
    pose_writers_ = writers;
  }
  const std::uint32_t readers = writer_.matched_subscriptions();
  if (readers != connectivity_readers_) {
    spdlog::info("connectivity readers matched: {}", readers);
    connectivity_readers_ = readers;
  }
}

int Coordinator::Run() {
  spdlog::info("coordinating scenario '{}' ({} robots), strength {}, {} mode, domain {}",
               scenario_.name, scenario_.robots.size(), options_.strength,
               options_.lockstep ? "lockstep" : "real-time", bus_.participant().domain_id());
  const auto summary = [&] {
    return std::to_string(stats_.frames.load()) + " frames, " +
           std::to_string(stats_.published.load()) + " connectivity samples, " +
           std::to_string(stats_.incomplete.load()) + " skipped, " +
           std::to_string(poses_.drops().Total()) + " rejected; " +
           std::to_string(stats_.saturated.load()) + " saturated, " +
           std::to_string(stats_.shortenings.load()) + " guard shortenings in " +
           std::to_string(stats_.shortened.load()) + " ticks, " +
           std::to_string(stats_.infeasible.load()) + " infeasible";
  };
  pose_listener_.emplace(poses_.reader(), [this] { OnPoses(); });
  pose_listener_->Drain();  // what arrived before the listener
  const auto leave = [&](int code) {
    pose_listener_.reset();  // waits for a frame in progress; mu_ is not held here
    return code;
  };
  for (;;) {
    Retired retired;  // destroyed after the lock (see CheckRivals)
    {
      const std::lock_guard lock(mu_);
      LogMatches();
      if (refused_ || !CheckRivals(true)) {
        refused_ = true;
        break;
      }
      retired = std::move(retired_);
      TakeUpdates();
      // Ready once the role is known and the queued requests are answered (see the header).
      ready_.Poll(runtime::MonotonicNs(), poses_.matched() > 0 && !rivals_);
      if (const auto end = run_end_.Poll()) {
        spdlog::info("run {} at tick {}: exiting ({})", end->Describe(), end->tick, summary());
        break;
      }
      if (Stopping()) {
        spdlog::info("stop requested: exiting ({})", summary());
        break;
      }
    }
    waitset_.wait(std::chrono::milliseconds(ready_.announced() ? 200 : 20));
    pose_listener_->Rethrow();
  }
  return leave(refused_ ? runtime::kExitBadInput : runtime::kExitOk);
}

}  // namespace swarm::coordinator
