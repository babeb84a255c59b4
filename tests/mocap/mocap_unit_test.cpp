// swarm_mocap's pure parts: VRPN framing and validation, config (VRPN trackers and ROS 2
// topics), frame mapping, staleness, time stamps.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "swarm/mocap/bridge.hpp"
#include "swarm/mocap/config.hpp"
#include "swarm/mocap/vrpn.hpp"

namespace swarm::mocap {
namespace {

using vrpn::Message;
using vrpn::StreamParser;

TEST(VrpnWire, CookieIsVersion0735PaddedTo24) {
  const std::string c = vrpn::MakeCookie();
  ASSERT_EQ(c.size(), 24u);
  EXPECT_EQ(std::string(c.c_str()), "vrpn: ver. 07.35  0");
  const auto* p = reinterpret_cast<const std::uint8_t*>(c.data());
  EXPECT_EQ(vrpn::CheckCookie(p, c.size()), "");
  std::string old = c;
  old[11] = '0';
  old[12] = '6';
  EXPECT_NE(vrpn::CheckCookie(reinterpret_cast<const std::uint8_t*>(old.data()), 24), "");
  std::string bad = "HTTP/1.1 200 OK\r\n";
  bad.resize(24, '\0');
  EXPECT_NE(vrpn::CheckCookie(reinterpret_cast<const std::uint8_t*>(bad.data()), 24), "");
  EXPECT_NE(vrpn::CheckCookie(p, 23), "");
}

TEST(VrpnWire, HeaderIsBigEndianLengthTimeSenderTypeAndBodyPaddedTo8) {
  Message m;
  m.time_sec = 0x01020304;
  m.time_usec = 5;
  m.sender = 7;
  m.type = -2;
  m.body = {0xAA, 0xBB, 0xCC};
  const auto bytes = vrpn::EncodeMessage(m);
  ASSERT_EQ(bytes.size(), 24u + 8u);
  EXPECT_EQ(bytes[3], 27);  // length = 24 + unpadded body
  EXPECT_EQ(bytes[4], 1);
  EXPECT_EQ(bytes[7], 4);
  EXPECT_EQ(bytes[15], 7);
  EXPECT_EQ(bytes[16], 0xFF);
  EXPECT_EQ(bytes[19], 0xFE);
  EXPECT_EQ(bytes[24], 0xAA);
  EXPECT_EQ(bytes[27], 0);
}

TEST(VrpnWire, ParserReassemblesByteByByteAndRejectsImpossibleLengths) {
  Message a;
  a.sender = 1;
  a.type = 2;
  a.body = vrpn::EncodePosQuat({3, {1, 2, 3}, {0, 0, 0, 1}});
  auto bytes = vrpn::EncodeMessage(a);
  const auto d = vrpn::EncodeDescription(true, 4, "Tracker0");
  bytes.insert(bytes.end(), d.begin(), d.end());
  StreamParser parser;
  std::vector<Message> got;
  Message m;
  for (std::uint8_t b : bytes) {
    parser.Feed(&b, 1);
    while (parser.Next(m) == StreamParser::Status::kMessage) got.push_back(m);
  }
  ASSERT_EQ(got.size(), 2u);
  EXPECT_EQ(got[0].body, a.body);
  EXPECT_EQ(vrpn::DecodeDescription(got[1].body).value(), "Tracker0");
  EXPECT_EQ(got[1].sender, 4);
  EXPECT_EQ(got[1].type, vrpn::kSenderDescription);

  for (std::uint32_t length : {0u, 23u, 1'000'000u}) {
    StreamParser p;
    const std::uint8_t h[4] = {
        static_cast<std::uint8_t>(length >> 24), static_cast<std::uint8_t>(length >> 16),
        static_cast<std::uint8_t>(length >> 8), static_cast<std::uint8_t>(length)};
    p.Feed(h, 4);
    EXPECT_EQ(p.Next(m), StreamParser::Status::kBadFrame) << length;
  }
}

TEST(VrpnWire, PosQuatRoundTripAndDescriptionValidation) {
  const vrpn::PosQuat r{2, {1.5, -2.5, 0.25}, {0.1, 0.2, 0.3, 0.9}};
  const auto body = vrpn::EncodePosQuat(r);
  ASSERT_EQ(body.size(), 64u);
  const auto back = vrpn::DecodePosQuat(body).value();
  EXPECT_EQ(back.sensor, 2);
  EXPECT_EQ(back.pos, r.pos);
  EXPECT_EQ(back.quat, r.quat);
  EXPECT_FALSE(vrpn::DecodePosQuat(std::vector<std::uint8_t>(body.begin(), body.end() - 8)));
  EXPECT_FALSE(vrpn::DecodeDescription({0, 0, 0, 9, 'a', 0}));    // length past the body
  EXPECT_FALSE(vrpn::DecodeDescription({0, 0, 0, 2, 'a', 'b'}));  // no NUL
}

class SessionTest : public ::testing::Test {
 protected:
  SessionTest() : session({{"Tracker0", {{0, 1}, {1, 2}}}}, 0.01) { Describe(); }
  void Describe() {
    Handle(Desc(true, 11, "Tracker0"));
    Handle(Desc(true, 12, "Stranger"));
    Handle(Desc(false, 21, vrpn::kPosQuatType));
  }
  static Message Desc(bool sender, std::int32_t id, const std::string& name) {
    StreamParser p;
    const auto b = vrpn::EncodeDescription(sender, id, name);
    p.Feed(b.data(), b.size());
    Message m;
    p.Next(m);
    return m;
  }
  static Message Pose(std::int32_t sensor, std::array<double, 3> pos, std::array<double, 4> q,
                      std::int32_t sender = 11) {
    Message m;
    m.sender = sender;
    m.type = 21;
    m.time_sec = 100;
    m.time_usec = 7;
    m.body = vrpn::EncodePosQuat({sensor, pos, q});
    return m;
  }
  std::optional<vrpn::BodyReport> Handle(const Message& m) { return session.Handle(m); }
  vrpn::Session session;
};

TEST_F(SessionTest, AcceptsConfiguredSensorsAndNormalisesTheQuaternion) {
  const auto r = Handle(Pose(1, {1, 2, 3}, {0, 0, 0, 1.005}));
  ASSERT_TRUE(r);
  EXPECT_EQ(r->robot, 2);
  EXPECT_DOUBLE_EQ(r->report.quat[3], 1.0);
  EXPECT_EQ(r->time_sec, 100);
  EXPECT_EQ(r->time_usec, 7);
  EXPECT_EQ(session.counters().reports, 1u);
}

TEST_F(SessionTest, DropsAndCountsBadReports) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_FALSE(Handle(Pose(0, {nan, 0, 0}, {0, 0, 0, 1})));
  EXPECT_FALSE(Handle(Pose(0, {0, inf, 0}, {0, 0, 0, 1})));
  EXPECT_FALSE(Handle(Pose(0, {0, 0, 0}, {0, 0, nan, 1})));
  EXPECT_FALSE(Handle(Pose(0, {0, 0, 0}, {0, 0, 0, 1.5})));    // far from unit length
  EXPECT_FALSE(Handle(Pose(0, {0, 0, 0}, {0, 0, 0, 0})));      // zero quaternion
  EXPECT_FALSE(Handle(Pose(7, {0, 0, 0}, {0, 0, 0, 1})));      // unknown sensor
  EXPECT_FALSE(Handle(Pose(0, {0, 0, 0}, {0, 0, 0, 1}, 12)));  // tracker not configured
  EXPECT_FALSE(Handle(Pose(0, {0, 0, 0}, {0, 0, 0, 1}, 99)));  // undescribed sender
  Message shortbody = Pose(0, {0, 0, 0}, {0, 0, 0, 1});
  shortbody.body.resize(40);
  EXPECT_FALSE(Handle(shortbody));
  Message baddesc = Desc(true, 13, "X");
  baddesc.body[3] = 50;
  EXPECT_FALSE(Handle(baddesc));
  Message other;
  other.type = 77;  // undescribed type (ping, velocity...): ignored
  EXPECT_FALSE(Handle(other));
  const auto& c = session.counters();
  EXPECT_EQ(c.dropped_nonfinite, 3u);
  EXPECT_EQ(c.dropped_bad_quaternion, 2u);
  EXPECT_EQ(c.dropped_unknown_sensor, 3u);
  EXPECT_EQ(c.dropped_malformed, 2u);
  EXPECT_EQ(c.ignored, 1u);
  EXPECT_EQ(c.reports, 0u);
  EXPECT_EQ(c.Dropped(), 10u);
}

TEST_F(SessionTest, ResetForgetsTheServersIds) {
  ASSERT_TRUE(Handle(Pose(0, {0, 0, 0}, {0, 0, 0, 1})));
  session.Reset();
  EXPECT_FALSE(Handle(Pose(0, {0, 0, 0}, {0, 0, 0, 1})));  // type 21 no longer known
  Describe();
  EXPECT_TRUE(Handle(Pose(0, {0, 0, 0}, {0, 0, 0, 1})));
}

std::array<double, 4> AxisAngle(std::array<double, 3> axis, double angle) {
  const double s = std::sin(angle / 2);
  return {axis[0] * s, axis[1] * s, axis[2] * s, std::cos(angle / 2)};
}

TEST(FrameMapping, ZUpDefaultWithOriginAndYaw) {
  FrameMapping f;
  f.origin = {0.5, 1.0};
  const Pose2 p = f.Map({1.0, 2.0, 3.0}, AxisAngle({0, 0, 1}, M_PI / 2));
  EXPECT_NEAR(p.x_m, 0.5, 1e-12);
  EXPECT_NEAR(p.y_m, 1.0, 1e-12);
  EXPECT_NEAR(p.theta_rad, M_PI / 2, 1e-12);
  EXPECT_NEAR(f.Map({0, 0, 0}, AxisAngle({0, 0, 1}, -2.5)).theta_rad, -2.5, 1e-12);
  // A tilted body still reports its heading about the vertical.
  const auto yaw = AxisAngle({0, 0, 1}, 0.7);
  const auto tilt = AxisAngle({1, 0, 0}, 0.1);  // roll about the body's forward axis
  // q = yaw * tilt
  const std::array<double, 4> q = {
      yaw[3] * tilt[0] + yaw[0] * tilt[3] + yaw[1] * tilt[2] - yaw[2] * tilt[1],
      yaw[3] * tilt[1] - yaw[0] * tilt[2] + yaw[1] * tilt[3] + yaw[2] * tilt[0],
      yaw[3] * tilt[2] + yaw[0] * tilt[1] - yaw[1] * tilt[0] + yaw[2] * tilt[3],
      yaw[3] * tilt[3] - yaw[0] * tilt[0] - yaw[1] * tilt[1] - yaw[2] * tilt[2]};
  EXPECT_NEAR(f.Map({0, 0, 0}, q).theta_rad, 0.7, 1e-12);
}

TEST(FrameMapping, YUpTrackerLikeMotive) {
  const auto c = LoadBridgeConfigText(
      "trackers: [{address: T@127.0.0.1, bodies: [{sensor: 0, robot: 0}]}]\n"
      "frame: {x_axis: x, y_axis: -z, yaw: y, yaw_offset: 0.1}\n",
      "t.yaml");
  const Pose2 p = c.frame.Map({1.0, 5.0, 2.0}, AxisAngle({0, 1, 0}, 0.4));
  EXPECT_NEAR(p.x_m, 1.0, 1e-12);
  EXPECT_NEAR(p.y_m, -2.0, 1e-12);
  EXPECT_NEAR(p.theta_rad, 0.5, 1e-12);
}

TEST(FrameMapping, SwappedAxes) {
  FrameMapping f;
  f.x_axis = {1, 1.0};   // plane x = tracker y
  f.y_axis = {0, -1.0};  // plane y = tracker -x (vertical still +z)
  const Pose2 p = f.Map({3.0, 4.0, 0.0}, AxisAngle({0, 0, 1}, M_PI / 2));
  EXPECT_NEAR(p.x_m, 4.0, 1e-12);
  EXPECT_NEAR(p.y_m, -3.0, 1e-12);
  EXPECT_NEAR(p.theta_rad, M_PI / 2, 1e-12);
}

TEST(BridgeConfig, FullFileAndDefaults) {
  const auto c = LoadBridgeConfigText(
      "trackers:\n"
      "  - address: \"Tracker0@127.0.0.1:4000\"\n"
      "    bodies: [{sensor: 0, robot: 3}, {sensor: 2, robot: 1}]\n"
      "  - address: Robot7@localhost\n"
      "    bodies: [{sensor: 0, robot: 7}]\n"
      "stale_after: 0.1\nrate: 50\n",
      "c.yaml");
  ASSERT_EQ(c.trackers.size(), 2u);
  EXPECT_EQ(c.trackers[0].name, "Tracker0");
  EXPECT_EQ(c.trackers[0].host, "127.0.0.1");
  EXPECT_EQ(c.trackers[0].port, 4000);
  EXPECT_EQ(c.trackers[1].port, 3883);
  EXPECT_EQ(c.RobotIds(), (std::vector<int>{1, 3, 7}));
  EXPECT_DOUBLE_EQ(c.stale_after_s, 0.1);
  EXPECT_DOUBLE_EQ(c.rate_hz, 50);
  const auto d =
      LoadBridgeConfigText("trackers: [{address: A@h, bodies: [{sensor: 0, robot: 0}]}]", "d.yaml");
  EXPECT_DOUBLE_EQ(d.stale_after_s, 0.05);
  EXPECT_DOUBLE_EQ(d.rate_hz, 100);
  EXPECT_DOUBLE_EQ(d.handshake_timeout_s, 3.0);
  EXPECT_DOUBLE_EQ(
      LoadBridgeConfigText("trackers: [{address: A@h, bodies: [{sensor: 0, robot: 0}]}]\n"
                           "handshake_timeout: 0.5\n",
                           "e.yaml")
          .handshake_timeout_s,
      0.5);
}

void ExpectError(const std::string& yaml, const std::string& needle) {
  try {
    LoadBridgeConfigText(yaml, "bad.yaml");
    ADD_FAILURE() << "no error for: " << yaml;
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos)
        << "message: " << e.what() << "\nexpected: " << needle;
  }
}

