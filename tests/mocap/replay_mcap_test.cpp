// swarm-mocap's replay of a run.mcap (mocap/replay.hpp, runlog/run_file.hpp): the rows read from
// a run.mcap are the rows of the log.csv written beside it, so a replay publishes the same
// frames either way; a damaged run.mcap is a ReplayLogError naming the file; and
// `swarm run --world replay --replay run.mcap` re-runs the recorded poses. DDS domain 182.
#include <gtest/gtest.h>

#include <fstream>

#include "mocap_test.hpp"
#include "support/files.hpp"
#include "support/run_log.hpp"
#include "swarm/mocap/replay.hpp"
#include "swarm/runlog/run_file.hpp"
#include "swarm/scenario/load.hpp"
#include "swarm/sim/runner.hpp"

namespace swarm {
namespace {

using namespace mocap_test;

/// A recorder's two files for `scenario_file`, from the reference runner: DIR/log.csv and
/// DIR/run.mcap (with the scenario attached).
void Record(const fs::path& scenario_file, const fs::path& dir) {
  const std::string yaml = testing::ReadText(scenario_file);
  const Scenario s = LoadScenarioText(yaml, scenario_file.string());
  fs::create_directories(dir);
  sim::CsvLogWriter csv(dir / "log.csv", s);
  runlog::RunFileWriter mcap(dir / "run.mcap", s);
  mcap.ScenarioDoc(
      swarm_msg_ScenarioDoc{const_cast<char*>(s.name.c_str()), const_cast<char*>(yaml.c_str())}, 1,
      0);
  std::int64_t t = 2;
  sim::RunReference(s, [&](const sim::TickRecord& r) {
    csv.Write(r);
    mcap.Row(r, t++);
  });
  csv.Close();
  mcap.Close();
}

TEST(MocapReplayMcap, RowsAreTheLogCsvRows) {
  const fs::path dir = TestDir("replay_mcap_rows");
  Record(testing::ShortScenario(dir, "experiment1", 3.0), dir);
  const mocap::ReplayLog csv = mocap::LoadReplayLogFile((dir / "log.csv").string());
  const mocap::ReplayLog mcap = mocap::LoadReplayLogFile((dir / "run.mcap").string());
  EXPECT_EQ(mcap.robot_ids, csv.robot_ids);
  ASSERT_EQ(mcap.rows.size(), csv.rows.size());
  for (std::size_t i = 0; i < csv.rows.size(); ++i) {
    const msg::PoseFrame a = mocap::ReplayFrame(csv, csv.rows[i]);
    const msg::PoseFrame b = mocap::ReplayFrame(mcap, mcap.rows[i]);
    EXPECT_EQ(a.tick, b.tick);
    EXPECT_EQ(a.stamp_ns, b.stamp_ns);
    ASSERT_EQ(a.poses.size(), b.poses.size());
    for (std::size_t k = 0; k < a.poses.size(); ++k) {
      EXPECT_EQ(a.poses[k].id, b.poses[k].id);
      EXPECT_EQ(a.poses[k].x_m, b.poses[k].x_m) << "row " << i;
      EXPECT_EQ(a.poses[k].y_m, b.poses[k].y_m);
      EXPECT_EQ(a.poses[k].theta_rad, b.poses[k].theta_rad);
    }
  }
  fs::remove_all(dir);
}

TEST(MocapReplayMcap, DamagedFileIsAnErrorNamingIt) {
  const fs::path dir = TestDir("replay_mcap_bad");
  Record(testing::ShortScenario(dir, "experiment1", 1.0), dir);
  const std::string bytes = testing::ReadText(dir / "run.mcap");
  std::ofstream(dir / "cut.mcap", std::ios::binary) << bytes.substr(0, bytes.size() / 2);
  try {
    mocap::LoadReplayLogFile((dir / "cut.mcap").string());
    FAIL() << "no error";
  } catch (const mocap::ReplayLogError& e) {
    EXPECT_NE(std::string(e.what()).find((dir / "cut.mcap").string()), std::string::npos)
        << e.what();
  }
  const auto r = RunCommand(testing::Program("swarm-mocap") + " --replay " +
                            (dir / "cut.mcap").string() + " --domain 182");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("truncated"), std::string::npos) << r.output;
  fs::remove_all(dir);
}

TEST(MocapReplayMcap, SwarmRunReplaysARunMcap) {
  const fs::path dir = TestDir("replay_mcap_run");
  const fs::path scenario = testing::ShortScenario(dir, "experiment2", 4.0);
  Record(scenario, dir / "original");
  const auto r = RunCommand(testing::Program("swarm") + " run " + scenario.string() + " --out " +
                            (dir / "replayed").string() + " --domain 182 --world replay --replay " +
                            (dir / "original" / "run.mcap").string() + " --speed 4");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const testing::CsvLog original = testing::ReadCsvLog((dir / "original" / "log.csv").string());
  const testing::CsvLog replayed = testing::ReadCsvLog((dir / "replayed" / "log.csv").string());
  // Real time: the recorder writes a row per frame it received; its poses are the recorded ones.
  ASSERT_GE(replayed.rows.size(), original.rows.size() * 9 / 10);
  std::map<double, std::size_t> by_tick;
  for (std::size_t i = 0; i < original.rows.size(); ++i) by_tick[original.rows[i][1]] = i;
  for (const auto& row : replayed.rows) {
    const auto it = by_tick.find(row[1]);
    ASSERT_NE(it, by_tick.end()) << "tick " << row[1];
    for (const char* c : {"x_1", "y_1", "theta_1", "x_4", "y_4", "theta_4"}) {
      EXPECT_EQ(row[replayed.Column(c)], original.rows[it->second][original.Column(c)])
          << c << " at tick " << row[1];
    }
  }
  fs::remove_all(dir);
}

}  // namespace
}  // namespace swarm
