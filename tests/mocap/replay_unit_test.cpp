// The replay source's pure parts: reading a recorded log.csv (every bad case names the file,
// line and column), the frames of its rows and the playback schedule.
#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <fstream>

#include "swarm/mocap/replay.hpp"

namespace swarm::mocap {
namespace {

const std::string kHeader =
    "t,tick,x_1,y_1,theta_1,v_1,omega_1,x_7,y_7,theta_7,v_7,omega_7,"
    "det_m,log_det_m,lambda2,beta,min_pair_distance\n";
const std::string kRow0 =
    "0,0,-1,-0.80000000000000004,0.59999999999999998,0.5,0.1,1,2,3,0,0,"
    "0.5,-0.69314718055994529,0.2,1,1.5\n";
const std::string kRow1 = "0.01,1,-0.995,-0.797,0.601,0.5,0.1,1,2,3,0,0,0,-inf,nan,1,1.5\n";

/// The message of the ReplayLogError `text` throws ("" if none).
std::string ErrorOf(const std::string& text) {
  try {
    ParseReplayLog(text, "run/log.csv");
  } catch (const ReplayLogError& e) {
    return e.what();
  }
  return "";
}

TEST(ReplayLog, ReadsTheRecorderFormat) {
  const ReplayLog log = ParseReplayLog(kHeader + kRow0 + kRow1, "log.csv");
  EXPECT_EQ(log.robot_ids, (std::vector<int>{1, 7}));
  ASSERT_EQ(log.rows.size(), 2u);
  EXPECT_EQ(log.rows[0].tick, 0u);
  EXPECT_EQ(log.rows[1].tick, 1u);
  EXPECT_EQ(log.rows[1].line, 3);
  EXPECT_DOUBLE_EQ(log.rows[1].t_s, 0.01);
  ASSERT_EQ(log.rows[0].poses.size(), 2u);
  // 17 significant digits round-trip exactly.
  EXPECT_EQ(log.rows[0].poses[0].y_m, -0.8);
  EXPECT_EQ(log.rows[0].poses[0].theta_rad, 0.6);
  EXPECT_EQ(log.rows[0].poses[1].x_m, 1.0);
  EXPECT_EQ(log.rows[0].poses[1].theta_rad, 3.0);
  EXPECT_DOUBLE_EQ(log.Span(), 0.01);
}

TEST(ReplayLog, AcceptsCrlfNoFinalNewlineAndNonFiniteDiagnostics) {
  std::string text = kHeader + kRow0 + kRow1;
  text.pop_back();  // no final newline
  EXPECT_EQ(ParseReplayLog(text, "a").rows.size(), 2u);
  std::string crlf;
  for (char c : kHeader + kRow0 + kRow1) {
    if (c == '\n') crlf += '\r';
    crlf += c;
  }
  EXPECT_EQ(ParseReplayLog(crlf, "a").rows.size(), 2u);
}

TEST(ReplayLog, FrameHasTheRowsTickStampAndPosesByColumnId) {
  const ReplayLog log = ParseReplayLog(kHeader + kRow0 + kRow1, "log.csv");
  const msg::PoseFrame f = ReplayFrame(log, log.rows[1]);
  EXPECT_EQ(f.tick, 1u);
  EXPECT_EQ(f.stamp_ns, 10'000'000);
  ASSERT_EQ(f.poses.size(), 2u);
  EXPECT_EQ(f.poses[0].id, 1);
  EXPECT_EQ(f.poses[1].id, 7);
  EXPECT_EQ(f.poses[0].x_m, -0.995);
  EXPECT_EQ(f.poses[0].y_m, -0.797);
  EXPECT_EQ(f.poses[0].theta_rad, 0.601);
  EXPECT_TRUE(f.poses[0].valid);
  EXPECT_TRUE(f.poses[1].valid);
}

TEST(ReplayLog, BadHeadersNameTheColumn) {
  EXPECT_EQ(ErrorOf(""), "run/log.csv: empty file (no header line)");
  EXPECT_EQ(ErrorOf("time,tick\n"),
            "run/log.csv:1: header column 1 'time': expected 't' (recorder log format)");
  EXPECT_NE(ErrorOf("t,tick,x_1,y_1\n").find("run/log.csv:1: header: 4 columns"),
            std::string::npos);
  std::string h = kHeader;
  h.replace(h.find("y_7"), 3, "y_8");
  EXPECT_EQ(ErrorOf(h + kRow0), "run/log.csv:1: header column 9 'y_8': expected y_7");
  h = kHeader;
  h.replace(h.find("x_1"), 3, "x_a");
  EXPECT_EQ(ErrorOf(h + kRow0),
            "run/log.csv:1: header column 3 'x_a': expected x_ID (ID an integer robot id)");
  h = kHeader;
  h.replace(h.find("x_7,y_7,theta_7,v_7,omega_7"), 27, "x_1,y_1,theta_1,v_1,omega_1");
  EXPECT_EQ(ErrorOf(h + kRow0), "run/log.csv:1: header column 8 'x_1': robot 1 twice");
  h = kHeader;
  h.replace(h.find("lambda2"), 7, "lambda3");
  EXPECT_EQ(ErrorOf(h + kRow0), "run/log.csv:1: header column 15 'lambda3': expected lambda2");
}

TEST(ReplayLog, BadRowsNameLineAndColumn) {
  EXPECT_EQ(ErrorOf(kHeader), "run/log.csv: no rows after the header: nothing to replay");
  std::string r = kRow1;
  r.replace(r.find("-0.797"), 6, "abc");
  EXPECT_EQ(ErrorOf(kHeader + kRow0 + r), "run/log.csv:3: column y_1 = 'abc': not a number");
  r = kRow1;
  r.replace(r.find("-0.797"), 6, "");
  EXPECT_EQ(ErrorOf(kHeader + kRow0 + r), "run/log.csv:3: column y_1 = '': not a number");
  r = kRow1;
  r.replace(r.find("-0.797"), 6, "1.5x");
  EXPECT_EQ(ErrorOf(kHeader + kRow0 + r), "run/log.csv:3: column y_1 = '1.5x': not a number");
  r = kRow1;
  r.replace(r.find("0.601"), 5, "nan");
  EXPECT_EQ(ErrorOf(kHeader + kRow0 + r),
            "run/log.csv:3: column theta_1 = 'nan': not a finite number");
  EXPECT_EQ(ErrorOf(kHeader + kRow0 + "0.01,1,2\n"),
            "run/log.csv:3: ragged row: 3 cells, the header has 17");
  EXPECT_EQ(ErrorOf(kHeader + kRow0 + "\n" + kRow1),
            "run/log.csv:3: ragged row: 1 cells, the header has 17");
  r = kRow1;
  r.pop_back();
  EXPECT_EQ(ErrorOf(kHeader + kRow0 + r + ",9\n"),
            "run/log.csv:3: ragged row: 18 cells, the header has 17");
  r = kRow1;
  r.replace(r.find(",1,"), 3, ",1.5,");
  EXPECT_EQ(ErrorOf(kHeader + kRow0 + r),
            "run/log.csv:3: column tick = '1.5': not a non-negative integer");
  r = kRow1;
  r.replace(r.find(",1,"), 3, ",0,");
  EXPECT_EQ(ErrorOf(kHeader + kRow0 + r),
            "run/log.csv:3: column tick = '0': not after the previous row's tick 0");
  r = kRow1;
  r.replace(0, 4, "-1.0");
  EXPECT_EQ(ErrorOf(kHeader + kRow0 + r),
            "run/log.csv:3: column t = '-1.0': earlier than the previous row's t");
}

TEST(ReplayLog, MissingFileIsNamed) {
  try {
    LoadReplayLogFile("/nonexistent/dir/log.csv");
    FAIL() << "no error";
  } catch (const ReplayLogError& e) {
    EXPECT_EQ(std::string(e.what()), "/nonexistent/dir/log.csv: cannot open the log file");
  }
  const auto path = std::filesystem::temp_directory_path() /
                    ("swarm_replay_unit_" + std::to_string(::getpid()) + ".csv");
  std::ofstream(path) << kHeader << kRow0 << kRow1;
  EXPECT_EQ(LoadReplayLogFile(path.string()).rows.size(), 2u);
  std::filesystem::remove(path);
}

TEST(PlayReplay, PublishesEveryRowAtRecordedTimeOverSpeed) {
  std::string text = kHeader;
  for (int k = 0; k < 21; ++k) {  // 0.2 s recorded at 100 Hz
    std::string row = kRow0;
    row.replace(0, 4, std::to_string(k * 0.01) + "," + std::to_string(k) + ",");
    text += row;
  }
  const ReplayLog log = ParseReplayLog(text, "log.csv");
  ASSERT_EQ(log.rows.size(), 21u);
  std::vector<std::uint64_t> ticks;
  std::vector<double> at;
  const auto start = std::chrono::steady_clock::now();
  const std::size_t n = PlayReplay(
      log, 2.0,
      [&](const msg::PoseFrame& f) {
        ticks.push_back(f.tick);
        at.push_back(
            std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
      },
      [] { return false; });
  EXPECT_EQ(n, 21u);
  ASSERT_EQ(ticks.size(), 21u);
  for (std::size_t k = 0; k < ticks.size(); ++k) {
    EXPECT_EQ(ticks[k], k);
    EXPECT_GE(at[k], k * 0.005 - 1e-4);  // never early
  }

  // A stop ends it early.
  int published = 0;
  EXPECT_LT(
      PlayReplay(
          log, 1.0, [&](const msg::PoseFrame&) { ++published; }, [&] { return published >= 3; }),
      21u);
  EXPECT_EQ(published, 3);
  EXPECT_THROW(PlayReplay(
                   log, 0.0, [](const msg::PoseFrame&) {}, [] { return false; }),
               std::invalid_argument);
}

}  // namespace
}  // namespace swarm::mocap
