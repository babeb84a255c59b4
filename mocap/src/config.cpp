#include "swarm/mocap/config.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <set>

#include "swarm/dds/ros2.hpp"

namespace swarm::mocap {

Pose2 FrameMapping::Map(const std::array<double, 3>& p, const std::array<double, 4>& q) const {
  const double x = q[0], y = q[1], z = q[2], w = q[3];
  // Rotation matrix of the unit quaternion (x, y, z, w).
  const double r[3][3] = {{1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)},
                          {2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)},
                          {2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)}};
  // The plane's +x in tracker coordinates, rotated by the body's orientation.
  std::array<double, 3> f{};
  for (int i = 0; i < 3; ++i) f[i] = r[i][x_axis.index] * x_axis.sign;
  const double fx = f[x_axis.index] * x_axis.sign;
  const double fy = f[y_axis.index] * y_axis.sign;
  Pose2 out;
  out.x_m = p[x_axis.index] * x_axis.sign - origin[0];
  out.y_m = p[y_axis.index] * y_axis.sign - origin[1];
  out.theta_rad = std::remainder(std::atan2(fy, fx) + yaw_offset, 2 * M_PI);
  return out;
}

ReportCheck CheckReport(const std::array<double, 3>& pos, std::array<double, 4>& quat,
                        double quaternion_tolerance) {
  const auto finite = [](double v) { return std::isfinite(v); };
  if (!std::all_of(pos.begin(), pos.end(), finite) ||
      !std::all_of(quat.begin(), quat.end(), finite)) {
    return ReportCheck::kNonFinite;
  }
  double norm2 = 0;
  for (double q : quat) norm2 += q * q;
  const double norm = std::sqrt(norm2);
  if (!(std::abs(norm - 1.0) <= quaternion_tolerance)) return ReportCheck::kBadQuaternion;
  for (double& q : quat) q /= norm;
  return ReportCheck::kAccepted;
}

const char* Ros2MessageName(Ros2Message message) {
  switch (message) {
    case Ros2Message::kPoseStamped:
      return "geometry_msgs/msg/PoseStamped";
    case Ros2Message::kRigidBodies:
      return "mocap4r2_msgs/msg/RigidBodies";
    case Ros2Message::kNamedPoseArray:
      return "motion_capture_tracking_interfaces/msg/NamedPoseArray";
  }
  return "?";
}

std::vector<int> BridgeConfig::RobotIds() const {
  std::vector<int> ids;
  for (const auto& t : trackers)
    for (const auto& b : t.bodies) ids.push_back(b.robot);
  for (const auto& b : ros2.bodies) ids.push_back(b.robot);
  std::sort(ids.begin(), ids.end());
  return ids;
}

