// swarm-mocap with ROS 2 pose sources: the real binary reads topics that this test
// publishes as ROS 2 tracking nodes do (rt/... names, rclcpp's default QoS), and the test reads
// swarm/pose back. A ROS 2-only config (no TCP connection at all), a config mixing a VRPN
// tracker with ROS 2 bodies on the tracking nodes' own DDS domain, and a bad config.
// The same for the types that carry every body by name: mocap4r2_msgs/msg/RigidBodies on
// rigid_bodies and motion_capture_tracking_interfaces/msg/NamedPoseArray on /poses.
// DDS domains 203 (ROS 2 only), 204 + 205 (mixed: the run's domain, the tracking nodes'),
// 209 (RigidBodies), 219 (NamedPoseArray); the bad-config test exits before it opens any.
// Loopback only.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <regex>
#include <set>
#include <sstream>
#include <thread>

#include "mocap_test.hpp"
#include "ros2_tracking_node.hpp"
#include "swarm/dds/dds.hpp"
#include "swarm/mocap/config.hpp"
#include "swarm/msg/messages.hpp"
#include "swarm/runtime/bus.hpp"
#include "test_vrpn_server.hpp"

namespace swarm {
namespace {

using namespace mocap_test;
using testing::NamedBody;
using testing::NamedPoseArray;
using testing::RigidBodies;
using testing::Ros2ArrayNode;

constexpr std::int32_t kEpoch = 1'700'000'000;  // header stamp seconds of robot 1

/// The run's DDS domain as the test joins it: the bus, and a reader of the bridge's frames.
struct RunDomain {
  explicit RunDomain(int domain) : bus(domain), reader(bus.pose(), t::PoseQos(256)) {}
  runtime::Bus bus;
  dds::Reader<swarm_msg_PoseFrame> reader;
};

/// Calls `send` and takes the frames on `reader` every 10 ms until `done` holds for one of them
/// (true) or `timeout` passes (false). `last` is the newest frame taken.
bool Pump(dds::Reader<swarm_msg_PoseFrame>& reader, std::chrono::milliseconds timeout,
          const std::function<void()>& send, const std::function<bool(const msg::PoseFrame&)>& done,
          msg::PoseFrame& last) {
  const auto deadline = Clock::now() + timeout;
  while (Clock::now() < deadline) {
    send();
    bool hit = false;
    for (const auto& f :
         reader.take_as([](const swarm_msg_PoseFrame& w) { return msg::FromWire(w); })) {
      last = f;
      if (done(f)) hit = true;
    }
    if (hit) return true;
    std::this_thread::sleep_for(10ms);
  }
  return false;
}

bool Valid(const msg::PoseFrame& f, std::size_t k) {
  return k < f.poses.size() && f.poses[k].valid;
}

/// Inodes of the TCP sockets (IPv4 or IPv6, any state) that process `pid` holds open.
std::set<std::string> TcpSocketsOf(pid_t pid) {
  std::set<std::string> held;
  for (const auto& fd : fs::directory_iterator("/proc/" + std::to_string(pid) + "/fd")) {
    std::error_code ec;
    const std::string target = fs::read_symlink(fd.path(), ec).string();
    if (!ec && target.rfind("socket:[", 0) == 0) held.insert(target.substr(8, target.size() - 9));
  }
  std::set<std::string> tcp;
  for (const char* table : {"/proc/net/tcp", "/proc/net/tcp6"}) {
    std::ifstream in(table);
    std::string line;
    std::getline(in, line);  // column names
    while (std::getline(in, line)) {
      std::istringstream columns(line);
      std::string inode;
      for (int i = 0; i < 10; ++i) columns >> inode;  // the 10th column
      if (held.count(inode) != 0) tcp.insert(inode);
    }
  }
  return tcp;
}

TEST(MocapRos2Process, PublishesMappedPosesAndMarksASilentBodyStale) {
  const fs::path dir = TestDir("mocap_ros2_poses");
  const fs::path config = dir / "mocap.yaml";
  // A tracker frame rotated against the plane: plane x = tracker y, plane y = -tracker x.
  std::ofstream(config) << "ros2:\n"
                        << "  bodies:\n"
                        << "    - {topic: /vrpn_client_node/robot1/pose, robot: 1}\n"
                        << "    - {topic: /vrpn_client_node/robot2/pose, robot: 2}\n"
                        << "frame: {x_axis: y, y_axis: -x, yaw: z, origin: [0.0, 1.0]}\n"
                        << "stale_after: 0.1\nrate: 100\n";
  RunDomain run(203);
  Ros2TrackingNode node1(run.bus.participant(), "/vrpn_client_node/robot1/pose");
  Ros2TrackingNode node2(run.bus.participant(), "/vrpn_client_node/robot2/pose");
  Child bridge("swarm-mocap",
               {testing::Program("swarm-mocap"), "--config", config.string(), "--domain", "203",
                "--log-level", "debug"},
               dir / "mocap.log");
  ASSERT_TRUE(node1.writer().wait_for_subscriptions(1, 10s)) << ReadText(dir / "mocap.log");
  ASSERT_TRUE(node2.writer().wait_for_subscriptions(1, 10s)) << ReadText(dir / "mocap.log");

  // Robot 1 stamps its samples, robot 2 sends none (0, 0).
  std::uint32_t nanosec = 0;
  const auto send1 = [&] {
    nanosec += 1000;
    node1.Send({0.5, 3.0, 0.3}, Yaw(0.2), kEpoch, nanosec);
  };
  const auto both = [&] {
    send1();
    node2.Send({1.0, 4.0, 0.3}, Yaw(-0.4));
  };
  msg::PoseFrame f;
  ASSERT_TRUE(Pump(
      run.reader, 5s, both, [](const msg::PoseFrame& g) { return Valid(g, 0) && Valid(g, 1); }, f))
      << ReadText(dir / "mocap.log");
  ASSERT_EQ(f.poses.size(), 2u);
  EXPECT_EQ(f.poses[0].id, 1);
  EXPECT_NEAR(f.poses[0].x_m, 3.0, 1e-12);
  EXPECT_NEAR(f.poses[0].y_m, -1.5, 1e-12);  // -0.5 - origin 1.0
  EXPECT_NEAR(f.poses[0].theta_rad, 0.2, 1e-12);
  EXPECT_EQ(f.poses[1].id, 2);
  EXPECT_NEAR(f.poses[1].x_m, 4.0, 1e-12);
  EXPECT_NEAR(f.poses[1].y_m, -2.0, 1e-12);
  EXPECT_NEAR(f.poses[1].theta_rad, -0.4, 1e-12);
  // The newest stamp is robot 2's receive time on the bridge's wall clock, after kEpoch.
  EXPECT_GT(f.stamp_ns, std::int64_t{kEpoch + 1} * 1'000'000'000);
  EXPECT_TRUE(TcpSocketsOf(bridge.pid()).empty());  // ROS 2 only: no TCP connection at all

  // Bad samples interleaved with good ones: never published.
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const auto with_bad = [&] {
    both();
    node1.Send({nan, 99, 0}, Yaw(0), kEpoch, 1);
    node1.Send({99, 99, 0}, {0, 0, 0, 1.5}, kEpoch, 2);
    send1();  // the newest sample of each poll is good
  };
  EXPECT_FALSE(Pump(
      run.reader, 300ms, with_bad,
      [](const msg::PoseFrame& g) {
        for (const auto& p : g.poses) {
          if (!std::isfinite(p.x_m) || std::abs(p.x_m) > 50 || std::abs(p.y_m) > 50) {
            return true;
          }
        }
        return false;
      },
      f));
  EXPECT_TRUE(Valid(f, 0) && Valid(f, 1));

  // Robot 2's node stops publishing (still matched): robot 2 goes invalid after stale_after of
  // the bridge's receive time, not before; robot 1 stays valid, and the frame's stamp is now
  // robot 1's header stamp.
  node2.Send({1.0, 4.0, 0.3}, Yaw(-0.4));
  const auto silent = Clock::now();
  bool robot1_valid = true;
  ASSERT_TRUE(Pump(
      run.reader, 2s, send1,
      [&](const msg::PoseFrame& g) {
        robot1_valid = robot1_valid && Valid(g, 0);
        return !Valid(g, 1);
      },
      f));
  const double after = std::chrono::duration<double>(Clock::now() - silent).count();
  EXPECT_GE(after, 0.1 - 0.005);
  EXPECT_TRUE(robot1_valid);
  EXPECT_NEAR(f.poses[1].x_m, 4.0, 1e-12);  // last pose kept
  EXPECT_GE(f.stamp_ns, std::int64_t{kEpoch} * 1'000'000'000);
  EXPECT_LT(f.stamp_ns, std::int64_t{kEpoch + 1} * 1'000'000'000);
  EXPECT_TRUE(WaitForText(dir / "mocap.log", "robot 2: stale", 2s));
  // It comes back when its node publishes again.
  ASSERT_TRUE(Pump(
      run.reader, 2s, both, [](const msg::PoseFrame& g) { return Valid(g, 1); }, f));

  bridge.Signal(SIGTERM);
  EXPECT_EQ(WaitExit(bridge, 5000ms), 0) << ReadText(dir / "mocap.log");
  const std::string log = ReadText(dir / "mocap.log");
  EXPECT_NE(log.find("NaN/inf value"), std::string::npos) << log;
  EXPECT_NE(log.find("quaternion far from unit length"), std::string::npos) << log;
  EXPECT_TRUE(std::regex_search(
      log, std::regex("stopped: ROS 2: [0-9]+ poses accepted; dropped: [1-9][0-9]* non-finite, "
                      "[1-9][0-9]* bad quaternion")))
      << log;
  EXPECT_EQ(log.find("VRPN"), std::string::npos) << log;
}

// A VRPN tracker and ROS 2 bodies in one config, into one PoseFrame. The tracking nodes are on
// their own domain (ros2.domain 205; the run is on 204): a publisher of the same topic on the
// run's domain is not read. Reliable readers: a best-effort publisher is refused and logged.
TEST(MocapRos2Process, MixesVrpnAndRos2OnTheTrackingNodesDomain) {
  const fs::path dir = TestDir("mocap_ros2_mixed");
  TestVrpnServer server;
  const fs::path config = dir / "mocap.yaml";
  std::ofstream(config) << "trackers:\n"
                        << "  - {address: \"Tracker0@127.0.0.1:" << server.port()
                        << "\", bodies: [{sensor: 0, robot: 1}]}\n"
                        << "ros2:\n"
                        << "  domain: 205\n"
                        << "  reliability: reliable\n"
                        << "  bodies:\n"
                        << "    - {topic: /mocap/robot2/pose, robot: 2}\n"
                        << "    - {topic: /mocap/robot3/pose, robot: 3}\n";
  RunDomain run(204);
  dds::Participant tracking(205);
  Ros2TrackingNode node2(tracking, "/mocap/robot2/pose");
  Ros2TrackingNode node3(tracking, "/mocap/robot3/pose", dds::ros2::SensorDataQos());
  Ros2TrackingNode decoy(run.bus.participant(), "/mocap/robot2/pose");  // the run's domain
  Child bridge("swarm-mocap",
               {testing::Program("swarm-mocap"), "--config", config.string(), "--domain", "204"},
               dir / "mocap.log");
  ASSERT_TRUE(server.Accept(5s)) << ReadText(dir / "mocap.log");
  ASSERT_TRUE(node2.writer().wait_for_subscriptions(1, 10s)) << ReadText(dir / "mocap.log");
  std::int32_t usec = 0;
  const auto send = [&] {
    server.SendPose(0, {1.0, 0.1, 0.0}, Yaw(0.1), kEpoch, ++usec);
    node2.Send({2.0, 0.2, 0.0}, Yaw(0.2));
    node3.Send({3.0, 0.3, 0.0}, Yaw(0.3));
    decoy.Send({77.0, 77.0, 0.0}, Yaw(0.0));
  };
  bool robot3_valid = false;
  bool decoy_seen = false;
  msg::PoseFrame f;
  ASSERT_TRUE(Pump(
      run.reader, 5s, send,
      [&](const msg::PoseFrame& g) {
        robot3_valid = robot3_valid || Valid(g, 2);
        decoy_seen = decoy_seen || (g.poses.size() > 1 && g.poses[1].x_m == 77.0);
        return Valid(g, 0) && Valid(g, 1);
      },
      f))
      << ReadText(dir / "mocap.log");
  ASSERT_EQ(f.poses.size(), 3u);
  for (int k = 0; k < 2; ++k) {
    EXPECT_EQ(f.poses[k].id, k + 1);
    EXPECT_NEAR(f.poses[k].x_m, 1.0 + k, 1e-12) << "robot " << k + 1;
    EXPECT_NEAR(f.poses[k].y_m, 0.1 * (k + 1), 1e-12) << "robot " << k + 1;
    EXPECT_NEAR(f.poses[k].theta_rad, 0.1 * (k + 1), 1e-12) << "robot " << k + 1;
  }
  // A while longer: the decoy never shows, and robot 3's best-effort node never matches.
  Pump(
      run.reader, 300ms, send,
      [&](const msg::PoseFrame& g) {
        robot3_valid = robot3_valid || Valid(g, 2);
        decoy_seen = decoy_seen || g.poses[1].x_m == 77.0;
        return false;
      },
      f);
  EXPECT_FALSE(decoy_seen);
  EXPECT_FALSE(robot3_valid);
  EXPECT_TRUE(WaitForText(dir / "mocap.log",
                          "ROS 2 topic /mocap/robot3/pose: a publisher offers incompatible QoS "
                          "(best effort",
                          2s))
      << ReadText(dir / "mocap.log");
  EXPECT_FALSE(TcpSocketsOf(bridge.pid()).empty());  // the VRPN connection
  bridge.Signal(SIGTERM);
  EXPECT_EQ(WaitExit(bridge, 5000ms), 0) << ReadText(dir / "mocap.log");
  const std::string log = ReadText(dir / "mocap.log");
  EXPECT_NE(log.find("stopped: VRPN: "), std::string::npos) << log;
  EXPECT_NE(log.find("stopped: ROS 2: "), std::string::npos) << log;
}

/// The run's DDS domain of each array type's test.
template <class Msg>
const char* const kArrayDomain = std::is_same_v<Msg, RigidBodies> ? "209" : "219";

template <class Msg>
class MocapRos2ArrayProcess : public ::testing::Test {};
using ArrayMessages = ::testing::Types<RigidBodies, NamedPoseArray>;
TYPED_TEST_SUITE(MocapRos2ArrayProcess, ArrayMessages);

// The real binary reads one topic that carries every body (on its default name, with rclcpp's
// default QoS): the published PoseFrame has the mapped poses bit for bit, an unknown name is
// dropped and counted (its name logged), and a body that leaves the samples goes stale while
// the other stays valid.
TYPED_TEST(MocapRos2ArrayProcess, PublishesMappedPosesCountsUnknownNamesAndMarksStale) {
  using P = testing::ArrayMessage<TypeParam>;
  const char* const domain = kArrayDomain<TypeParam>;
  const fs::path dir = TestDir(std::string("mocap_ros2_array_") + domain);
  const fs::path config = dir / "mocap.yaml";
  std::ofstream(config) << "ros2:\n"
                        << "  message: " << P::kMessage << "\n"
                        << "  bodies: [{name: cf1, robot: 1}, {name: cf2, robot: 2}]\n"
                        << "frame: {x_axis: y, y_axis: -x, yaw: z, origin: [0.0, 1.0]}\n"
                        << "stale_after: 0.1\nrate: 100\n";
  const mocap::BridgeConfig loaded = mocap::LoadBridgeConfigFile(config.string());
  RunDomain run(std::stoi(domain));
  Ros2ArrayNode<TypeParam> node(run.bus.participant(), P::kDefaultTopic);
  Child bridge("swarm-mocap",
               {testing::Program("swarm-mocap"), "--config", config.string(), "--domain", domain},
               dir / "mocap.log");
  ASSERT_TRUE(node.writer().wait_for_subscriptions(1, 10s)) << ReadText(dir / "mocap.log");

  const NamedBody cf1{"cf1", {0.5, 3.0, 0.3}, Yaw(0.2)};
  const NamedBody cf2{"cf2", {-1.25, 4.0, 0.3}, Yaw(-0.4)};
  const NamedBody stranger{"cf9", {40.0, 40.0, 0.0}, Yaw(0.0)};
  std::uint32_t nanosec = 0;
  msg::PoseFrame f;
  ASSERT_TRUE(Pump(
      run.reader, 5s,
      [&] {
        node.Send({cf1, stranger, cf2}, kEpoch, ++nanosec);
      },
      [](const msg::PoseFrame& g) { return Valid(g, 0) && Valid(g, 1); }, f))
      << ReadText(dir / "mocap.log");
  ASSERT_EQ(f.poses.size(), 2u);
  Pose2 expected2;
  for (const auto& [k, body] : {std::pair{0, cf1}, std::pair{1, cf2}}) {
    std::array<double, 4> q = body.quat;
    ASSERT_EQ(mocap::CheckReport(body.pos, q, loaded.quaternion_tolerance),
              mocap::ReportCheck::kAccepted);
    const Pose2 expected = loaded.frame.Map(body.pos, q);
    if (k == 1) expected2 = expected;
    EXPECT_EQ(f.poses[k].id, k + 1);
    EXPECT_EQ(f.poses[k].x_m, expected.x_m) << body.name;  // bit for bit
    EXPECT_EQ(f.poses[k].y_m, expected.y_m) << body.name;
    EXPECT_EQ(f.poses[k].theta_rad, expected.theta_rad) << body.name;
  }
  EXPECT_NEAR(f.poses[0].x_m, 3.0, 1e-12);   // plane x = tracker y
  EXPECT_NEAR(f.poses[0].y_m, -1.5, 1e-12);  // -tracker x - origin 1.0
  EXPECT_NEAR(f.poses[0].theta_rad, 0.2, 1e-12);
  EXPECT_GE(f.stamp_ns, std::int64_t{kEpoch} * 1'000'000'000);  // the samples' header stamp
  EXPECT_LT(f.stamp_ns, std::int64_t{kEpoch + 1} * 1'000'000'000);

  // cf2 leaves the samples: robot 2 goes stale, robot 1 stays valid in every frame.
  bool robot1_valid = true;
  ASSERT_TRUE(Pump(
      run.reader, 2s,
      [&] {
        node.Send({cf1, stranger}, kEpoch, ++nanosec);
      },
      [&](const msg::PoseFrame& g) {
        robot1_valid = robot1_valid && Valid(g, 0);
        return !Valid(g, 1);
      },
      f));
  EXPECT_TRUE(robot1_valid);
  EXPECT_EQ(f.poses[1].x_m, expected2.x_m);  // last pose kept
  EXPECT_EQ(f.poses[1].theta_rad, expected2.theta_rad);
  EXPECT_TRUE(WaitForText(dir / "mocap.log", "robot 2: stale", 2s));

  bridge.Signal(SIGTERM);
  EXPECT_EQ(WaitExit(bridge, 5000ms), 0) << ReadText(dir / "mocap.log");
  const std::string log = ReadText(dir / "mocap.log");
  EXPECT_NE(log.find("dropped a report: unknown body name 'cf9'"), std::string::npos) << log;
  EXPECT_TRUE(std::regex_search(
      log, std::regex("stopped: ROS 2: [1-9][0-9]* poses accepted; dropped: 0 non-finite, 0 bad "
                      "quaternion, [1-9][0-9]* unknown name")))
      << log;
}

TEST(MocapRos2Process, BadTopicNameExitsWith2NamingFileLineAndField) {
  const fs::path dir = TestDir("mocap_ros2_badconfig");
  const fs::path path = dir / "bad.yaml";
  std::ofstream(path) << "ros2:\n  bodies:\n    - {topic: /robot-1/pose, robot: 1}\n";
  // Exits on the config, before joining any DDS domain.
  const auto r = testing::RunCommand(testing::Program("swarm-mocap") + " --config " +
                                     path.string() + " --domain 205");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(
      r.output.find(path.string() +
                    ":3:15: ros2.bodies[0].topic = /robot-1/pose: must be a ROS 2 topic name"),
      std::string::npos)
      << r.output;
}

}  // namespace
}  // namespace swarm
