#pragma once
/// @file The coordinator of the distributed runtime (docs/runtime.md, step 2): for every complete
/// PoseFrame(k) it computes the terms and lambda2 (ComputeCoordinatorTerms, lambda2 warm-started
/// from the previous frame's eigenvector on the sparse path) and publishes Connectivity(k)
/// (same tick, pose stamp copied) on the exclusive-ownership topic with its strength. Frames with
/// a missing, invalid or non-finite pose get no sample (rate-limited warning). Ends on
/// RunControl finished/aborted or on a stop.
///
/// Pose reader depth: 1 in real time (the newest frame wins; a slow coordinator skips stale
/// frames instead of computing terms nobody can use). In lockstep simworld publishes k+1 only
/// after every command k, and agents answer only after Connectivity(k), so at most one frame
/// is outstanding and depth 1 would lose nothing; the reader still keeps kTickWriterDepth
/// frames there, so a run without agents (every robot scripted: simworld does not wait) also
/// gets a sample for every tick.

#include <atomic>
#include <cstdint>

#include "swarm/core/scenario.hpp"
#include "swarm/dds/dds.hpp"
#include "swarm/msg/messages.hpp"
#include "swarm/runtime/bus.hpp"
#include "swarm/runtime/process.hpp"

namespace swarm::coordinator {

struct CoordinatorOptions {
  std::int32_t strength = 100;  ///< Ownership strength of the connectivity writer.
  bool lockstep = false;
};

/// Counters, readable from another thread while Run() is going.
struct CoordinatorStats {
  std::atomic<std::uint64_t> frames{0};       ///< Pose frames taken.
  std::atomic<std::uint64_t> published{0};    ///< Connectivity samples written.
  std::atomic<std::uint64_t> incomplete{0};   ///< Frames skipped (not Complete()).
};

class Coordinator {
 public:
  /// `stop` (may be null) is checked besides RequestStop(); its guard must belong to
  /// bus.participant().
  Coordinator(runtime::Bus& bus, Scenario scenario, CoordinatorOptions options,
              const runtime::StopSignals* stop = nullptr);
  Coordinator(const Coordinator&) = delete;
  Coordinator& operator=(const Coordinator&) = delete;

  /// Runs until RunControl finished/aborted or a stop; returns the exit code (0).
  int Run();
  void RequestStop();
  const CoordinatorStats& stats() const { return stats_; }

 private:
  bool Stopping() const;
  void OnFrame(const msg::PoseFrame& frame);

  runtime::Bus& bus_;
  Scenario scenario_;
  CoordinatorOptions options_;
  const runtime::StopSignals* stop_;
  std::atomic<bool> stop_requested_{false};
  CoordinatorStats stats_;

  dds::GuardCondition guard_;
  dds::Reader<swarm_msg_PoseFrame> pose_reader_;
  dds::Reader<swarm_msg_RunControl> run_control_reader_;
  dds::Writer<swarm_msg_Connectivity> writer_;
  dds::WaitSet waitset_;

  Lambda2WarmStart lambda2_state_;
  bool have_state_ = false;
  bool lost_ = false;
  std::int64_t last_warn_ns_ = 0;
  std::uint64_t skipped_since_warn_ = 0;
  uint32_t pose_writers_ = 0;
  uint32_t connectivity_readers_ = 0;
};

}  // namespace swarm::coordinator
