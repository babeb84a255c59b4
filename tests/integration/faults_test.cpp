// Faults injected into a `swarm run` (every process separate, over DDS on loopback): in real
// time an agent killed, the launcher interrupted, the coordinator terminated; in lockstep the
// recorder paused. Each run is a short copy of experiment 2; faults are injected at a known
// tick (the test reads swarm/pose).
// An emergency stop (swarm estop) in the middle of a real-time run.
// DDS domains 171-173, 176 and 65, one per test.
#include <gtest/gtest.h>
#include <signal.h>

#include <cerrno>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "support/child.hpp"
#include "support/process.hpp"
#include "support/run_log.hpp"
#include "support/scenario_runs.hpp"
#include "swarm_run.hpp"

namespace swarm::testing {
namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;

constexpr double kRate = 100.0;           // experiment 2's tick rate, Hz
constexpr double kCommandTimeoutS = 0.5;  // swarm-simworld --command-timeout default
constexpr double kStaleAfterS = 0.05;     // swarm-agent --stale-after default
constexpr double kMarginS = 0.3;          // scheduling slack on a loaded 2-core machine

std::uint64_t Ticks(double seconds) {
  return static_cast<std::uint64_t>(std::lround(seconds * kRate));
}

/// Row index of `tick` in a log (rows are ticks 0..K).
std::size_t RowOf(const CsvLog& log, std::uint64_t tick) {
  const std::size_t c = log.Column("tick");
  for (std::size_t i = 0; i < log.rows.size(); ++i) {
    if (static_cast<std::uint64_t>(log.rows[i][c]) == tick) return i;
  }
  return log.rows.size();
}

bool PositionChanges(const CsvLog& log, int id, std::size_t from_row) {
  const std::size_t x = log.Column("x_" + std::to_string(id));
  const std::size_t y = log.Column("y_" + std::to_string(id));
  for (std::size_t i = from_row + 1; i < log.rows.size(); ++i) {
    if (log.rows[i][x] != log.rows[from_row][x] || log.rows[i][y] != log.rows[from_row][y]) {
      return true;
    }
  }
  return false;
}

// (b) SIGKILL agent-2 at ~3 s: the run completes without it (exit 1: a process failed), robot 2
// stops within the command timeout and stays stopped, the other robots go on, and every log
// says what happened.
TEST(SwarmRunFaults, KilledAgentStopsItsRobotAndTheRunCompletes) {
  const fs::path dir = TestDir("faults_agent_kill");
  const fs::path scenario = ShortScenario(dir, "experiment2", 8);
  TickWatcher ticks(171);
  SwarmRun run(dir, scenario, 171);
  const auto agent2 = run.WaitForPid("agent-2", 20s);
  ASSERT_TRUE(agent2) << run.Output();
  ASSERT_TRUE(ticks.WaitForTick(Ticks(3.0), 30s)) << run.Output();
  ASSERT_EQ(::kill(*agent2, SIGKILL), 0);
  // The tick at the kill: no later than the newest frame seen right after it.
  std::this_thread::sleep_for(5ms);
  const std::uint64_t kill_tick = *ticks.Latest();

  const auto rc = WaitExit(run.child, 60s);
  ASSERT_TRUE(rc) << "swarm run still running\n" << run.Output();
  EXPECT_NE(*rc, 0) << run.Output();
  ASSERT_TRUE(fs::exists(run.out / "summary.json")) << run.Output();

  // swarm run names the process and how it ended.
  const std::string out = run.Output();
  EXPECT_NE(out.find("swarm run: agent-2 ended with killed by signal 9"), std::string::npos) << out;

  // simworld stopped robot 2: none received for 0.5 s, or none for a frame of the last 0.5 s.
  const std::string world = ReadText(run.ProcessLog("simworld"));
  EXPECT_NE(world.find("robot 2: no command for "), std::string::npos) << world;

  const CsvLog log = ReadCsvLog((run.out / "log.csv").string());
  const std::uint64_t stopped_tick = kill_tick + Ticks(kCommandTimeoutS + kMarginS);
  const std::size_t stopped_row = RowOf(log, stopped_tick);
  ASSERT_LT(stopped_row + 100, log.rows.size())
      << "the log ends before robot 2 could be seen stopped (kill at tick " << kill_tick << ")";
  RecordProperty("kill_tick", std::to_string(kill_tick));
  // Its position no longer changes ...
  EXPECT_FALSE(PositionChanges(log, 2, stopped_row))
      << "robot 2 still moves after tick " << stopped_tick;
  // ... while another robot keeps moving after the kill.
  bool other_moves = false;
  for (int id : {1, 3, 4}) other_moves = other_moves || PositionChanges(log, id, stopped_row);
  EXPECT_TRUE(other_moves) << "no robot moves after tick " << stopped_tick;
  // The logged (applied) command of robot 2 is zero from then on.
  const std::size_t v = log.Column("v_2");
  const std::size_t w = log.Column("omega_2");
  std::size_t nonzero = 0;
  std::string first;
  for (std::size_t i = stopped_row; i < log.rows.size(); ++i) {
    if (log.rows[i][v] != 0.0 || log.rows[i][w] != 0.0) {
      if (nonzero++ == 0) {
        first = "t = " + std::to_string(log.rows[i][log.Column("t")]) +
                ": v_2 = " + std::to_string(log.rows[i][v]) +
                ", omega_2 = " + std::to_string(log.rows[i][w]);
      }
    }
  }
  EXPECT_EQ(nonzero, 0u) << "robot 2's logged command after its agent died (first: " << first
                         << "); the world applies zero after the command timeout";
}

// (c) SIGINT to swarm run mid-run: exit 130 within a few seconds and no process left behind.
TEST(SwarmRunFaults, SigintStopsEveryProcessAndExits130) {
  const fs::path dir = TestDir("faults_sigint");
  const fs::path scenario = ShortScenario(dir, "experiment2", 20);
  TickWatcher ticks(172);
  SwarmRun run(dir, scenario, 172);
  ASSERT_TRUE(run.WaitForPid("simworld", 20s)) << run.Output();
  ASSERT_TRUE(ticks.WaitForTick(Ticks(1.0), 30s)) << run.Output();
  const auto pids = run.Pids();
  ASSERT_EQ(pids.size(), 7u) << run.Output();  // recorder, coordinator, 4 agents, simworld

  const auto start = std::chrono::steady_clock::now();
  run.child.Signal(SIGINT);
  // The children are stopped side by side, each within the launcher's grace: 10 s is the
  // test's own bound (one after another with a SIGKILLed child took 30 s).
  const auto rc = WaitExit(run.child, 10s);
  const double took_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  ASSERT_TRUE(rc) << "swarm run still running 10 s after SIGINT\n" << run.Output();
  EXPECT_EQ(*rc, 130) << run.Output();
  RecordProperty("sigint_to_exit_s", std::to_string(took_s));
  for (const auto& [name, pid] : pids) {
    errno = 0;
    EXPECT_EQ(::kill(pid, 0), -1) << name << " (pid " << pid << ") still exists";
    EXPECT_EQ(errno, ESRCH) << name << " (pid " << pid << ")";
  }
  EXPECT_NE(run.Output().find("interrupted"), std::string::npos) << run.Output();
}

// (d) SIGTERM to the coordinator mid-run: it exits 0; the agents go stale and command zero, so
// every robot stops; the run completes.
TEST(SwarmRunFaults, TerminatedCoordinatorExitsZeroAndAgentsGoStale) {
  const fs::path dir = TestDir("faults_coordinator_term");
  const fs::path scenario = ShortScenario(dir, "experiment2", 5);
  TickWatcher ticks(173);
  SwarmRun run(dir, scenario, 173);
  const auto coordinator = run.WaitForPid("coordinator", 20s);
  ASSERT_TRUE(coordinator) << run.Output();
  ASSERT_TRUE(run.WaitForPid("simworld", 20s)) << run.Output();
  ASSERT_TRUE(ticks.WaitForTick(Ticks(2.0), 30s)) << run.Output();
  ASSERT_EQ(::kill(*coordinator, SIGTERM), 0);
  std::this_thread::sleep_for(5ms);
  const std::uint64_t term_tick = *ticks.Latest();

  const auto rc = WaitExit(run.child, 60s);
  ASSERT_TRUE(rc) << "swarm run still running\n" << run.Output();
  const std::string out = run.Output();
  // The coordinator ended cleanly: swarm run reports only processes that did not exit 0.
  EXPECT_EQ(out.find("swarm run: coordinator ended with"), std::string::npos) << out;
  const std::string coordinator_log = ReadText(run.ProcessLog("coordinator"));
  EXPECT_NE(coordinator_log.find("stop requested: exiting"), std::string::npos) << coordinator_log;
  // Nothing failed, so the run succeeds.
  EXPECT_EQ(*rc, 0) << out;

  for (int id : {1, 2, 3, 4}) {
    const std::string name = "agent-" + std::to_string(id);
    const std::string agent = ReadText(run.ProcessLog(name));
    EXPECT_NE(agent.find("stale pose/connectivity data"), std::string::npos) << name << "\n"
                                                                             << agent;
    EXPECT_NE(agent.find("commanding zero velocity"), std::string::npos) << name << "\n" << agent;
  }
  // The zero commands reach the world: nobody moves once the agents went stale.
  ASSERT_TRUE(fs::exists(run.out / "log.csv")) << out;
  const CsvLog log = ReadCsvLog((run.out / "log.csv").string());
  const std::uint64_t still_tick = term_tick + Ticks(kStaleAfterS + kMarginS);
  const std::size_t still_row = RowOf(log, still_tick);
  ASSERT_LT(still_row + 50, log.rows.size()) << "log ends before tick " << still_tick;
  for (int id : {1, 2, 3, 4}) {
    EXPECT_FALSE(PositionChanges(log, id, still_row))
        << "robot " << id << " still moves after tick " << still_tick << " (SIGTERM at tick "
        << term_tick << ")";
  }
}

// (e) The recorder paused (SIGSTOP) for 1 s mid-run in lockstep: the world holds its ticks for
// the recorder (back-pressure: it publishes k+1 only once the recorder has recorded k + 1 - 8),
// so after SIGCONT the run completes with every row and no gap.
TEST(SwarmRunFaults, PausedRecorderInLockstepLosesNoRow) {
  const fs::path dir = TestDir("faults_recorder_pause");
  const double duration_s = 40;
  const fs::path scenario = ShortScenario(dir, "experiment2", duration_s);
  TickWatcher ticks(176);
  SwarmRun run(dir, scenario, 176, {"--lockstep"});
  const auto recorder = run.WaitForPid("recorder", 20s);
  ASSERT_TRUE(recorder) << run.Output();
  ASSERT_TRUE(ticks.WaitForTick(100, 30s)) << run.Output();
  ASSERT_EQ(::kill(*recorder, SIGSTOP), 0);
  const std::uint64_t stop_tick = *ticks.Latest();
  std::this_thread::sleep_for(1s);
  const std::uint64_t held_tick = *ticks.Latest();
  ASSERT_EQ(::kill(*recorder, SIGCONT), 0);
  // The recorder had recorded at most stop_tick, so the world can publish at most 8 ticks past
  // it, plus the frames the recorder had received but not yet written (the same window again).
  EXPECT_LE(held_tick, stop_tick + 16) << "the world did not wait for the paused recorder";

  const auto rc = WaitExit(run.child, 60s);
  ASSERT_TRUE(rc) << "swarm run still running\n" << run.Output();
  EXPECT_EQ(*rc, 0) << run.Output();
  const std::string world = ReadText(run.ProcessLog("simworld"));
  EXPECT_NE(world.find("held for the recorder"), std::string::npos) << world;
  const auto summary = nlohmann::json::parse(ReadText(run.out / "summary.json"));
  EXPECT_EQ(summary.at("missing_ticks"), 0) << summary.dump(2);
  EXPECT_EQ(summary.at("incomplete_rows"), 0) << summary.dump(2);
  const CsvLog log = ReadCsvLog((run.out / "log.csv").string());
  EXPECT_EQ(log.rows.size(), Ticks(duration_s) + 1);
}

// `swarm estop` at ~2 s of a real-time run of experiment 2: every holder (simworld, four agents,
// the recorder) confirms it, and no robot moves from the tick after it returned to the end.
TEST(SwarmRunEStop, StoppedMidRunNoRobotMovesAfterwards) {
  const fs::path dir = TestDir("estop_run");
  const fs::path scenario = ShortScenario(dir, "experiment2", 6);
  TickWatcher ticks(65);
  SwarmRun run(dir, scenario, 65);
  ASSERT_TRUE(run.WaitForPid("simworld", 20s)) << run.Output();
  ASSERT_TRUE(ticks.WaitForTick(Ticks(2.0), 30s)) << run.Output();
  const ProcessResult stop =
      RunCommand(std::string(SWARM_BIN_DIR) + "/swarm estop --domain 65 --reason mid-run");
  // The world adopted the stop (and re-published it) before the command returned, so before
  // stepping past the newest frame seen now.
  const std::uint64_t stop_tick = *ticks.Latest();
  ASSERT_EQ(stop.exit_code, 0) << stop.output;
  EXPECT_NE(stop.output.find("re-published (latched) by 6 of 6 holder(s)"), std::string::npos)
      << stop.output;

  const auto rc = WaitExit(run.child, 60s);
  ASSERT_TRUE(rc) << "swarm run still running\n" << run.Output();
  EXPECT_EQ(*rc, 0) << run.Output();
  EXPECT_NE(ReadText(run.ProcessLog("simworld")).find("EMERGENCY STOP engaged for every robot"),
            std::string::npos);
  EXPECT_NE(ReadText(run.ProcessLog("recorder")).find("emergency stop event after recorded tick"),
            std::string::npos);
  const CsvLog log = ReadCsvLog((run.out / "log.csv").string());
  const std::size_t stopped_row = RowOf(log, stop_tick + 1);
  ASSERT_LT(stopped_row + 100, log.rows.size()) << "the log ends before tick " << stop_tick + 100;
  bool moved_before = false;
  for (int id : {1, 2, 3, 4}) {
    EXPECT_FALSE(PositionChanges(log, id, stopped_row))
        << "robot " << id << " moves after tick " << stop_tick + 1;
    moved_before = moved_before || PositionChanges(log, id, 0);
  }
  EXPECT_TRUE(moved_before) << "no robot moved before the stop";
}

}  // namespace
}  // namespace swarm::testing