TEST(BridgeConfig, ErrorsNameFileLineFieldAndValue) {
  const std::string t = "trackers: [{address: A@h, bodies: [{sensor: 0, robot: 0}]}]\n";
  ExpectError(t + "frame: {x_axis: w}\n", "bad.yaml:2:17: frame.x_axis = w: must be one of");
  ExpectError(t + "frame: {x_axis: x, y_axis: -x}\n", "frame.y_axis = -x: must be perpendicular");
  ExpectError(t + "frame: {yaw: -z}\n", "frame.yaw = -z: must be the vertical axis");
  ExpectError(t + "stale_after: -1\n", "bad.yaml:2:14: stale_after = -1: must be from 0.001 to 1");
  ExpectError(t + "stale_after: 1e9\n",
              "bad.yaml:2:14: stale_after = 1e9: must be from 0.001 to 1");
  ExpectError(t + "rate: fast\n", "rate = fast: must be a number");
  ExpectError(t + "rate: 1e-300\n", "bad.yaml:2:7: rate = 1e-300: must be from 1 to 10000");
  ExpectError(t + "rate: 20000\n", "rate = 20000: must be from 1 to 10000");
  ExpectError(t + "reconnect_max: 1e12\n", "reconnect_max = 1e12: must be from 0.1 to 60");
  ExpectError(t + "quaternion_tolerance: 0\n", "quaternion_tolerance = 0: must be > 0");
  ExpectError(t + "quaternion_tolerance: 2\n", "quaternion_tolerance = 2: must be from 0 to 1");
  ExpectError(t + "frame: {yaw_offset: 90}\n",
              "bad.yaml:2:21: frame.yaw_offset = 90: must be from -6.28319 to 6.28319");
  ExpectError(t + "colour: red\n", "bad.yaml:2:1: colour = red: unknown field (known: trackers, ");
  ExpectError("trackers: [{address: nohost, bodies: [{sensor: 0, robot: 0}]}]\n",
              "trackers[0].address = nohost: must be NAME@HOST[:PORT]");
  ExpectError("trackers: [{address: A@h:99999, bodies: [{sensor: 0, robot: 0}]}]\n",
              "trackers[0].address = A@h:99999: port must be");
  ExpectError(
      "trackers: [{address: A@h, bodies: [{sensor: 0, robot: 1}, {sensor: 1, robot: 1}]}]\n",
      "trackers[0].bodies[1].robot = 1: is mapped twice");
  ExpectError("trackers: [{address: A@h, bodies: [{sensor: x, robot: 1}]}]\n",
              "trackers[0].bodies[0].sensor = x: must be an integer");
  ExpectError("rate: 100\n", "trackers: is required");
  ExpectError("trackers: [\n", "bad.yaml:");
  ExpectError("", "bad.yaml: is empty");
}

