// run.mcap without DDS (runlog/run_file.hpp, topics.hpp): the reference runner's rows written
// through RunFileWriter read back bit for bit, export as the very bytes of log.csv, and the wire
// samples' JSON carries every field (non-finite values included). Bad files name the problem.
#include "swarm/runlog/run_file.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>
#include <regex>

#include "support/files.hpp"
#include "swarm/runlog/topics.hpp"
#include "swarm/scenario/load.hpp"
#include "swarm/sim/runner.hpp"

namespace swarm::runlog {
namespace {

namespace fs = std::filesystem;

/// scenarios/NAME.yaml with its duration cut to `seconds`.
std::string ShortYaml(const std::string& name, const std::string& seconds) {
  const std::string text =
      testing::ReadText(std::string(SWARM_SOURCE_DIR) + "/scenarios/" + name + ".yaml");
  return std::regex_replace(text, std::regex("\nduration: *[0-9.]+"), "\nduration: " + seconds);
}

bool Same(double a, double b) { return a == b || (std::isnan(a) && std::isnan(b)); }

void ExpectSameRecord(const sim::TickRecord& a, const sim::TickRecord& b) {
  EXPECT_EQ(a.tick, b.tick);
  EXPECT_EQ(a.t_s, b.t_s);
  ASSERT_EQ(a.poses.size(), b.poses.size());
  for (std::size_t k = 0; k < a.poses.size(); ++k) {
    EXPECT_EQ(a.poses[k].x_m, b.poses[k].x_m) << "tick " << a.tick << " robot " << k;
    EXPECT_EQ(a.poses[k].y_m, b.poses[k].y_m);
    EXPECT_EQ(a.poses[k].theta_rad, b.poses[k].theta_rad);
    EXPECT_EQ(a.applied[k].vx_mps, b.applied[k].vx_mps);
    EXPECT_EQ(a.applied[k].vy_mps, b.applied[k].vy_mps);
    EXPECT_EQ(a.applied[k].v_mps, b.applied[k].v_mps);
    EXPECT_EQ(a.applied[k].omega_radps, b.applied[k].omega_radps);
  }
  EXPECT_TRUE(Same(a.log_det_m, b.log_det_m));
  EXPECT_TRUE(Same(a.lambda2, b.lambda2));
  EXPECT_TRUE(Same(a.beta, b.beta));
  EXPECT_TRUE(Same(a.min_pair_distance_m, b.min_pair_distance_m));
}

class RunFileRoundTrip : public ::testing::TestWithParam<std::string> {};

TEST_P(RunFileRoundTrip, RowsReadBackExactlyAndExportAsTheSameCsv) {
  const fs::path dir = testing::TestDir("run_file_" + GetParam());
  const std::string yaml = ShortYaml(GetParam(), "4");
  const Scenario scenario = LoadScenarioText(yaml, GetParam());
  std::vector<sim::TickRecord> records;
  sim::RunReference(scenario, [&](const sim::TickRecord& r) { records.push_back(r); });

  {
    RunFileWriter w(dir / "run.mcap", scenario);
    const swarm_msg_ScenarioDoc doc{const_cast<char*>(scenario.name.c_str()),
                                    const_cast<char*>(yaml.c_str())};
    w.ScenarioDoc(doc, 1000, 0);
    std::int64_t t = 2000;
    for (const sim::TickRecord& r : records) w.Row(r, t++);
    w.Close();
  }
  sim::CsvLogWriter direct(dir / "direct.csv", scenario);
  for (const sim::TickRecord& r : records) direct.Write(r);
  direct.Close();

  const RunFile run = ReadRunFile(dir / "run.mcap");
  EXPECT_EQ(run.scenario_yaml, yaml);
  ASSERT_EQ(run.rows.size(), records.size());
  for (const RobotSpec& r : scenario.robots) {
    EXPECT_NE(std::find(run.robot_ids.begin(), run.robot_ids.end(), r.id), run.robot_ids.end());
  }
  for (std::size_t i = 0; i < records.size(); ++i) ExpectSameRecord(run.rows[i], records[i]);

  WriteLogCsv(dir / "run.mcap", dir / "exported.csv");
  EXPECT_EQ(testing::ReadText(dir / "exported.csv"), testing::ReadText(dir / "direct.csv"));
  fs::remove_all(dir);
}

// Unicycles with a scripted robot, single integrators, and goals that split the network.
INSTANTIATE_TEST_SUITE_P(Shipped, RunFileRoundTrip,
                         ::testing::Values("experiment1", "experiment4", "disconnected_goals"),
                         [](const auto& info) { return info.param; });

TEST(RunFileTopics, NonFiniteValuesAreStringsAndReadBack) {
  const double inf = std::numeric_limits<double>::infinity();
  sim::TickRecord r;
  r.tick = 3;
  r.t_s = 0.03;
  r.poses = {Pose2{1.5, -2.25, 0.1}};
  r.applied = {Command{0.0, 0.0, 0.3, -0.2}};
  r.log_det_m = -inf;
  r.lambda2 = 0.0;
  r.beta = std::numeric_limits<double>::quiet_NaN();
  r.min_pair_distance_m = inf;
  Scenario s;
  s.robots = {RobotSpec{7, {}, {}, {}}};
  const std::string text = LogRowJson(r, s);
  const nlohmann::json j = nlohmann::json::parse(text);  // valid JSON despite the infinities
  EXPECT_EQ(j["log_det_m"], "-inf");
  EXPECT_EQ(j["det_m"], 0.0);
  EXPECT_EQ(j["beta"], "nan");
  EXPECT_EQ(j["min_pair_distance_m"], "inf");
  EXPECT_EQ(j["robots"][0]["id"], 7);
  const LogRow back = ParseLogRow(text);
  EXPECT_EQ(back.ids, std::vector<int>{7});
  ExpectSameRecord(back.record, r);
}

TEST(RunFileTopics, WireSamplesKeepEveryField) {
  swarm_msg_RobotPose poses[2] = {
      {1, 0.5, -0.25, 3.0, true},
      {2, std::numeric_limits<double>::quiet_NaN(), 1e-300, -0.0, false}};
  swarm_msg_PoseFrame frame{};
  frame.tick = 42;
  frame.stamp_ns = -5;
  frame.poses._buffer = poses;
  frame.poses._length = frame.poses._maximum = 2;
  const nlohmann::json p = nlohmann::json::parse(PoseFrameJson(frame));
  EXPECT_EQ(p["tick"], 42);
  EXPECT_EQ(p["stamp_ns"], -5);
  EXPECT_EQ(p["poses"][0]["theta_rad"], 3.0);
  EXPECT_EQ(p["poses"][1]["x_m"], "nan");
  EXPECT_EQ(p["poses"][1]["y_m"].get<double>(), 1e-300);
  EXPECT_EQ(p["poses"][1]["valid"], false);

  swarm_msg_EdgeFactor edges[1] = {{1, 2, 0.75}};
  swarm_msg_Connectivity c{};
  c.tick = 9;
  c.connected = true;
  c.log_det_m = 2.5;
  c.lambda2 = 0.125;
  c.beta = -1.5;
  c.log_det_scale = -1.0;
  c.step = {0.5, 0.25, 2, 1, false};
  c.edges._buffer = edges;
  c.edges._length = c.edges._maximum = 1;
  const nlohmann::json cj = nlohmann::json::parse(ConnectivityJson(c));
  EXPECT_EQ(cj["edges"][0]["resistance"], 0.75);
  EXPECT_EQ(cj["lambda2"], 0.125);
  EXPECT_EQ(cj["step"]["saturation"], 0.5);
  EXPECT_EQ(cj["step"]["guard"], 0.25);
  EXPECT_EQ(cj["step"]["shortenings"], 2);
  EXPECT_EQ(cj["step"]["connectivity_shortenings"], 1);
  EXPECT_EQ(cj["step"]["feasible"], false);

  const nlohmann::json cmd =
      nlohmann::json::parse(CommandJson(swarm_msg_Command{3, 8, 0.1, 0.2, 0.3, 0.4}));
  EXPECT_EQ(cmd["robot_id"], 3);
  EXPECT_EQ(cmd["omega_radps"], 0.4);
  std::string yaml = "name: \"x\"\n\ttab";
  std::string name = "n";
  const nlohmann::json doc =
      nlohmann::json::parse(ScenarioDocJson(swarm_msg_ScenarioDoc{name.data(), yaml.data()}));
  EXPECT_EQ(doc["yaml"], yaml);  // quotes and control characters escaped
  for (const JsonSchema* schema : {&PoseFrameSchema(), &ConnectivitySchema(), &CommandSchema(),
                                   &ScenarioDocSchema(), &RunControlSchema(), &LogRowSchema()}) {
    const nlohmann::json sj = nlohmann::json::parse(schema->text);
    EXPECT_EQ(sj["title"], schema->name);
    EXPECT_EQ(sj["type"], "object");
  }
}

TEST(RunFileErrors, NamesTheFileAndTheProblem) {
  const fs::path dir = testing::TestDir("run_file_errors");
  {
    McapWriter w(dir / "other.mcap");
    w.AddChannel(0, "/x", "json");
    w.Close();
  }
  try {
    ReadRunFile(dir / "other.mcap");
    FAIL() << "no error";
  } catch (const RunFileError& e) {
    EXPECT_NE(std::string(e.what()).find("no 'swarm/log' channel"), std::string::npos) << e.what();
  }
  {
    McapWriter w(dir / "bad_row.mcap");
    const std::uint16_t ch = w.AddChannel(0, kLogTopic, "json");
    w.WriteMessage(ch, 1, 1, R"({"tick": 0, "t_s": 0, "robots": []})");
    w.WriteMessage(ch, 2, 2, R"({"tick": 1, "t_s": "soon"})");
    w.Close();
  }
  try {
    ReadRunFile(dir / "bad_row.mcap");
    FAIL() << "no error";
  } catch (const RunFileError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("bad_row.mcap: swarm/log message 0"), std::string::npos) << what;
  }
  fs::remove_all(dir);
}

}  // namespace
}  // namespace swarm::runlog
