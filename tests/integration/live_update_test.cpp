// `swarm set` against a lockstep `swarm run` of experiment 2 (four unicycles, 60 s): the robots
// reach the paper's square, then a bigger square and then a line, both queued before the run,
// with connectivity kept at every tick; bad updates are refused with their reason and change
// nothing; the run's record (summary.json, updates.yaml) has the two updates, and `swarm sim` of
// the scenario with updates.yaml appended writes the same log.csv byte for byte, so every
// process switched at the tick the coordinator gave. DDS domain 87.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "support/child.hpp"
#include "support/files.hpp"
#include "support/process.hpp"
#include "support/run_log.hpp"
#include "swarm/core/schedule.hpp"
#include "swarm/runlog/mcap.hpp"
#include "swarm/runlog/run_file.hpp"
#include "swarm/scenario/load.hpp"

namespace swarm {
namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;
using testing::Child;
using testing::Program;

constexpr int kDomain = 87;
constexpr std::int64_t kSquareTick = 2500;  // 25 s: the paper's square is reached by 20 s
constexpr std::int64_t kLineTick = 4000;    // 40 s

TEST(LiveUpdate, FormationsQueuedForALockstepRunAreReachedAtTheirTicksAndReplayBySwarmSim) {
  const fs::path dir = fs::temp_directory_path() / ("swarm_live_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const fs::path scenario = testing::ShortScenario(dir, "experiment2", 60.0);

  // Every request is queued before the run (latched until a coordinator answers), one after the
  // other: the coordinator answers them in that order before it says it is ready, so each gets
  // the tick it asked for however fast the lockstep run goes (6000 ticks take about 2 s).
  struct Queued {
    fs::path log;
    std::unique_ptr<Child> child;
  };
  const auto queue = [&](const std::string& name, std::vector<std::string> args) {
    Queued q{dir / ("set-" + name + ".log"), nullptr};
    args.insert(args.begin(),
                {Program("swarm"), "set", "--domain", std::to_string(kDomain), "--timeout", "120"});
    q.child = std::make_unique<Child>("swarm set " + name, args, q.log);
    EXPECT_TRUE(testing::WaitForText(q.log, "swarm set: request ", 60s))
        << testing::ReadText(q.log);
    return q;
  };
  // A bigger square, from a file, with a lower alpha_bar: its D is below the paper's 1, and by
  // Remark 1 only a goal with D >= alpha_bar is reached exactly (sides < rho2 keep it connected).
  const fs::path square = dir / "square.yaml";
  std::ofstream(square) << "formation: {kind: square, side: 1.7}\ngains: {alpha_bar: 0.05}\n";
  Queued first =
      queue("square", {"--at-tick", std::to_string(kSquareTick), "goals", square.string()});
  // Refused: radii out of order, an unknown robot. Nothing changes (checked by the replay).
  Queued radii = queue("radii", {"gains", "rho1=3"});
  const fs::path unknown = dir / "unknown.yaml";
  std::ofstream(unknown) << "goals:\n  - {id: 9, goal: [0.0, 0.0]}\n";
  Queued id = queue("unknown", {"goals", unknown.string()});
  // A line, through the command's own flags.
  Queued line = queue("line", {"--at-tick", std::to_string(kLineTick), "goals", "--formation",
                               "line", "--spacing", "1.0"});

  Child run("swarm run",
            {Program("swarm"), "run", scenario.string(), "--out", (dir / "out").string(),
             "--lockstep", "--domain", std::to_string(kDomain)},
            dir / "run.log");
  const auto verdict = [](Queued& q, int code, const std::string& text) {
    EXPECT_EQ(testing::WaitExit(*q.child, 180s), code) << testing::ReadText(q.log);
    EXPECT_NE(testing::ReadText(q.log).find(text), std::string::npos) << testing::ReadText(q.log);
  };
  verdict(first, 0, "accepted as update 1: applies from tick " + std::to_string(kSquareTick));
  verdict(radii, 2,
          "refused by the coordinator: swarm set gains:1:15: gains.rho1 = 3: must be smaller "
          "than rho2 (2.3)");
  verdict(id, 2, unknown.string() + ":2:10: goals[0].id = 9: no robot has this id");
  verdict(line, 0, "accepted as update 2: applies from tick " + std::to_string(kLineTick));

  ASSERT_EQ(testing::WaitExit(run, 300s), 0) << testing::ReadText(dir / "run.log");
  const fs::path out = dir / "out";
  const auto summary = nlohmann::json::parse(testing::ReadText(out / "summary.json"));
  ASSERT_EQ(summary["updates"].size(), 2u) << summary.dump(2);
  EXPECT_EQ(summary["updates"][0]["tick"], kSquareTick);
  EXPECT_EQ(summary["updates"][1]["tick"], kLineTick);
  EXPECT_EQ(summary["disconnected_ticks"], 0);
  EXPECT_EQ(summary["collisions"], 0);
  EXPECT_LT(summary["max_final_goal_error"].get<double>(), 1e-6) << "the line";

  // Each formation is reached before the next is commanded, and lambda2 > 0 at every tick.
  const fs::path replay = dir / "replay.yaml";
  std::ofstream(replay) << testing::ReadText(scenario) << testing::ReadText(out / "updates.yaml");
  LiveScenario live(LoadScenarioFile(replay.string()));
  const testing::CsvLog log = testing::ReadCsvLog((out / "log.csv").string());
  ASSERT_EQ(log.rows.size(), 6001u);
  for (std::int64_t tick : {kSquareTick - 1, kLineTick - 1, std::int64_t{6000}}) {
    const Scenario& s = live.Advance(tick);
    for (const RobotSpec& r : s.robots) {
      const std::string rid = std::to_string(r.id);
      const auto& row = log.rows[static_cast<std::size_t>(tick)];
      EXPECT_LT(std::hypot(row[log.Column("x_" + rid)] - r.goal_m->x(),
                           row[log.Column("y_" + rid)] - r.goal_m->y()),
                1e-3)
          << "robot " << rid << " at tick " << tick;
    }
  }
  ASSERT_EQ(live.applied().size(), 2u) << "updates.yaml replays both updates";
  double min_lambda2 = INFINITY;
  for (const auto& row : log.rows) min_lambda2 = std::min(min_lambda2, row[log.Column("lambda2")]);
  EXPECT_GT(min_lambda2, 0.01);
  RecordProperty("min_lambda2", std::to_string(min_lambda2));

  // run.mcap carries the same updates as an attachment.
  std::string attached;
  const runlog::McapReader mcap(out / "run.mcap");
  for (const runlog::McapAttachment& a : mcap.attachments()) {
    if (a.name == runlog::kUpdatesAttachment) attached = a.data;
  }
  EXPECT_EQ(attached, testing::ReadText(out / "updates.yaml"));

  // swarm sim with the recorded updates as the scenario's schedule: the same log, byte for byte.
  const auto sim = testing::RunCommand(Program("swarm") + " sim " + replay.string() + " --out " +
                                       (dir / "sim").string());
  ASSERT_EQ(sim.exit_code, 0) << sim.output;
  EXPECT_TRUE(testing::ReadText(dir / "sim" / "log.csv") == testing::ReadText(out / "log.csv"))
      << "the lockstep run's log.csv differs from swarm sim's with the recorded schedule";
  fs::remove_all(dir);
}

}  // namespace
}  // namespace swarm
