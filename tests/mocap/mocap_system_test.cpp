// Whole runs with swarm-mocap as the world (`swarm run --world replay|mocap`): the coordinator,
// agents and recorder run unchanged on poses that come from a recorded log or from a VRPN
// tracker (the scripted test server). DDS domains 200-209 (loopback), TCP to 127.0.0.1 only.
//
// Replay: experiment 2 (shortened) is recorded with `swarm sim` (its log.csv is the lockstep
// run's, bit for bit: tests/integration/lockstep_test.cpp), then replayed at 2x to real-time
// agents. The agents see exactly the recorded poses and the coordinator computes exactly the
// recorded connectivity terms from them, so every command an agent computes for tick k must be
// the original run's command for tick k: the test reads swarm/command itself and requires
// equality to 1e-9 (in practice bit-identical) for every computed command, and coverage of
// >= 50 % of the (robot, tick) pairs. The recorder's log is compared too: its poses are the
// original's exactly, and its v/omega match at >= 50 % of ticks (in real time the recorder
// writes a row once frame k+2 has arrived even if command k is late, and then logs the robot's
// previous command, as the world would apply it).
// Coverage is not 100 % by design: a real-time agent acts on the newest frame, so when the
// machine is loaded (CI runs two tests at once on 2 cores) it skips frames. The property is that
// nothing computed differs; the coverage bound only proves that the replay ran and was compared
// (a quiet machine gives ~99 %, a loaded CI machine was seen at 91 % with 4x replay, and the
// recorder's rows at 74.5 % at 2x with three builds beside the suite, load ~15).
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <map>
#include <regex>
#include <thread>

#include "mocap_test.hpp"
#include "support/run_log.hpp"
#include "swarm/core/kinematics.hpp"
#include "swarm/dds/dds.hpp"
#include "swarm/mocap/replay.hpp"
#include "swarm/msg/messages.hpp"
#include "swarm/runtime/bus.hpp"
#include "swarm/scenario/load.hpp"
#include "test_vrpn_server.hpp"

