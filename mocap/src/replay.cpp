#include "swarm/mocap/replay.hpp"

#include <algorithm>
#include <charconv>
#include <chrono>
#include <cmath>
#include <fstream>
#include <optional>
#include <set>
#include <sstream>
#include <thread>

#include "swarm/runlog/mcap.hpp"
#include "swarm/runlog/run_file.hpp"

namespace swarm::mocap {
namespace {

constexpr const char* kFields[5] = {"x", "y", "theta", "v", "omega"};
constexpr const char* kDiagnostics[5] = {"det_m", "log_det_m", "lambda2", "beta",
                                         "min_pair_distance"};

std::vector<std::string_view> Split(std::string_view line) {
  std::vector<std::string_view> cells;
  std::size_t start = 0;
  for (;;) {
    const std::size_t comma = line.find(',', start);
    if (comma == std::string_view::npos) {
      cells.push_back(line.substr(start));
      return cells;
    }
    cells.push_back(line.substr(start, comma - start));
    start = comma + 1;
  }
}

std::string Shown(std::string_view cell) {
  std::string s(cell);
  if (s.size() > 40) s = s.substr(0, 37) + "...";
  return "'" + s + "'";
}

[[noreturn]] void Fail(const std::string& file, int line, const std::string& what,
                       const std::string& problem) {
  std::string out = file;
  if (line > 0) out += ":" + std::to_string(line);
  out += ": ";
  if (!what.empty()) out += what + ": ";
  throw ReplayLogError(out + problem);
}

/// A robot id from "FIELD_ID"; nullopt when the name is not of that shape.
std::optional<int> IdOf(std::string_view name, std::string_view field) {
  if (name.size() <= field.size() + 1 || name.substr(0, field.size()) != field ||
      name[field.size()] != '_') {
    return std::nullopt;
  }
  const std::string_view digits = name.substr(field.size() + 1);
  int id = 0;
  const auto [end, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), id);
  if (ec != std::errc() || end != digits.data() + digits.size()) return std::nullopt;
  return id;
}

bool ParseDouble(std::string_view cell, double& out) {
  if (cell.empty()) return false;
  const char* first = cell.data();
  if (*first == '+') ++first;  // from_chars takes no '+'
  const auto [end, ec] = std::from_chars(first, cell.data() + cell.size(), out);
  return ec == std::errc() && end == cell.data() + cell.size();
}

}  // namespace

ReplayLog ParseReplayLog(std::string_view text, const std::string& file) {
  // Lines, CR stripped; a final newline ends the last line, it does not start an empty one.
  std::vector<std::string_view> lines;
  for (std::size_t start = 0; start < text.size();) {
    std::size_t nl = text.find('\n', start);
    if (nl == std::string_view::npos) nl = text.size();
    std::string_view line = text.substr(start, nl - start);
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    lines.push_back(line);
    start = nl + 1;
  }
  if (lines.empty()) Fail(file, 0, "", "empty file (no header line)");

  // Header.
  const std::vector<std::string_view> header = Split(lines[0]);
  auto header_fail = [&](std::size_t col, const std::string& problem) {
    const std::string name = col < header.size() ? Shown(header[col]) : "(missing)";
    Fail(file, 1, "header column " + std::to_string(col + 1) + " " + name, problem);
  };
  if (header.size() < 2 || header[0] != "t") header_fail(0, "expected 't' (recorder log format)");
  if (header[1] != "tick") header_fail(1, "expected 'tick'");
  const std::size_t robot_cells = header.size() >= 7 ? header.size() - 7 : 0;
  if (header.size() < 12 || robot_cells % 5 != 0) {
    Fail(file, 1, "header",
         std::to_string(header.size()) +
             " columns: expected t,tick, five per robot (x_ID,y_ID,theta_ID,v_ID,omega_ID) and "
             "det_m,log_det_m,lambda2,beta,min_pair_distance");
  }
  ReplayLog log;
  std::set<int> seen;
  for (std::size_t r = 0; r < robot_cells / 5; ++r) {
    const std::size_t base = 2 + 5 * r;
    const auto id = IdOf(header[base], "x");
    if (!id) header_fail(base, "expected x_ID (ID an integer robot id)");
    for (int f = 1; f < 5; ++f) {
      const auto other = IdOf(header[base + f], kFields[f]);
      if (!other || *other != *id) {
        header_fail(base + f, std::string("expected ") + kFields[f] + "_" + std::to_string(*id));
      }
    }
    if (!seen.insert(*id).second) header_fail(base, "robot " + std::to_string(*id) + " twice");
    log.robot_ids.push_back(*id);
  }
  for (int d = 0; d < 5; ++d) {
    const std::size_t col = 2 + robot_cells + d;
    if (header[col] != kDiagnostics[d])
      header_fail(col, std::string("expected ") + kDiagnostics[d]);
  }

  // Rows.
  std::size_t last = lines.size();
  const std::size_t n = log.robot_ids.size();
  for (std::size_t i = 1; i < last; ++i) {
    const int line_no = static_cast<int>(i + 1);
    const std::vector<std::string_view> cells = Split(lines[i]);
    if (cells.size() != header.size()) {
      Fail(file, line_no, "",
           "ragged row: " + std::to_string(cells.size()) + " cells, the header has " +
               std::to_string(header.size()));
    }
    std::vector<double> values(cells.size());
    for (std::size_t c = 0; c < cells.size(); ++c) {
      const std::string what = "column " + std::string(header[c]) + " = " + Shown(cells[c]);
      if (!ParseDouble(cells[c], values[c])) Fail(file, line_no, what, "not a number");
      // t, tick and the poses must be finite; v, omega and the diagnostics may be inf/nan.
      const bool pose_cell = c >= 2 && c < 2 + 5 * n && (c - 2) % 5 < 3;
      if ((c < 2 || pose_cell) && !std::isfinite(values[c])) {
        Fail(file, line_no, what, "not a finite number");
      }
    }
    ReplayRow row;
    row.line = line_no;
    row.t_s = values[0];
    const std::string tick_what = "column tick = " + Shown(cells[1]);
    std::uint64_t tick = 0;
    const auto [end, ec] =
        std::from_chars(cells[1].data(), cells[1].data() + cells[1].size(), tick);
    if (ec != std::errc() || end != cells[1].data() + cells[1].size()) {
      Fail(file, line_no, tick_what, "not a non-negative integer");
    }
    row.tick = tick;
    if (!log.rows.empty()) {
      const ReplayRow& prev = log.rows.back();
      if (row.tick <= prev.tick) {
        Fail(file, line_no, tick_what,
             "not after the previous row's tick " + std::to_string(prev.tick));
      }
      if (row.t_s < prev.t_s) {
        Fail(file, line_no, "column t = " + Shown(cells[0]), "earlier than the previous row's t");
      }
    }
    row.poses.resize(n);
    for (std::size_t r = 0; r < n; ++r) {
      row.poses[r] = Pose2{values[2 + 5 * r], values[3 + 5 * r], values[4 + 5 * r]};
    }
    log.rows.push_back(std::move(row));
  }
  if (log.rows.empty()) Fail(file, 0, "", "no rows after the header: nothing to replay");
  return log;
}

