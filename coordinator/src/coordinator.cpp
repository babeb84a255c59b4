#include "coordinator.hpp"

#include <spdlog/spdlog.h>

#include <chrono>
#include <cmath>

#include "swarm/core/controller.hpp"
#include "swarm/runtime/wire.hpp"

namespace swarm::coordinator {

namespace t = dds::topics;

namespace {

constexpr dds_attach_t kTokenPose = 1;
constexpr dds_attach_t kTokenRunControl = 2;
constexpr dds_attach_t kTokenStop = 3;
constexpr dds_attach_t kTokenSignal = 4;

dds::Qos WriterQos(std::int32_t strength) {
  dds::Qos q = t::ConnectivityQos(t::kTickWriterDepth);
  q.ownership_strength(strength);
  return q;
}

}  // namespace

Coordinator::Coordinator(runtime::Bus& bus, Scenario scenario, CoordinatorOptions options,
                         const runtime::StopSignals* stop)
    : bus_(bus),
      scenario_(std::move(scenario)),
      options_(options),
      stop_(stop),
      guard_(bus.participant()),
      pose_reader_(bus.pose(), t::PoseQos(options.lockstep ? t::kTickWriterDepth : 1)),
      run_control_reader_(bus.run_control(), t::LatchedQos()),
      writer_(bus.connectivity(), WriterQos(options.strength)),
      waitset_(bus.participant()) {
  waitset_.attach(pose_reader_, kTokenPose);
  waitset_.attach(run_control_reader_, kTokenRunControl);
  waitset_.attach(guard_, kTokenStop);
  if (stop_ != nullptr) waitset_.attach(stop_->guard(), kTokenSignal);
}

void Coordinator::RequestStop() {
  stop_requested_ = true;
  guard_.trigger();
}

bool Coordinator::Stopping() const {
  return stop_requested_.load() || (stop_ != nullptr && stop_->Requested());
}

void Coordinator::OnFrame(const msg::PoseFrame& wire_frame) {
  ++stats_.frames;
  const runtime::FrameReading frame = runtime::ReadPoseFrame(scenario_, wire_frame);
  const bool complete = frame.Complete();
  if (!complete || frame.HadBadEntries()) {
    if (!complete) ++stats_.incomplete;
    ++skipped_since_warn_;
    const std::int64_t now = runtime::MonotonicNs();
    if (now - last_warn_ns_ >= 1'000'000'000) {
      int missing = 0;
      for (bool p : frame.present) missing += p ? 0 : 1;
      spdlog::warn(
          "pose frame {}: {} robot(s) without a usable pose ({} non-finite, {} unknown id, {} "
          "marked invalid){}; {} bad frame(s) since the last warning ({} skipped in total)",
          frame.tick, missing, frame.dropped_nonfinite, frame.dropped_unknown_id,
          frame.marked_invalid, complete ? "" : ", no connectivity for this tick",
          skipped_since_warn_, stats_.incomplete.load());
      last_warn_ns_ = now;
      skipped_since_warn_ = 0;
    }
    if (!complete) return;
  }

  const Positions x = PositionsOf(frame.poses);
  const CoordinatorTerms computed =
      ComputeCoordinatorTerms(x, scenario_.controller, lambda2_state_);
  const ConnectivityTerms& terms = computed.terms;
  const double lambda2 = computed.lambda2;
  const msg::Connectivity sample =
      runtime::MakeConnectivity(scenario_, frame.tick, frame.stamp_ns, terms, lambda2);
  writer_.write(msg::WireView(sample));
  ++stats_.published;

  // D <= alpha: the barrier failed (log D = -inf when disconnected, so alpha = 0 works too).
  const bool lost =
      !terms.connected || terms.log_det_m <= std::log(scenario_.controller.connectivity.alpha);
  if (!have_state_ || lost != lost_) {
    if (lost) {
      spdlog::warn("tick {}: connectivity lost (D = {:.3g} <= alpha = {}, lambda2 = {:.3g})",
                   frame.tick, std::exp(terms.log_det_m), scenario_.controller.connectivity.alpha,
                   lambda2);
    } else if (have_state_) {
      spdlog::info("tick {}: connectivity restored (D = {:.3g}, lambda2 = {:.3g})", frame.tick,
                   std::exp(terms.log_det_m), lambda2);
    }
    have_state_ = true;
    lost_ = lost;
  }
}

int Coordinator::Run() {
  spdlog::info("coordinating scenario '{}' ({} robots), strength {}, {} mode, domain {}",
               scenario_.name, scenario_.robots.size(), options_.strength,
               options_.lockstep ? "lockstep" : "real-time", bus_.participant().domain_id());
  for (;;) {
    const uint32_t writers = pose_reader_.matched_publications();
    if (writers != pose_writers_) {
      spdlog::info("pose publishers matched: {}", writers);
      pose_writers_ = writers;
    }
    const uint32_t readers = writer_.matched_subscriptions();
    if (readers != connectivity_readers_) {
      spdlog::info("connectivity readers matched: {}", readers);
      connectivity_readers_ = readers;
    }

    pose_reader_.take([&](const swarm_msg_PoseFrame& f, const dds_sample_info_t&) {
      OnFrame(msg::FromWire(f));
    });
    bool end = false;
    run_control_reader_.take([&](const swarm_msg_RunControl& rc, const dds_sample_info_t&) {
      if (rc.state == static_cast<std::int32_t>(runtime::RunState::kFinished) ||
          rc.state == static_cast<std::int32_t>(runtime::RunState::kAborted)) {
        spdlog::info("run {} at tick {}: exiting ({} frames, {} connectivity samples, {} skipped)",
                     rc.state == static_cast<std::int32_t>(runtime::RunState::kFinished)
                         ? "finished"
                         : "aborted",
                     rc.tick, stats_.frames.load(), stats_.published.load(),
                     stats_.incomplete.load());
        end = true;
      }
    });
    if (end) return 0;
    if (Stopping()) {
      spdlog::info("stop requested: exiting ({} frames, {} connectivity samples, {} skipped)",
                   stats_.frames.load(), stats_.published.load(), stats_.incomplete.load());
      return 0;
    }
    waitset_.wait(std::chrono::milliseconds(200));
  }
}

}  // namespace swarm::coordinator
