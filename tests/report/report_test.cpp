// `swarm report --quick --runner sim`: every figure and the results page are written, every claim
// row has a measured value and a verdict, and the page names the commit and the scenario files.

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "support/files.hpp"
#include "support/process.hpp"

namespace swarm {
namespace {

namespace fs = std::filesystem;
using testing::Program;
using testing::ReadText;
using testing::RunCommand;
using testing::TestDir;

const std::vector<std::string> kShipped = {
    "crossing",           "disconnected_goals", "experiment1", "experiment2",
    "experiment3",        "experiment4",        "far_goals",   "motivating_bounded",
    "motivating_lambda2", "remark2_offset"};

// What the page must say the commit is: git's short hash (maybe -dirty), or "unknown".
std::string ExpectedCommitPrefix() {
  const auto r = RunCommand("git -C " + std::string(SWARM_SOURCE_DIR) + " rev-parse --short HEAD");
  if (r.exit_code != 0) return "unknown";
  std::string hash = r.output;
  while (!hash.empty() && (hash.back() == '\n' || hash.back() == '\r')) hash.pop_back();
  return hash;
}

TEST(SwarmReport, QuickSimWritesFiguresAndClaimsTable) {
  const fs::path out =
      fs::temp_directory_path() / ("swarm_report_test_" + std::to_string(::getpid()));
  fs::remove_all(out);
  const auto r =
      RunCommand(Program("swarm") + " report --quick --runner sim --jobs 2 --out " + out.string());
  ASSERT_EQ(r.exit_code, 0) << r.output;

  std::vector<std::string> pngs = {"fig2_motivating.png", "fig4_experiment1.png",
                                   "fig5_experiment2.png", "sweep.png"};
  for (const std::string& name : kShipped) {
    pngs.push_back(name + "_connectivity.png");
    EXPECT_TRUE(fs::exists(out / "runs" / name / "log.csv")) << name;
    EXPECT_TRUE(fs::exists(out / "runs" / name / "summary.json")) << name;
    EXPECT_TRUE(fs::exists(out / "quick-scenarios" / (name + ".yaml"))) << name;
    EXPECT_NE(r.output.find(name), std::string::npos) << "progress line for " << name;
  }
  for (const std::string& png : pngs) {
    ASSERT_TRUE(fs::exists(out / png)) << png;
    EXPECT_GT(fs::file_size(out / png), 1000u) << png;
  }
  EXPECT_TRUE(fs::exists(out / "sweep" / "sweep_s1.50_bounded_ab20.yaml"));
  // --quick: the saturation study on its three cases, both rates, four modes.
  for (const char* name : {"disconnected_goals", "remark2_offset", "far_goals"}) {
    for (const char* run : {"_100hz_per_robot", "_1000hz_common_descent"}) {
      EXPECT_TRUE(fs::exists(out / "study" / "runs" / (name + std::string(run)) / "summary.json"))
          << name << run;
    }
  }
  EXPECT_FALSE(fs::exists(out / "study" / "experiment1_100hz_per_robot.yaml"));

  const std::string page = ReadText(out / "README.md");
  ASSERT_FALSE(page.empty());
  for (const std::string& png : pngs)
    EXPECT_NE(page.find("](" + png + ")"), std::string::npos) << png;
  for (const std::string& name : kShipped) {
    EXPECT_NE(page.find(name + ".yaml"), std::string::npos) << "scenario file " << name;
  }
  EXPECT_NE(page.find("sweep/sweep_s0.50_lambda2.yaml"), std::string::npos);
  EXPECT_NE(page.find("Commit: `" + ExpectedCommitPrefix()), std::string::npos) << page;
  EXPECT_NE(page.find("Runner: `swarm sim`"), std::string::npos);

  // Claims table: rows "| Cn | claim | measured | **PASS** |" between the claims heading and the
  // next heading.
  const auto begin = page.find("## Claims");
  ASSERT_NE(begin, std::string::npos);
  const auto end = page.find("\n## ", begin + 1);
  std::istringstream table(page.substr(begin, end - begin));
  const std::regex row(R"(^\| C(\d+) \| (.+?) \| (.+?) \| \*\*(PASS|FAIL)\*\* \|$)");
  int rows = 0;
  for (std::string line; std::getline(table, line);) {
    if (line.rfind("| C", 0) != 0) continue;
    std::smatch m;
    ASSERT_TRUE(std::regex_match(line, m, row)) << line;
    ++rows;
    EXPECT_EQ(std::stoi(m[1].str()), rows) << line;
    const std::string measured = m[3].str();
    EXPECT_TRUE(std::regex_search(measured, std::regex("[0-9]"))) << "no number: " << line;
    EXPECT_EQ(measured.find("missing"), std::string::npos) << line;
  }
  EXPECT_EQ(rows, 15) << page;
  EXPECT_NE(page.find("## Saturation and the guard"), std::string::npos);
  fs::remove_all(out);
}

}  // namespace
}  // namespace swarm
