// swarm_bench_estop: emergency stop -> zero at the robot, through two real swarm-driver processes:
// robot 2 on a fake iRobot Create (tests/driver/fake_create.hpp: the time its pseudo-terminal
// delivered Drive Direct 0 0) and robot 1 on ROS 2 cmd_vel (a plain DDS reader with the ROS 2
// type name, in this process: the time the zero Twist was taken). Each trial moves both robots,
// publishes an engaged stop on swarm/estop (t0), waits for both zeros, then releases.
//   swarm_bench_estop [--bin DIR] [--trials N] [--domain D] [--mode loopback|netns|both]
// loopback (default): every process on this host, DDS as CYCLONEDDS_URI (or the loopback
// default) says. netns: three hosts in network namespaces this program makes and removes
// (tests/deploy/netns_lab.hpp; root): the issuer (this process's participant) on one, each
// driver on its own, DDS on their net0 only with the configuration `swarm deploy` emits. The
// Twist reader is the issuer's, so that path crosses the link twice. both: loopback, then netns.
// Prints p50 / p99 / max per robot kind and mode. Exit 77: netns asked for but namespaces
// cannot be made here; 2: bad flags; 1: a measurement failed (logs named on stderr).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "deploy/netns_lab.hpp"
#include "fake_create.hpp"
#include "ros2.h"
#include "support/child.hpp"
#include "swarm/dds/ros2.hpp"
#include "swarm/deploy/emit.hpp"
#include "swarm/msg/messages.hpp"
#include "swarm/runtime/bus.hpp"
#include "swarm/runtime/clock.hpp"
#include "swarm/runtime/estop.hpp"
#include "swarm/runtime/topics.hpp"
#include "swarm/runtime/wire.hpp"
#include "swarm/scenario/load.hpp"

namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;
using Twist = geometry_msgs_msg_dds__Twist_;
using swarm::launch::Child;
namespace t = swarm::runtime::topics;

const char* const kUsage =
    "usage: swarm_bench_estop [--bin DIR] [--trials N] [--domain D] [--mode loopback|netns|both]\n"
    "  --bin DIR      where swarm-driver is (default: this program's directory)\n"
    "  --trials N     stops per mode, 1..10000 (default 100)\n"
    "  --domain D     DDS domain id, 0..231 (default 64)\n"
    "  --mode M       loopback (default): all on this host; netns: issuer and each driver on\n"
    "                 its own network-namespace host (root; exit 77 if it cannot make them);\n"
    "                 both: loopback, then netns\n";

// Set by SIGINT / SIGTERM: the trials stop, and the drivers and namespaces are removed on the
// way out.
volatile std::sig_atomic_t g_interrupted = 0;

double Quantile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  const auto i = static_cast<std::size_t>(std::ceil(q * static_cast<double>(v.size()))) - 1;
  return v[std::min(i, v.size() - 1)];
}

void Print(const std::string& what, const std::vector<double>& ms) {
  std::printf("%-50s n=%zu  p50 %.3f ms  p99 %.3f ms  max %.3f ms\n", what.c_str(), ms.size(),
              Quantile(ms, 0.5), Quantile(ms, 0.99), *std::max_element(ms.begin(), ms.end()));
}

/// Stop -> zero latencies, ms, one per trial.
struct Samples {
  std::vector<double> oi_ms, twist_ms;
};

/// Where the run's processes are: the issuer's DDS domain, and how a driver is started (argv
/// without the program's own DDS configuration).
struct Hosts {
  std::shared_ptr<const swarm::dds::Domain> domain;
  std::function<Child(int id, std::vector<std::string> argv, const fs::path& log)> start_driver;
};

