// Multi-host runs: one network namespace per robot computer plus a base station, joined by veth
// pairs to a bridge (netns_lab.hpp, made and removed by each test). Each host runs the launch
// script `swarm deploy --emit` wrote for it, with the Cyclone configuration it wrote: interface
// net0, unicast peers, 1 s lease. The base runs simworld, the coordinator and the recorder; each
// robot computer its agent and its driver, driving a fake iRobot Create on a pseudo-terminal
// (tests/driver/fake_create.hpp: the bytes the robot would get). DDS domains 223-225 (inside
// the lab, so isolated anyway).
//
// - Experiment 2 completes across five hosts with the core's properties, and the control-loop
//   latency across namespaces is recorded.
// - A robot host's link goes down mid-run: the base notices within the lease, its robot is
//   stopped, the others keep running; the link comes back and the robot rejoins.
// - Rate-limited robot links (tc tbf) and 2 % packet loss (XmitLossiness): the run completes
//   connected and the logs say how late data was.
// - Secured (`swarm deploy --secure`): every process joins with its own identity from its
//   host's key directory, and experiment 2 completes connected without collision (DDS domain
//   27).
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <ctime>
#include <fstream>
#include <nlohmann/json.hpp>
#include <regex>
#include <thread>

#include "driver/fake_create.hpp"
#include "netns_lab.hpp"
#include "support/child.hpp"
#include "support/process.hpp"

namespace swarm::testing {
namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;

const std::vector<std::string> kHosts = {"base", "robot1", "robot2", "robot3", "robot4"};

/// A deployment of experiment 2 over the lab's five hosts, emitted and launched.
class LabRun {
 public:
  LabRun(const std::string& name, double duration_s, int domain, int loss_permille = 0,
         bool secure = false)
      : dir_(TestDir(name)), lab_(kHosts), creates_(4) {
    const fs::path scenario = ShortScenario(dir_, "experiment2", duration_s);
    std::ostringstream y;
    y << "name: " << name << "\nscenario: " << scenario.string() << "\ndomain: " << domain
      << "\nbin_dir: " << SWARM_BIN_DIR << "\nstart_wait: 30\nhosts:\n";
    for (const std::string& h : kHosts) {
      y << "  - name: " << h << "\n    address: " << lab_.Address(h) << "\n    interface: net0\n";
      if (loss_permille > 0) y << "    xmit_loss_permille: " << loss_permille << "\n";
      y << "    run:\n";
      if (h == "base") {
        y << "      - {process: coordinator}\n      - {process: recorder, out: run}\n"
          << "      - {process: simworld, args: [--latency-out, latency.json]}\n";
      } else {
        const std::string id = h.substr(5);
        const fs::path driver = dir_ / ("driver-" + id + ".yaml");
        std::ofstream(driver) << "kind: create_oi\ncreate_oi:\n  port: "
                              << creates_[std::stoi(id) - 1].path()
                              << "\n  baud: 115200\n  wheelbase: 0.235\n";
        y << "      - {process: agent, id: " << id << "}\n"
          << "      - {process: driver, id: " << id << ", config: " << driver.string() << "}\n";
      }
    }
    std::ofstream(dir_ / "deployment.yaml") << y.str();
    const auto r = RunCommand(Program("swarm") + " deploy " + (dir_ / "deployment.yaml").string() +
                              " --emit " + (dir_ / "hosts").string() + (secure ? " --secure" : ""));
    if (r.exit_code != 0) throw std::runtime_error("swarm deploy failed: " + r.output);
  }

  NetnsLab& lab() { return lab_; }
  /// Robot `id`'s fake Create.
  const FakeCreate& create(int id) const { return creates_[id - 1]; }
  fs::path HostDir(const std::string& host) const { return dir_ / "hosts" / host; }
  fs::path Log(const std::string& host, const std::string& process) const {
    return HostDir(host) / "logs" / (process + ".log");
  }
  std::string Launcher(const std::string& host) const {
    return ReadText(dir_ / (host + ".launch.log"));
  }

