#pragma once
/// @file The driver loop (docs/driver.md): robot K's commands from swarm/command and the pose
/// frames from swarm/pose through the CommandGate to the robot's actuators, until the run ends
/// or a stop signal; the robot is stopped either way.

#include <cstdint>
#include <optional>
#include <string>

#include "swarm/core/scenario.hpp"
#include "swarm/dds/pubsub.hpp"
#include "swarm/dds/waitset.hpp"
#include "swarm/driver/actuator.hpp"
#include "swarm/driver/config.hpp"
#include "swarm/driver/gate.hpp"
#include "swarm/runtime/bus.hpp"
#include "swarm/runtime/command_origin.hpp"
#include "swarm/runtime/estop.hpp"
#include "swarm/runtime/pose_intake.hpp"
#include "swarm/runtime/rate_limited.hpp"
#include "swarm/runtime/run_end.hpp"
#include "swarm/runtime/signals.hpp"

namespace swarm::driver {

/// Why the robot kind cannot drive this scenario's model, or "" when it can: a Create is a
/// unicycle and takes no single-integrator (vx, vy) command.
std::string CheckModel(const Scenario& scenario, const DriverConfig& config);

/// One robot's driver, for a robot runtime::ControlledRobotIndex accepted and after CheckModel
/// succeeded.
class Driver {
 public:
  /// `peers` (may be null) names intruding pose writers in logs.
  Driver(runtime::Bus& bus, const Scenario& scenario, int index, const DriverConfig& config,
         Actuator& actuator, const runtime::StopSignals& stop,
         const runtime::PeerWatch* peers = nullptr);

  /// Runs until RunControl finished/aborted or a stop signal; stops the robot (Shutdown) and
  /// returns 0. An emergency stop on swarm/estop that covers this robot zeroes it on receipt
  /// (the waitset wakes on it) and commands are ignored until it is released; no command passes
  /// before another process has answered on swarm/estop (a stop may be latched there).
  int Run();

 private:
  void TakePoses(std::int64_t now_ns);
  void TakeCommands(std::int64_t now_ns);
  /// Takes swarm/estop; true when this robot just became stopped.
  bool TakeStop();
  /// The gate's output, overridden by the emergency stop.
  GateOutput Output(std::int64_t now_ns, bool just_stopped);
  void LogMatches();
  void LogTransition(const GateOutput& out);
  void LogTotals() const;

  const Scenario& scenario_;
  int index_;
  int id_;
  DriverConfig config_;
  Actuator& actuator_;
  const runtime::StopSignals& stop_;
  CommandGate gate_;

  runtime::PoseIntake poses_;
  dds::Reader<swarm_msg_Command> command_reader_;
  runtime::CommandOrigin command_origin_;
  runtime::RunEndWatch run_end_;
  runtime::StopLatch estop_;
  dds::WaitSet waitset_;

  bool moving_ = false;
  bool stopped_ = false;  ///< An emergency stop covers this robot.
  runtime::RateLimited ignored_while_stopped_;
  std::int64_t frames_ = 0;
  runtime::RateLimited nonfinite_commands_;
  std::uint32_t pose_matched_ = 0;
  std::uint32_t command_matched_ = 0;
};

}  // namespace swarm::driver
