// The bridge's ROS 2 pose source in-process: PoseStamped samples written as a ROS 2 tracking
// node writes them (default profile, its own participant) go through the frame mapping into the
// BodyTable; header stamps or the receive time; bad samples dropped and counted; staleness after
// stale_after on the bridge's clock; a body whose publisher goes away is stale at once.
// Receive times are passed to Poll explicitly, so the staleness checks are exact.
// The same for the types that carry every body by name (mocap4r2_msgs/msg/RigidBodies,
// motion_capture_tracking_interfaces/msg/NamedPoseArray), unknown names counted, and the XCDR1
// bytes of one sample of each against the .msg layout computed by hand.
// DDS domains 202 (PoseStamped), 206 (RigidBodies), 207 (NamedPoseArray), 208 (bytes); loopback.
#include "swarm/mocap/ros2_source.hpp"

#include <dds/ddsi/ddsi_serdata.h>
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstring>
#include <limits>
#include <optional>
#include <thread>
#include <vector>

#include "ros2_tracking_node.hpp"
#include "swarm/dds/dds.hpp"
#include "swarm/mocap/bridge.hpp"
#include "swarm/mocap/config.hpp"

namespace swarm::mocap {
namespace {

using namespace std::chrono_literals;
using swarm::testing::NamedBody;
using swarm::testing::NamedPoseArray;
using swarm::testing::RigidBodies;
using swarm::testing::Ros2ArrayNode;
using swarm::testing::Ros2TrackingNode;

constexpr std::int64_t kMs = 1'000'000;
constexpr std::int64_t kS = 1'000'000'000;

std::array<double, 4> AboutY(double angle, double scale = 1.0) {
  return {0, scale * std::sin(angle / 2), 0, scale * std::cos(angle / 2)};
}

/// Polls `source` (receive time `now`, stamp fallback `wall`) until it has taken `n` samples
/// in all, accepted or dropped; false after 5 s.
bool PollUntilTaken(Ros2PoseSource& source, BodyTable& table, std::uint64_t n, std::int64_t now,
                    std::int64_t wall) {
  const auto deadline = std::chrono::steady_clock::now() + 5s;
  for (;;) {
    source.Poll(table, now, wall);
    const auto& c = source.counters();
    if (c.reports + c.Dropped() >= n) return c.reports + c.Dropped() == n;
    if (std::chrono::steady_clock::now() >= deadline) return false;
    std::this_thread::sleep_for(1ms);
  }
}

TEST(Ros2Source, MapsStampsDropsAndGoesStale) {
  // A Y-up tracker (Motive-like) seen from a rotated plane, origin moved, marker set turned.
  const BridgeConfig config = LoadBridgeConfigText(
      "ros2:\n"
      "  bodies:\n"
      "    - {topic: /vrpn_client_node/robot1/pose, robot: 1}\n"
      "    - {topic: tracker/robot2/pose, robot: 2}\n"
      "frame: {x_axis: x, y_axis: -z, yaw: y, origin: [0.5, -1.0], yaw_offset: 0.1}\n"
      "stale_after: 0.05\n",
      "ros2.yaml");
  dds::Participant bridge_side(202);
  dds::Participant node_side(bridge_side.domain());  // the tracking node's own participant
  Ros2PoseSource source(bridge_side, config.ros2, config.frame, config.quaternion_tolerance);
  BodyTable table(config.RobotIds(), static_cast<std::int64_t>(config.stale_after_s * 1e9));
  Ros2TrackingNode robot1(node_side, "/vrpn_client_node/robot1/pose");
  std::optional<Ros2TrackingNode> robot2(std::in_place, node_side, "/tracker/robot2/pose");
  ASSERT_TRUE(robot1.writer().wait_for_subscriptions(1, 10s));
  ASSERT_TRUE(robot2->writer().wait_for_subscriptions(1, 10s));

  // Mapped: plane x = tracker x - 0.5, plane y = -tracker z + 1.0, heading = rotation about +y
  // plus 0.1; a quaternion 0.4 % off unit length is normalised, not dropped.
  const std::int32_t epoch = 1'700'000'000;
  robot1.Send({1.0, 5.0, 2.0}, AboutY(0.4, 1.004), epoch, 250);
  ASSERT_TRUE(PollUntilTaken(source, table, 1, 1000 * kMs, 9 * kS));
  msg::PoseFrame f = table.Frame(0, 1000 * kMs, 0);
  ASSERT_EQ(f.poses.size(), 2u);
  EXPECT_TRUE(f.poses[0].valid);
  EXPECT_FALSE(f.poses[1].valid);  // never seen
  EXPECT_NEAR(f.poses[0].x_m, 0.5, 1e-12);
  EXPECT_NEAR(f.poses[0].y_m, -1.0, 1e-12);
  EXPECT_NEAR(f.poses[0].theta_rad, 0.5, 1e-12);
  EXPECT_EQ(f.stamp_ns, std::int64_t{epoch} * kS + 250);  // header.stamp

  // No stamp (0, 0), or an impossible one: the wall clock at the poll instead.
  const std::int64_t wall = (std::int64_t{epoch} + 10) * kS;
  robot2->Send({2.0, 0.0, -3.0}, AboutY(-1.0));
  ASSERT_TRUE(PollUntilTaken(source, table, 2, 1010 * kMs, wall));
  f = table.Frame(1, 1010 * kMs, 0);
  EXPECT_TRUE(f.poses[1].valid);
  EXPECT_NEAR(f.poses[1].x_m, 1.5, 1e-12);
  EXPECT_NEAR(f.poses[1].y_m, 4.0, 1e-12);
  EXPECT_NEAR(f.poses[1].theta_rad, -0.9, 1e-12);
  EXPECT_EQ(f.stamp_ns, wall);  // the newest valid stamp
  robot2->Send({2.0, 0.0, -3.0}, AboutY(-1.0), epoch + 20, 1'000'000'000);
  ASSERT_TRUE(PollUntilTaken(source, table, 3, 1010 * kMs, wall + 1));
  EXPECT_EQ(table.Frame(2, 1010 * kMs, 0).stamp_ns, wall + 1);

  // Bad samples: dropped and counted, the last good pose stays.
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  robot1.Send({nan, 0, 0}, AboutY(0), epoch, 1);
  robot1.Send({0, 0, 0}, {0, inf, 0, 1}, epoch, 2);
  robot1.Send({9, 9, 9}, AboutY(0.3, 1.5), epoch, 3);  // |q| = 1.5
  robot1.Send({9, 9, 9}, {0, 0, 0, 0}, epoch, 4);
  ASSERT_TRUE(PollUntilTaken(source, table, 7, 1020 * kMs, wall));
  EXPECT_EQ(source.counters().reports, 3u);
  EXPECT_EQ(source.counters().dropped_nonfinite, 2u);
  EXPECT_EQ(source.counters().dropped_bad_quaternion, 2u);
  f = table.Frame(3, 1020 * kMs, 0);
  EXPECT_TRUE(f.poses[0].valid);  // still within stale_after of its last good sample
  EXPECT_NEAR(f.poses[0].x_m, 0.5, 1e-12);
  EXPECT_NEAR(f.poses[0].theta_rad, 0.5, 1e-12);

  // Staleness on the bridge's clock: robot 1 was last received at 1000 ms, robot 2 at 1010 ms.
  f = table.Frame(4, 1050 * kMs, 0);
  EXPECT_TRUE(f.poses[0].valid);
  EXPECT_TRUE(f.poses[1].valid);
  f = table.Frame(5, 1050 * kMs + 1, 0);
  EXPECT_FALSE(f.poses[0].valid);
  EXPECT_TRUE(f.poses[1].valid);
  EXPECT_NEAR(f.poses[0].x_m, 0.5, 1e-12);  // last pose kept
  EXPECT_EQ(table.went_stale(), std::vector<int>{1});
  f = table.Frame(6, 1060 * kMs + 1, 0);
  EXPECT_FALSE(f.poses[1].valid);
  // A new sample brings robot 1 back.
  robot1.Send({1.5, 0.0, 0.0}, AboutY(0.0), epoch, 5);
  ASSERT_TRUE(PollUntilTaken(source, table, 8, 2000 * kMs, wall));
  f = table.Frame(7, 2000 * kMs, 0);
  EXPECT_TRUE(f.poses[0].valid);
  EXPECT_NEAR(f.poses[0].x_m, 1.0, 1e-12);
  EXPECT_NEAR(f.poses[0].theta_rad, 0.1, 1e-12);

  // Robot 2's publisher goes away: stale at once, long before stale_after would say so.
  robot2->Send({2.0, 0.0, -3.0}, AboutY(-1.0), epoch, 6);
  ASSERT_TRUE(PollUntilTaken(source, table, 9, 2000 * kMs, wall));
  EXPECT_TRUE(table.Frame(8, 2000 * kMs, 0).poses[1].valid);
  robot2.reset();
  const auto deadline = std::chrono::steady_clock::now() + 5s;
  bool stale = false;
  while (!stale && std::chrono::steady_clock::now() < deadline) {
    source.Poll(table, 2000 * kMs, wall);
    stale = !table.Frame(9, 2000 * kMs, 0).poses[1].valid;
    std::this_thread::sleep_for(1ms);
  }
  EXPECT_TRUE(stale);
  EXPECT_TRUE(table.Frame(10, 2000 * kMs, 0).poses[0].valid);  // robot 1 is unaffected
}

/// The DDS domain of each array type's test.
template <class Msg>
constexpr int kArrayDomain = std::is_same_v<Msg, RigidBodies> ? 206 : 207;

template <class Msg>
class Ros2ArraySource : public ::testing::Test {};
using ArrayTypes = ::testing::Types<RigidBodies, NamedPoseArray>;
TYPED_TEST_SUITE(Ros2ArraySource, ArrayTypes);

// A node publishing every body in one sample on the type's default topic (no `topic:` in the
// config): names map to robots, an unknown name is counted and dropped without touching the
// others, poses are the frame mapping's bit for bit, a name missing from the samples goes stale
// while the others stay valid, and a lost publisher makes all of them stale.
TYPED_TEST(Ros2ArraySource, MapsNamesCountsUnknownOnesAndGoesStale) {
  using T = swarm::testing::ArrayMessage<TypeParam>;
  EXPECT_STREQ(Ros2ArrayNode<TypeParam>::Descriptor()->m_typename, T::kTypeName);
  EXPECT_EQ(Ros2ArrayNode<TypeParam>::Descriptor()->m_nkeys, 0u);
  const BridgeConfig config = LoadBridgeConfigText(
      std::string("ros2:\n  message: ") + T::kMessage +
          "\n"
          "  bodies:\n"
          "    - {name: cf1, robot: 4}\n"
          "    - {name: cf2, robot: 9}\n"
          "frame: {x_axis: x, y_axis: -z, yaw: y, origin: [0.5, -1.0], yaw_offset: 0.1}\n"
          "stale_after: 0.05\n",
      "array.yaml");
  ASSERT_EQ(config.ros2.topic, T::kDefaultTopic);
  dds::Participant bridge_side(kArrayDomain<TypeParam>);
  dds::Participant node_side(bridge_side.domain());
  Ros2PoseSource source(bridge_side, config.ros2, config.frame, config.quaternion_tolerance);
  BodyTable table(config.RobotIds(), static_cast<std::int64_t>(config.stale_after_s * 1e9));
  std::optional<Ros2ArrayNode<TypeParam>> node(std::in_place, node_side, T::kDefaultTopic);
  ASSERT_TRUE(node->writer().wait_for_subscriptions(1, 10s));

  const std::int32_t epoch = 1'700'000'000;
  const NamedBody cf1{"cf1", {1.0, 5.0, 2.0}, AboutY(0.4, 1.004)};
  const NamedBody cf2{"cf2", {-0.25, 0.0, 3.5}, AboutY(-2.0)};
  const NamedBody stranger{"cf3", {7.0, 7.0, 7.0}, AboutY(0.0)};
  node->Send({cf1, stranger, cf2}, epoch, 250, 17);
  ASSERT_TRUE(PollUntilTaken(source, table, 3, 1000 * kMs, 9 * kS));
  EXPECT_EQ(source.counters().reports, 2u);
  EXPECT_EQ(source.counters().dropped_unknown_name, 1u);
  EXPECT_EQ(source.counters().Dropped(), 1u);
  msg::PoseFrame f = table.Frame(0, 1000 * kMs, 0);
  ASSERT_EQ(f.poses.size(), 2u);
  EXPECT_EQ(f.stamp_ns, std::int64_t{epoch} * kS + 250);  // the sample's header.stamp
  for (const auto& [k, body] : {std::pair{0, cf1}, std::pair{1, cf2}}) {
    std::array<double, 4> q = body.quat;
    ASSERT_EQ(CheckReport(body.pos, q, config.quaternion_tolerance), ReportCheck::kAccepted);
    const Pose2 expected = config.frame.Map(body.pos, q);
    EXPECT_TRUE(f.poses[k].valid) << body.name;
    EXPECT_EQ(f.poses[k].x_m, expected.x_m) << body.name;  // bit for bit
    EXPECT_EQ(f.poses[k].y_m, expected.y_m) << body.name;
    EXPECT_EQ(f.poses[k].theta_rad, expected.theta_rad) << body.name;
  }
  EXPECT_EQ(f.poses[0].id, 4);
  EXPECT_NEAR(f.poses[0].x_m, 0.5, 1e-12);
  EXPECT_NEAR(f.poses[0].y_m, -1.0, 1e-12);
  EXPECT_NEAR(f.poses[0].theta_rad, 0.5, 1e-12);

  // cf2 leaves the samples (occluded): stale after stale_after of its last receive time; cf1
  // keeps reporting and stays valid. A bad pose of cf1 is dropped as a PoseStamped's is.
  const double nan = std::numeric_limits<double>::quiet_NaN();
  node->Send({cf1, {"cf1", {nan, 0, 0}, AboutY(0)}}, epoch, 300);
  ASSERT_TRUE(PollUntilTaken(source, table, 5, 1040 * kMs, 9 * kS));
  EXPECT_EQ(source.counters().dropped_nonfinite, 1u);
  f = table.Frame(1, 1050 * kMs + 1, 0);
  EXPECT_TRUE(f.poses[0].valid);
  EXPECT_FALSE(f.poses[1].valid);
  EXPECT_EQ(table.went_stale(), std::vector<int>{9});
  EXPECT_EQ(f.poses[1].x_m, config.frame.Map(cf2.pos, {0, std::sin(-1.0), 0, std::cos(-1.0)}).x_m);

  // The node goes away: every body of the topic is stale at once.
  node.reset();
  const auto deadline = std::chrono::steady_clock::now() + 5s;
  bool stale = false;
  while (!stale && std::chrono::steady_clock::now() < deadline) {
    source.Poll(table, 1060 * kMs, 9 * kS);
    stale = !table.Frame(2, 1060 * kMs, 0).poses[0].valid;
    std::this_thread::sleep_for(1ms);
  }
  EXPECT_TRUE(stale);
}

/// The serialized form (encapsulation header + body) of the first sample `reader` receives.
std::vector<unsigned char> TakeSerialized(dds_entity_t reader) {
  struct ddsi_serdata* sd = nullptr;
  dds_sample_info_t info;
  for (int i = 0; i < 5000 && sd == nullptr; ++i) {
    const dds_return_t n = dds_takecdr(reader, &sd, 1, &info, DDS_ANY_STATE);
    if (n < 0) throw dds::Error("dds_takecdr", n);
    if (n == 0) std::this_thread::sleep_for(1ms);
  }
  if (sd == nullptr) return {};
  std::vector<unsigned char> bytes(ddsi_serdata_size(sd));
  ddsi_serdata_to_ser(sd, 0, bytes.size(), bytes.data());
  ddsi_serdata_unref(sd);
  return bytes;
}

/// Little-endian CDR bytes written by hand: every padding byte is put explicitly by the test
/// (Pad), none is inferred, so the expected layout is the .msg files' read by a person.
struct Bytes {
  std::vector<unsigned char> b{0x00, 0x01, 0x00, 0x00};  // CDR_LE (XCDR1), options 0
  std::size_t offset() const { return b.size() - 4; }    // from the body's start
  template <class V>
  void Put(V v) {
    unsigned char raw[sizeof v];
    std::memcpy(raw, &v, sizeof v);  // this host is little-endian, as is the sample
    b.insert(b.end(), raw, raw + sizeof v);
  }
  void String(const std::string& s) {  // uint32 length with the NUL, the chars, the NUL
    Put(static_cast<std::uint32_t>(s.size() + 1));
    b.insert(b.end(), s.begin(), s.end());
    b.push_back(0);
  }
  void Pad(std::size_t n) { b.insert(b.end(), n, 0); }
  void Pose(const NamedBody& body) {
    for (double v : body.pos) Put(v);
    for (double v : body.quat) Put(v);
  }
};

/// Header of every test sample: stamp (1700000000, 5), frame_id "world" (ends at offset 18).
void PutHeader(Bytes& e) {
  e.Put(std::int32_t{1'700'000'000});  // builtin_interfaces/Time sec, offset 0
  e.Put(std::uint32_t{5});             // nanosec, offset 4
  e.String("world");                   // std_msgs/Header frame_id: 8..11 length 6, 12..17
}

TEST(Ros2ArrayWire, RigidBodiesIsXcdr1WithTheMsgLayout) {
  // mocap4r2_msgs/msg/RigidBodies: std_msgs/Header header, uint32 frame_number,
  // RigidBody[] rigidbodies; RigidBody: string rigid_body_name, Marker[] markers,
  // geometry_msgs/Pose pose; Marker: int8 id_type, int32 marker_index, string marker_name,
  // geometry_msgs/Point translation.
  dds::Participant participant(208);
  Ros2ArrayNode<RigidBodies> node(participant, "rigid_bodies");
  dds::Topic<RigidBodies> topic(participant, "rt/rigid_bodies",
                                &mocap4r2_msgs_msg_dds__RigidBodies__desc);
  dds::Reader<RigidBodies> reader(topic, dds::ros2::DefaultQos());
  ASSERT_TRUE(node.writer().wait_for_subscriptions(1, 10s));
  const NamedBody body{"cf1", {1.5, -2.25, 0.125}, {0.0, 0.0, 0.6, 0.8}};
  node.Send({body}, 1'700'000'000, 5, 42);
  const std::vector<unsigned char> got = TakeSerialized(reader.handle());

  Bytes e;
  PutHeader(e);
  e.Pad(2);                  // to 4 for the uint32
  e.Put(std::uint32_t{42});  // frame_number, offset 20
  e.Put(std::uint32_t{1});   // rigidbodies length, offset 24
  e.String("cf1");           // rigid_body_name: 28..31 length 4, 32..35
  e.Put(std::uint32_t{1});   // markers length, offset 36
  e.Put(std::int8_t{1});     // id_type, offset 40
  e.Pad(3);                  // to 4
  e.Put(std::int32_t{0});    // marker_index, offset 44
  e.String("m");             // marker_name: 48..51 length 2, 52..53
  e.Pad(2);                  // to 8 for the doubles (XCDR1 aligns them to 8)
  ASSERT_EQ(e.offset(), 56u);
  e.Put(1.5);  // translation, 56..79
  e.Put(-2.25);
  e.Put(0.125 + 0.05);
  e.Pose(body);  // pose: position 80..103, orientation 104..135
  ASSERT_EQ(e.offset(), 136u);
  EXPECT_EQ(got, e.b);
}

TEST(Ros2ArrayWire, NamedPoseArrayIsXcdr1WithTheMsgLayout) {
  // motion_capture_tracking_interfaces/msg/NamedPoseArray: std_msgs/Header header,
  // NamedPose[] poses; NamedPose: string name, geometry_msgs/Pose pose.
  dds::Participant participant(208);
  Ros2ArrayNode<NamedPoseArray> node(participant, "/poses");
  dds::Topic<NamedPoseArray> topic(
      participant, "rt/poses", &motion_capture_tracking_interfaces_msg_dds__NamedPoseArray__desc);
  dds::Reader<NamedPoseArray> reader(topic, dds::ros2::DefaultQos());
  ASSERT_TRUE(node.writer().wait_for_subscriptions(1, 10s));
  const NamedBody a{"cf1", {1.5, -2.25, 0.125}, {0.0, 0.0, 0.6, 0.8}};
  const NamedBody b{"crazyflie10", {-1.0, 0.5, 2.0}, {1.0, 0.0, 0.0, 0.0}};
  node.Send({a, b}, 1'700'000'000, 5);
  const std::vector<unsigned char> got = TakeSerialized(reader.handle());

  Bytes e;
  PutHeader(e);
  e.Pad(2);                 // to 4
  e.Put(std::uint32_t{2});  // poses length, offset 20
  e.String("cf1");          // name: 24..27 length 4, 28..31
  ASSERT_EQ(e.offset(), 32u);
  e.Pose(a);                // already at 8: 32..87
  e.String("crazyflie10");  // 88..91 length 12, 92..103
  ASSERT_EQ(e.offset(), 104u);
  e.Pose(b);  // 104..159
  EXPECT_EQ(got, e.b);
}

}  // namespace
}  // namespace swarm::mocap
