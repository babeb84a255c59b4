#pragma once
/// @file ROS 2 wire conventions over plain Cyclone DDS (no ROS installation needed): topic
/// names and the QoS of ROS 2's default profile, for the types in idl/ros2.idl.
///
/// A ROS 2 topic `/robot1/cmd_vel` is the DDS topic `rt/robot1/cmd_vel`; its type is the
/// rosidl-generated one (`geometry_msgs::msg::dds_::Twist_`), keyless, @final, XCDR1. ROS 2's
/// default QoS profile is reliable, volatile, keep-last 10: a reliable transient-local writer
/// still matches a volatile ROS subscriber, but a best-effort ROS 2 publisher (sensor-data
/// profile) does not match a reliable reader, so pose readers may ask for best effort.
///
/// Names follow ROS 2's rules as rmw checks them (rmw_validate_full_topic_name,
/// rmw_validate_namespace; design article "Topic and Service name mapping to DDS"): tokens of
/// [A-Za-z0-9_] separated by single '/', no token starting with a digit, no trailing '/', and
/// a fully qualified topic name of at most kMaxTopicNameLength characters. The substitutions
/// `~` and `{...}` need a ROS node to expand them and are refused here.

#include <cstddef>
#include <string>

#include "swarm/dds/qos.hpp"

namespace swarm::dds::ros2 {

/// Longest fully qualified ROS 2 topic name (rmw's RMW_TOPIC_MAX_NAME_LENGTH): DDS topic names
/// end at 255 characters and ROS reserves 8 of them for prefixes such as "rt".
inline constexpr std::size_t kMaxTopicNameLength = 255 - 8;
/// Longest namespace (RMW_NAMESPACE_MAX_LENGTH): room is left for the shortest topic, "/x".
inline constexpr std::size_t kMaxNamespaceLength = kMaxTopicNameLength - 2;

/// Why `ns` is not a ROS 2 namespace, or "" when it is one. "" and "/" are the root namespace;
/// a relative one ("robot1") is taken from the root, as rcl does for a node's namespace.
std::string NamespaceProblem(const std::string& ns);

/// Why `name` in namespace `ns` (which NamespaceProblem accepts) does not make a ROS 2 topic
/// name, or "" when it does. An absolute `name` ("/vicon/robot1/pose") ignores `ns`.
std::string TopicNameProblem(const std::string& ns, const std::string& name);

/// The DDS topic name of the ROS 2 topic `name` in namespace `ns`: "rt" + the fully qualified
/// name. Throws std::invalid_argument naming the namespace or the name and the problem
/// (NamespaceProblem, TopicNameProblem) when either is not valid.
std::string TopicName(const std::string& ns, const std::string& name);

/// ROS 2's default profile: reliable, volatile, keep-last `depth` (10 in rclcpp).
Qos DefaultQos(int depth = 10);

/// ROS 2's sensor-data profile: best effort, volatile, keep-last `depth` (5 in rclcpp). A
/// reader with it matches both reliable and best-effort publishers.
Qos SensorDataQos(int depth = 5);

}  // namespace swarm::dds::ros2