namespace swarm {
namespace {

using namespace mocap_test;

Child SwarmRun(const fs::path& dir, const fs::path& scenario, int domain,
               std::vector<std::string> extra) {
  std::vector<std::string> argv{
      testing::Program("swarm"), "run",      scenario.string(),     "--out",
      (dir / "out").string(),    "--domain", std::to_string(domain)};
  argv.insert(argv.end(), extra.begin(), extra.end());
  return Child("swarm run", argv, dir / "swarm-run.log");
}

double AngleDiff(double a, double b) { return std::abs(std::remainder(a - b, 2 * M_PI)); }

TEST(MocapSystem, ReplayedRunReproducesTheAgentsCommands) {
  const fs::path dir = TestDir("mocap_system_replay");
  const fs::path scenario_file = testing::ShortScenario(dir, "experiment2", 8.0);
  const Scenario scenario = LoadScenarioFile(scenario_file.string());
  const fs::path original = SimLog(scenario_file, dir / "original");
  const testing::CsvLog ref = testing::ReadCsvLog(original.string());

  const int domain = 200;
  runtime::Bus bus(domain);
  dds::Reader<swarm_msg_Command> commands(bus.command(), t::CommandReaderQos(100000));
  Child run = SwarmRun(dir, scenario_file, domain,
                       {"--world", "replay", "--replay", original.string(), "--speed", "2"});
  // First command per (robot id, tick), in arrival order (one writer per robot: ordered).
  std::map<std::pair<int, std::uint64_t>, swarm_msg_Command> got;
  std::optional<int> code;
  const auto start = Clock::now();
  while (!code && Clock::now() - start < 90s) {
    commands.take([&](const swarm_msg_Command& c, const dds_sample_info_t&) {
      got.emplace(std::make_pair(c.robot_id, c.tick), c);
    });
    code = testing::ShellCode(run.Poll());
    std::this_thread::sleep_for(5ms);
  }
  commands.take([&](const swarm_msg_Command& c, const dds_sample_info_t&) {
    got.emplace(std::make_pair(c.robot_id, c.tick), c);
  });
  ASSERT_EQ(code, 0) << ReadText(dir / "swarm-run.log");

  // Commands on the wire vs the original's logged (actuator-limited) v, omega.
  const std::size_t n = scenario.robots.size();
  std::size_t pairs = 0, matched = 0, zero = 0, wrong = 0;
  double worst = 0.0;
  for (const auto& row : ref.rows) {
    const auto tick = static_cast<std::uint64_t>(row[ref.Column("tick")]);
    for (std::size_t k = 0; k < n; ++k) {
      const int id = scenario.robots[k].id;
      ++pairs;
      const auto it = got.find({id, tick});
      if (it == got.end()) {
        if (std::getenv("SWARM_TEST_VERBOSE"))
          std::printf("no command: robot %d tick %lu\n", id, static_cast<unsigned long>(tick));
        continue;
      }
      const swarm_msg_Command& c = it->second;
      const Command raw{c.vx_mps, c.vy_mps, c.v_mps, c.omega_radps};
      const Command applied = ApplyActuatorLimits(raw, scenario.model, scenario.limits);
      const double dv = std::abs(applied.v_mps - row[ref.Column("v_" + std::to_string(id))]);
      const double dw =
          std::abs(applied.omega_radps - row[ref.Column("omega_" + std::to_string(id))]);
      if (dv <= 1e-9 && dw <= 1e-9) {
        ++matched;
        worst = std::max({worst, dv, dw});
      } else if (raw.v_mps == 0 && raw.omega_radps == 0 && raw.vx_mps == 0 && raw.vy_mps == 0) {
        ++zero;  // a stale-data zero (not a computed command)
      } else {
        ++wrong;
        ADD_FAILURE() << "robot " << id << " tick " << tick << ": v " << applied.v_mps << " omega "
                      << applied.omega_radps << " vs original "
                      << row[ref.Column("v_" + std::to_string(id))] << " "
                      << row[ref.Column("omega_" + std::to_string(id))];
        if (wrong > 5) break;
      }
    }
  }
  const double coverage = static_cast<double>(matched) / static_cast<double>(pairs);
  std::printf(
      "replay: %zu of %zu (robot, tick) commands identical to the original (%.2f %%), "
      "%zu stale zeros, worst difference %.3g\n",
      matched, pairs, 100 * coverage, zero, worst);
  RecordProperty("command_coverage", std::to_string(coverage));
  EXPECT_EQ(wrong, 0u);
  EXPECT_GE(coverage, 0.5);

  // The recorder's log: the original's poses exactly, its commands at >= 50 % of ticks.
  const testing::CsvLog out = testing::ReadCsvLog((dir / "out" / "log.csv").string());
  std::map<long, const std::vector<double>*> by_tick;
  for (const auto& row : ref.rows) by_tick[std::lround(row[ref.Column("tick")])] = &row;
  std::size_t common = 0, same_commands = 0;
  for (const auto& row : out.rows) {
    const auto it = by_tick.find(std::lround(row[out.Column("tick")]));
    if (it == by_tick.end()) continue;
    ++common;
    bool same = true;
    for (std::size_t k = 0; k < n; ++k) {
      const std::string id = std::to_string(scenario.robots[k].id);
      for (const char* f : {"x_", "y_", "theta_"}) {
        ASSERT_EQ(row[out.Column(f + id)], (*it->second)[ref.Column(f + id)])
            << f << id << " tick " << row[out.Column("tick")];
      }
      for (const char* f : {"v_", "omega_"}) {
        same =
            same && std::abs(row[out.Column(f + id)] - (*it->second)[ref.Column(f + id)]) <= 1e-9;
      }
    }
    if (same)
      ++same_commands;
    else if (std::getenv("SWARM_TEST_VERBOSE"))
      std::printf("log differs: tick %ld\n", std::lround(row[out.Column("tick")]));
  }
  const double log_fraction = common ? static_cast<double>(same_commands) / common : 0.0;
  std::printf(
      "replay: recorder logged %zu of %zu ticks; v/omega of every robot identical at "
      "%zu (%.2f %%)\n",
      common, ref.rows.size(), same_commands, 100 * log_fraction);
  RecordProperty("log_command_fraction", std::to_string(log_fraction));
  EXPECT_GE(common, ref.rows.size() * 95 / 100);
  EXPECT_GE(log_fraction, 0.5);
  EXPECT_TRUE(fs::exists(dir / "out" / "summary.json"));
  if (!HasFailure()) fs::remove_all(dir);
}

TEST(MocapSystem, LiveRunOnTheTestTrackerServer) {
  const fs::path dir = TestDir("mocap_system_live");
  const double duration = 3.0;
  const fs::path scenario_file = testing::ShortScenario(dir, "experiment2", duration);
  // The server plays the reference run's poses, one row per 10 ms.
  const mocap::ReplayLog ref =
      mocap::LoadReplayLogFile(SimLog(scenario_file, dir / "reference").string());
  testing::TestVrpnServer server;
  const fs::path config = dir / "mocap.yaml";
  {
    std::ofstream c(config);
    c << "trackers:\n  - address: \"Tracker0@127.0.0.1:" << server.port() << "\"\n    bodies: [";
    for (std::size_t k = 0; k < ref.robot_ids.size(); ++k) {
      c << (k ? ", " : "") << "{sensor: " << k << ", robot: " << ref.robot_ids[k] << "}";
    }
    c << "]\nrate: 100\nstale_after: 0.1\n";
  }
  std::atomic<bool> stop{false};
  std::atomic<bool> accepted{false};
  std::thread tracker([&] {
    if (!server.Accept(30s)) return;
    accepted = true;
    std::size_t i = 0;
    auto next = Clock::now();
    while (!stop) {
      const mocap::ReplayRow& row = ref.rows[std::min(i++, ref.rows.size() - 1)];
      const auto now = std::chrono::system_clock::now().time_since_epoch();
      const auto sec = std::chrono::duration_cast<std::chrono::seconds>(now);
      const auto usec = std::chrono::duration_cast<std::chrono::microseconds>(now - sec);
      for (std::size_t k = 0; k < row.poses.size(); ++k) {
        const Pose2& p = row.poses[k];
        server.SendPose(static_cast<std::int32_t>(k), {p.x_m, p.y_m, 0.1},
                        {0, 0, std::sin(p.theta_rad / 2), std::cos(p.theta_rad / 2)},
                        static_cast<std::int32_t>(sec.count()),
                        static_cast<std::int32_t>(usec.count()));
      }
      next += 10ms;
      std::this_thread::sleep_until(next);
    }
  });

  Child run =
      SwarmRun(dir, scenario_file, 201, {"--world", "mocap", "--mocap-config", config.string()});
  const auto code = WaitExit(run, 60000ms);
  stop = true;
  tracker.join();
  const std::string output = ReadText(dir / "swarm-run.log");
  ASSERT_TRUE(accepted) << output;
  ASSERT_EQ(code, 0) << output << ReadText(dir / "out" / "processes" / "mocap.log");
  EXPECT_NE(output.find("stopping the bridge (SIGTERM)"), std::string::npos) << output;
  EXPECT_TRUE(fs::exists(dir / "out" / "summary.json"));

  // Coordinator and agents ran unchanged and saw the end of the run.
  const fs::path logs = dir / "out" / "processes";
  EXPECT_NE(ReadText(logs / "coordinator.log").find("run finished at tick"), std::string::npos)
      << ReadText(logs / "coordinator.log");
  static const std::regex answered(R"(run finished at tick \d+: exiting \((\d+) ticks answered\))");
  for (int id : ref.robot_ids) {
    const std::string text = ReadText(logs / ("agent-" + std::to_string(id) + ".log"));
    std::smatch m;
    ASSERT_TRUE(std::regex_search(text, m, answered)) << text;
    EXPECT_GT(std::stoi(m[1].str()), 100) << text;  // ~300 frames in 3 s
  }

  // Every recorded row holds poses the server sent: per robot, a reference row's pose, in order
  // (robots are checked separately: a frame may fall between two reports of one batch).
  const testing::CsvLog log = testing::ReadCsvLog((dir / "out" / "log.csv").string());
  ASSERT_GT(log.rows.size(), 150u);
  for (std::size_t k = 0; k < ref.robot_ids.size(); ++k) {
    const std::string id = std::to_string(ref.robot_ids[k]);
    std::size_t j = 0, moved = 0;
    for (const auto& row : log.rows) {
      auto same = [&](std::size_t r) {
        const Pose2& p = ref.rows[r].poses[k];
        return std::abs(row[log.Column("x_" + id)] - p.x_m) <= 1e-9 &&
               std::abs(row[log.Column("y_" + id)] - p.y_m) <= 1e-9 &&
               AngleDiff(row[log.Column("theta_" + id)], p.theta_rad) <= 1e-9;
      };
      const std::size_t before = j;
      while (j < ref.rows.size() && !same(j)) ++j;
      ASSERT_LT(j, ref.rows.size())
          << "robot " << id << ", row of tick " << row[log.Column("tick")]
          << ": no pose the server sent (after reference row " << before << ")";
      if (j != before) ++moved;
    }
    EXPECT_GT(j, 100u) << "robot " << id;  // the poses advanced through the reference run
    EXPECT_GT(moved, 50u) << "robot " << id;
  }
  if (!HasFailure()) fs::remove_all(dir);
}

}  // namespace
}  // namespace swarm
