#pragma once
// Stand-ins for ROS 2 tracking nodes, publishing on "rt/" + their ROS 2 topic name with the QoS
// an rclcpp publisher has by default (reliable, volatile, keep-last 10) unless told otherwise:
// one body's geometry_msgs/msg/PoseStamped (vrpn_mocap, vrpn_client_ros), or every body in one
// mocap4r2_msgs/msg/RigidBodies (mocap4r2 drivers) or
// motion_capture_tracking_interfaces/msg/NamedPoseArray (motion_capture_tracking).
#include <array>
#include <cstdint>
#include <string>
#include <type_traits>
#include <vector>

#include "ros2.h"
#include "swarm/dds/dds.hpp"
#include "swarm/dds/ros2.hpp"

namespace swarm::testing {

class Ros2TrackingNode {
 public:
  Ros2TrackingNode(const dds::Participant& participant, const std::string& ros_topic,
                   const dds::Qos& qos = dds::ros2::DefaultQos())
      : topic_(participant, dds::ros2::TopicName("", ros_topic),
               &geometry_msgs_msg_dds__PoseStamped__desc),
        writer_(topic_, qos) {}

  /// Publishes position `pos` and orientation `quat` (x, y, z, w), stamped (sec, nanosec).
  void Send(const std::array<double, 3>& pos, const std::array<double, 4>& quat,
            std::int32_t sec = 0, std::uint32_t nanosec = 0) {
    geometry_msgs_msg_dds__PoseStamped_ s{};
    s.header.stamp.sec = sec;
    s.header.stamp.nanosec = nanosec;
    s.header.frame_id = frame_id_.data();
    s.pose.position = {pos[0], pos[1], pos[2]};
    s.pose.orientation = {quat[0], quat[1], quat[2], quat[3]};
    writer_.write(s);
  }

  dds::Writer<geometry_msgs_msg_dds__PoseStamped_>& writer() { return writer_; }

 private:
  std::string frame_id_ = "world";
  dds::Topic<geometry_msgs_msg_dds__PoseStamped_> topic_;
  dds::Writer<geometry_msgs_msg_dds__PoseStamped_> writer_;
};

using RigidBodies = mocap4r2_msgs_msg_dds__RigidBodies_;
using NamedPoseArray = motion_capture_tracking_interfaces_msg_dds__NamedPoseArray_;

/// One body of an array sample: its name, position and orientation (x, y, z, w).
struct NamedBody {
  std::string name;
  std::array<double, 3> pos;
  std::array<double, 4> quat;
};

/// The ROS 2 names of an array message `Msg`: as the config spells it, the registered DDS type
/// name, and the topic its nodes publish on by default.
template <class Msg>
struct ArrayMessage;
template <>
struct ArrayMessage<RigidBodies> {
  static constexpr const char* kMessage = "mocap4r2_msgs/msg/RigidBodies";
  static constexpr const char* kTypeName = "mocap4r2_msgs::msg::dds_::RigidBodies_";
  static constexpr const char* kDefaultTopic = "rigid_bodies";
};
template <>
struct ArrayMessage<NamedPoseArray> {
  static constexpr const char* kMessage = "motion_capture_tracking_interfaces/msg/NamedPoseArray";
  static constexpr const char* kTypeName =
      "motion_capture_tracking_interfaces::msg::dds_::NamedPoseArray_";
  static constexpr const char* kDefaultTopic = "/poses";
};

/// A node that publishes all its bodies in one `Msg` (RigidBodies or NamedPoseArray) per Send.
/// RigidBodies entries carry one marker each (as mocap4r2 drivers fill them), so the layout
/// of a non-empty nested sequence is on the wire too.
template <class Msg>
class Ros2ArrayNode {
 public:
  static constexpr bool kRigidBodies = std::is_same_v<Msg, RigidBodies>;
  static const dds_topic_descriptor_t* Descriptor() {
    if constexpr (kRigidBodies) {
      return &mocap4r2_msgs_msg_dds__RigidBodies__desc;
    } else {
      return &motion_capture_tracking_interfaces_msg_dds__NamedPoseArray__desc;
    }
  }

  Ros2ArrayNode(const dds::Participant& participant, const std::string& ros_topic,
                const dds::Qos& qos = dds::ros2::DefaultQos())
      : topic_(participant, dds::ros2::TopicName("", ros_topic), Descriptor()),
        writer_(topic_, qos) {}

  /// Publishes `bodies` in one sample stamped (sec, nanosec), frame_number `frame`.
  void Send(const std::vector<NamedBody>& bodies, std::int32_t sec = 0, std::uint32_t nanosec = 0,
            std::uint32_t frame = 0) {
    Msg s{};
    s.header.stamp.sec = sec;
    s.header.stamp.nanosec = nanosec;
    s.header.frame_id = frame_id_.data();
    std::vector<std::string> names;  // writable copies: the C type has char*
    for (const auto& b : bodies) names.push_back(b.name);
    const auto pose = [](const NamedBody& b) {
      return geometry_msgs_msg_dds__Pose_{{b.pos[0], b.pos[1], b.pos[2]},
                                          {b.quat[0], b.quat[1], b.quat[2], b.quat[3]}};
    };
    if constexpr (kRigidBodies) {
      std::vector<mocap4r2_msgs_msg_dds__Marker_> markers(bodies.size());
      std::vector<mocap4r2_msgs_msg_dds__RigidBody_> entries(bodies.size());
      for (std::size_t i = 0; i < bodies.size(); ++i) {
        markers[i] = {1,
                      static_cast<std::int32_t>(i),
                      marker_name_.data(),
                      {bodies[i].pos[0], bodies[i].pos[1], bodies[i].pos[2] + 0.05}};
        entries[i].rigid_body_name = names[i].data();
        entries[i].markers = {1, 1, &markers[i], false};
        entries[i].pose = pose(bodies[i]);
      }
      s.frame_number = frame;
      s.rigidbodies = {static_cast<std::uint32_t>(entries.size()),
                       static_cast<std::uint32_t>(entries.size()), entries.data(), false};
      writer_.write(s);
    } else {
      (void)frame;  // NamedPoseArray has no frame number
      std::vector<motion_capture_tracking_interfaces_msg_dds__NamedPose_> entries(bodies.size());
      for (std::size_t i = 0; i < bodies.size(); ++i) {
        entries[i].name = names[i].data();
        entries[i].pose = pose(bodies[i]);
      }
      s.poses = {static_cast<std::uint32_t>(entries.size()),
                 static_cast<std::uint32_t>(entries.size()), entries.data(), false};
      writer_.write(s);
    }
  }

  dds::Writer<Msg>& writer() { return writer_; }

 private:
  std::string frame_id_ = "world";
  std::string marker_name_ = "m";
  dds::Topic<Msg> topic_;
  dds::Writer<Msg> writer_;
};

}  // namespace swarm::testing