  /// Robots first, the base (world) last; returns once the world has matched its peers.
  void Start() {
    for (const std::string& h : kHosts) {
      if (h == "base") continue;
      launches_.emplace(h, Launch(h));
    }
    launches_.emplace("base", Launch("base"));
    if (!WaitForText(Log("base", "simworld"), "peers matched", 60s)) {
      throw std::runtime_error("the world did not match its peers:\n" +
                               ReadText(Log("base", "simworld")));
    }
  }

  /// Waits for every host's launch script; their exit codes.
  std::map<std::string, std::optional<int>> Wait(std::chrono::seconds timeout) {
    std::map<std::string, std::optional<int>> codes;
    const auto deadline = Clock::now() + timeout;
    for (auto& [host, child] : launches_) {
      const auto left =
          std::chrono::duration_cast<std::chrono::milliseconds>(deadline - Clock::now());
      codes[host] = WaitExit(child, std::max(left, 1000ms));
    }
    return codes;
  }

  nlohmann::json Summary() const {
    return nlohmann::json::parse(ReadText(HostDir("base") / "run" / "summary.json"));
  }
  nlohmann::json Latency() const {
    return nlohmann::json::parse(ReadText(HostDir("base") / "latency.json"));
  }

  void Cleanup() { fs::remove_all(dir_); }

 private:
  Child Launch(const std::string& host) {
    return lab_.Start(host, host, {"/bin/bash", (HostDir(host) / "launch.sh").string()},
                      dir_ / (host + ".launch.log"));
  }