TEST(BridgeConfig, ValuesInMessagesAreOneShortLine) {
  // A 70 000-character or multi-line value is shown cut to one line (config::Render).
  for (const std::string& yaml :
       {"trackers: [{address: \"A@" + std::string(70000, 'h') + ":99999\", bodies: []}]\n",
        std::string("trackers: [{address: \"A@h\", bodies: [{sensor: 0, robot: 0}]}]\n"
                    "frame: {x_axis: \"x\\ny\"}\n")}) {
    try {
      LoadBridgeConfigText(yaml, "bad.yaml");
      ADD_FAILURE() << "accepted";
    } catch (const ConfigError& e) {
      const std::string what = e.what();
      EXPECT_LT(what.size(), 300u) << what.substr(0, 300);
      EXPECT_EQ(what.find('\n'), std::string::npos) << what;
    }
  }
}

TEST(BridgeConfig, Ros2SectionAlongsideTrackersOrAlone) {
  const auto c = LoadBridgeConfigText(
      "trackers: [{address: A@h, bodies: [{sensor: 0, robot: 3}]}]\n"
      "ros2:\n"
      "  domain: 7\n"
      "  reliability: reliable\n"
      "  bodies:\n"
      "    - {topic: /vrpn_client_node/robot1/pose, robot: 1}\n"
      "    - {topic: robot2/pose, robot: 2}\n",
      "c.yaml");
  ASSERT_EQ(c.trackers.size(), 1u);
  EXPECT_EQ(c.ros2.domain, 7);
  EXPECT_EQ(c.ros2.reliability, Ros2Reliability::kReliable);
  ASSERT_EQ(c.ros2.bodies.size(), 2u);
  EXPECT_EQ(c.ros2.bodies[0].topic, "/vrpn_client_node/robot1/pose");
  EXPECT_EQ(c.ros2.bodies[0].dds_topic, "rt/vrpn_client_node/robot1/pose");
  EXPECT_EQ(c.ros2.bodies[0].robot, 1);
  EXPECT_EQ(c.ros2.bodies[1].dds_topic, "rt/robot2/pose");  // root namespace
  EXPECT_EQ(c.RobotIds(), (std::vector<int>{1, 2, 3}));

  const auto d =
      LoadBridgeConfigText("ros2: {bodies: [{topic: /mocap/r0/pose, robot: 0}]}", "d.yaml");
  EXPECT_TRUE(d.trackers.empty());
  EXPECT_FALSE(d.ros2.domain);  // the bridge's own domain
  EXPECT_EQ(d.ros2.reliability, Ros2Reliability::kBestEffort);
  EXPECT_EQ(d.RobotIds(), (std::vector<int>{0}));
  EXPECT_TRUE(
      LoadBridgeConfigText("trackers: [{address: A@h, bodies: [{sensor: 0, robot: 0}]}]", "e.yaml")
          .ros2.bodies.empty());
}

