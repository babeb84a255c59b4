// swarm-mocap against the scripted VRPN server over loopback; frames read back on DDS.
// DDS domains 190-194, 198, 199, one per test.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <fstream>
#include <functional>
#include <limits>
#include <map>
#include <thread>

#include "mocap_test.hpp"
#include "swarm/dds/dds.hpp"
#include "swarm/msg/messages.hpp"
#include "swarm/runtime/bus.hpp"
#include "test_vrpn_server.hpp"

namespace swarm {
namespace {

using namespace mocap_test;

constexpr std::int32_t kEpoch = 1'700'000'000;  // tracker header seconds

std::filesystem::path WriteConfig(const std::filesystem::path& dir, int port) {
  const auto path = dir / "mocap.yaml";
  std::ofstream(path) << "trackers:\n"
                      << "  - address: \"Tracker0@127.0.0.1:" << port << "\"\n"
                      << "    bodies: [{sensor: 0, robot: 1}, {sensor: 1, robot: 2}]\n"
                      << "frame: {x_axis: x, y_axis: y, origin: [1.0, 0.0], yaw: z}\n"
                      << "stale_after: 0.05\nrate: 100\nreconnect_max: 0.5\n";
  return path;
}

/// The bridge plus a reader of its frames.
struct Rig {
  explicit Rig(const std::string& name, int domain)
      : dir(TestDir(name)),
        server(),
        bus(domain),
        reader(bus.pose(), t::PoseQos(256)),
        bridge(
            "swarm-mocap",
            {testing::Program("swarm-mocap"), "--config", WriteConfig(dir, server.port()).string(),
             "--domain", std::to_string(domain), "--log-level", "debug"},
            dir / "mocap.log") {}
  /// Sends reports of the given sensors every 10 ms and collects frames until `done` or the
  /// timeout; true if done.
  bool Pump(const std::vector<int>& sensors, std::chrono::milliseconds timeout,
            const std::function<bool(const msg::PoseFrame&)>& done, double x0 = 2.0) {
    const auto deadline = Clock::now() + timeout;
    while (Clock::now() < deadline) {
      if (server.connected()) {
        ++usec;
        for (int s : sensors)
          server.SendPose(s, {x0 + s, 0.5 * s, 0.3}, Yaw(0.2 * (s + 1)), kEpoch, usec);
      }
      bool hit = false;
      for (const auto& f :
           reader.take_as([](const swarm_msg_PoseFrame& w) { return msg::FromWire(w); })) {
        last = f;
        ++frames;
        if (done(f)) hit = true;
      }
      if (hit) return true;
      std::this_thread::sleep_for(10ms);
    }
    return false;
  }
  std::filesystem::path dir;
  TestVrpnServer server;
  runtime::Bus bus;
  dds::Reader<swarm_msg_PoseFrame> reader;
  Child bridge;
  msg::PoseFrame last;
  int frames = 0;
  std::int32_t usec = 0;
};

bool AllValid(const msg::PoseFrame& f) {
  if (f.poses.size() != 2) return false;
  for (const auto& p : f.poses)
    if (!p.valid) return false;
  return true;
}

TEST(MocapProcess, PublishesTheScriptedPosesAndMarksASilentBodyStale) {
  Rig rig("mocap_poses", 190);
  ASSERT_TRUE(rig.server.Accept(5s)) << ReadText(rig.dir / "mocap.log");
  EXPECT_EQ(std::string(rig.server.client_cookie().c_str()), "vrpn: ver. 07.35  0");
  ASSERT_TRUE(rig.Pump({0, 1}, 5s, AllValid)) << ReadText(rig.dir / "mocap.log");
  const auto& f = rig.last;
  ASSERT_EQ(f.poses.size(), 2u);
  EXPECT_EQ(f.poses[0].id, 1);
  EXPECT_EQ(f.poses[1].id, 2);
  EXPECT_NEAR(f.poses[0].x_m, 1.0, 1e-12);  // 2.0 + 0 - origin 1.0
  EXPECT_NEAR(f.poses[0].y_m, 0.0, 1e-12);
  EXPECT_NEAR(f.poses[0].theta_rad, 0.2, 1e-12);
  EXPECT_NEAR(f.poses[1].x_m, 2.0, 1e-12);
  EXPECT_NEAR(f.poses[1].y_m, 0.5, 1e-12);
  EXPECT_NEAR(f.poses[1].theta_rad, 0.4, 1e-12);
  EXPECT_GE(f.stamp_ns, std::int64_t{kEpoch} * 1'000'000'000);  // the tracker's time stamp
  EXPECT_LT(f.stamp_ns, std::int64_t{kEpoch + 1} * 1'000'000'000);
  const std::uint64_t tick = f.tick;
  ASSERT_TRUE(rig.Pump({0, 1}, 2s, [&](const msg::PoseFrame& g) { return g.tick >= tick + 10; }));

  // Sensor 1 goes silent: robot 2 goes invalid, robot 1 stays valid.
  bool robot1_always_valid = true;
  ASSERT_TRUE(rig.Pump({0}, 2s, [&](const msg::PoseFrame& g) {
    robot1_always_valid = robot1_always_valid && g.poses[0].valid;
    return !g.poses[1].valid;
  }));
  EXPECT_TRUE(robot1_always_valid);
  EXPECT_NEAR(rig.last.poses[1].x_m, 2.0, 1e-12);  // last pose kept
  EXPECT_TRUE(WaitForText(rig.dir / "mocap.log", "robot 2: stale", 2s));
  // It comes back when reports resume.
  ASSERT_TRUE(rig.Pump({0, 1}, 2s, AllValid));
  rig.bridge.Signal(SIGTERM);
  EXPECT_EQ(WaitExit(rig.bridge, 5000ms), 0) << ReadText(rig.dir / "mocap.log");
}

TEST(MocapProcess, DropsGarbageAndResynchronisesAfterABrokenStream) {
  Rig rig("mocap_garbage", 191);
  ASSERT_TRUE(rig.server.Accept(5s));
  ASSERT_TRUE(rig.Pump({0, 1}, 5s, AllValid));
  // Bad reports interleaved with good ones: never published.
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const auto bad_seen = [&](const msg::PoseFrame& g) {
    for (const auto& p : g.poses) {
      if (!std::isfinite(p.x_m) || std::abs(p.x_m) > 50) return true;
    }
    return false;
  };
  for (int i = 0; i < 20; ++i) {
    rig.server.SendPose(0, {nan, 0, 0}, Yaw(0), kEpoch, 1);
    rig.server.SendPose(0, {std::numeric_limits<double>::infinity(), 0, 0}, Yaw(0), kEpoch, 1);
    rig.server.SendPose(1, {99, 0, 0}, {0, 0, 0, 1.5}, kEpoch, 1);
    rig.server.SendPose(5, {99, 0, 0}, Yaw(0), kEpoch, 1);  // unknown sensor
    rig.server.SendPose(0, {99, 0, 0}, Yaw(0), kEpoch, 1, TestVrpnServer::kOtherSender);
    rig.server.SendMessage(TestVrpnServer::kTrackerSender, TestVrpnServer::kPosQuatType,
                           std::vector<std::uint8_t>(40, 0x7F));  // short body
    rig.server.SendMessage(TestVrpnServer::kTrackerSender, TestVrpnServer::kPingType, {});
    EXPECT_FALSE(rig.Pump({0, 1}, 10ms, bad_seen));
  }
  EXPECT_TRUE(rig.Pump({0, 1}, 1s, AllValid));
  EXPECT_TRUE(Running(rig.bridge));
  const std::string log = ReadText(rig.dir / "mocap.log");
  EXPECT_NE(log.find("NaN/inf value"), std::string::npos) << log;
  EXPECT_NE(log.find("quaternion far from unit length"), std::string::npos);
  EXPECT_NE(log.find("unknown sensor"), std::string::npos);
  EXPECT_NE(log.find("malformed message"), std::string::npos);

  // Raw garbage: an impossible length field breaks the framing; the bridge drops the
  // connection and comes back.
  rig.server.Send({0xFF, 0xFF, 0xFF, 0xFF, 'g', 'a', 'r', 'b', 'a', 'g', 'e', 0, 0, 0, 0, 0});
  EXPECT_TRUE(WaitForText(rig.dir / "mocap.log", "malformed stream", 3s))
      << ReadText(rig.dir / "mocap.log");
  ASSERT_TRUE(rig.server.Accept(5s));
  EXPECT_TRUE(rig.Pump({0, 1}, 3s, AllValid));
  EXPECT_TRUE(Running(rig.bridge));
  rig.bridge.Signal(SIGTERM);
  EXPECT_EQ(WaitExit(rig.bridge, 5000ms), 0);
  const std::string end = ReadText(rig.dir / "mocap.log");
  EXPECT_NE(end.find("1 framing errors"), std::string::npos) << end;
}

TEST(MocapProcess, ServerRestartMarksBodiesStaleAndReconnects) {
  Rig rig("mocap_restart", 192);
  ASSERT_TRUE(rig.server.Accept(5s));
  ASSERT_TRUE(rig.Pump({0, 1}, 5s, AllValid));
  rig.server.Close();  // the tracker server goes away
  ASSERT_TRUE(rig.Pump(
      {}, 2s, [](const msg::PoseFrame& g) { return !g.poses[0].valid && !g.poses[1].valid; }));
  EXPECT_TRUE(WaitForText(rig.dir / "mocap.log", "went away", 2s))
      << ReadText(rig.dir / "mocap.log");
  // Frames keep coming while the server is down.
  const int before = rig.frames;
  rig.Pump({}, 700ms, [](const msg::PoseFrame&) { return false; });
  EXPECT_GT(rig.frames, before + 30);
  rig.server.Reopen();
  ASSERT_TRUE(rig.server.Accept(5s)) << ReadText(rig.dir / "mocap.log");
  ASSERT_TRUE(rig.Pump({0, 1}, 3s, AllValid, 3.0));
  EXPECT_NEAR(rig.last.poses[0].x_m, 2.0, 1e-12);
  EXPECT_TRUE(WaitForText(rig.dir / "mocap.log", "reconnected", 2s));
  rig.bridge.Signal(SIGINT);
  EXPECT_EQ(WaitExit(rig.bridge, 5000ms), 0);
}

TEST(MocapProcess, BadConfigExitsWith2NamingFileFieldAndValue) {
  const auto dir = TestDir("mocap_badconfig");
  const auto path = dir / "bad.yaml";
  std::ofstream(path) << "trackers:\n  - address: Tracker0@127.0.0.1\n"
                         "    bodies: [{sensor: 0, robot: 1}]\nframe: {x_axis: q}\n";
  const auto r = testing::RunCommand(testing::Program("swarm-mocap") + " --config " +
                                     path.string() + " --domain 193");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find(path.string() + ":4:17: frame.x_axis = q"), std::string::npos)
      << r.output;
  const auto missing = testing::RunCommand(testing::Program("swarm-mocap") + " --config " +
                                           (dir / "none.yaml").string() + " --domain 193");
  EXPECT_EQ(missing.exit_code, 2) << missing.output;
  EXPECT_NE(missing.output.find("none.yaml"), std::string::npos);
  EXPECT_EQ(testing::RunCommand(testing::Program("swarm-mocap") + " --domain 193").exit_code, 2);
}

TEST(MocapProcess, UnreachableServerKeepsPublishingInvalidFrames) {
  const auto dir = TestDir("mocap_unreachable");
  int port = 0;
  {
    TestVrpnServer probe;  // a free port, then closed: nobody listens there
    port = probe.port();
  }
  runtime::Bus bus(194);
  dds::Reader<swarm_msg_PoseFrame> reader(bus.pose(), t::PoseQos(256));
  Child bridge("swarm-mocap",
               {testing::Program("swarm-mocap"), "--config", WriteConfig(dir, port).string(),
                "--domain", "194"},
               dir / "mocap.log");
  // Counted, not timed: 51 frames, however long a loaded machine takes (bounded at 30 s).
  int frames = 0;
  bool any_valid = false;
  const auto deadline = Clock::now() + 30s;
  while (frames <= 50 && Clock::now() < deadline) {
    for (const auto& f :
         reader.take_as([](const swarm_msg_PoseFrame& w) { return msg::FromWire(w); })) {
      ++frames;
      for (const auto& p : f.poses) any_valid = any_valid || p.valid;
    }
    std::this_thread::sleep_for(20ms);
  }
  EXPECT_GT(frames, 50);
  EXPECT_FALSE(any_valid);
  EXPECT_TRUE(testing::Running(bridge));
  EXPECT_TRUE(WaitForText(dir / "mocap.log", "cannot reach tracker server", 10s))
      << ReadText(dir / "mocap.log");
  bridge.Signal(SIGTERM);
  EXPECT_EQ(WaitExit(bridge, 5000ms), 0);
}

// Several trackers at once: two tracker names on one server (one shared connection) and a
// second server, each body mapped to its own robot.
TEST(MocapProcess, SeveralTrackersOnSeveralServers) {
  const auto dir = TestDir("mocap_several");
  TestVrpnServer a;
  TestVrpnServer b;
  const auto config = dir / "mocap.yaml";
  std::ofstream(config) << "trackers:\n"
                        << "  - {address: \"Tracker0@127.0.0.1:" << a.port()
                        << "\", bodies: [{sensor: 0, robot: 1}]}\n"
                        << "  - {address: \"Other0@127.0.0.1:" << a.port()
                        << "\", bodies: [{sensor: 0, robot: 2}]}\n"
                        << "  - {address: \"Tracker0@127.0.0.1:" << b.port()
                        << "\", bodies: [{sensor: 0, robot: 3}]}\n";
  runtime::Bus bus(198);
  dds::Reader<swarm_msg_PoseFrame> reader(bus.pose(), t::PoseQos(256));
  Child bridge("swarm-mocap",
               {testing::Program("swarm-mocap"), "--config", config.string(), "--domain", "198"},
               dir / "mocap.log");
  ASSERT_TRUE(a.Accept(5s)) << ReadText(dir / "mocap.log");
  ASSERT_TRUE(b.Accept(5s)) << ReadText(dir / "mocap.log");
  std::optional<msg::PoseFrame> seen;
  const auto deadline = Clock::now() + 5s;
  std::int32_t usec = 0;
  while (!seen && Clock::now() < deadline) {
    ++usec;
    a.SendPose(0, {1.0, 0.1, 0.0}, Yaw(0.1), kEpoch, usec, TestVrpnServer::kTrackerSender);
    a.SendPose(0, {2.0, 0.2, 0.0}, Yaw(0.2), kEpoch, usec, TestVrpnServer::kOtherSender);
    b.SendPose(0, {3.0, 0.3, 0.0}, Yaw(0.3), kEpoch, usec, TestVrpnServer::kTrackerSender);
    for (const auto& f :
         reader.take_as([](const swarm_msg_PoseFrame& w) { return msg::FromWire(w); })) {
      if (f.poses.size() == 3 && f.poses[0].valid && f.poses[1].valid && f.poses[2].valid) seen = f;
    }
    std::this_thread::sleep_for(10ms);
  }
  ASSERT_TRUE(seen) << ReadText(dir / "mocap.log");
  for (int k = 0; k < 3; ++k) {
    EXPECT_EQ(seen->poses[k].id, k + 1);
    EXPECT_NEAR(seen->poses[k].x_m, 1.0 + k, 1e-12) << "robot " << k + 1;
    EXPECT_NEAR(seen->poses[k].y_m, 0.1 * (k + 1), 1e-12) << "robot " << k + 1;
    EXPECT_NEAR(seen->poses[k].theta_rad, 0.1 * (k + 1), 1e-12) << "robot " << k + 1;
  }
  bridge.Signal(SIGTERM);
  EXPECT_EQ(WaitExit(bridge, 5000ms), 0) << ReadText(dir / "mocap.log");
}

// What the binary says when poses never come: a TCP server that never answers the handshake
// (handshake_timeout from the config, then retried: the server sees our cookie again), and a
// tracker name the VRPN server does not have (named with the robot, at warning).
TEST(MocapProcess, SilentServerAndUnknownTrackerAreNamedAtWarning) {
  const auto dir = TestDir("mocap_silent");
  testing::NotVrpnServer silent;
  TestVrpnServer vrpn;
  const auto config = dir / "mocap.yaml";
  std::ofstream(config) << "trackers:\n"
                        << "  - {address: \"Tracker0@127.0.0.1:" << silent.port()
                        << "\", bodies: [{sensor: 0, robot: 1}]}\n"
                        << "  - {address: \"Robot3@127.0.0.1:" << vrpn.port()
                        << "\", bodies: [{sensor: 0, robot: 3}]}\n"
                        << "handshake_timeout: 0.2\nreconnect_max: 0.5\n";
  Child bridge("swarm-mocap",
               {testing::Program("swarm-mocap"), "--config", config.string(), "--domain", "199"},
               dir / "mocap.log");
  ASSERT_TRUE(vrpn.Accept(5s)) << ReadText(dir / "mocap.log");
  // Two attempts on the silent server (bounded at 20 s: counted, not timed).
  const auto deadline = Clock::now() + 20s;
  while (silent.received().size() < 2 * mocap::vrpn::kCookieSize && Clock::now() < deadline) {
    silent.Serve();
    std::this_thread::sleep_for(10ms);
  }
  EXPECT_EQ(silent.received().substr(0, 2 * mocap::vrpn::kCookieSize),
            mocap::vrpn::MakeCookie() + mocap::vrpn::MakeCookie());
  const std::string silent_label = "127.0.0.1:" + std::to_string(silent.port());
  EXPECT_TRUE(WaitForText(dir / "mocap.log",
                          "[warning] cannot reach tracker server " + silent_label +
                              ": no answer to the VRPN handshake within 0.2 s",
                          10s))
      << ReadText(dir / "mocap.log");
  EXPECT_TRUE(WaitForText(dir / "mocap.log",
                          "[warning] tracker server 127.0.0.1:" + std::to_string(vrpn.port()) +
                              " has no tracker named 'Robot3' (its trackers: VRPN Control, "
                              "Tracker0, Other0): robot 3 (sensor 0) never reports",
                          10s))
      << ReadText(dir / "mocap.log");
  bridge.Signal(SIGTERM);
  EXPECT_EQ(WaitExit(bridge, 5000ms), 0) << ReadText(dir / "mocap.log");
}

}  // namespace
}  // namespace swarm
