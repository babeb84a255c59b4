#pragma once
/// @file The coordinator of the distributed runtime (docs/runtime.md, step 2): for every complete
/// PoseFrame(k) it computes the terms and lambda2 (ComputeCoordinatorTerms, lambda2 warm-started
/// from the previous frame's eigenvector on the sparse path) and publishes Connectivity(k)
/// (same tick, pose stamp copied, with the tick's step factor: ComputeStepScale, as in the
/// in-process runner) on the exclusive-ownership topic with its strength. Frames with
/// a missing, invalid or non-finite pose get no sample (rate-limited warning); frames the pose
/// intake rejects (another world's, ticks outside the run) are not seen at all. Ends on
/// RunControl finished/aborted or on a stop.
///
/// For its first `rival_wait_s` (discovery takes a moment) it looks for other coordinators
/// (rivals.hpp) before every sample it publishes: one of the same strength makes it refuse to
/// run (exit 2); a weaker one is a standby, a stronger one makes this the standby (both logged).
/// Each look costs one read of the discovery data.
///
/// Live updates (`swarm set`, runtime/live_update.hpp): once the rival check is over, a
/// coordinator that is not a standby arbitrates them (checks each request, gives it a tick at
/// least `update_lead_ticks` after the newest frame, publishes it); a standby follows the
/// primary's. The request reader exists from the start, and the coordinator says it is ready
/// (runtime/ready.hpp) only after the window, once it has answered the requests queued by then:
/// so `swarm set` before `swarm run` is applied at the tick it asked for, in lockstep too, and a
/// run's start waits rival_wait_s.
///
/// Threads (docs/runtime.md, "Hot path"): frames are taken and Connectivity computed and written
/// by a data-available listener on Cyclone's receive thread (one thread wake-up per frame
/// instead of two); Run()'s thread handles the rest (rival check window, readiness, live
/// updates, run end, stop). Both hold `mu_` for the state they share.
///
/// Pose reader depth: 1 in real time (the newest frame wins; a slow coordinator skips stale
/// frames instead of computing terms nobody can use). In lockstep simworld publishes k+1 only
/// after every command k, and agents answer only after Connectivity(k), so at most one frame
/// is outstanding and depth 1 would lose nothing; the reader still keeps kTickWriterDepth
/// frames there, so a run without agents (every robot scripted: simworld does not wait) also
/// gets a sample for every tick.

#include <atomic>
#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>

#include "swarm/core/scenario.hpp"
#include "swarm/core/schedule.hpp"
#include "swarm/dds/entity.hpp"
#include "swarm/dds/listener.hpp"
#include "swarm/dds/pubsub.hpp"
#include "swarm/dds/waitset.hpp"
#include "swarm/runtime/bus.hpp"
#include "swarm/runtime/live_update.hpp"
#include "swarm/runtime/pose_intake.hpp"
#include "swarm/runtime/rate_limited.hpp"
#include "swarm/runtime/ready.hpp"
#include "swarm/runtime/run_end.hpp"
#include "swarm/runtime/signals.hpp"

namespace swarm::runtime {
class PeerWatch;
}

namespace swarm::coordinator {

class RivalWatch;

struct CoordinatorOptions {
  std::int32_t strength = 100;  ///< Ownership strength of the connectivity writer.
  bool lockstep = false;
  /// How long after the start to keep looking for other coordinators.
  double rival_wait_s = 1.0;
  /// Fewest ticks between the newest frame and the first tick an accepted update applies at:
  /// time for the update to reach every agent before it computes that tick.
  std::int64_t update_lead_ticks = 20;
};

/// Counters, readable from another thread while Run() is going.
struct CoordinatorStats {
  std::atomic<std::uint64_t> frames{0};      ///< Pose frames taken.
  std::atomic<std::uint64_t> published{0};   ///< Connectivity samples written.
  std::atomic<std::uint64_t> incomplete{0};  ///< Frames skipped (not Complete()).
  // The step factors published (StepScale; the recorder's summary.json has the same measures).
  std::atomic<std::uint64_t> saturated{0};    ///< Samples with common saturation s < 1.
  std::atomic<std::uint64_t> shortenings{0};  ///< The guard's halvings, summed over samples.
  std::atomic<std::uint64_t> shortened{0};    ///< Samples the guard shortened.
  std::atomic<std::uint64_t> infeasible{0};   ///< Samples where not even a zero step was safe.
};

class Coordinator {
 public:
  /// `stop` (may be null) is checked besides RequestStop(); its guard must belong to
  /// bus.participant(). `peers` (may be null) names other processes in logs.
  Coordinator(runtime::Bus& bus, Scenario scenario, CoordinatorOptions options,
              const runtime::StopSignals* stop = nullptr,
              const runtime::PeerWatch* peers = nullptr);
  ~Coordinator();
  Coordinator(const Coordinator&) = delete;
  Coordinator& operator=(const Coordinator&) = delete;