TEST(BridgeConfig, Ros2ErrorsNameFileLineFieldAndValue) {
  const std::string t = "trackers: [{address: A@h, bodies: [{sensor: 0, robot: 1}]}]\n";
  ExpectError("ros2:\n  bodies:\n    - {robot: 1}\n",
              "bad.yaml:3:7: ros2.bodies[0].topic: is required");
  ExpectError(
      "ros2:\n  bodies:\n    - {topic: /robot1/pose, robot: 1}\n"
      "    - {topic: /robot-2/pose, robot: 2}\n",
      "bad.yaml:4:15: ros2.bodies[1].topic = /robot-2/pose: must be a ROS 2 topic name");
  ExpectError("ros2: {bodies: [{topic: 1robot/pose, robot: 1}]}\n",
              "bad.yaml:1:25: ros2.bodies[0].topic = 1robot/pose: must be a ROS 2 topic name");
  ExpectError(
      "ros2: {bodies: [{topic: /robot1/pose/, robot: 1}]}\n",
      "ros2.bodies[0].topic = /robot1/pose/: must be a ROS 2 topic name, but it ends with '/'");
  ExpectError("ros2: {bodies: [{topic: /r/" + std::string(70000, 'p') + ", robot: 1}]}\n",
              "bad.yaml:1:25: ros2.bodies[0].topic = /r/ppp");
  ExpectError("ros2: {bodies: [{topic: " + std::string(247, 'p') + ", robot: 1}]}\n",
              "must be a ROS 2 topic name, but it is 248 characters long with its namespace; ROS 2 "
              "allows 247");
  ExpectError(t + "ros2: {bodies: [{topic: /r/pose, robot: 1}]}\n",
              "bad.yaml:2:41: ros2.bodies[0].robot = 1: is mapped twice (also "
              "trackers[0].bodies[0].robot)");
  ExpectError("ros2: {bodies: [{topic: /r/pose, robot: 1}, {topic: r/pose, robot: 2}]}\n",
              "ros2.bodies[1].topic = r/pose: is listed twice (also ros2.bodies[0].topic: DDS "
              "topic rt/r/pose)");
  ExpectError(t + "ros2: {qos: fast, bodies: [{topic: /r/pose, robot: 2}]}\n",
              "bad.yaml:2:8: ros2.qos = fast: unknown field (known: domain, reliability, message, "
              "topic, bodies)");
  ExpectError(t + "ros2: {bodies: [{topic: /r/pose, robot: 2, sensor: 0}]}\n",
              "ros2.bodies[0].sensor = 0: unknown field (known: topic, robot)");
  ExpectError(t + "ros2: {reliability: sometimes, bodies: [{topic: /r/pose, robot: 2}]}\n",
              "bad.yaml:2:21: ros2.reliability = sometimes: must be best_effort or reliable");
  ExpectError(t + "ros2: {domain: 300, bodies: [{topic: /r/pose, robot: 2}]}\n",
              "bad.yaml:2:16: ros2.domain = 300: must be a DDS domain id from 0 to 232");
  ExpectError(t + "ros2: {domain: -1, bodies: [{topic: /r/pose, robot: 2}]}\n",
              "ros2.domain = -1: must be an integer >= 0");
  ExpectError(t + "ros2: {domain: 1}\n", "bad.yaml:2:7: ros2.bodies: is required");
  ExpectError(t + "ros2: {bodies: []}\n", "ros2.bodies = []: must be a non-empty sequence");
  ExpectError("stale_after: 0.1\n", "bad.yaml:1:1: trackers: is required, or ros2");
}

