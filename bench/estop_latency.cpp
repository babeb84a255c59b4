// swarm_bench_estop: emergency stop -> zero at the robot, through two real swarm-driver processes
// on this host: robot 2 on a fake iRobot Create (tests/driver/fake_create.hpp: the time its
// pseudo-terminal delivered Drive Direct 0 0) and robot 1 on ROS 2 cmd_vel (a plain DDS reader
// with the ROS 2 type name: the time the zero Twist was taken). Each trial moves both robots,
// publishes an engaged stop on swarm/estop (t0), waits for both zeros, then releases.
//   swarm_bench_estop [--bin DIR] [--trials N] [--domain D]
// Prints p50 / p99 / max per robot kind. Loopback only (CYCLONEDDS_URI or the default config).
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "fake_create.hpp"
#include "ros2.h"
#include "support/child.hpp"
#include "swarm/dds/ros2.hpp"
#include "swarm/msg/messages.hpp"
#include "swarm/runtime/bus.hpp"
#include "swarm/runtime/clock.hpp"
#include "swarm/runtime/estop.hpp"
#include "swarm/runtime/topics.hpp"
#include "swarm/runtime/wire.hpp"
#include "swarm/scenario/load.hpp"

namespace {

using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;
using Twist = geometry_msgs_msg_dds__Twist_;
namespace t = swarm::runtime::topics;

double Quantile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  const auto i = static_cast<std::size_t>(std::ceil(q * static_cast<double>(v.size()))) - 1;
  return v[std::min(i, v.size() - 1)];
}

void Print(const char* what, const std::vector<double>& ms) {
  std::printf("%-34s n=%zu  p50 %.3f ms  p99 %.3f ms  max %.3f ms\n", what, ms.size(),
              Quantile(ms, 0.5), Quantile(ms, 0.99), *std::max_element(ms.begin(), ms.end()));
}

}  // namespace

