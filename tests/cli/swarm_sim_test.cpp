// `swarm sim` as a user runs it: files written, summary printed, help, and every bad-file case
// ending with exit status 2 and a message naming the file, the field and the value.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "support/files.hpp"
#include "support/process.hpp"

namespace swarm {
namespace {

namespace fs = std::filesystem;
using testing::Program;
using testing::ReadText;
using testing::RunCommand;
using testing::TestDir;

const std::string kExperiment2 = std::string(SWARM_SOURCE_DIR) + "/scenarios/experiment2.yaml";

TEST(SwarmSim, WritesLogAndSummaryAndPrintsSummary) {
  const fs::path out = TestDir("ok");
  const auto r = RunCommand(Program("swarm") + " sim " + kExperiment2 + " --out " + out.string());
  ASSERT_EQ(r.exit_code, 0) << r.output;

  const auto summary = nlohmann::json::parse(ReadText(out / "summary.json"));
  for (const char* key : {"ticks", "min_lambda2", "min_det_m", "final_det_m", "min_pair_distance",
                          "collisions", "max_final_goal_error", "centroid_error"}) {
    EXPECT_TRUE(summary.contains(key)) << key;
  }
  EXPECT_EQ(summary["ticks"], 4001);  // 40 s at 100 Hz, ticks 0..4000
  EXPECT_GT(summary["min_lambda2"].get<double>(), 0.0);
  EXPECT_EQ(summary["collisions"], 0);
  EXPECT_NE(r.output.find("\"final_det_m\""), std::string::npos) << "summary printed";

  std::ifstream log(out / "log.csv");
  std::string header;
  std::getline(log, header);
  EXPECT_EQ(header.rfind("t,tick,x_1,y_1,theta_1,v_1,omega_1,x_2,", 0), 0u) << header;
  EXPECT_NE(header.find(",det_m,log_det_m,lambda2,beta,min_pair_distance"), std::string::npos);
  const auto columns = std::count(header.begin(), header.end(), ',') + 1;
  EXPECT_EQ(columns, 2 + 5 * 4 + 5);
  int rows = 0;
  for (std::string line; std::getline(log, line);) {
    ++rows;
    ASSERT_EQ(std::count(line.begin(), line.end(), ',') + 1, columns) << "row " << rows;
  }
  EXPECT_EQ(rows, 4001);
  fs::remove_all(out);
}

// limits.saturation and guard: `swarm sim` runs them and says so in the summary, and so does a
// lockstep `swarm run` (tests/integration/lockstep_step_test.cpp compares the whole runs).
TEST(SwarmSim, CommonSaturationAndGuardRunInSimAndInRun) {
  std::string text = ReadText(kExperiment2);
  const std::string limits = "limits: {v_max: 0.5, omega_max: 3.9}";
  const auto at = text.find(limits);
  ASSERT_NE(at, std::string::npos);
  text.replace(at, limits.size(),
               "limits: {v_max: 0.5, omega_max: 3.9, saturation: common}\n"
               "guard: {margin: 0.001}");
  const fs::path dir = TestDir("common_guard");
  const fs::path file = dir / "common_guard.yaml";
  std::ofstream(file) << text;

  const auto sim = RunCommand(Program("swarm") + " sim " + file.string() + " --out " +
                              (dir / "sim").string() + " --quiet");
  ASSERT_EQ(sim.exit_code, 0) << sim.output;
  const auto summary = nlohmann::json::parse(ReadText(dir / "sim" / "summary.json"));
  EXPECT_EQ(summary["saturation"], "common");
  EXPECT_EQ(summary["guard"]["margin"], 0.001);
  EXPECT_GT(summary["saturated_ticks"].get<int>(), 0);
  EXPECT_EQ(summary["guard_infeasible_ticks"], 0);
  EXPECT_TRUE(summary["settled"].get<bool>());

  const auto run = RunCommand(Program("swarm") + " run " + file.string() + " --out " +
                              (dir / "run").string() + " --lockstep --domain 231");
  ASSERT_EQ(run.exit_code, 0) << run.output;
  const auto run_summary = nlohmann::json::parse(ReadText(dir / "run" / "summary.json"));
  for (const char* key : {"saturation", "guard", "saturated_ticks", "guard_shortenings",
                          "min_step_factor", "chatter", "settled"}) {
    EXPECT_EQ(run_summary[key], summary[key]) << key;
  }
  fs::remove_all(dir);
}

TEST(SwarmSim, HelpOnEveryCommand) {
  for (const char* args : {" --help", " sim --help"}) {
    const auto r = RunCommand(Program("swarm") + args);
    EXPECT_EQ(r.exit_code, 0) << args;
    EXPECT_NE(r.output.find("Usage"), std::string::npos) << args << r.output;
  }
}

TEST(SwarmSim, MissingArgumentsAreBadInput) {
  EXPECT_EQ(RunCommand(Program("swarm")).exit_code, 2);
  EXPECT_EQ(RunCommand(Program("swarm") + " sim").exit_code, 2);
  EXPECT_EQ(RunCommand(Program("swarm") + " sim " + kExperiment2).exit_code, 2) << "no --out";
  EXPECT_EQ(RunCommand(Program("swarm") + " fly").exit_code, 2);
}

TEST(SwarmRun, RobotsPerAgentNeedsAPositiveCount) {
  const std::string out = (std::filesystem::temp_directory_path() / "swarm_run_per_agent").string();
  for (const char* bad : {"0", "-1", "x"}) {
    const auto r = RunCommand(Program("swarm") + " run " + kExperiment2 + " --out " + out +
                              " --robots-per-agent " + bad);
    EXPECT_EQ(r.exit_code, 2) << bad << ": " << r.output;
    EXPECT_NE(r.output.find("--robots-per-agent"), std::string::npos) << bad << ": " << r.output;
  }
  std::filesystem::remove_all(out);
}

TEST(SwarmSim, MissingFileNamesIt) {
  const auto r = RunCommand(Program("swarm") + " sim /nonexistent/x.yaml --out /tmp/unused");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("/nonexistent/x.yaml"), std::string::npos) << r.output;
}

// One edit of experiment2.yaml that makes it invalid, and what the message must name.
struct BadCase {
  std::string name;
  std::string from;
  std::string to;
  std::string field;  ///< Must appear in the message.
  std::string value;  ///< Must appear in the message (empty: nothing to show).
  friend void PrintTo(const BadCase& c, std::ostream* os) { *os << c.name; }
};

class BadScenarioFile : public ::testing::TestWithParam<BadCase> {};

TEST_P(BadScenarioFile, ExitsTwoNamingFileFieldAndValue) {
  const BadCase& c = GetParam();
  std::string text = ReadText(kExperiment2);
  const auto at = text.find(c.from);
  ASSERT_NE(at, std::string::npos) << c.from;
  text.replace(at, c.from.size(), c.to);
  const fs::path dir = TestDir(c.name);
  const fs::path file = dir / (c.name + ".yaml");
  std::ofstream(file) << text;

  const auto r =
      RunCommand(Program("swarm") + " sim " + file.string() + " --out " + (dir / "out").string());
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find(file.string()), std::string::npos) << r.output;
  EXPECT_NE(r.output.find(c.field), std::string::npos) << r.output;
  EXPECT_NE(r.output.find(c.value), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir / "out" / "summary.json")) << "no run on a bad file";
  fs::remove_all(dir);
}