namespace {

using config::Reader;
using config::Render;

Axis ParseAxis(const Reader& r, const YAML::Node& node, const std::string& field) {
  const std::string s = r.String(node, field);
  static const std::map<std::string, Axis> kAxes = {
      {"x", {0, 1}},  {"y", {1, 1}},   {"z", {2, 1}},   {"+x", {0, 1}}, {"+y", {1, 1}},
      {"+z", {2, 1}}, {"-x", {0, -1}}, {"-y", {1, -1}}, {"-z", {2, -1}}};
  const auto it = kAxes.find(s);
  if (it == kAxes.end()) r.Fail(node, field, Render(node), "must be one of x, y, z, -x, -y, -z");
  return it->second;
}

/// The entries of `node`.bodies, a required non-empty sequence of mappings {KEY, robot} with
/// both required (KEY: a tracker's "sensor", the ros2 section's "topic"): calls
/// each(entry's field "FIELD.bodies[i]", entry[KEY], entry.robot) for each, in order.
template <class Each>
void ForEachBody(const Reader& r, const YAML::Node& node, const std::string& field, const char* key,
                 Each&& each) {
  const std::string bodies_field = field + ".bodies";
  const YAML::Node bodies = r.Sequence(r.Required(node, "bodies", bodies_field), bodies_field);
  for (std::size_t i = 0; i < bodies.size(); ++i) {
    const std::string f = bodies_field + "[" + std::to_string(i) + "]";
    const YAML::Node b = bodies[i];
    r.Fields(b, f, {key, "robot"});
    const YAML::Node id = r.Required(b, key, f + "." + key);
    each(f, id, r.Required(b, "robot", f + ".robot"));
  }
}

TrackerConfig ParseTracker(const Reader& r, const YAML::Node& node, const std::string& field) {
  r.Fields(node, field, {"address", "bodies"});
  TrackerConfig t;
  const YAML::Node address = r.Required(node, "address", field + ".address");
  t.address = r.String(address, field + ".address");
  const auto at = t.address.find('@');
  if (at == std::string::npos || at == 0 || at + 1 == t.address.size()) {
    r.Fail(address, field + ".address", Render(address), "must be NAME@HOST[:PORT]");
  }
  t.name = t.address.substr(0, at);
  std::string rest = t.address.substr(at + 1);
  const auto colon = rest.rfind(':');
  if (colon != std::string::npos) {
    const std::string port = rest.substr(colon + 1);
    int p = -1;
    const auto [ptr, ec] = std::from_chars(port.data(), port.data() + port.size(), p);
    if (ec != std::errc() || ptr != port.data() + port.size() || p < 1 || p > 65535) {
      r.Fail(address, field + ".address", Render(address), "port must be a number from 1 to 65535");
    }
    t.port = p;
    rest = rest.substr(0, colon);
  }
  if (rest.empty()) r.Fail(address, field + ".address", Render(address), "has no host");
  t.host = rest;
  std::set<int> sensors;
  ForEachBody(r, node, field, "sensor",
              [&](const std::string& f, const YAML::Node& sensor, const YAML::Node& robot) {
                BodyConfig body{r.Int(sensor, f + ".sensor"), r.Int(robot, f + ".robot")};
                if (!sensors.insert(body.sensor).second) {
                  r.Fail(sensor, f + ".sensor", std::to_string(body.sensor),
                         "is listed twice for tracker " + t.name);
                }
                t.bodies.push_back(body);
              });
  return t;
}

/// The DDS topic of the ROS 2 topic name `topic` (at `node`, field `field`); a name ROS 2 would
/// refuse is a ConfigError.
std::string DdsTopic(const Reader& r, const YAML::Node& node, const std::string& field,
                     const std::string& topic) {
  if (const std::string problem = dds::ros2::TopicNameProblem("", topic); !problem.empty()) {
    r.Fail(node, field, Render(node), "must be a ROS 2 topic name, but it " + problem);
  }
  return dds::ros2::TopicName("", topic);
}

Ros2Config ParseRos2(const Reader& r, const YAML::Node& node, const std::string& field) {
  r.Fields(node, field, {"domain", "reliability", "message", "topic", "bodies"});
  Ros2Config c;
  if (const YAML::Node d = node["domain"]) {
    c.domain = r.DomainId(d, field + ".domain");
  }
  if (const YAML::Node rel = node["reliability"]) {
    const std::string s = r.String(rel, field + ".reliability");
    if (s == "best_effort") {
      c.reliability = Ros2Reliability::kBestEffort;
    } else if (s == "reliable") {
      c.reliability = Ros2Reliability::kReliable;
    } else {
      r.Fail(rel, field + ".reliability", Render(rel), "must be best_effort or reliable");
    }
  }
  if (const YAML::Node m = node["message"]) {
    const Ros2Message kAll[] = {Ros2Message::kPoseStamped, Ros2Message::kRigidBodies,
                                Ros2Message::kNamedPoseArray};
    const std::string s =
        r.OneOf(m, field + ".message",
                {Ros2MessageName(kAll[0]), Ros2MessageName(kAll[1]), Ros2MessageName(kAll[2])});
    for (Ros2Message k : kAll) {
      if (s == Ros2MessageName(k)) c.message = k;
    }
  }
  const bool by_name = c.message != Ros2Message::kPoseStamped;
  if (const YAML::Node t = node["topic"]) {
    if (!by_name) {
      r.Fail(t, field + ".topic", Render(t),
             "is for the message types that carry every body (mocap4r2_msgs/msg/RigidBodies, "
             "motion_capture_tracking_interfaces/msg/NamedPoseArray); a PoseStamped body names "
             "its topic in bodies[i].topic");
    }
    c.topic = r.String(t, field + ".topic");
    c.dds_topic = DdsTopic(r, t, field + ".topic", c.topic);
  } else if (by_name) {
    // The topics those nodes publish on by default.
    c.topic = c.message == Ros2Message::kRigidBodies ? "rigid_bodies" : "/poses";
    c.dds_topic = dds::ros2::TopicName("", c.topic);
  }
  std::map<std::string, std::string> seen;  // DDS topic or body name -> field that lists it
  ForEachBody(r, node, field, by_name ? "name" : "topic",
              [&](const std::string& f, const YAML::Node& key, const YAML::Node& robot) {
                Ros2BodyConfig body;
                std::string unique;
                if (by_name) {
                  body.name = r.String(key, f + ".name");
                  unique = body.name;
                } else {
                  body.topic = r.String(key, f + ".topic");
                  body.dds_topic = DdsTopic(r, key, f + ".topic", body.topic);
                  unique = body.dds_topic;
                }
                const std::string key_field = f + (by_name ? ".name" : ".topic");
                const auto [first, fresh] = seen.emplace(unique, key_field);
                if (!fresh) {
                  r.Fail(key, key_field, Render(key),
                         "is listed twice (also " + first->second +
                             (by_name ? ")" : ": DDS topic " + body.dds_topic + ")"));
                }
                body.robot = r.Int(robot, f + ".robot");
                c.bodies.push_back(std::move(body));
              });
  return c;
}

FrameMapping ParseFrame(const Reader& r, const YAML::Node& frame) {
  FrameMapping m;
  r.Fields(frame, "frame", {"x_axis", "y_axis", "origin", "yaw", "yaw_offset"});
  if (frame["x_axis"]) m.x_axis = ParseAxis(r, frame["x_axis"], "frame.x_axis");
  if (frame["y_axis"]) m.y_axis = ParseAxis(r, frame["y_axis"], "frame.y_axis");
  if (m.x_axis.index == m.y_axis.index) {
    r.Fail(frame["y_axis"] ? frame["y_axis"] : frame, "frame.y_axis", Render(frame["y_axis"]),
           "must be perpendicular to frame.x_axis");
  }
  if (const YAML::Node o = frame["origin"]) {
    if (!o.IsSequence() || o.size() != 2) {
      r.Fail(o, "frame.origin", Render(o), "must be a sequence of 2 numbers [x0, y0]");
    }
    m.origin = {r.Number(o[0], "frame.origin[0]"), r.Number(o[1], "frame.origin[1]")};
  }
  // Vertical = x_axis cross y_axis, as a signed axis.
  const int vi = 3 - m.x_axis.index - m.y_axis.index;
  const bool cyclic = (m.x_axis.index + 1) % 3 == m.y_axis.index;
  const double vs = m.x_axis.sign * m.y_axis.sign * (cyclic ? 1.0 : -1.0);
  if (const YAML::Node yaw = frame["yaw"]) {
    const Axis a = ParseAxis(r, yaw, "frame.yaw");
    if (a.index != vi || a.sign != vs) {
      const std::string expect = std::string(vs < 0 ? "-" : "") + "xyz"[vi];
      r.Fail(yaw, "frame.yaw", Render(yaw),
             "must be the vertical axis x_axis cross y_axis = " + expect +
                 " (the plane's headings turn counter-clockwise about it)");
    }
  }
  if (frame["yaw_offset"]) {
    m.yaw_offset = r.InRange(frame["yaw_offset"], "frame.yaw_offset", -2 * M_PI, 2 * M_PI);
  }
  return m;
}

BridgeConfig Parse(const YAML::Node& root, const Reader& r) {
  BridgeConfig c;
  r.Fields(root, "",
           {"trackers", "ros2", "frame", "stale_after", "rate", "quaternion_tolerance",
            "reconnect_max", "handshake_timeout"});
  if (!root["trackers"] && !root["ros2"]) {
    r.Fail(root, "trackers", "", "is required, or ros2 (at least one pose source)");
  }
  std::map<int, std::string> robots;  // robot id -> field that maps it
  const auto claim = [&](int robot, const YAML::Node& node, const std::string& field) {
    const auto [first, fresh] = robots.emplace(robot, field);
    if (!fresh) {
      r.Fail(node, field, std::to_string(robot), "is mapped twice (also " + first->second + ")");
    }
  };
  if (const YAML::Node trackers = root["trackers"]) {
    r.Sequence(trackers, "trackers");
    std::set<std::string> addresses;
    for (std::size_t i = 0; i < trackers.size(); ++i) {
      const std::string f = "trackers[" + std::to_string(i) + "]";
      TrackerConfig t = ParseTracker(r, trackers[i], f);
      const std::string key = t.name + "@" + t.host + ":" + std::to_string(t.port);
      if (!addresses.insert(key).second) {
        r.Fail(trackers[i]["address"], f + ".address", Render(trackers[i]["address"]),
               "is listed twice");
      }
      for (std::size_t k = 0; k < t.bodies.size(); ++k) {
        claim(t.bodies[k].robot, trackers[i]["bodies"][k]["robot"],
              f + ".bodies[" + std::to_string(k) + "].robot");
      }
      c.trackers.push_back(std::move(t));
    }
  }
  if (const YAML::Node ros2 = root["ros2"]) {
    c.ros2 = ParseRos2(r, ros2, "ros2");
    for (std::size_t k = 0; k < c.ros2.bodies.size(); ++k) {
      claim(c.ros2.bodies[k].robot, ros2["bodies"][k]["robot"],
            "ros2.bodies[" + std::to_string(k) + "].robot");
    }
  }
  if (const YAML::Node frame = root["frame"]) c.frame = ParseFrame(r, frame);
  // Bounds and their reasons: config.hpp.
  if (root["stale_after"]) {
    c.stale_after_s =
        r.InRange(root["stale_after"], "stale_after", kMinStaleAfterS, kMaxStaleAfterS);
  }
  if (root["rate"]) c.rate_hz = r.InRange(root["rate"], "rate", kMinRateHz, kMaxRateHz);
  if (const YAML::Node q = root["quaternion_tolerance"]) {
    r.Positive(q, "quaternion_tolerance");
    c.quaternion_tolerance = r.InRange(q, "quaternion_tolerance", 0, kMaxQuaternionTolerance);
  }
  if (root["reconnect_max"]) {
    c.reconnect_max_s =
        r.InRange(root["reconnect_max"], "reconnect_max", kMinReconnectMaxS, kMaxReconnectMaxS);
  }
  if (root["handshake_timeout"]) {
    c.handshake_timeout_s = r.InRange(root["handshake_timeout"], "handshake_timeout",
                                      kMinHandshakeTimeoutS, kMaxHandshakeTimeoutS);
  }
  return c;
}

}  // namespace

BridgeConfig LoadBridgeConfigText(const std::string& yaml, const std::string& source_name) {
  return Parse(Reader::LoadText(yaml, source_name), Reader(source_name));
}

BridgeConfig LoadBridgeConfigFile(const std::string& path) {
  return Parse(Reader::LoadFile(path), Reader(path));
}

}  // namespace swarm::mocap