TEST(BridgeConfig, Ros2ArrayMessagesMapBodiesByNameOnOneTopic) {
  const auto c = LoadBridgeConfigText(
      "ros2:\n"
      "  message: mocap4r2_msgs/msg/RigidBodies\n"
      "  bodies: [{name: robot1, robot: 1}, {name: '2', robot: 2}]\n",
      "c.yaml");
  EXPECT_EQ(c.ros2.message, Ros2Message::kRigidBodies);
  EXPECT_EQ(c.ros2.topic, "rigid_bodies");  // mocap4r2's default
  EXPECT_EQ(c.ros2.dds_topic, "rt/rigid_bodies");
  ASSERT_EQ(c.ros2.bodies.size(), 2u);
  EXPECT_EQ(c.ros2.bodies[0].name, "robot1");
  EXPECT_EQ(c.ros2.bodies[1].name, "2");  // OptiTrack drivers name bodies by their number
  EXPECT_TRUE(c.ros2.bodies[1].topic.empty());
  EXPECT_EQ(c.RobotIds(), (std::vector<int>{1, 2}));
  const auto d = LoadBridgeConfigText(
      "ros2: {message: motion_capture_tracking_interfaces/msg/NamedPoseArray,\n"
      "       bodies: [{name: cf1, robot: 1}]}\n",
      "d.yaml");
  EXPECT_EQ(d.ros2.message, Ros2Message::kNamedPoseArray);
  EXPECT_EQ(d.ros2.dds_topic, "rt/poses");  // motion_capture_tracking's default
  const auto e = LoadBridgeConfigText(
      "ros2: {message: motion_capture_tracking_interfaces/msg/NamedPoseArray, topic: lab/poses,\n"
      "       bodies: [{name: cf1, robot: 1}]}\n",
      "e.yaml");
  EXPECT_EQ(e.ros2.topic, "lab/poses");
  EXPECT_EQ(e.ros2.dds_topic, "rt/lab/poses");
  const auto f = LoadBridgeConfigText(
      "ros2: {message: geometry_msgs/msg/PoseStamped, bodies: [{topic: /vrpn_mocap/r1/pose, "
      "robot: 1}]}\n",
      "f.yaml");
  EXPECT_EQ(f.ros2.message, Ros2Message::kPoseStamped);
  EXPECT_TRUE(f.ros2.topic.empty());
  EXPECT_EQ(f.ros2.bodies[0].dds_topic, "rt/vrpn_mocap/r1/pose");
}