int main(int argc, char** argv) {
  std::filesystem::path bin = std::filesystem::read_symlink("/proc/self/exe").parent_path();
  int trials = 100;
  int domain = 64;
  for (int i = 1; i + 1 < argc; i += 2) {
    if (!std::strcmp(argv[i], "--bin")) bin = argv[i + 1];
    if (!std::strcmp(argv[i], "--trials")) trials = std::atoi(argv[i + 1]);
    if (!std::strcmp(argv[i], "--domain")) domain = std::atoi(argv[i + 1]);
  }
  const std::string scenario_file = std::string(SWARM_SOURCE_DIR) + "/scenarios/experiment2.yaml";
  const swarm::Scenario scenario = swarm::LoadScenarioFile(scenario_file);
  const auto dir = std::filesystem::temp_directory_path() / "swarm_bench_estop";
  std::filesystem::create_directories(dir);

  swarm::testing::FakeCreate create;
  std::ofstream(dir / "create.yaml") << "kind: create_oi\ncreate_oi:\n  port: " << create.path()
                                     << "\n  baud: 115200\n  wheelbase: 0.235\n";
  std::ofstream(dir / "ros2.yaml") << "kind: ros2_cmd_vel\nros2_cmd_vel:\n  namespace: /bench\n";

  swarm::runtime::Bus bus(domain);
  swarm::dds::Writer<swarm_msg_PoseFrame> poses(bus.pose(), t::PoseQos(t::kTickWriterDepth));
  // Plays agents 1 and 2: writes in both robots' command partitions.
  swarm::dds::Writer<swarm_msg_Command> commands(bus.command(),
                                                 t::CommandWriterQos(std::vector<int>{1, 2}));
  swarm::runtime::StopLatch latch(bus, "");
  swarm::dds::Topic<Twist> twist_topic(bus.participant(), "rt/bench/cmd_vel",
                                       &geometry_msgs_msg_dds__Twist__desc);
  swarm::dds::Reader<Twist> twists(twist_topic, swarm::dds::ros2::DefaultQos());

  const auto args = [&](int id, const char* config) {
    return std::vector<std::string>{(bin / "swarm-driver").string(),
                                    "--domain",
                                    std::to_string(domain),
                                    "--id",
                                    std::to_string(id),
                                    "--config",
                                    (dir / config).string(),
                                    "--scenario",
                                    scenario_file};
  };
  swarm::launch::Child ros_driver("ros2", args(1, "ros2.yaml"), dir / "ros2.log");
  swarm::launch::Child oi_driver("create", args(2, "create.yaml"), dir / "create.log");
  if (!poses.wait_for_subscriptions(2, 20s) || !commands.wait_for_subscriptions(2, 20s) ||
      !twists.wait_for_publications(1, 20s) || !latch.writer().wait_for_subscriptions(2, 20s)) {
    std::fprintf(stderr, "swarm_bench_estop: the drivers did not match (logs in %s)\n",
                 dir.c_str());
    return 1;
  }
  std::this_thread::sleep_for(200ms);  // both sides of every match

  const swarm::Command go{0, 0, 0.2, 0.5};
  std::uint64_t k = 0;
  const auto move = [&] {
    std::vector<swarm::Pose2> p;
    for (const auto& r : scenario.robots) p.push_back(r.start);
    const auto frame = swarm::runtime::MakePoseFrame(scenario, k, swarm::runtime::WallClockNs(), p);
    poses.write(swarm::msg::WireView(frame));
    commands.write(swarm::runtime::MakeCommand(1, k, go));
    commands.write(swarm::runtime::MakeCommand(2, k, go));
    ++k;
  };
  std::vector<double> oi_ms, twist_ms;
  for (int trial = 0; trial < trials; ++trial) {
    // Both moving (re-sent until seen: the release may still be on its way).
    const std::size_t mark = create.events().size();
    bool oi_moving = false, twist_moving = false;
    const auto until = Clock::now() + 5s;
    while (!(oi_moving && twist_moving) && Clock::now() < until) {
      move();
      std::this_thread::sleep_for(2ms);
      for (const Twist& tw : twists.take_copies()) twist_moving |= tw.linear.x != 0;
      const auto ev = create.events();
      for (std::size_t i = mark; i < ev.size(); ++i) {
        oi_moving |= ev[i].op == swarm::testing::OiEvent::kDriveDirect && !ev[i].IsDrive({0, 0});
      }
    }
    if (!(oi_moving && twist_moving)) {
      std::fprintf(stderr, "trial %d: the robots did not move (logs in %s)\n", trial, dir.c_str());
      return 1;
    }
    const std::size_t stop_mark = create.events().size();
    swarm::runtime::StopState stop = latch.state();
    ++stop.sequence;
    stop.engaged = true;
    stop.robot_ids.clear();
    stop.issuer = "bench";
    const auto t0 = Clock::now();
    latch.Publish(stop);
    std::optional<Clock::time_point> twist_zero;
    while (!twist_zero && Clock::now() - t0 < 2s) {
      for (const Twist& tw : twists.take_copies()) {
        if (tw.linear.x == 0 && tw.angular.z == 0 && !twist_zero) twist_zero = Clock::now();
      }
      std::this_thread::sleep_for(50us);
    }
    const auto oi_zero = create.WaitFor(
        [](const swarm::testing::OiEvent& e) {
          return e.IsDrive({0, 0});
        },
        stop_mark, 2000ms);
    if (!twist_zero || !oi_zero) {
      std::fprintf(stderr, "trial %d: no zero after the stop (logs in %s)\n", trial, dir.c_str());
      return 1;
    }
    oi_ms.push_back(std::chrono::duration<double, std::milli>(oi_zero->time - t0).count());
    twist_ms.push_back(std::chrono::duration<double, std::milli>(*twist_zero - t0).count());
    ++stop.sequence;
    stop.engaged = false;
    latch.Publish(stop);
  }
  Print("stop -> Drive Direct 0 0 (fake Create)", oi_ms);
  Print("stop -> zero Twist (ROS 2 reader)", twist_ms);
  return 0;
}
