#pragma once
/// @file The bridge's ROS 2 pose source: geometry_msgs/msg/PoseStamped from ROS 2 tracking nodes
/// (vrpn_client_ros, mocap4ros2, OptiTrack/VICON drivers), read over plain Cyclone DDS with
/// ROS 2's wire conventions (dds/include/swarm/dds/ros2.hpp): per configured body one DDS topic
/// "rt/" + the ROS 2 name, of type geometry_msgs::msg::dds_::PoseStamped_ (idl/ros2.idl), and
/// one reader of it.
///
/// QoS: volatile, keep-last 10, reliability from the config. best_effort (ROS's sensor-data
/// profile) matches reliable and best-effort publishers; reliable matches reliable publishers
/// only, and a best-effort one is logged as offering incompatible QoS (never matched).
/// Samples: Poll() takes every sample received since the last call, in arrival order, and
/// never blocks. Each goes through CheckReport and the frame mapping exactly as a VRPN report:
/// accepted ones replace the body's pose; NaN/inf or a quaternion off unit length are dropped,
/// counted (Ros2Counters) and warned about at most once a second per topic and reason.
/// Times: a sample's stamp is its header.stamp (StampNs: the tracking node's clock) when
/// non-zero and well-formed, else the bridge's wall clock at the poll. Staleness uses the
/// receive time only: the bridge's monotonic clock at the poll that took the sample (the bridge
/// polls at every wake-up, at least once per published frame), never a stamp from another host.
/// Lost publishers: when the last matched publisher of a topic goes away (its node exited or its
/// lease expired), the body is marked stale at once, as the bodies of a dropped VRPN server.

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
  std::uint64_t Dropped() const { return dropped_nonfinite + dropped_bad_quaternion; }
};

/// The readers of every ROS 2 body of a config and what they deliver.
class Ros2PoseSource {
 public:
  /// Creates one topic and reader per body of `config.bodies` in `participant`, which must
  /// outlive the source.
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
  struct Body;
  std::vector<std::unique_ptr<Body>> bodies_;
  FrameMapping frame_;
  double tolerance_;
  Ros2Counters counters_;
};

}  // namespace swarm::mocap
