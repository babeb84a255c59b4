#pragma once
/// @file The motion-capture bridge's configuration: which tracker reports become which robot,
/// and how the tracker's 3-D frame maps to the plane of motion. Two kinds of pose source, each
/// optional but at least one present, both allowed at once (robot ids unique across all):
/// VRPN trackers (`trackers:`) and the pose messages of ROS 2 tracking nodes (`ros2:`): one
/// geometry_msgs/msg/PoseStamped topic per body (vrpn_mocap, vrpn_client_ros), or one topic of
/// mocap4r2_msgs/msg/RigidBodies (mocap4r2 drivers) or
/// motion_capture_tracking_interfaces/msg/NamedPoseArray (motion_capture_tracking, Crazyswarm2)
/// whose bodies are mapped by name.
///
/// ```yaml
/// trackers:                          # one entry per VRPN tracker (rigid body or body set)
///   - address: "Tracker0@127.0.0.1:3883"   # NAME@HOST[:PORT], port default 3883
///     bodies:                        # sensor number -> robot id (the scenario's ids)
///       - {sensor: 0, robot: 1}
///       - {sensor: 1, robot: 2}
///   - address: "Robot3@127.0.0.1"    # one rigid body per tracker (Motive, VICON): sensor 0
///     bodies: [{sensor: 0, robot: 3}]
/// ros2:                              # poses from ROS 2 tracking nodes, plain Cyclone DDS
///   domain: 0                        # optional ROS_DOMAIN_ID of those nodes, 0..232; default:
///                                    # the bridge's --domain (one participant for both)
///   reliability: best_effort         # reader: best_effort (matches reliable and best-effort
///                                    # publishers, ROS's sensor-data profile) or reliable
///   message: geometry_msgs/msg/PoseStamped   # optional, the default: one topic per body
///   bodies:                          # one topic per robot, each topic once
///     - {topic: /vrpn_mocap/robot1/pose, robot: 1}   # vrpn_mocap; DDS topic rt/vrpn_mocap/...
///     - {topic: robot2/pose, robot: 2}   # a relative name is resolved in the root namespace
/// ```
/// or one topic that carries every body, mapped by name:
/// ```yaml
/// ros2:
///   message: mocap4r2_msgs/msg/RigidBodies   # or motion_capture_tracking_interfaces/msg/
///                                    # NamedPoseArray
///   topic: rigid_bodies              # optional; default rigid_bodies (RigidBodies) or /poses
///                                    # (NamedPoseArray), the names those nodes publish on
///   bodies:                          # rigid_body_name / NamedPose.name -> robot id, names once
///     - {name: robot1, robot: 1}
///     - {name: robot2, robot: 2}
/// ```
/// A sample's entries with a name not in `bodies` are dropped and counted (dropped_unknown_name);
/// a configured name missing from the samples goes stale as a silent VRPN body does.
/// ```yaml
/// frame:                             # optional; the defaults are shown
///   x_axis: x                        # tracker axis that is the plane's +x: x, y, z, -x, -y, -z
///   y_axis: y                        # tracker axis that is the plane's +y (perpendicular)
///   origin: [0.0, 0.0]               # plane coordinates of the world origin, metres: a body
///                                    # at tracker position p is at (p.x_axis - x0, p.y_axis - y0)
///   yaw: z                           # the vertical axis headings turn about; must be
///                                    # x_axis cross y_axis (checked; a mirrored frame is refused)
///   yaw_offset: 0.0                  # rad added to every heading (marker set mounted
///                                    # rotated), -2 pi..2 pi (more is degrees by mistake)
/// stale_after: 0.05                  # s without a report before a body is valid = false,
///                                    # 0.001..1
/// rate: 100                          # Hz, PoseFrames published per second, 1..10000
/// quaternion_tolerance: 0.01         # reports with | |q| - 1 | above it are dropped, (0, 1]
/// reconnect_max: 2.0                 # s, cap of the reconnect backoff (starts at 0.1 s),
///                                    # 0.1..60
/// handshake_timeout: 3.0             # s a VRPN attempt may take from its start (the TCP
///                                    # connect included) to the server's cookie; longer is a
///                                    # failed attempt (retried with the backoff), 0.1..60
/// ```
/// ROS 2 topic names follow ROS 2's rules, length included (dds/ros2.hpp). Why the numbers are
/// bounded: the constants below.
/// Heading: the body's orientation q rotates the plane's +x axis (given in tracker axes);
/// theta = atan2 of that vector's y_axis and x_axis components, plus yaw_offset. So heading 0
/// is a body whose tracker-reported orientation is identity, and for a level body it is the
/// rotation about the vertical axis. Both sources go through the same mapping: a PoseStamped's
/// pose.position (x, y, z) and pose.orientation (x, y, z, w) are a VRPN report's pos and quat.
/// Checks on every report, both sources (CheckReport): NaN/inf anywhere, or | |q| - 1 | above
/// quaternion_tolerance, and it is dropped and counted, never published. ROS 2 stamps, QoS and
/// lost publishers: ros2_source.hpp.
/// Errors: ConfigError "FILE:LINE:COL: FIELD = VALUE: problem", as the scenario loader
/// (swarm::config::Reader).

#include <array>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "swarm/config/yaml_reader.hpp"
#include "swarm/core/types.hpp"

