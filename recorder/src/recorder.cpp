#include "recorder.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>

#include "swarm/msg/messages.hpp"
#include "swarm/runtime/clock.hpp"
#include "swarm/runtime/exit_codes.hpp"
#include "swarm/runtime/topics.hpp"
#include "swarm/runtime/wire.hpp"
#include "swarm/scenario/load.hpp"

namespace swarm::recorder {

namespace t = runtime::topics;

namespace {

/// Deep enough that the recorder never loses a sample between two drains.
constexpr int32_t kDeepHistory = 1000;
constexpr auto kWaitTimeout = std::chrono::milliseconds(10);

/// run.mcap's publish time: the writer's DDS source timestamp (ns since the epoch).
std::int64_t SourceNs(const dds_sample_info_t& info) { return info.source_timestamp; }

}  // namespace

// ---------------------------------------------------------------------------------------------
RowAssembler::RowAssembler(const Scenario& scenario, std::uint64_t command_timeout_ticks,
                           bool strict)
    : live_(scenario),
      commands_(scenario.robots.size()),
      command_timeout_ticks_(command_timeout_ticks),
      strict_(strict),
      last_used_(scenario.robots.size()) {}

void RowAssembler::AddFrame(std::uint64_t tick, const std::vector<Pose2>& poses) {
  if (last_row_ && tick <= *last_row_) {
    ++late_frames_;
    return;
  }
  frames_[tick] = poses;
}

void RowAssembler::AddConnectivity(std::uint64_t tick, runtime::ConnectivityReading reading) {
  if (last_row_ && tick <= *last_row_) return;
  connectivity_[tick] = std::move(reading);
}

void RowAssembler::AddCommand(int index, std::uint64_t tick, const Command& command) {
  if (last_row_ && tick <= *last_row_) return;  // its row is written (counted as late there)
  commands_[index][tick] = command;
}

bool RowAssembler::Complete(std::uint64_t k) const {
  if (!frames_.contains(k) || !connectivity_.contains(k)) return false;
  const Scenario& scenario = live_.current();
  for (std::size_t i = 0; i < scenario.robots.size(); ++i) {
    if (scenario.robots[i].script) continue;
    if (!commands_[i].contains(k)) return false;
  }
  return true;
}

sim::TickRecord RowAssembler::MakeRow(std::uint64_t k) {
  // The goals and gains of tick k, as the coordinator and the agents computed it.
  const Scenario& scenario = live_.Advance(static_cast<std::int64_t>(k));
  auto frame = frames_.find(k);
  std::vector<Pose2> poses = std::move(frame->second);
  frames_.erase(frame);
  const Positions x = PositionsOf(poses);

  bool incomplete = false;
  ConnectivityTerms terms;
  StepScale step;
  if (auto c = connectivity_.find(k); c != connectivity_.end()) {
    terms = std::move(c->second.terms);
    step = c->second.step;
  } else {
    // Same functions and input as the coordinator, so the same log D, beta and step factor.
    terms = ComputeConnectivityTerms(x, scenario.controller);
    step = ComputeStepScale(scenario, poses, terms);
    ++missing_connectivity_;
    incomplete = true;
  }
  connectivity_.erase(connectivity_.begin(), connectivity_.upper_bound(k));

  const int n = static_cast<int>(scenario.robots.size());
  sim::TickRecord record;
  record.tick = static_cast<std::int64_t>(k);
  record.t_s = static_cast<double>(k) * scenario.TickPeriod();
  record.applied.reserve(n);
  for (int i = 0; i < n; ++i) {
    Command raw{};
    if (scenario.robots[i].script) {
      raw = RobotCommand(scenario, i, poses, x, terms);
    } else {
      auto& held = commands_[i];
      const auto after = held.upper_bound(k);
      if (after != held.begin()) last_used_[i] = *std::prev(after);  // newest tick <= k
      if (!held.contains(k)) {
        ++late_commands_;
        incomplete = true;
      }
      // Like the world: no command (or none within the timeout) means the robot is stopped.
      if (last_used_[i] && k - last_used_[i]->first <= command_timeout_ticks_) {
        raw = last_used_[i]->second;
      }
      held.erase(held.begin(), after);
    }
    record.applied.push_back(ApplyActuatorLimits(raw, scenario.model, scenario.limits));
  }

  const sim::Diagnostics diag = sim::Diagnose(x, scenario.controller.bump, lambda2_state_);
  record.log_det_m = terms.log_det_m;
  record.beta = terms.beta;
  record.lambda2 = diag.lambda2;
  record.min_pair_distance_m = diag.min_pair_distance_m;
  record.step = step;
  record.poses = std::move(poses);
  last_row_ = k;
  if (incomplete) ++incomplete_rows_;
  return record;
}

// ---------------------------------------------------------------------------------------------
void TickGaps::Gap(std::uint64_t first, std::uint64_t last) {
  missing_ += static_cast<std::int64_t>(last - first + 1);
  if (ranges_.size() < kMaxRanges) ranges_.emplace_back(first, last);
}

void TickGaps::OnRow(std::uint64_t tick) {
  const std::uint64_t expected = last_row_ ? *last_row_ + 1 : 0;
  if (tick > expected) Gap(expected, tick - 1);
  last_row_ = tick;
}

void TickGaps::OnEnd(std::uint64_t last_tick) {
  const std::uint64_t expected = last_row_ ? *last_row_ + 1 : 0;
  if (last_tick >= expected) Gap(expected, last_tick);
}

std::string TickGaps::Describe() const {
  std::string out;
  for (const auto& [a, b] : ranges_) {
    if (!out.empty()) out += ", ";
    out += a == b ? std::to_string(a) : std::to_string(a) + "-" + std::to_string(b);
  }
  if (static_cast<std::int64_t>(ranges_.size()) == kMaxRanges) out += ", ...";
  return out;
}

// ---------------------------------------------------------------------------------------------
void CommandLag::OnFrame(std::uint64_t tick, std::int64_t written_ns) {
  frame_ns_.emplace(tick, written_ns);
  // Commands answer recent frames; 1000 ticks (10 s at 100 Hz) is far beyond any timeout.
  while (frame_ns_.size() > 1000) frame_ns_.erase(frame_ns_.begin());
}

void CommandLag::OnCommand(std::uint64_t tick, std::int64_t written_ns) {
  const auto it = frame_ns_.find(tick);
  if (it == frame_ns_.end()) return;
  lags_.Add(std::max<std::int64_t>(0, written_ns - it->second));
}

CommandLag::Stats CommandLag::Summarize() const {
  Stats s;
  s.count = lags_.count();
  if (s.count == 0) return s;
  const auto ms = [](std::int64_t ns) { return static_cast<double>(ns) / 1e6; };
  s.p50_ms = ms(lags_.Quantile(0.50));
  s.p90_ms = ms(lags_.Quantile(0.90));
  s.p99_ms = ms(lags_.Quantile(0.99));
  s.max_ms = ms(lags_.max());
  return s;
}

// ---------------------------------------------------------------------------------------------
Recorder::Recorder(runtime::Bus& bus, const Scenario& scenario, const RecorderOptions& options,
                   const runtime::StopSignals& stop, const runtime::PeerWatch* peers)
    : scenario_(scenario),
      ids_(scenario),
      options_(options),
      stop_(stop),
      controlled_(
          static_cast<std::uint32_t>(std::count_if(scenario.robots.begin(), scenario.robots.end(),
                                                   [](const RobotSpec& r) { return !r.script; }))),
      poses_(bus, scenario, kDeepHistory, options.lockstep, peers),
      connectivity_reader_(bus.connectivity(), t::ConnectivityQos(kDeepHistory)),
      command_reader_(bus.command(), t::EveryRobotCommandReaderQos()),
      command_origin_(command_reader_.handle()),
      run_end_(bus),
      scenario_reader_(bus.scenario(), t::LatchedQos()),
      ready_(bus, {runtime::kRoleRecorder, -1}),
      estop_(bus, "recorder"),
      updates_(bus, "recorder"),
      waitset_(bus.participant()),
      rows_(scenario,
            static_cast<std::uint64_t>(
                std::llround(options.command_timeout_s * scenario.tick_rate_hz)),
            options.lockstep),
      log_((std::filesystem::create_directories(options.out_dir), options.out_dir / "log.csv"),
           scenario),
      run_file_(options.out_dir / "run.mcap", scenario),
      summary_(rows_.live().current()),
      last_known_poses_(InitialState(scenario).poses) {
  // Not woken per sample (3.6-9.5 wake-ups a tick, on the CPUs the loop needs: docs/benchmarks.md,
  // "Issue 15"): real time takes everything once a tick (Run()); lockstep wakes once per frame,
  // which brings the commands of the tick before it (the world holds frame k + 1 until they are
  // all in, and waits for the recorder only kRecorderWindow ticks behind).
  if (options_.lockstep) waitset_.attach(poses_.reader());
  waitset_.attach(run_end_.reader());
  waitset_.attach(updates_.reader());
  waitset_.attach(stop_.guard());
}

void Recorder::LogMatches() {
  const std::uint32_t now[3] = {poses_.matched(), connectivity_reader_.matched_publications(),
                                command_reader_.matched_publications()};
  const char* names[3] = {"pose", "connectivity", "command"};
  for (int i = 0; i < 3; ++i) {
    if (now[i] != matched_[i]) spdlog::info("{} publications matched: {}", names[i], now[i]);
    matched_[i] = now[i];
  }
}

bool Recorder::Matched() const {
  // Every writer of the run, on the reader's side: the world, a coordinator, every agent.
  return matched_[0] > 0 && matched_[1] > 0 && matched_[2] >= controlled_;
}

void Recorder::TakeAll() {
  // Before the rows: an update due at tick k must be in before row k is assembled.
  updates_.Poll(rows_.live(),
                rows_.last_row_tick() ? static_cast<std::int64_t>(*rows_.last_row_tick()) + 1 : 0);
  const std::int64_t now_ns = runtime::MonotonicNs();
  const std::int64_t wall_ns = runtime::WallClockNs();
  std::uint64_t bad = 0;
  poses_.Take(now_ns, [&](runtime::FrameReading&& r, const swarm_msg_PoseFrame& w,
                          const dds_sample_info_t& info) {
    run_file_.Pose(w, wall_ns, SourceNs(info));
    ready_.Settle();
    if (!r.Complete()) {
      if (const auto n = incomplete_frames_.Count(now_ns)) {
        spdlog::warn(
            "{} incomplete frame(s) since the last warning (frame {}: {} non-finite or "
            "out of the arena, {} unknown id, {} invalid entries); missing robots keep "
            "their previous pose in the log",
            n, r.tick, r.dropped_nonfinite, r.dropped_unknown_id, r.marked_invalid);
      }
    }
    for (std::size_t k = 0; k < r.poses.size(); ++k)
      if (r.present[k]) last_known_poses_[k] = r.poses[k];
    rows_.AddFrame(r.tick, last_known_poses_);
    lag_.OnFrame(r.tick, SourceNs(info));
  });
  connectivity_reader_.take([&](const swarm_msg_Connectivity& w, const dds_sample_info_t& info) {
    run_file_.Connectivity(w, wall_ns, SourceNs(info));
    const msg::Connectivity sample = msg::FromWire(w);
    if (auto reading = runtime::ReadConnectivity(ids_, sample)) {
      rows_.AddConnectivity(sample.tick, std::move(*reading));
    } else {
      ++bad;
    }
  });
  command_reader_.take([&](const swarm_msg_Command& s, const dds_sample_info_t& info) {
    run_file_.Command(s, wall_ns, SourceNs(info));         // run.mcap keeps what arrived
    if (!command_origin_.Accept(s, info, now_ns)) return;  // logs itself
    const auto index = ids_(s.robot_id);
    const auto command = runtime::ReadCommand(s);
    if (!index || !command) {
      ++bad;
      return;
    }
    rows_.AddCommand(*index, s.tick, *command);
    lag_.OnCommand(s.tick, SourceNs(info));
  });
  scenario_reader_.take([&](const swarm_msg_ScenarioDoc& d, const dds_sample_info_t& info) {
    run_file_.ScenarioDoc(d, wall_ns, SourceNs(info));
  });
  const auto end =
      run_end_.Poll([&](const swarm_msg_RunControl& rc, const dds_sample_info_t& info) {
        run_file_.RunControl(rc, wall_ns, SourceNs(info));
      });
  if (estop_.Poll()) spdlog::info("emergency stop event after recorded tick {}", rows_written_ - 1);
  if (end && !end_) {
    end_ = end;
    spdlog::info("run {} at tick {}", end_->Describe(), end_->tick);
  }
  if (const auto n = bad_samples_.Count(now_ns, bad)) {
    spdlog::warn(
        "{} sample(s) dropped since the last warning (unknown ids or non-finite values; "
        "{} in total)",
        n, bad_samples_.total());
  }
}

void Recorder::Write(const sim::TickRecord& row) {
  log_.Write(row);
  run_file_.Row(row, runtime::WallClockNs());
  summary_.Add(row);
  gaps_.OnRow(static_cast<std::uint64_t>(row.tick));
  ++rows_written_;
  if (options_.lockstep) ready_.Progress(row.tick);
  spdlog::debug("row {} written", row.tick);
}

int Recorder::Finish(const char* why) {
  rows_.Emit(/*flush_all=*/true, [&](const sim::TickRecord& r) { Write(r); });
  log_.Close();
  // The live updates: DIR/updates.yaml and the same text attached to run.mcap.
  const std::string updates = UpdatesYaml();
  if (!updates.empty()) {
    const auto path = options_.out_dir / "updates.yaml";
    std::ofstream out(path);
    out << updates;
    if (!out) throw std::runtime_error("failed writing " + path.string());
    run_file_.Updates(updates, runtime::WallClockNs());
    spdlog::info("{} live update(s) ({} late); wrote {}", updates_.added().size(), updates_.late(),
                 path.string());
  }
  run_file_.Close();
  // Only a run that ended has a known last tick; a stopped recorder records what it saw.
  if (end_) gaps_.OnEnd(end_->tick);
  if (rows_.late_commands() > 0 || rows_.missing_connectivity() > 0 || rows_.late_frames() > 0) {
    spdlog::warn(
        "{} late/missing command(s) (latest earlier command or zero used), {} missing "
        "connectivity sample(s) (recomputed), {} late frame(s) dropped",
        rows_.late_commands(), rows_.missing_connectivity(), rows_.late_frames());
  }
  const auto log_path = options_.out_dir / "log.csv";
  if (rows_written_ == 0) {
    spdlog::warn("{}: no pose frame recorded; {} has only its header, no summary.json written", why,
                 log_path.string());
    return runtime::kExitOk;
  }
  sim::Summary summary = summary_.Finish();
  summary.updates = sim::UpdateMarks(rows_.live());
  summary.missing_ticks = gaps_.missing();
  for (const auto& [a, b] : gaps_.ranges()) {
    summary.missing_tick_ranges.emplace_back(static_cast<std::int64_t>(a),
                                             static_cast<std::int64_t>(b));
  }
  summary.incomplete_rows = rows_.incomplete_rows();
  auto j = nlohmann::json::parse(sim::SummaryJson(summary, scenario_));
  j["late_commands"] = rows_.late_commands();
  const CommandLag::Stats lag = lag_.Summarize();
  j["command_lag_ms"] = {{"count", lag.count},
                         {"p50", lag.p50_ms},
                         {"p90", lag.p90_ms},
                         {"p99", lag.p99_ms},
                         {"max", lag.max_ms}};
  const auto summary_path = options_.out_dir / "summary.json";
  std::ofstream out(summary_path);
  out << j.dump(2) << '\n';
  if (!out) throw std::runtime_error("failed writing summary file " + summary_path.string());
  spdlog::info(
      "{}: {} rows, {} late command(s), command lag after its frame p50 {:.2f} ms, "
      "p99 {:.2f} ms, max {:.2f} ms; wrote {} and {}",
      why, rows_written_, rows_.late_commands(), lag.p50_ms, lag.p99_ms, lag.max_ms,
      log_path.string(), summary_path.string());
  const bool gaps = summary.missing_ticks > 0 || summary.incomplete_rows > 0;
  if (gaps) {
    spdlog::log(options_.lockstep ? spdlog::level::err : spdlog::level::warn,
                "the record has gaps: {} tick(s) without a row ({}), {} incomplete row(s){}",
                summary.missing_ticks, gaps_.missing() > 0 ? gaps_.Describe() : "none",
                summary.incomplete_rows,
                options_.lockstep ? " (a lockstep record must be complete)" : "");
  }
  return gaps && options_.lockstep ? runtime::kExitFailure : runtime::kExitOk;
}

std::string Recorder::UpdatesYaml() const {
  if (updates_.added().empty()) return {};
  std::ostringstream out;
  out << "# The live updates (swarm set) of this run, as the coordinator accepted them: append\n"
         "# these entries to the scenario's schedule: (by tick) and `swarm sim` replays the run.\n"
         "schedule:\n";
  for (const runtime::LiveUpdate& u : updates_.added()) {
    out << "  # update " << u.sequence << ", " << u.request_id << " (" << u.source << ")\n";
    std::istringstream entry(ScheduleEntryText(u.tick, u.yaml));
    for (std::string line; std::getline(entry, line);) out << "  " << line << '\n';
  }
  return out.str();
}

int Recorder::Run() {
  spdlog::info("recording '{}' ({} robots) to {}", scenario_.name, scenario_.robots.size(),
               options_.out_dir.string());
  std::optional<std::chrono::steady_clock::time_point> finish_by;
  // Real time: one take a tick period (readers deep enough for kDeepHistory ticks).
  const auto period = std::chrono::duration_cast<std::chrono::steady_clock::duration>(
      std::chrono::duration<double>(options_.lockstep ? 0.0 : scenario_.TickPeriod()));
  auto next_take = std::chrono::steady_clock::now();
  for (;;) {
    if (stop_.Requested()) {
      TakeAll();
      return Finish("stopped by signal");
    }
    if (options_.lockstep) {
      waitset_.wait(kWaitTimeout);  // the timeout: the last tick's commands come after its frame
    } else {
      // Run control, updates and stop signals still wake it at once, for a take of its own.
      const auto now = std::chrono::steady_clock::now();
      if (now < next_take) {
        waitset_.wait(std::chrono::duration_cast<dds::Duration>(next_take - now));
      }
      const auto after = std::chrono::steady_clock::now();
      if (after >= next_take) next_take += period;
      if (next_take <= after) next_take = after + period;  // after a stall: no burst of takes
    }
    LogMatches();
    ready_.Poll(runtime::MonotonicNs(), Matched());
    TakeAll();
    rows_.Emit(false, [&](const sim::TickRecord& r) { Write(r); });
    if (end_) {
      const auto now = std::chrono::steady_clock::now();
      if (!finish_by) {
        finish_by = now + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                              std::chrono::duration<double>(options_.finish_grace_s));
      }
      // Done when every row up to the end tick is written, or the grace period is over.
      const bool all_written =
          rows_.held_frames() == 0 && rows_.last_row_tick() && *rows_.last_row_tick() >= end_->tick;
      if (all_written || now >= *finish_by) return Finish("run ended");
    }
  }
}

}  // namespace swarm::recorder