INSTANTIATE_TEST_SUITE_P(
    Cases, BadScenarioFile,
    ::testing::Values(BadCase{"unknown_field", "kc: 1.0", "kcc: 1.0", "kcc", ""},
                      BadCase{"missing_field", "duration: 40\n", "", "duration", ""},
                      BadCase{"wrong_type", "rate: 100", "rate: fast", "rate", "fast"},
                      BadCase{"rho1_not_below_rho2", "rho1: 0.7", "rho1: 2.5", "rho1", "2.5"},
                      BadCase{"alpha_not_below_alpha_bar", "alpha: 0.0", "alpha: 1.5", "alpha",
                              "1.5"},
                      BadCase{"r_not_below_R", "r: 0.45", "r: 1.5", "r", "1.5"},
                      BadCase{"duplicate_ids", "id: 2,", "id: 1,", "id", "1"},
                      BadCase{"nan", "kf: 1.0", "kf: .nan", "kf", ".nan"},
                      BadCase{"inf", "v_max: 0.5", "v_max: .inf", "v_max", ".inf"},
                      BadCase{"disconnected_start", "start: [-1.0, -0.8, 0.6]",
                              "start: [-20.0, -20.0, 0.6]", "start", "D = 0"},
                      BadCase{"robots_within_r", "start: [0.9, -0.95, 2.4]",
                              "start: [-0.9, -0.8, 2.4]", "start", ""}),
    [](const auto& info) { return info.param.name; });

}  // namespace
}  // namespace swarm