  /// Runs until RunControl finished/aborted or a stop; returns the exit code (0, or 2 when a
  /// coordinator of the same strength is already there).
  int Run();
  void RequestStop();
  const CoordinatorStats& stats() const { return stats_; }

 private:
  bool Stopping() const;
  /// False when a rival of the same strength is there (logged). Within the first rival_wait_s
  /// only; afterwards, if `end_window` (Run()'s thread: it deletes the discovery reader, which
  /// the listener must not), logs the others once and stops looking.
  bool CheckRivals(bool end_window);
  /// The listener's work: takes the frames that arrived and answers each (OnFrame).
  void OnPoses();
  void OnFrame(const runtime::FrameReading& frame);
  /// Counts and logs tick `tick`'s step factor (a warning, rate-limited, when infeasible).
  void CountStep(std::uint64_t tick, const StepScale& step);
  void LogMatches();
  /// Arbitrates (or, as a standby, follows) the live updates that arrived.
  void TakeUpdates();

  runtime::Bus& bus_;
  /// Guards the loop's state (every member from live_ on but the atomics, the guard and the
  /// waitset) between the listener and Run()'s thread.
  std::mutex mu_;
  Scenario scenario_;
  LiveScenario live_;  ///< scenario_ with the updates due by the last frame applied
  CoordinatorOptions options_;
  const runtime::StopSignals* stop_;
  const runtime::PeerWatch* peers_;
  std::atomic<bool> stop_requested_{false};
  CoordinatorStats stats_;

  dds::GuardCondition guard_;
  runtime::PoseIntake poses_;
  runtime::RunEndWatch run_end_;
  dds::Writer<swarm_msg_Connectivity> writer_;
  std::unique_ptr<RivalWatch> rivals_;  // null once the window is over
  std::int64_t rivals_until_ns_ = 0;
  runtime::ReadyAnnouncer ready_;
  dds::WaitSet waitset_;
  // The arbiter is made at the start, so requests queued before the run have arrived when the
  // window ends; a standby drops it then and follows the primary's updates instead.
  std::unique_ptr<runtime::UpdateArbiter> arbiter_;
  std::optional<runtime::UpdateFollower> follower_;
  bool updates_attached_ = false;  ///< The arbiter's or follower's reader is in waitset_.
  /// What the window's end drops (the discovery reader; a standby's arbiter), for Run() to
  /// delete once mu_ is released (see CheckRivals).
  struct Retired {
    std::unique_ptr<RivalWatch> rivals;
    std::unique_ptr<runtime::UpdateArbiter> arbiter;
  };
  Retired retired_;

  bool standby_ = false;                    ///< A stronger coordinator was seen by the rival check.
  std::optional<std::uint64_t> last_tick_;  ///< Of the newest complete frame.
  Lambda2WarmStart lambda2_state_;
  bool have_state_ = false;
  bool lost_ = false;
  runtime::RateLimited bad_frames_;
  runtime::RateLimited infeasible_steps_;
  std::uint32_t pose_writers_ = 0;
  std::uint32_t connectivity_readers_ = 0;
  bool refused_ = false;  ///< The listener saw a rival of the same strength: Run() exits 2.

  // Last: removed first on destruction, before the state its callback uses.
  std::optional<dds::DataAvailable> pose_listener_;
};

}  // namespace swarm::coordinator
