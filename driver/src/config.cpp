#include "swarm/driver/config.hpp"

#include "swarm/dds/ros2.hpp"
#include "swarm/driver/serial.hpp"

namespace swarm::driver {
namespace {

using swarm::config::Reader;
using swarm::config::Render;

CreateOiConfig ParseCreateOi(const Reader& r, const YAML::Node& node) {
  const std::string b = "create_oi";
  r.Fields(node, b, {"port", "baud", "mode", "wheelbase", "max_wheel_speed"});
  CreateOiConfig c;
  c.port = r.String(r.Required(node, "port", b + ".port"), b + ".port");
  const YAML::Node baud = r.Required(node, "baud", b + ".baud");
  c.baud = r.Int(baud, b + ".baud");
  if (!TermiosSpeed(c.baud)) {
    r.Fail(baud, b + ".baud", Render(baud),
           "must be one of the Open Interface's rates " + SupportedBauds() +
               " (Create 2: 115200, Create 1: 57600)");
  }
  if (const YAML::Node mode = node["mode"]) {
    c.mode = r.OneOf(mode, b + ".mode", {"safe", "full"}) == "safe" ? OiMode::kSafe : OiMode::kFull;
  }
  c.wheelbase_m = r.InRange(r.Required(node, "wheelbase", b + ".wheelbase"), b + ".wheelbase",
                            kMinWheelbaseM, kMaxWheelbaseM);
  if (const YAML::Node max = node["max_wheel_speed"]) {
    c.max_wheel_speed_mps = r.Positive(max, b + ".max_wheel_speed");
    if (c.max_wheel_speed_mps > 0.5) {
      r.Fail(max, b + ".max_wheel_speed", Render(max),
             "must be <= 0.5 m/s (the Open Interface's 500 mm/s)");
    }
  }
  return c;
}

CmdVelConfig ParseCmdVel(const Reader& r, const YAML::Node& node) {
  const std::string b = "ros2_cmd_vel";
  r.Fields(node, b, {"namespace", "topic", "domain"});
  CmdVelConfig c;
  const YAML::Node ns = r.Required(node, "namespace", b + ".namespace");
  c.ros_namespace = r.String(ns, b + ".namespace");
  if (const std::string problem = dds::ros2::NamespaceProblem(c.ros_namespace); !problem.empty()) {
    r.Fail(ns, b + ".namespace", Render(ns),
           "must be a ROS 2 namespace (\"/\" for none), but it " + problem);
  }
  if (const YAML::Node topic = node["topic"]) c.topic = r.String(topic, b + ".topic");
  if (const std::string problem = dds::ros2::TopicNameProblem(c.ros_namespace, c.topic);
      !problem.empty()) {
    r.Fail(node["topic"], b + ".topic", Render(YAML::Node(c.topic)),
           "must be a ROS 2 topic name, but it " + problem, node);
  }
  c.dds_topic = dds::ros2::TopicName(c.ros_namespace, c.topic);
  if (const YAML::Node domain = node["domain"]) {
    c.domain = r.DomainId(domain, b + ".domain");
  }
  return c;
}

DriverConfig Parse(const YAML::Node& root, const std::string& source_name) {
  const Reader r(source_name);
  r.Fields(root, "", {"kind", "command_timeout", "pose_timeout", "create_oi", "ros2_cmd_vel"});
  DriverConfig c;
  const std::string kind =
      r.OneOf(r.Required(root, "kind", "kind"), "kind", {"create_oi", "ros2_cmd_vel"});
  // Bounds and their reasons: config.hpp.
  if (const YAML::Node t = root["command_timeout"]) {
    c.command_timeout_s = r.InRange(t, "command_timeout", kMinTimeoutS, kMaxCommandTimeoutS);
  }
  if (const YAML::Node t = root["pose_timeout"]) {
    c.pose_timeout_s = r.InRange(t, "pose_timeout", kMinTimeoutS, kMaxPoseTimeoutS);
  }
  const std::string other = kind == "create_oi" ? "ros2_cmd_vel" : "create_oi";
  if (const YAML::Node block = root[other]) {
    r.Fail(block, other, "", "is only allowed with kind: " + other + " (kind is " + kind + ")",
           root);
  }
  const YAML::Node block = r.Required(root, kind, kind);
  if (kind == "create_oi") {
    c.robot = ParseCreateOi(r, block);
  } else {
    c.robot = ParseCmdVel(r, block);
  }
  return c;
}

}  // namespace

DriverConfig LoadDriverConfigText(const std::string& yaml, const std::string& source_name) {
  return Parse(Reader::LoadText(yaml, source_name), source_name);
}

DriverConfig LoadDriverConfigFile(const std::string& path) {
  return Parse(Reader::LoadFile(path), path);
}

}  // namespace swarm::driver