TEST(BridgeConfig, Ros2ArrayErrorsNameFileLineFieldAndValue) {
  const std::string rb = "ros2:\n  message: mocap4r2_msgs/msg/RigidBodies\n";
  ExpectError("ros2: {message: geometry_msgs/msg/Pose, bodies: [{topic: /r, robot: 1}]}\n",
              "bad.yaml:1:17: ros2.message = geometry_msgs/msg/Pose: must be one of "
              "geometry_msgs/msg/PoseStamped, mocap4r2_msgs/msg/RigidBodies, "
              "motion_capture_tracking_interfaces/msg/NamedPoseArray");
  ExpectError(rb + "  bodies: [{topic: /r/pose, robot: 1}]\n",
              "bad.yaml:3:13: ros2.bodies[0].topic = /r/pose: unknown field (known: name, robot)");
  ExpectError(rb + "  bodies: [{name: cf1, robot: 1}, {name: cf1, robot: 2}]\n",
              "bad.yaml:3:42: ros2.bodies[1].name = cf1: is listed twice (also "
              "ros2.bodies[0].name)");
  ExpectError(rb + "  topic: /mocap/rigid-bodies\n  bodies: [{name: cf1, robot: 1}]\n",
              "bad.yaml:3:10: ros2.topic = /mocap/rigid-bodies: must be a ROS 2 topic name");
  ExpectError("ros2: {topic: /poses, bodies: [{topic: /r/pose, robot: 1}]}\n",
              "bad.yaml:1:15: ros2.topic = /poses: is for the message types that carry every body");
  ExpectError(rb + "  bodies: [{name: cf1, robot: 1}]\nhandshake_timeout: 0.01\n",
              "bad.yaml:4:20: handshake_timeout = 0.01: must be from 0.1 to 60");
}

