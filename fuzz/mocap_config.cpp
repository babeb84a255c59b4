// The motion-capture bridge's config files (mocap/src/config.cpp, through config::Reader).
// Properties: a refusal is a ConfigError naming the file; what is accepted has at least one
// body, each robot once, trackers with a host and a port, ROS 2 topics ROS 2 accepts, a frame
// that is a rotation (not mirrored), and every number inside its documented bounds.
#include <algorithm>
#include <cmath>
#include <string>

#include "check.hpp"
#include "swarm/dds/ros2.hpp"
#include "swarm/mocap/config.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  namespace mocap = swarm::mocap;
  const std::string yaml(reinterpret_cast<const char*>(data), size);
  try {
    const mocap::BridgeConfig c = mocap::LoadBridgeConfigText(yaml, "m.yaml");
    const std::vector<int> ids = c.RobotIds();
    FUZZ_CHECK(!ids.empty(), "at least one body");
    FUZZ_CHECK(std::adjacent_find(ids.begin(), ids.end()) == ids.end(), "each robot once");
    for (const mocap::TrackerConfig& t : c.trackers) {
      FUZZ_CHECK(!t.name.empty() && !t.host.empty() && t.port >= 1 && t.port <= 65535,
                 "NAME@HOST:PORT");
      FUZZ_CHECK(!t.bodies.empty(), "a tracker has bodies");
    }
    const bool by_name = c.ros2.message != mocap::Ros2Message::kPoseStamped;
    for (const mocap::Ros2BodyConfig& b : c.ros2.bodies) {
      // PoseStamped: a topic per body; the array types: a name per body on the section's topic.
      const std::string& topic = by_name ? c.ros2.topic : b.topic;
      const std::string& dds_topic = by_name ? c.ros2.dds_topic : b.dds_topic;
      FUZZ_CHECK(swarm::dds::ros2::TopicNameProblem("", topic).empty() &&
                     dds_topic == swarm::dds::ros2::TopicName("", topic),
                 "a ROS 2 topic and its DDS name");
      FUZZ_CHECK(by_name ? !b.name.empty() && b.topic.empty() : b.name.empty(),
                 "a body name exactly for the array types");
    }
    FUZZ_CHECK(c.handshake_timeout_s >= mocap::kMinHandshakeTimeoutS &&
                   c.handshake_timeout_s <= mocap::kMaxHandshakeTimeoutS,
               "handshake_timeout in its bounds");
    FUZZ_CHECK(c.frame.x_axis.index != c.frame.y_axis.index, "perpendicular axes");
    FUZZ_CHECK(std::isfinite(c.frame.origin[0]) && std::isfinite(c.frame.origin[1]) &&
                   std::abs(c.frame.yaw_offset) <= 2 * M_PI,
               "a finite origin and a yaw offset in radians");
    FUZZ_CHECK(c.stale_after_s >= mocap::kMinStaleAfterS &&
                   c.stale_after_s <= mocap::kMaxStaleAfterS && c.rate_hz >= mocap::kMinRateHz &&
                   c.rate_hz <= mocap::kMaxRateHz && c.quaternion_tolerance > 0 &&
                   c.quaternion_tolerance <= mocap::kMaxQuaternionTolerance &&
                   c.reconnect_max_s >= mocap::kMinReconnectMaxS &&
                   c.reconnect_max_s <= mocap::kMaxReconnectMaxS,
               "numbers in bounds");
    // The mapping the bridge applies to every report stays finite for a finite report.
    std::array<double, 4> q{0, 0, 0, 1};
    FUZZ_CHECK(
        mocap::CheckReport({1, 2, 3}, q, c.quaternion_tolerance) == mocap::ReportCheck::kAccepted,
        "the identity is a rotation");
    const swarm::Pose2 p = c.frame.Map({1, 2, 3}, q);
    FUZZ_CHECK(std::isfinite(p.x_m) && std::isfinite(p.y_m) && std::isfinite(p.theta_rad),
               "a finite pose");
  } catch (const mocap::ConfigError& e) {
    FUZZ_CHECK(std::string(e.what()).rfind("m.yaml", 0) == 0, "the message names the file");
  }
  return 0;
}