namespace swarm::mocap {

/// A bad config file (swarm::config's: the message says where and what).
using ConfigError = config::ConfigError;

/// stale_after bounds, s. Below 1 ms is below the tracker's own period at any rate it has; above
/// 1 s a lost body is still published as valid while a robot at 0.5 m/s moves 0.5 m.
inline constexpr double kMinStaleAfterS = 0.001;
inline constexpr double kMaxStaleAfterS = 1.0;
/// rate bounds, Hz. Below 1 Hz every frame is stale to its consumers (agents act on frames up to
/// 50 ms old); above 10 kHz is beyond any tracker and a busy loop.
inline constexpr double kMinRateHz = 1.0;
inline constexpr double kMaxRateHz = 10000.0;
/// Largest quaternion_tolerance: a quaternion whose norm is off by more than 1 is no rotation.
inline constexpr double kMaxQuaternionTolerance = 1.0;
/// reconnect_max bounds, s: the backoff starts at 0.1 s; a tracker server that comes back is
/// reconnected at most a minute later.
inline constexpr double kMinReconnectMaxS = 0.1;
inline constexpr double kMaxReconnectMaxS = 60.0;
/// handshake_timeout bounds, s: a VRPN server answers the cookie at once (loopback: well under a
/// millisecond); 0.1 s leaves room for a loaded network, and a minute is the reconnect cap.
inline constexpr double kMinHandshakeTimeoutS = 0.1;
inline constexpr double kMaxHandshakeTimeoutS = 60.0;

/// One signed tracker axis: index 0..2 and sign +-1.
struct Axis {
  int index = 0;
  double sign = 1.0;
};

/// Tracker frame -> plane.
struct FrameMapping {
  Axis x_axis{0, 1.0};
  Axis y_axis{1, 1.0};
  std::array<double, 2> origin{0.0, 0.0};
  double yaw_offset = 0.0;
  /// (x, y, theta) of a tracker position and unit quaternion (x, y, z, w).
  Pose2 Map(const std::array<double, 3>& pos, const std::array<double, 4>& quat_xyzw) const;
};

/// What CheckReport makes of a report's values.
enum class ReportCheck {
  kAccepted,       ///< Finite, quaternion normalised.
  kNonFinite,      ///< NaN/inf in the position or the quaternion.
  kBadQuaternion,  ///< | |q| - 1 | above the tolerance (a zero quaternion too).
};

/// Checks a reported position and quaternion (x, y, z, w); normalises `quat` when accepted.
ReportCheck CheckReport(const std::array<double, 3>& pos, std::array<double, 4>& quat,
                        double quaternion_tolerance);

struct BodyConfig {
  int sensor = 0;
  int robot = 0;
};

struct TrackerConfig {
  std::string address;  ///< As written.
  std::string name;     ///< The VRPN sender name (before '@').
  std::string host;
  int port = 3883;
  std::vector<BodyConfig> bodies;
};

/// One ROS 2 body: a PoseStamped topic, or a name in the samples of the section's one topic,
/// and the robot it tracks.
struct Ros2BodyConfig {
  /// PoseStamped: the ROS 2 name as written, e.g. "/vrpn_mocap/robot1/pose"; otherwise empty.
  std::string topic;
  std::string dds_topic;  ///< Its DDS topic (dds::ros2::TopicName), "rt/vrpn_mocap/..."; or empty.
  std::string name;       ///< RigidBodies / NamedPoseArray: the body's name; otherwise empty.
  int robot = 0;
};

/// Reliability of the ROS 2 source's readers.
enum class Ros2Reliability { kBestEffort, kReliable };

/// The ROS 2 message the source reads.
enum class Ros2Message {
  kPoseStamped,     ///< geometry_msgs/msg/PoseStamped, one topic per body.
  kRigidBodies,     ///< mocap4r2_msgs/msg/RigidBodies, one topic, bodies by rigid_body_name.
  kNamedPoseArray,  ///< motion_capture_tracking_interfaces/msg/NamedPoseArray, by name.
};

/// The ROS 2 type name of `message` ("mocap4r2_msgs/msg/RigidBodies"), as the config spells it.
const char* Ros2MessageName(Ros2Message message);

struct Ros2Config {
  /// ROS_DOMAIN_ID of the tracking nodes; nullopt: the bridge's own DDS domain.
  std::optional<int> domain;
  Ros2Reliability reliability = Ros2Reliability::kBestEffort;
  Ros2Message message = Ros2Message::kPoseStamped;
  /// RigidBodies / NamedPoseArray: the one topic (ROS 2 name as written, or its default) and its
  /// DDS topic; empty for PoseStamped.
  std::string topic, dds_topic;
  std::vector<Ros2BodyConfig> bodies;  ///< Empty: no ROS 2 source.
};

struct BridgeConfig {
  std::vector<TrackerConfig> trackers;  ///< Empty: no VRPN source (no TCP connection at all).
  Ros2Config ros2;
  FrameMapping frame;
  double stale_after_s = 0.05;
  double rate_hz = 100.0;
  double quaternion_tolerance = 0.01;
  double reconnect_max_s = 2.0;
  double handshake_timeout_s = 3.0;
  /// Every configured robot id, ascending (the PoseFrame's entries).
  std::vector<int> RobotIds() const;
};

/// Loads and checks a config file; throws ConfigError naming the file, field and value.
BridgeConfig LoadBridgeConfigFile(const std::string& path);
BridgeConfig LoadBridgeConfigText(const std::string& yaml, const std::string& source_name);

}  // namespace swarm::mocap
