#pragma once
/// @file The simulated world of the distributed runtime (docs/runtime.md, "One tick"): publishes
/// the scenario (latched), waits until every expected process is ready (runtime/ready.hpp),
/// then publishes PoseFrame(k) for k = 0..K, stepping the world with the robots' commands
/// between frames by its stepping policy (stepping.hpp: lockstep or real time), then
/// RunControl{K, finished} (latched). Frame K is published, not stepped, as in the reference
/// runner. Scripted robots follow their script (RobotCommand) and take no commands.
/// Control-loop latency: loop_latency.hpp.

#include <atomic>
#include <cstdint>
#include <string>
#include <vector>

#include "command_inbox.hpp"
#include "loop_latency.hpp"
#include "stats.hpp"
#include "swarm/core/scenario.hpp"
#include "swarm/dds/waitset.hpp"
#include "swarm/msg/messages.hpp"
#include "swarm/runtime/bus.hpp"
#include "swarm/runtime/estop.hpp"
#include "swarm/runtime/signals.hpp"
#include "swarm/runtime/world_link.hpp"

namespace swarm::simworld {

struct WorldOptions {
  bool lockstep = false;
  /// Real time: a command received longer ago than this is replaced by zero.
  double command_timeout_s = 0.5;
  /// Real time: a command answering a frame older than this (in the scenario's ticks behind
  /// the frame being stepped from) is replaced by zero. Agents judge freshness by reception
  /// time, so one that was frozen answers the frames queued meanwhile as if fresh; the world
  /// knows their age. As long as the command timeout, so a robot never moves on data older
  /// than either; 0.1 s (the drivers' pose_timeout) stopped robots ~2.6 times a second each
  /// under 20 % packet loss, where repairs make commands 250 ms late at p90.
  double command_max_age_s = 0.5;
  /// How long to wait for every expected process before frame 0 (lockstep aborts without
  /// them; real time starts anyway, with a warning).
  double wait_peers_s = 10.0;
  /// Lockstep: how long to wait for the commands (and the recorder) of one tick.
  double lockstep_timeout_s = 5.0;
  /// After RunControl: how long to stay on the bus so readers receive it.
  double linger_s = 0.5;
  /// swarm/pose readers to wait for (the writer's count); < 0 means one per expected process.
  int pose_readers = -1;
  /// swarm/command writers to wait for; < 0 means one per non-scripted robot.
  int command_writers = -1;
  /// Wait for a recorder (readiness, and in lockstep its progress: back-pressure).
  bool expect_recorder = true;
  /// Keep every tick's latency for WriteLatencyJson (memory grows with the run).
  bool keep_latency_per_tick = false;
};

class World {
 public:
  /// `doc` is what is published on swarm/scenario (the file's text). `stop` (may be null) is
  /// checked besides RequestStop(); its guard must belong to bus.participant().
  World(runtime::Bus& bus, Scenario scenario, msg::ScenarioDoc doc, WorldOptions options,
        const runtime::StopSignals* stop = nullptr);
  World(const World&) = delete;
  World& operator=(const World&) = delete;

  /// Runs the whole run. Returns kExitOk when finished or stopped (RunControl finished or
  /// aborted published), kExitFailure when lockstep peers or commands did not arrive in time
  /// (RunControl aborted published).
  int Run();

  /// Stops Run() from another thread (as a stop signal does).
  void RequestStop();

  const WorldStats& stats() const { return stats_; }
  const Scenario& scenario() const { return scenario_; }
  /// The processes waited for before frame 0 (options resolved).
  const std::vector<runtime::ReadyKey>& ExpectedReady() const { return expected_; }

  /// Control-loop latency so far (call after Run(), or from Run()'s thread).
  LatencySummary Latency() const { return latency_.Summary(); }
  /// Writes a JSON object: mode, robots, controlled, rate_hz, ticks_published, the summary
  /// fields (ns), loop_wall_s (frame 0 published to the tick loop's end) and "latency_ns": one
  /// entry per published tick (null when incomplete) if keep_latency_per_tick.
  /// Throws std::runtime_error when the file cannot be written.
  void WriteLatencyJson(const std::string& path) const;
  /// Seconds from frame 0 to the end of the tick loop (so far, while running; 0 before).
  double LoopWallSeconds() const;

 private:
  bool Stopping() const;
  bool WaitUntilReady();
  void PublishFrame(std::int64_t k);

  runtime::Bus& bus_;
  WorldStats stats_;
  Scenario scenario_;
  WorldOptions options_;
  const runtime::StopSignals* stop_;
  std::atomic<bool> stop_requested_{false};
  std::vector<runtime::ReadyKey> expected_;
  std::size_t controlled_ = 0;

  dds::GuardCondition guard_;
  runtime::WorldLink link_;
  LoopLatency latency_;
  CommandInbox inbox_;
  runtime::StopLatch estop_;  ///< Robots it covers are not stepped (scripted ones too).
  dds::WaitSet waitset_;

  SwarmState state_;
  std::uint32_t pose_readers_seen_ = 0;
  std::int64_t published_upto_ = -1;
  std::int64_t loop_start_ns_ = 0;  // monotonic: frame 0 about to be published
  std::int64_t loop_end_ns_ = 0;    // monotonic: the tick loop left
};

}  // namespace swarm::simworld
