#pragma once
/// @file The agent loop of docs/runtime.md: the controller of robot K, or of several robots, as
/// a process. It holds the newest PoseFrame and Connectivity, answers each tick k once both are
/// for k with each robot's command scaled by the sample's step factor (ScaleCommand), and
/// commands zero velocity when its data is stale, incomplete, when it is stopped, or, robot by
/// robot, while an emergency stop (swarm/estop) covers a robot (a zero at once on receipt, then
/// every tick it answers). Live updates of goals and gains (swarm/update) join its LiveScenario
/// as they arrive.
///
/// Several robots in one process (`swarm-agent --id 1-16`) share its participant and its
/// readers, so a host pays Cyclone's per-process cost (receive threads, discovery: N² in the
/// participants) once for them; each robot keeps its own command writer in its own partition
/// (robot-K), exactly as a process of its own would have it (docs/runtime.md, "Many robots in
/// one agent process").
///
/// Threads (docs/runtime.md, "Hot path"): pose frames and connectivity are taken, and the tick
/// answered, by data-available listeners on Cyclone's receive thread, so a sample is acted on
/// without waking this process's own thread. Run()'s thread waits for the rest (run end,
/// estop, live updates, stop signals) and for the moment data would turn stale. Both hold
/// `mu_` for everything they touch, including the writes of commands.

#include <atomic>
#include <cstdint>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "swarm/core/scenario.hpp"
#include "swarm/core/schedule.hpp"
#include "swarm/dds/listener.hpp"
#include "swarm/dds/pubsub.hpp"
#include "swarm/dds/waitset.hpp"
#include "swarm/runtime/bus.hpp"
#include "swarm/runtime/estop.hpp"
#include "swarm/runtime/live_update.hpp"
#include "swarm/runtime/pose_intake.hpp"
#include "swarm/runtime/rate_limited.hpp"
#include "swarm/runtime/ready.hpp"
#include "swarm/runtime/run_end.hpp"
#include "swarm/runtime/signals.hpp"
#include "swarm/runtime/wire.hpp"

namespace swarm::runtime {
class PeerWatch;
}

namespace swarm::agent {

struct AgentOptions {
  double stale_after_s = 0.05;  ///< Data older than this (reception time) -> zero command.
  bool lockstep = false;        ///< Lockstep run: no staleness zeroing (pauses are legal).
};

/// The control loop of one or more robots, at scenario indices runtime::ControlledRobotIndices
/// accepted. Not copyable or movable (it refers to the scenario and the bus).
class Agent {
 public:
  /// `indices`: not empty, no index twice. `peers` (may be null) names intruding writers in
  /// logs.
  Agent(runtime::Bus& bus, const Scenario& scenario, const std::vector<int>& indices,
        const AgentOptions& options, const runtime::StopSignals& stop,
        const runtime::PeerWatch* peers = nullptr);
  Agent(const Agent&) = delete;
  Agent& operator=(const Agent&) = delete;

  /// Runs until RunControl finished/aborted (returns 0) or a stop signal (publishes a zero
  /// command, returns 0). Ticks are answered only while it runs.
  int Run();
  /// Ticks answered so far (any thread); a tick counts once, however many robots.
  std::int64_t answered() const { return answered_.load(); }

 private:
  /// A robot this process controls.
  struct Robot {
    int index;  ///< In the scenario.
    int id;
    dds::Writer<swarm_msg_Command> command_writer;  ///< In partition robot-<id> only.
  };

  struct HeldFrame {
    runtime::FrameReading reading;
    std::int64_t received_ns = 0;
  };
  struct HeldConnectivity {
    std::uint64_t tick = 0;
    runtime::ConnectivityReading reading;  ///< The terms and the tick's step factor.
    std::int64_t received_ns = 0;
  };

  /// The listeners' work: takes poses and connectivity and answers the tick when it can.
  void OnData();
  /// Run()'s thread, after a wait: estop, run end, readiness, updates, staleness. Returns the
  /// run's end once seen.
  std::optional<runtime::RunEnd> OnWake();
  /// How long Run()'s thread may wait: until the held data would turn stale (real time), else
  /// a poll interval.
  dds::Duration WaitTimeout(std::int64_t now_ns) const;
  /// Removes both listeners (waits for a call in progress; mu_ must not be held).
  void StopListening();
  /// The first tick not answered yet (live updates for earlier ticks are late).
  std::int64_t NextTick() const;
  void TakePoses(std::int64_t now_ns);
  void TakeConnectivity(std::int64_t now_ns);
  void LogMatches();
  void CheckStaleness(std::int64_t now_ns);
  void AnswerIfReady(std::int64_t now_ns);
  /// Takes swarm/estop; publishes a zero at once for each robot that just became stopped.
  void TakeStop();
  void Publish(Robot& robot, std::uint64_t tick, const Command& command);
  /// A zero command for every robot (stale data, a stop signal).
  void PublishZeros(std::uint64_t tick);
  /// Waits until each robot's last command reached its matched readers, 500 ms at most in all.
  void WaitForAcks();
  /// Tick a zero command (stale data, stop) is published for.
  std::uint64_t LastKnownTick() const;

  const Scenario& scenario_;
  LiveScenario live_;  ///< scenario_ with the updates due by the last tick answered applied
  IdIndex ids_;
  std::vector<Robot> robots_;
  std::string who_;  ///< "robot 3", "robots 1-16": for logs.
  AgentOptions options_;
  const runtime::StopSignals& stop_;

  runtime::PoseIntake poses_;
  dds::Reader<swarm_msg_Connectivity> connectivity_reader_;
  runtime::RunEndWatch run_end_;
  runtime::ReadyAnnouncer ready_;
  runtime::StopLatch estop_;
  runtime::UpdateFollower updates_;  ///< Live updates (swarm set), added to live_.
  dds::WaitSet waitset_;

  /// Held by the listeners and by Run()'s thread for all of the loop's state: the members
  /// below, live_, the readers' and the intake's takes, ready_, estop_, updates_, the rate
  /// limiters and the command writes. Not held while removing the listeners.
  mutable std::mutex mu_;
  std::optional<HeldFrame> frame_;
  std::optional<HeldConnectivity> connectivity_;
  std::optional<std::uint64_t> last_answered_;
  bool stale_zeroed_ = false;
  std::atomic<std::int64_t> answered_{0};

  // Rate-limited warnings (at most one per second each), with counts since the last report.
  runtime::RateLimited dropped_entries_;
  runtime::RateLimited incomplete_;
  runtime::RateLimited bad_connectivity_;

  std::uint32_t pose_matched_ = 0;
  std::uint32_t connectivity_matched_ = 0;
  std::uint32_t command_matched_ = 0;

  // Last: removed first on destruction, before the state their callbacks use.
  std::optional<dds::DataAvailable> pose_listener_;
  std::optional<dds::DataAvailable> connectivity_listener_;
};

}  // namespace swarm::agent