TEST(BodyTable, StaleAfterTheThresholdLastPoseKept) {
  const std::int64_t ms = 1'000'000;
  BodyTable t({2, 1}, 50 * ms);
  auto f = t.Frame(0, 0, 123);
  ASSERT_EQ(f.poses.size(), 2u);
  EXPECT_EQ(f.poses[0].id, 1);
  EXPECT_FALSE(f.poses[0].valid);  // never seen
  EXPECT_EQ(f.stamp_ns, 123);      // none valid: wall clock
  t.Update(1, {1, 2, 3}, 1000, 10 * ms);
  t.Update(2, {4, 5, 6}, 2000, 10 * ms);
  f = t.Frame(1, 60 * ms, 0);
  EXPECT_TRUE(f.poses[0].valid);
  EXPECT_TRUE(f.poses[1].valid);
  EXPECT_EQ(f.stamp_ns, 2000);  // newest tracker stamp
  EXPECT_EQ(t.came_back(), (std::vector<int>{1, 2}));
  t.Update(1, {1.5, 2, 3}, 3000, 40 * ms);
  f = t.Frame(2, 61 * ms, 0);
  EXPECT_TRUE(f.poses[0].valid);
  EXPECT_FALSE(f.poses[1].valid);
  EXPECT_DOUBLE_EQ(f.poses[1].x_m, 4);  // last pose kept
  EXPECT_EQ(t.went_stale(), (std::vector<int>{2}));
  EXPECT_EQ(f.stamp_ns, 3000);
  t.MarkStale(1);
  f = t.Frame(3, 62 * ms, 0);
  EXPECT_FALSE(f.poses[0].valid);
  EXPECT_DOUBLE_EQ(f.poses[0].x_m, 1.5);
}

TEST(BodyTable, TrackerStampOrReceiveTime) {
  EXPECT_EQ(TrackerStampNs(10, 5, 99), 10'000'005'000);
  EXPECT_EQ(TrackerStampNs(0, 0, 99), 99);
  EXPECT_EQ(TrackerStampNs(10, 1'000'000, 99), 99);
  EXPECT_EQ(TrackerStampNs(-1, 0, 99), 99);
  EXPECT_EQ(TrackerStampNs(10, -1, 99), 99);
  // ROS 2 header stamps: (sec, nanosec).
  EXPECT_EQ(StampNs(10, 5, 99), 10'000'000'005);
  EXPECT_EQ(StampNs(0, 5, 99), 5);
  EXPECT_EQ(StampNs(0, 0, 99), 99);
  EXPECT_EQ(StampNs(10, 1'000'000'000, 99), 99);
  EXPECT_EQ(StampNs(-3, 0, 99), 99);
}

}  // namespace
}  // namespace swarm::mocap
