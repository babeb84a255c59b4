#pragma once
/// @file The bridge's ROS 2 pose source: the pose messages of ROS 2 tracking nodes, read over
/// plain Cyclone DDS with ROS 2's wire conventions (dds/include/swarm/dds/ros2.hpp; types in
/// idl/ros2.idl), one reader per DDS topic "rt/" + the ROS 2 name:
///  - geometry_msgs/msg/PoseStamped (vrpn_mocap on /vrpn_mocap/<tracker>/pose, vrpn_client_ros):
///    one topic per configured body, type geometry_msgs::msg::dds_::PoseStamped_;
///  - mocap4r2_msgs/msg/RigidBodies (mocap4r2 drivers, on rigid_bodies): one topic, type
///    mocap4r2_msgs::msg::dds_::RigidBodies_, each rigidbodies[i] mapped by rigid_body_name
///    (its markers are not used);
///  - motion_capture_tracking_interfaces/msg/NamedPoseArray (motion_capture_tracking,
///    Crazyswarm2, on /poses): one topic, each poses[i] mapped by name.
/// An entry whose name is not configured is dropped and counted (dropped_unknown_name, a warning
/// naming it at most once a second). Every entry of an array sample shares the sample's
/// header.stamp and receive time.
///
/// QoS: volatile, keep-last 10, reliability from the config. best_effort (ROS's sensor-data
/// profile) matches reliable and best-effort publishers; reliable matches reliable publishers
/// only, and a best-effort one is logged as offering incompatible QoS (never matched).
/// Samples: Poll() takes every sample received since the last call, in arrival order, and
/// never blocks. Each pose goes through CheckReport and the frame mapping exactly as a VRPN report:
/// accepted ones replace the body's pose; NaN/inf or a quaternion off unit length are dropped,
/// counted (Ros2Counters) and warned about at most once a second per topic and reason.
/// Times: a sample's stamp is its header.stamp (StampNs: the tracking node's clock) when
/// non-zero and well-formed, else the bridge's wall clock at the poll. Staleness uses the
/// receive time only: the bridge's monotonic clock at the poll that took the sample (the bridge
/// polls at every wake-up, at least once per published frame), never a stamp from another host.
/// Lost publishers: when the last matched publisher of a topic goes away (its node exited or its
/// lease expired), its bodies are marked stale at once, as the bodies of a dropped VRPN server.

#include <array>
#include <cstdint>
#include <memory>
#include <vector>

#include "swarm/dds/entity.hpp"
#include "swarm/mocap/body_table.hpp"
#include "swarm/mocap/config.hpp"

namespace swarm::mocap {

/// What the ROS 2 source took and did not publish.
struct Ros2Counters {
  std::uint64_t reports = 0;                 ///< Accepted samples.
  std::uint64_t dropped_nonfinite = 0;       ///< NaN/inf in the position or orientation.
  std::uint64_t dropped_bad_quaternion = 0;  ///< | |q| - 1 | > quaternion_tolerance.
  std::uint64_t dropped_unknown_name = 0;    ///< An array entry whose name is not configured.
  std::uint64_t Dropped() const {
    return dropped_nonfinite + dropped_bad_quaternion + dropped_unknown_name;
  }
};

/// The readers of every ROS 2 body of a config and what they deliver.
class Ros2PoseSource {
 public:
  /// One topic's reader (defined in ros2_source.cpp).
  struct Stream;

  /// Creates the topics and readers of `config` in `participant` (one per body for
  /// PoseStamped, one in all otherwise), which must outlive the source.
  Ros2PoseSource(const dds::Participant& participant, const Ros2Config& config,
                 const FrameMapping& frame, double quaternion_tolerance);
  ~Ros2PoseSource();
  Ros2PoseSource(const Ros2PoseSource&) = delete;
  Ros2PoseSource& operator=(const Ros2PoseSource&) = delete;

  /// Takes every sample received since the last call into `bodies`, received at `now_mono_ns`
  /// (stamp fallback `now_wall_ns`), and marks the bodies whose last publisher went away stale.
  void Poll(BodyTable& bodies, std::int64_t now_mono_ns, std::int64_t now_wall_ns);
  const Ros2Counters& counters() const { return counters_; }

 private:
  /// Checks one received pose (x, y, z; x, y, z, w) of `stream` and updates its robot in
  /// `table`, or drops and counts it; `body_name`: the entry's name (null for PoseStamped).
  void Accept(Stream& stream, const char* body_name, const std::array<double, 3>& pos,
              std::array<double, 4> quat, std::int64_t stamp_ns, BodyTable& table,
              std::int64_t now_mono_ns);

  std::vector<std::unique_ptr<Stream>> streams_;
  FrameMapping frame_;
  double tolerance_;
  Ros2Counters counters_;
};

}  // namespace swarm::mocap