/// `trials` stops through the drivers `hosts` starts; nullopt (after a message) on failure.
std::optional<Samples> Measure(const Hosts& hosts, const fs::path& bin, const fs::path& dir,
                               int trials) {
  const std::string scenario_file = std::string(SWARM_SOURCE_DIR) + "/scenarios/experiment2.yaml";
  const swarm::Scenario scenario = swarm::LoadScenarioFile(scenario_file);
  swarm::testing::FakeCreate create;
  std::ofstream(dir / "create.yaml") << "kind: create_oi\ncreate_oi:\n  port: " << create.path()
                                     << "\n  baud: 115200\n  wheelbase: 0.235\n";
  std::ofstream(dir / "ros2.yaml") << "kind: ros2_cmd_vel\nros2_cmd_vel:\n  namespace: /bench\n";

  swarm::runtime::Bus bus(hosts.domain);
  swarm::dds::Writer<swarm_msg_PoseFrame> poses(bus.pose(), t::PoseQos(t::kTickWriterDepth));
  // Plays agents 1 and 2: writes in both robots' command partitions.
  swarm::dds::Writer<swarm_msg_Command> commands(bus.command(),
                                                 t::CommandWriterQos(std::vector<int>{1, 2}));
  swarm::runtime::StopLatch latch(bus, "");
  swarm::dds::Topic<Twist> twist_topic(bus.participant(), "rt/bench/cmd_vel",
                                       &geometry_msgs_msg_dds__Twist__desc);
  swarm::dds::Reader<Twist> twists(twist_topic, swarm::dds::ros2::DefaultQos());

  const auto start = [&](int id, const char* config, const char* log) {
    return hosts.start_driver(
        id,
        {(bin / "swarm-driver").string(), "--domain", std::to_string(hosts.domain->id()), "--id",
         std::to_string(id), "--config", (dir / config).string(), "--scenario", scenario_file},
        dir / log);
  };
  Child ros_driver = start(1, "ros2.yaml", "ros2.log");
  Child oi_driver = start(2, "create.yaml", "create.log");
  if (!poses.wait_for_subscriptions(2, 20s) || !commands.wait_for_subscriptions(2, 20s) ||
      !twists.wait_for_publications(1, 20s) || !latch.writer().wait_for_subscriptions(2, 20s)) {
    std::fprintf(stderr, "swarm_bench_estop: the drivers did not match (logs in %s)\n",
                 dir.c_str());
    return std::nullopt;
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
  Samples samples;
  for (int trial = 0; trial < trials; ++trial) {
    if (g_interrupted) {
      std::fprintf(stderr, "swarm_bench_estop: interrupted at trial %d\n", trial);
      return std::nullopt;
    }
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
      return std::nullopt;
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
      return std::nullopt;
    }
    samples.oi_ms.push_back(std::chrono::duration<double, std::milli>(oi_zero->time - t0).count());
    samples.twist_ms.push_back(std::chrono::duration<double, std::milli>(*twist_zero - t0).count());
    ++stop.sequence;
    stop.engaged = false;
    latch.Publish(stop);
  }
  return samples;
}

/// Every process on this host, DDS configured by CYCLONEDDS_URI (or the loopback default).
std::optional<Samples> MeasureLoopback(const fs::path& bin, const fs::path& dir, int domain,
                                       int trials) {
  const Hosts hosts{std::make_shared<const swarm::dds::Domain>(domain, std::nullopt),
                    [](int id, std::vector<std::string> argv, const fs::path& log) {
                      return Child("driver-" + std::to_string(id), argv, log);
                    }};
  return Measure(hosts, bin, dir, trials);
}

/// The issuer on host "issuer", driver i on host "roboti", each on its own network namespace.
/// Each host's DDS configuration is the one `swarm deploy` emits for it (interface net0 only,
/// unicast peers), so no participant uses any other interface.
std::optional<Samples> MeasureNetns(const fs::path& bin, const fs::path& dir, int domain,
                                    int trials) {
  swarm::testing::NetnsLab lab({"issuer", "robot1", "robot2"});
  swarm::deploy::Deployment d;
  d.name = "estop-bench";
  d.source = "swarm_bench_estop";
  d.domain = domain;
  d.hosts.push_back({"issuer", lab.Address("issuer"), "net0", 0, {}});
  for (const int id : {1, 2}) {
    const std::string host = "robot" + std::to_string(id);
    swarm::deploy::ProcessSpec driver;
    driver.kind = swarm::deploy::ProcessSpec::Kind::kDriver;
    driver.ids = {id};
    d.hosts.push_back({host, lab.Address(host), "net0", 0, {driver}});
  }
  for (const auto& h : d.hosts) {
    std::ofstream(dir / (h.name + ".xml")) << swarm::deploy::CycloneConfigXml(d, h);
  }
  // After the lab: the domain goes before this thread leaves the namespace, and the thread
  // leaves it before the lab removes it.
  const auto entered = lab.Enter("issuer");
  const Hosts hosts{
      std::make_shared<const swarm::dds::Domain>(domain,
                                                 swarm::deploy::CycloneConfigXml(d, d.hosts[0])),
      [&](int id, std::vector<std::string> argv, const fs::path& log) {
        const std::string host = "robot" + std::to_string(id);
        argv.insert(argv.begin(),
                    {"/usr/bin/env", "CYCLONEDDS_URI=file://" + (dir / (host + ".xml")).string()});
        return lab.Start(host, "driver-" + std::to_string(id), argv, log);
      }};
  auto samples = Measure(hosts, bin, dir, trials);
  // What crossed the veth links (there is no other way between the hosts).
  std::printf("netns: bytes sent on net0: issuer %lld, robot1 %lld, robot2 %lld\n",
              lab.TxBytes("issuer"), lab.TxBytes("robot1"), lab.TxBytes("robot2"));
  return samples;
}