namespace {

/// A run.mcap's swarm/log rows (runlog/run_file.hpp), checked as log.csv rows are.
ReplayLog ReplayLogFromMcap(const std::string& path) {
  runlog::RunFile run;
  try {
    run = runlog::ReadRunFile(path);
  } catch (const std::runtime_error& e) {  // McapError, RunFileError
    throw ReplayLogError(e.what());
  }
  ReplayLog log;
  log.robot_ids = run.robot_ids;
  for (std::size_t i = 0; i < run.rows.size(); ++i) {
    const sim::TickRecord& r = run.rows[i];
    const int row_no = static_cast<int>(i + 1);
    const std::string what = std::string(runlog::kLogTopic) + " row " + std::to_string(row_no) +
                             " (tick " + std::to_string(r.tick) + ")";
    if (r.tick < 0) Fail(path, 0, what, "negative tick");
    if (!log.rows.empty() && static_cast<std::uint64_t>(r.tick) <= log.rows.back().tick) {
      Fail(path, 0, what, "not after the previous row's tick");
    }
    if (!log.rows.empty() && r.t_s < log.rows.back().t_s)
      Fail(path, 0, what, "earlier than the previous row");
    for (const Pose2& p : r.poses) {
      if (!std::isfinite(p.x_m) || !std::isfinite(p.y_m) || !std::isfinite(p.theta_rad)) {
        Fail(path, 0, what, "a pose that is not finite");
      }
    }
    log.rows.push_back(ReplayRow{r.t_s, static_cast<std::uint64_t>(r.tick), r.poses, row_no});
  }
  return log;
}

}  // namespace

ReplayLog LoadReplayLogFile(const std::string& path) {
  if (runlog::LooksLikeMcap(path)) return ReplayLogFromMcap(path);
  std::ifstream in(path, std::ios::binary);
  if (!in) Fail(path, 0, "", "cannot open the log file");
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) Fail(path, 0, "", "cannot read the log file");
  return ParseReplayLog(text.str(), path);
}

msg::PoseFrame ReplayFrame(const ReplayLog& log, const ReplayRow& row) {
  msg::PoseFrame frame;
  frame.tick = row.tick;
  frame.stamp_ns = std::llround(row.t_s * 1e9);
  frame.poses.reserve(log.robot_ids.size());
  for (std::size_t r = 0; r < log.robot_ids.size(); ++r) {
    const Pose2& p = row.poses[r];
    frame.poses.push_back(swarm_msg_RobotPose{log.robot_ids[r], p.x_m, p.y_m, p.theta_rad, true});
  }
  return frame;
}

std::size_t PlayReplay(const ReplayLog& log, double speed,
                       const std::function<void(const msg::PoseFrame&)>& publish,
                       const std::function<bool()>& stop) {
  if (!(speed > 0.0) || !std::isfinite(speed))
    throw std::invalid_argument("replay speed must be > 0");
  using Clock = std::chrono::steady_clock;
  const auto start = Clock::now();
  const double t0 = log.rows.empty() ? 0.0 : log.rows.front().t_s;
  std::size_t published = 0;
  for (const ReplayRow& row : log.rows) {
    const auto due = start + std::chrono::duration_cast<Clock::duration>(
                                 std::chrono::duration<double>((row.t_s - t0) / speed));
    for (;;) {
      if (stop()) return published;
      const auto now = Clock::now();
      if (now >= due) break;
      std::this_thread::sleep_for(
          std::min<Clock::duration>(due - now, std::chrono::milliseconds(50)));
    }
    publish(ReplayFrame(log, row));
    ++published;
  }
  return published;
}

}  // namespace swarm::mocap
