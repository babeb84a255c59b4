#pragma once
/// @file The agent loop of docs/runtime.md: robot K's controller as a process. It holds the
/// newest PoseFrame and Connectivity, answers each tick k once both are for k with its own
/// command scaled by the sample's step factor (ScaleCommand), and commands zero velocity when
/// its data is stale, incomplete, when it is stopped, or while an emergency stop (swarm/estop)
/// covers its robot (a zero at once on receipt, then every tick it answers). Live updates of
/// goals and gains (swarm/update) join its LiveScenario as they arrive.

#include <cstdint>
#include <optional>

#include "swarm/core/scenario.hpp"
#include "swarm/core/schedule.hpp"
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
  int id = -1;                  ///< Scenario robot id this agent controls.
  double stale_after_s = 0.05;  ///< Data older than this (reception time) -> zero command.
  bool lockstep = false;        ///< Lockstep run: no staleness zeroing (pauses are legal).
};

/// One robot's control loop, for a robot runtime::ControlledRobotIndex accepted. Not copyable
/// or movable (it refers to the scenario and the bus).
class Agent {
 public:
  /// `peers` (may be null) names intruding writers in logs.
  Agent(runtime::Bus& bus, const Scenario& scenario, int index, const AgentOptions& options,
        const runtime::StopSignals& stop, const runtime::PeerWatch* peers = nullptr);
  Agent(const Agent&) = delete;
  Agent& operator=(const Agent&) = delete;

  /// Runs until RunControl finished/aborted (returns 0) or a stop signal (publishes a zero
  /// command, returns 0).
  int Run();
  /// Ticks answered so far (Run()'s thread, or after it).
  std::int64_t answered() const { return answered_; }

 private:
  struct HeldFrame {
    runtime::FrameReading reading;
    std::int64_t received_ns = 0;
  };
  struct HeldConnectivity {
    std::uint64_t tick = 0;
    runtime::ConnectivityReading reading;  ///< The terms and the tick's step factor.
    std::int64_t received_ns = 0;
  };

  void TakePoses(std::int64_t now_ns);
  void TakeConnectivity(std::int64_t now_ns);
  void LogMatches();
  void CheckStaleness(std::int64_t now_ns);
  void AnswerIfReady(std::int64_t now_ns);
  /// Takes swarm/estop; publishes a zero at once when this robot just became stopped.
  void TakeStop();
  void Publish(std::uint64_t tick, const Command& command);
  /// Tick a zero command (stale data, stop) is published for.
  std::uint64_t LastKnownTick() const;

  const Scenario& scenario_;
  LiveScenario live_;  ///< scenario_ with the updates due by the last tick answered applied
  IdIndex ids_;
  int index_;
  int id_;
  AgentOptions options_;
  const runtime::StopSignals& stop_;

  runtime::PoseIntake poses_;
  dds::Reader<swarm_msg_Connectivity> connectivity_reader_;
  runtime::RunEndWatch run_end_;
  dds::Writer<swarm_msg_Command> command_writer_;
  runtime::ReadyAnnouncer ready_;
  runtime::StopLatch estop_;
  runtime::UpdateFollower updates_;  ///< Live updates (swarm set), added to live_.
  dds::WaitSet waitset_;

  std::optional<HeldFrame> frame_;
  std::optional<HeldConnectivity> connectivity_;
  std::optional<std::uint64_t> last_answered_;
  bool stale_zeroed_ = false;
  std::int64_t answered_ = 0;

  // Rate-limited warnings (at most one per second each), with counts since the last report.
  runtime::RateLimited dropped_entries_;
  runtime::RateLimited incomplete_;
  runtime::RateLimited bad_connectivity_;

  std::uint32_t pose_matched_ = 0;
  std::uint32_t connectivity_matched_ = 0;
  std::uint32_t command_matched_ = 0;
};

}  // namespace swarm::agent
