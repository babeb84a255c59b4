#pragma once
/// @file The robot driver's configuration (docs/driver.md): which kind of robot, the safety
/// timeouts, and the robot's own settings.
///
/// ```yaml
/// kind: create_oi            # create_oi | ros2_cmd_vel (required)
/// command_timeout: 0.5       # s, 0.01..2, default 0.5: no fresh command this long -> stop
/// pose_timeout: 0.1          # s, 0.01..1, default 0.1: a command for tick k is used only while
///                            # this driver received PoseFrame k (own pose valid) at most this
///                            # long ago
/// create_oi:                 # iRobot Create / Create 2 Open Interface; only with that kind
///   port: /dev/ttyUSB0       # serial device (required)
///   baud: 115200             # required: Create 2 115200, Create 1 57600; one of the OI's
///                            # rates termios supports (300 ... 115200)
///   mode: safe               # safe | full, default safe
///   wheelbase: 0.235         # m, 0.05..1, required: Create 2 0.235, Create 1 0.258
///   max_wheel_speed: 0.5     # m/s, in (0, 0.5], default 0.5 (the OI's 500 mm/s)
/// ros2_cmd_vel:              # geometry_msgs/Twist on a ROS 2 topic; only with that kind
///   namespace: /robot1       # ROS 2 namespace (required; "/" for none; at most 245 characters)
///   topic: cmd_vel           # default cmd_vel; absolute ("/x/cmd_vel") ignores the namespace;
///                            # fully qualified at most 247 characters (dds/ros2.hpp: ROS 2's
///                            # name rules, which are checked here)
///   domain: 0                # optional ROS_DOMAIN_ID 0..232; default: the swarm's --domain
/// ```
/// Unknown fields, missing required ones and the other kind's block are refused. Why the
/// timeouts are bounded: kMinTimeoutS, kMaxCommandTimeoutS, kMaxPoseTimeoutS.
/// Errors: ConfigError "FILE:LINE:COL: FIELD = VALUE: problem" (swarm::config::Reader).

#include <optional>
#include <string>
#include <variant>

#include "swarm/config/yaml_reader.hpp"

namespace swarm::driver {

using ConfigError = swarm::config::ConfigError;

/// Shortest command_timeout and pose_timeout, s: one tick at the runtime's 100 Hz; a shorter one
/// would stop the robot between any two commands.
inline constexpr double kMinTimeoutS = 0.01;
/// Longest command_timeout, s: a robot whose agent stops keeps driving on its last command this
/// long, up to 1 m at the Create's 0.5 m/s.
inline constexpr double kMaxCommandTimeoutS = 2.0;
/// Longest pose_timeout, s: a command is applied this long after the pose it answered, in which
/// a robot at 0.5 m/s moves 0.5 m from where its agent saw it.
inline constexpr double kMaxPoseTimeoutS = 1.0;

/// Wheelbase bounds, m: a Create's is 0.235 or 0.258; outside them it is a unit mistake (mm).
inline constexpr double kMinWheelbaseM = 0.05;
inline constexpr double kMaxWheelbaseM = 1.0;

/// Open Interface operating mode while driving. Safe: the robot stops itself on cliffs, wheel
/// drops and the charger; Full: no such reflexes.
enum class OiMode { kSafe, kFull };

/// An iRobot Create or Create 2 on a serial port.
struct CreateOiConfig {
  std::string port;
  int baud = 115200;
  OiMode mode = OiMode::kSafe;
  double wheelbase_m = 0.235;
  double max_wheel_speed_mps = 0.5;
};

/// A ROS 2 base (Create 3, TurtleBot 4, ...) taking geometry_msgs/Twist on cmd_vel.
struct CmdVelConfig {
  std::string ros_namespace;
  std::string topic = "cmd_vel";
  std::string dds_topic;      ///< The DDS topic name, "rt/" + namespace + topic.
  std::optional<int> domain;  ///< ROS_DOMAIN_ID; nullopt: the swarm's domain.
};

struct DriverConfig {
  double command_timeout_s = 0.5;
  double pose_timeout_s = 0.1;
  std::variant<CreateOiConfig, CmdVelConfig> robot;  ///< The `kind` and its block.
};

/// Loads and checks a config file; throws ConfigError naming the file, field and value.
DriverConfig LoadDriverConfigFile(const std::string& path);
DriverConfig LoadDriverConfigText(const std::string& yaml, const std::string& source_name);

}  // namespace swarm::driver