  fs::path dir_;
  NetnsLab lab_;
  std::vector<FakeCreate> creates_;  // robot 1..4; outlive the launches (declared before them)
  std::map<std::string, Child> launches_;
};

/// Seconds since midnight (local time) of the "[HH:MM:SS.mmm]" stamps of the lines of `log`
/// that contain `text`, in order.
std::vector<double> LogTimes(const std::string& log, const std::string& text) {
  std::vector<double> times;
  std::istringstream in(log);
  const std::regex stamp(R"(^\[(\d\d):(\d\d):(\d\d)\.(\d\d\d)\])");
  for (std::string line; std::getline(in, line);) {
    std::smatch m;
    if (line.find(text) == std::string::npos || !std::regex_search(line, m, stamp)) continue;
    times.push_back(std::stoi(m[1]) * 3600.0 + std::stoi(m[2]) * 60.0 + std::stoi(m[3]) +
                    std::stoi(m[4]) * 1e-3);
  }
  return times;
}

/// The first of LogTimes at or after `after`, if any.
std::optional<double> LogTime(const std::string& log, const std::string& text, double after = 0.0) {
  for (const double t : LogTimes(log, text)) {
    if (t >= after) return t;
  }
  return std::nullopt;
}

/// Now as seconds since local midnight (the clock spdlog stamps lines with).
double NowOfDay() {
  const auto now = std::chrono::system_clock::now();
  const std::time_t t = std::chrono::system_clock::to_time_t(now);
  std::tm tm{};
  localtime_r(&t, &tm);
  const double frac =
      std::chrono::duration<double>(now.time_since_epoch()).count() - static_cast<double>(t);
  return tm.tm_hour * 3600.0 + tm.tm_min * 60.0 + tm.tm_sec + frac;
}

void ExpectAllExitedZero(const std::map<std::string, std::optional<int>>& codes, LabRun& run) {
  for (const auto& [host, code] : codes) {
    EXPECT_EQ(code, 0) << host << ":\n" << run.Launcher(host);
  }
}

/// Every robot's byte stream: only Open Interface commands; Start and Safe first; it drove; and
/// at the end Drive Direct 0 0 then Start (Passive), as the driver does when the run ends.
void ExpectEveryCreateDroveAndWasStopped(const LabRun& run) {
  for (int id = 1; id <= 4; ++id) {
    const FakeCreate& create = run.create(id);
    EXPECT_TRUE(create.errors().empty()) << "robot " << id << ": " << create.errors().front();
    const FakeCreate::Events e = create.events();
    ASSERT_GE(e.size(), 4u) << "robot " << id;
    EXPECT_TRUE(e[0].Is(OiEvent::kStart) && e[1].Is(OiEvent::kSafe)) << "robot " << id;
    EXPECT_TRUE(std::any_of(e.begin(), e.end(),
                            [](const OiEvent& ev) {
                              return ev.Is(OiEvent::kDriveDirect) && !ev.IsDrive({0, 0});
                            }))
        << "robot " << id << " never drove";
    EXPECT_TRUE(e[e.size() - 2].IsDrive({0, 0}) && e.back().Is(OiEvent::kStart))
        << "robot " << id << " ends with " << e[e.size() - 2].Describe() << ", "
        << e.back().Describe();
  }
}

/// The core's properties on the recorded run.
void ExpectConnectedWithoutCollisions(const nlohmann::json& summary) {
  EXPECT_EQ(summary["disconnected_ticks"].get<int>(), 0) << summary.dump(2);
  EXPECT_GT(summary["min_lambda2"].get<double>(), 0.0);
  EXPECT_EQ(summary["collisions"].get<int>(), 0);
}

#define SKIP_WITHOUT_NETNS() \
  if (const auto why = NetnsLab::Unavailable()) GTEST_SKIP() << *why;

TEST(MultiHost, Experiment2CompletesAcrossFiveHosts) {
  SKIP_WITHOUT_NETNS();
  LabRun run("multihost_exp2", 40.0, 223);
  run.Start();
  const auto codes = run.Wait(120s);
  ExpectAllExitedZero(codes, run);
  ExpectEveryCreateDroveAndWasStopped(run);
  const nlohmann::json summary = run.Summary();
  ExpectConnectedWithoutCollisions(summary);
  EXPECT_LT(summary["max_final_goal_error"].get<double>(), 0.02) << summary.dump(2);
  EXPECT_LT(summary["goal_hull_distance"].get<double>(), 0.02);  // Thm IV.1
  EXPECT_LT(summary["centroid_error"].get<double>(), 0.02);      // Prop. IV.3
  const nlohmann::json latency = run.Latency();
  std::printf(
      "across namespaces: control loop p50 %.3f ms, p99 %.3f ms, max %.3f ms over %d "
      "ticks (%d missed); %d late commands at the recorder\n",
      latency["p50"].get<double>() * 1e-6, latency["p99"].get<double>() * 1e-6,
      latency["max"].get<double>() * 1e-6, latency["count"].get<int>(),
      latency["missed"].get<int>(), summary["late_commands"].get<int>());
  RecordProperty("latency_p50_ms", std::to_string(latency["p50"].get<double>() * 1e-6));
  RecordProperty("latency_p99_ms", std::to_string(latency["p99"].get<double>() * 1e-6));
  if (!HasFailure()) run.Cleanup();
}

TEST(MultiHost, RobotHostLinkDownIsNoticedWithinTheLeaseAndTheRobotRejoins) {
  SKIP_WITHOUT_NETNS();
  LabRun run("multihost_linkdown", 16.0, 224);
  run.Start();
  std::this_thread::sleep_for(4s);
  const std::size_t before_down = run.create(2).events().size();
  const auto down_mono = Clock::now();
  const double down_at = NowOfDay();
  run.lab().LinkDown("robot2");
  std::this_thread::sleep_for(3s);
  const std::size_t before_up = run.create(2).events().size();
  const auto up_mono = Clock::now();
  const double up_at = NowOfDay();
  run.lab().LinkUp("robot2");
  const auto codes = run.Wait(90s);
  ExpectAllExitedZero(codes, run);
  ExpectConnectedWithoutCollisions(run.Summary());
  ExpectEveryCreateDroveAndWasStopped(run);

  // Robot 2's driver, cut off with its agent, stops the robot within the command timeout, sends
  // nothing but stops while the link is down, and drives again once it is back.
  const FakeCreate::Events e = run.create(2).events();
  const auto stop = std::find_if(e.begin() + before_down, e.end(), [](const OiEvent& ev) {
    return ev.IsDrive({0, 0});
  });
  ASSERT_NE(stop, e.end());
  const double stop_after_s = std::chrono::duration<double>(stop->time - down_mono).count();
  std::printf("robot 2's driver stopped the robot %.3f s after its link went down\n", stop_after_s);
  for (auto it = stop; it != e.end() && it->time < up_mono; ++it) {
    EXPECT_TRUE(it->IsDrive({0, 0})) << it->Describe() << " while the link was down";
  }
  EXPECT_TRUE(std::any_of(e.begin() + before_up, e.end(), [&](const OiEvent& ev) {
    return ev.time > up_mono && ev.Is(OiEvent::kDriveDirect) && !ev.IsDrive({0, 0});
  })) << "robot 2 never drove again";

  const std::string agent2 = "swarm-agent --domain 224 --scenario-wait 30 --id 2 on robot2";
  // The base station notices within the 1 s lease (plus the lease check's granularity).
  for (const char* process : {"coordinator", "simworld", "recorder"}) {
    const std::string log = ReadText(run.Log("base", process));
    const auto lost = LogTime(log, "peer left or lost: " + agent2, down_at);
    ASSERT_TRUE(lost) << process << ":\n" << log;
    EXPECT_GT(*lost - down_at, 0.3) << process;  // the lease, not a clean leave
    EXPECT_LT(*lost - down_at, 1.5) << process;
    std::printf("%s noticed robot2's loss after %.3f s\n", process, *lost - down_at);
    const auto back = LogTime(log, "peer joined: " + agent2, *lost);
    ASSERT_TRUE(back) << process << " never saw robot2 again:\n" << log;
    EXPECT_GT(*back, up_at);
    std::printf("%s saw robot2 rejoin %.3f s after the link came back\n", process, *back - up_at);
  }
  // The world stopped robot 2 when its commands stopped, and moved it again once they came back.
  const std::string world = ReadText(run.Log("base", "simworld"));
  const auto stopped = LogTime(world, "robot 2: no command for ", down_at);
  ASSERT_TRUE(stopped) << world;
  EXPECT_LT(*stopped - down_at, 1.0);
  const auto resumed = LogTime(world, "robot 2: commands arriving", *stopped);
  ASSERT_TRUE(resumed) << world;
  EXPECT_GT(*resumed, up_at);
  // Robot 2's agent saw its data go stale (zero command) and fresh again.
  const std::string agent = ReadText(run.Log("robot2", "agent-2"));
  const auto stale = LogTime(agent, "stale pose/connectivity data", down_at);
  ASSERT_TRUE(stale) << agent;
  EXPECT_LT(*stale - down_at, 0.5);
  // The other robots lost robot 2 but never the base while the link was down (everyone
  // leaves at the end of the run).
  for (const char* host : {"robot1", "robot3", "robot4"}) {
    const std::string log = ReadText(run.Log(host, std::string("agent-") + host[5]));
    const auto base_lost = LogTime(log, "peer left or lost: swarm-coordinator", down_at);
    EXPECT_TRUE(!base_lost || *base_lost > up_at + 3.0) << host << ":\n" << log;
    EXPECT_TRUE(LogTime(log, "peer left or lost: " + agent2, down_at)) << host;
  }
  if (!HasFailure()) run.Cleanup();
}

TEST(MultiHost, RateLimitedLossyLinksStillComplete) {
  SKIP_WITHOUT_NETNS();
  LabRun run("multihost_lossy", 12.0, 225, /*loss_permille=*/20);
  // 2 Mbit/s per robot computer: about twice what one sends here (agent + driver: ~118 kB/s
  // measured). At 1 Mbit/s the link saturates: the run still completed connected, with
  // commands ~50-80 ms late (p50).
  for (const std::string& h : kHosts) {
    if (h == "base") continue;
    if (const auto error = run.lab().RateLimit(h, "2mbit")) GTEST_SKIP() << *error;
  }
  run.Start();
  const long long tx0 = run.lab().TxBytes("robot1"), base0 = run.lab().TxBytes("base");
  const auto t0 = Clock::now();
  const auto codes = run.Wait(90s);
  const double wall_s = std::chrono::duration<double>(Clock::now() - t0).count();
  std::printf("egress: robot1 %.1f kB/s, base %.1f kB/s\n",
              (run.lab().TxBytes("robot1") - tx0) / wall_s * 1e-3,
              (run.lab().TxBytes("base") - base0) / wall_s * 1e-3);
  ExpectAllExitedZero(codes, run);
  ExpectEveryCreateDroveAndWasStopped(run);
  const nlohmann::json summary = run.Summary();
  ExpectConnectedWithoutCollisions(summary);
  // How late data was: the world's control-loop latency and the recorder's late commands.
  const nlohmann::json latency = run.Latency();
  std::printf(
      "rate limited + 2 %% loss: control loop p50 %.3f ms, p99 %.3f ms, max %.3f ms, %d "
      "ticks missed; %d late commands at the recorder\n",
      latency["p50"].get<double>() * 1e-6, latency["p99"].get<double>() * 1e-6,
      latency["max"].get<double>() * 1e-6, latency["missed"].get<int>(),
      summary["late_commands"].get<int>());
  const std::string world = ReadText(run.Log("base", "simworld"));
  std::printf(
      "robots stopped by the world (no command for 0.5 s, or none for a frame of the last "
      "0.5 s): %zu time(s)\n",
      LogTimes(world, ", stopping it").size());
  // The recorder's summary: commands' lag after their frame, by the writers' source timestamps
  // (the namespaces share this host's clock).
  const auto& lag = summary["command_lag_ms"];
  std::printf(
      "recorder: command lag after its frame p50 %.2f ms, p99 %.2f ms, max %.2f ms "
      "over %zu commands\n",
      lag["p50"].get<double>(), lag["p99"].get<double>(), lag["max"].get<double>(),
      lag["count"].get<std::size_t>());
  EXPECT_GT(lag["count"].get<std::size_t>(), 0u);
  EXPECT_TRUE(summary.contains("late_commands"));
  EXPECT_GT(latency["count"].get<int>(), 0);
  if (!HasFailure()) run.Cleanup();
}

TEST(MultiHost, SecuredExperiment2CompletesAcrossFiveHosts) {
  SKIP_WITHOUT_NETNS();
  LabRun run("multihost_secure", 12.0, 27, /*loss_permille=*/0, /*secure=*/true);
  run.Start();
  const auto codes = run.Wait(90s);
  ExpectAllExitedZero(codes, run);
  ExpectEveryCreateDroveAndWasStopped(run);
  ExpectConnectedWithoutCollisions(run.Summary());
  // Each process joined as itself, with the files of its own host's key directory.
  std::map<std::string, std::vector<std::string>> processes = {
      {"base", {"coordinator", "recorder", "simworld"}}};
  for (const char* id : {"1", "2", "3", "4"}) {
    processes[std::string("robot") + id] = {std::string("agent-") + id,
                                            std::string("driver-") + id};
  }
  for (const auto& [host, names] : processes) {
    for (const std::string& name : names) {
      const std::string log = ReadText(run.Log(host, name));
      EXPECT_NE(log.find("domain 27: secured as CN=" + name + ",OU=" + host +
                         ",O=multihost_secure (topic data ENCRYPT), keystore " +
                         run.HostDir(host).string() + "/keys"),
                std::string::npos)
          << host << " " << name << ":\n"
          << log.substr(0, 600);
    }
  }
  if (!HasFailure()) run.Cleanup();
}

}  // namespace
}  // namespace swarm::testing