/// Parses an integer flag value in [lo, hi]; nullopt (after a message) otherwise.
std::optional<int> IntFlag(const char* flag, const char* value, int lo, int hi) {
  char* end = nullptr;
  const long v = std::strtol(value, &end, 10);
  if (*value == '\0' || *end != '\0' || v < lo || v > hi) {
    std::fprintf(stderr, "swarm_bench_estop: %s %s: expected an integer in %d..%d\n", flag, value,
                 lo, hi);
    return std::nullopt;
  }
  return static_cast<int>(v);
}

}  // namespace

int main(int argc, char** argv) {
  fs::path bin = fs::read_symlink("/proc/self/exe").parent_path();
  int trials = 100;
  int domain = 64;
  std::string mode = "loopback";
  for (int i = 1; i < argc; ++i) {
    const std::string flag = argv[i];
    if (flag == "--help" || flag == "-h") {
      std::fputs(kUsage, stdout);
      return 0;
    }
    if (i + 1 >= argc) {
      std::fprintf(stderr, "swarm_bench_estop: %s needs a value\n%s", argv[i], kUsage);
      return 2;
    }
    const char* value = argv[++i];
    std::optional<int> n = 0;
    if (flag == "--bin") {
      bin = value;
    } else if (flag == "--trials") {
      if ((n = IntFlag(argv[i - 1], value, 1, 10000))) trials = *n;
    } else if (flag == "--domain") {
      if ((n = IntFlag(argv[i - 1], value, 0, 231))) domain = *n;
    } else if (flag == "--mode" && (!std::strcmp(value, "loopback") ||
                                    !std::strcmp(value, "netns") || !std::strcmp(value, "both"))) {
      mode = value;
    } else {
      std::fprintf(stderr, "swarm_bench_estop: unknown flag or value: %s %s\n%s", argv[i - 1],
                   value, kUsage);
      return 2;
    }
    if (!n) return 2;
  }
  if (mode != "loopback") {
    if (const auto why = swarm::testing::NetnsLab::Unavailable()) {
      std::fprintf(stderr, "swarm_bench_estop: --mode %s: %s\n", mode.c_str(), why->c_str());
      return 77;
    }
  }
  struct sigaction on_signal {};
  on_signal.sa_handler = [](int) { g_interrupted = 1; };
  sigaction(SIGINT, &on_signal, nullptr);
  sigaction(SIGTERM, &on_signal, nullptr);

  const auto dir = fs::temp_directory_path() / ("swarm_bench_estop." + std::to_string(getpid()));
  try {
    const auto run = [&](const char* name, auto measure) {
      fs::create_directories(dir / name);
      const auto samples = measure(bin, dir / name, domain, trials);
      if (!samples) return false;
      Print(std::string(name) + ": stop -> Drive Direct 0 0 (fake Create)", samples->oi_ms);
      Print(std::string(name) + ": stop -> zero Twist (ROS 2 reader)", samples->twist_ms);
      return true;
    };
    if (mode != "netns" && !run("loopback", MeasureLoopback)) return 1;
    if (mode != "loopback" && !run("netns", MeasureNetns)) return 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "swarm_bench_estop: %s (logs in %s)\n", e.what(), dir.c_str());
    return 1;
  }
  fs::remove_all(dir);
  return 0;
}
