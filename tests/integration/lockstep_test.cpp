// A lockstep run of every shipped scenario (a scheduled one, experiment2_reform, included) as
// separate processes (`swarm run --lockstep`) writes the log.csv `swarm sim` writes, byte for byte
// (every tick, every column: poses, v, omega, lambda2, D), and so the in-process reference runner's
// trajectory at every tick. So does a run whose agent processes control several robots each
// (`--robots-per-agent`), in chunks that divide the robots evenly or not.

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <sstream>

#include "support/files.hpp"
#include "support/process.hpp"
#include "support/run_log.hpp"
#include "support/scenario_runs.hpp"

namespace swarm {
namespace {

namespace fs = std::filesystem;

struct LockstepCase {
  std::string scenario;
  int domain;
  int robots_per_agent = 1;
  /// GoogleTest prints parameters in test listings: the name, not the bytes.
  friend void PrintTo(const LockstepCase& c, std::ostream* os) {
    *os << c.scenario << " (" << c.robots_per_agent << " robots per agent)";
  }
};

class LockstepMatchesReference : public ::testing::TestWithParam<LockstepCase> {};

TEST_P(LockstepMatchesReference, EveryTickAndColumnAsSwarmSim) {
  const LockstepCase& c = GetParam();
  const fs::path out = fs::temp_directory_path() /
                       ("swarm_lockstep_" + c.scenario + "_" + std::to_string(::getpid()));
  fs::remove_all(out);
  const std::string file = std::string(SWARM_SOURCE_DIR) + "/scenarios/" + c.scenario + ".yaml";
  const auto r =
      testing::RunCommand(testing::Program("swarm") + " run " + file + " --out " + out.string() +
                          " --lockstep --domain " + std::to_string(c.domain) +
                          " --robots-per-agent " + std::to_string(c.robots_per_agent));
  ASSERT_EQ(r.exit_code, 0) << r.output;

  const Scenario s = sim::testing::Shipped(c.scenario);
  // The processes the launcher started: one agent per chunk of robots_per_agent controlled robots.
  const auto controlled = static_cast<std::size_t>(std::count_if(
      s.robots.begin(), s.robots.end(), [](const RobotSpec& robot) { return !robot.script; }));
  std::size_t agent_logs = 0;
  for (const auto& e : fs::directory_iterator(out / "processes")) {
    if (e.path().filename().string().starts_with("agent-")) ++agent_logs;
  }
  const std::size_t per = static_cast<std::size_t>(c.robots_per_agent);
  EXPECT_EQ(agent_logs, (controlled + per - 1) / per);
  const sim::testing::Run reference = sim::testing::RunAll(s);
  const testing::CsvLog log = testing::ReadCsvLog((out / "log.csv").string());
  ASSERT_EQ(log.rows.size(), reference.records.size());
  double worst = 0.0;
  for (std::size_t t = 0; t < log.rows.size(); ++t) {
    const sim::TickRecord& ref = reference.records[t];
    for (std::size_t k = 0; k < s.robots.size(); ++k) {
      const std::string id = std::to_string(s.robots[k].id);
      const double dx = log.rows[t][log.Column("x_" + id)] - ref.poses[k].x_m;
      const double dy = log.rows[t][log.Column("y_" + id)] - ref.poses[k].y_m;
      worst = std::max(worst, std::hypot(dx, dy));
      ASSERT_LT(std::hypot(dx, dy), 1e-9) << "tick " << t << " robot " << id;
    }
  }
  RecordProperty("max_position_difference_m", std::to_string(worst));

  // Every column of every row, as `swarm sim` writes it (commands of tick 0 included).
  const fs::path sim_out = out / "sim";
  const auto sim = testing::RunCommand(testing::Program("swarm") + " sim " + file + " --out " +
                                       sim_out.string());
  ASSERT_EQ(sim.exit_code, 0) << sim.output;
  std::istringstream ours(testing::ReadText(out / "log.csv"));
  std::istringstream theirs(testing::ReadText(sim_out / "log.csv"));
  std::size_t line_no = 1;
  for (std::string a, b; std::getline(theirs, b); ++line_no) {
    ASSERT_TRUE(std::getline(ours, a)) << "lockstep log.csv ends at line " << line_no;
    ASSERT_EQ(a, b) << "log.csv line " << line_no << " differs from swarm sim's";
  }
  std::string extra;
  EXPECT_FALSE(std::getline(ours, extra)) << "lockstep log.csv has more lines than swarm sim's";
  fs::remove_all(out);
}

INSTANTIATE_TEST_SUITE_P(
    Shipped, LockstepMatchesReference,
    ::testing::Values(LockstepCase{"motivating_lambda2", 160},
                      LockstepCase{"motivating_bounded", 161}, LockstepCase{"experiment1", 162},
                      LockstepCase{"experiment2", 163}, LockstepCase{"experiment3", 164},
                      LockstepCase{"experiment4", 165}, LockstepCase{"crossing", 166},
                      LockstepCase{"disconnected_goals", 167},
                      LockstepCase{"experiment2_reform", 226}, LockstepCase{"experiment2", 220, 2},
                      LockstepCase{"crossing", 227, 4}, LockstepCase{"experiment2_reform", 229, 4}),
    [](const auto& info) {
      std::string name = info.param.scenario;
      if (info.param.robots_per_agent > 1) {
        name.append("_").append(std::to_string(info.param.robots_per_agent)).append("_per_agent");
      }
      return name;
    });

// 64 robots (the coordinator's and recorder's sparse path) generated as a user would (`swarm
// scenario grid`), in 4 agent processes of 16: log.csv byte for byte swarm sim's.
TEST(LockstepGenerated, SixtyFourRobotsInFourAgentProcessesAsSwarmSim) {
  const fs::path out =
      fs::temp_directory_path() / ("swarm_lockstep_grid64_" + std::to_string(::getpid()));
  fs::remove_all(out);
  fs::create_directories(out);
  const std::string swarm = testing::Program("swarm");
  const std::string scenario = (out / "grid64.yaml").string();
  ASSERT_EQ(testing::RunCommand(swarm + " scenario grid 64 --duration 3 -o " + scenario).exit_code,
            0);
  const auto run =
      testing::RunCommand(swarm + " run " + scenario + " --out " + (out / "run").string() +
                          " --lockstep --domain 99 --robots-per-agent 16");
  ASSERT_EQ(run.exit_code, 0) << run.output;
  EXPECT_NE(run.output.find("started agent-49-64"), std::string::npos) << run.output;
  const auto sim =
      testing::RunCommand(swarm + " sim " + scenario + " --out " + (out / "sim").string());
  ASSERT_EQ(sim.exit_code, 0) << sim.output;
  const std::string reference = testing::ReadText(out / "sim" / "log.csv");
  EXPECT_EQ(std::count(reference.begin(), reference.end(), '\n'), 302);  // header + 301 ticks
  EXPECT_TRUE(reference == testing::ReadText(out / "run" / "log.csv"))
      << "the lockstep log.csv differs from swarm sim's";
  fs::remove_all(out);
}

}  // namespace
}  // namespace swarm
