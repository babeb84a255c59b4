// `swarm report --runner run --log-source mcap --quick`: every lockstep run's run.mcap exports to
// the very bytes of its log.csv, and the figures and the claims table are drawn from those
// exports (the saturation study runs in-process and keeps its log.csv). DDS domains from 40
// (--domain-base 40), one per distributed run.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "support/files.hpp"
#include "support/process.hpp"

namespace swarm {
namespace {

namespace fs = std::filesystem;
using testing::ReadText;

TEST(SwarmReport, QuickRunFromMcapExportsEveryLogExactly) {
  const fs::path out =
      fs::temp_directory_path() / ("swarm_report_mcap_" + std::to_string(::getpid()));
  fs::remove_all(out);
  const auto r = testing::RunCommand(testing::Program("swarm") +
                                     " report --quick --runner run --log-source mcap --jobs 2 "
                                     "--domain-base 40 --out " +
                                     out.string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const nlohmann::json manifest = nlohmann::json::parse(ReadText(out / "manifest.json"));
  int runs = 0;
  for (const nlohmann::json& run : manifest["runs"]) {
    const fs::path dir = run["out"].get<std::string>();
    if (run["group"] == "study") {  // in-process runs: no run.mcap, plot.py reads their log.csv
      EXPECT_FALSE(run.contains("log")) << run.dump();
      EXPECT_FALSE(fs::exists(dir / "run.mcap")) << dir;
      EXPECT_FALSE(ReadText(dir / "log.csv").empty()) << dir;
      continue;
    }
    ASSERT_TRUE(run.contains("log")) << run.dump();
    EXPECT_EQ(fs::path(run["log"].get<std::string>()), dir / "log-from-mcap.csv");
    EXPECT_EQ(ReadText(dir / "log-from-mcap.csv"), ReadText(dir / "log.csv")) << dir;
    EXPECT_FALSE(ReadText(dir / "log.csv").empty()) << dir;
    ++runs;
  }
  int shipped = 0;
  for (const auto& f : fs::directory_iterator(fs::path(SWARM_SOURCE_DIR) / "scenarios"))
    shipped += f.path().extension() == ".yaml";
  EXPECT_EQ(runs, shipped + 12);  // every shipped scenario + 3 sides x 4 laws
  EXPECT_NE(ReadText(out / "README.md").find("## Claims"), std::string::npos);
  EXPECT_TRUE(fs::exists(out / "fig5_experiment2.png"));
  const auto bad = testing::RunCommand(
      testing::Program("swarm") + " report --runner sim --log-source mcap --out " + out.string());
  EXPECT_EQ(bad.exit_code, 2) << bad.output;
  fs::remove_all(out);
}

}  // namespace
}  // namespace swarm
