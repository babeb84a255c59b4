#pragma once
/// @file Where the gate's output goes: an iRobot Create over its serial Open Interface, or a
/// ROS 2 base through geometry_msgs/Twist on cmd_vel (docs/driver.md).

#include <cstdint>
#include <optional>

#include "ros2.h"
#include "swarm/core/kinematics.hpp"
#include "swarm/dds/dds.hpp"
#include "swarm/driver/config.hpp"
#include "swarm/driver/gate.hpp"
#include "swarm/driver/oi.hpp"
#include "swarm/driver/serial.hpp"

namespace swarm::driver {

/// One robot's actuators. The destructor of each implementation stops the robot (errors
/// ignored) if Shutdown() was not called, so an exception leaving the loop stops it too.
class Actuator {
 public:
  virtual ~Actuator() = default;
  /// Applies the gate's output at `now_ns` (monotonic); called every loop iteration.
  virtual void Apply(const GateOutput& out, std::int64_t now_ns) = 0;
  /// Stops the robot and ends the session; at most once, the last call.
  virtual void Shutdown() = 0;
};

/// The output an emergency stop gives on receipt (fresh kEmergencyStop): every actuator then
/// sends its zero at once, even when its last output was zero already.
bool StopsNow(const GateOutput& out);

/// Drive Direct is re-sent at least this often while the speeds stay the same (a lost byte
/// costs at most this long).
inline constexpr std::int64_t kOiRefreshNs = 200'000'000;

/// An iRobot Create / Create 2: Drive Direct with the unicycle command's wheel speeds
/// (oi::WheelSpeedsFor), zero unless the gate says kMoving; sent when the speeds change and
/// every kOiRefreshNs. Single-integrator commands are not for it (the driver refuses them).
class CreateOiActuator final : public Actuator {
 public:
  /// Opens the session: Start, then the config's mode (Safe or Full). Throws SerialError.
  CreateOiActuator(SerialPort port, const CreateOiConfig& config);
  ~CreateOiActuator() override;
  CreateOiActuator(const CreateOiActuator&) = delete;
  CreateOiActuator& operator=(const CreateOiActuator&) = delete;

  void Apply(const GateOutput& out, std::int64_t now_ns) override;
  /// Drive Direct 0 0, then Start (Passive mode); the port closes with the object.
  void Shutdown() override;

 private:
  void Send(oi::WheelSpeeds speeds, std::int64_t now_ns);

  SerialPort port_;
  CreateOiConfig config_;
  std::optional<oi::WheelSpeeds> last_;
  std::int64_t last_sent_ns_ = 0;
  std::int64_t drive_commands_ = 0;
  bool ended_ = false;
};

/// While stopped, the zero Twist is repeated this often (2 Hz).
inline constexpr std::int64_t kStoppedTwistPeriodNs = 500'000'000;

/// The Twist of a command in the robot's body frame. Unicycle: linear.x = v, angular.z = omega.
/// Single integrator (a holonomic base): the world-frame (vx, vy) rotated by -heading into
/// (linear.x, linear.y); angular.z = 0. Every other field is zero.
geometry_msgs_msg_dds__Twist_ TwistFor(RobotModel model, const Command& command,
                                       double heading_rad);

/// A ROS 2 base: geometry_msgs/msg/Twist on the config's topic, ROS 2's default QoS (reliable,
/// volatile, keep-last 10), XCDR1 (idl/ros2.idl). Each command the gate accepts (fresh,
/// kMoving) is published once; a zero Twist on every change to stopped, then every
/// kStoppedTwistPeriodNs while stopped. Logs the number of matched ROS 2 subscriptions when it
/// changes ("cmd_vel subscriptions matched: N").
class CmdVelActuator final : public Actuator {
 public:
  /// The topic and writer, in `participant` (on the ROS 2 domain).
  CmdVelActuator(const dds::Participant& participant, const CmdVelConfig& config, RobotModel model);
  ~CmdVelActuator() override;
  CmdVelActuator(const CmdVelActuator&) = delete;
  CmdVelActuator& operator=(const CmdVelActuator&) = delete;

  void Apply(const GateOutput& out, std::int64_t now_ns) override;
  /// Publishes a zero Twist and waits (at most 0.5 s) until matched readers acknowledge it.
  void Shutdown() override;

 private:
  void Publish(const geometry_msgs_msg_dds__Twist_& twist);

  dds::Topic<geometry_msgs_msg_dds__Twist_> topic_;
  dds::Writer<geometry_msgs_msg_dds__Twist_> writer_;
  RobotModel model_;
  bool moving_ = false;
  std::optional<std::int64_t> last_zero_ns_;
  std::int64_t published_ = 0;
  std::uint32_t matched_ = 0;
  bool ended_ = false;
};

}  // namespace swarm::driver
