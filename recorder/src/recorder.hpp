#pragma once
/// @file The recorder loop: reads every pose frame, connectivity sample and command of a run
/// and writes log.csv and summary.json in the reference runner's format (sim/record.hpp), one
/// row per pose frame k with the commands of tick k as the actuators realise them and the step
/// factor Connectivity(k) carried (summary.json's saturation and guard measures), and
/// run.mcap (every sample of every topic it accepts, and the rows; runlog/run_file.hpp).
///
/// Completeness: summary.json counts the run's ticks that have no row (missing_ticks, with
/// missing_tick_ranges) and the rows written without every sample of their tick
/// (incomplete_rows). In lockstep the world waits for the recorder (ready.hpp), so either is a
/// failure: logged with the ticks named, exit 1. In real time they are counted and reported.

#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "swarm/core/scenario.hpp"
#include "swarm/core/schedule.hpp"
#include "swarm/dds/pubsub.hpp"
#include "swarm/dds/waitset.hpp"
#include "swarm/runlog/run_file.hpp"
#include "swarm/runtime/bus.hpp"
#include "swarm/runtime/command_origin.hpp"
#include "swarm/runtime/estop.hpp"
#include "swarm/runtime/latency_histogram.hpp"
#include "swarm/runtime/live_update.hpp"
#include "swarm/runtime/pose_intake.hpp"
#include "swarm/runtime/rate_limited.hpp"
#include "swarm/runtime/ready.hpp"
#include "swarm/runtime/run_end.hpp"
#include "swarm/runtime/signals.hpp"
#include "swarm/runtime/wire.hpp"
#include "swarm/sim/record.hpp"

namespace swarm::recorder {

struct RecorderOptions {
  std::filesystem::path out_dir;
  /// After RunControl finished/aborted: how long to keep reading for the run's last frames
  /// and commands (they travel on other topics, so may arrive after it).
  double finish_grace_s = 1.0;
  /// The world's command timeout (swarm-simworld --command-timeout): a robot whose newest
  /// command is older than this is logged with the zero command the world applies.
  double command_timeout_s = 0.5;
  /// Lockstep run: every sample arrives, so rows are written strictly in tick order and only
  /// when complete (no fallbacks), and the log equals `swarm sim`'s.
  bool lockstep = false;
};

/// Row bookkeeping, independent of DDS (unit-testable).
class RowAssembler {
 public:
  /// `command_timeout_ticks`: see RecorderOptions::command_timeout_s. `strict`: see
  /// RecorderOptions::lockstep.
  RowAssembler(const Scenario& scenario, std::uint64_t command_timeout_ticks, bool strict = false);

  void AddFrame(std::uint64_t tick, const std::vector<Pose2>& poses);
  /// The coordinator's terms and step factor for tick `tick`.
  void AddConnectivity(std::uint64_t tick, runtime::ConnectivityReading reading);
  void AddCommand(int index, std::uint64_t tick, const Command& command);

  /// Emits, in tick order, every row that is complete, or that is forced because frame k+2
  /// arrived (or `flush_all`: every held frame). Strict: only complete rows, no tick skipped,
  /// until `flush_all`. Rows are passed to `sink`.
  template <class Sink>
  void Emit(bool flush_all, Sink&& sink) {
    while (!frames_.empty()) {
      const std::uint64_t k = frames_.begin()->first;
      const bool in_order = k == (last_row_ ? *last_row_ + 1 : 0);
      const bool forced = flush_all || (!strict_ && frames_.rbegin()->first >= k + 2);
      if (!forced && !(Complete(k) && (in_order || !strict_))) break;
      sink(MakeRow(k));
    }
  }

  /// True when frame k, connectivity k and every non-scripted robot's command for k are held.
  bool Complete(std::uint64_t k) const;
  std::size_t held_frames() const { return frames_.size(); }
  /// The goals and gains as of the last row, and the updates applied so far.
  const LiveScenario& live() const { return live_; }
  LiveScenario& live() { return live_; }
  std::optional<std::uint64_t> last_row_tick() const { return last_row_; }
  std::int64_t late_commands() const { return late_commands_; }
  std::int64_t missing_connectivity() const { return missing_connectivity_; }
  std::int64_t late_frames() const { return late_frames_; }
  /// Rows written with a late or missing command or connectivity sample.
  std::int64_t incomplete_rows() const { return incomplete_rows_; }

 private:
  sim::TickRecord MakeRow(std::uint64_t k);

  LiveScenario live_;
  std::map<std::uint64_t, std::vector<Pose2>> frames_;
  std::map<std::uint64_t, runtime::ConnectivityReading> connectivity_;
  std::vector<std::map<std::uint64_t, Command>> commands_;  ///< per robot index, by tick
  std::uint64_t command_timeout_ticks_;
  bool strict_;
  /// Per robot: latest command with tick <= row, and its tick.
  std::vector<std::optional<std::pair<std::uint64_t, Command>>> last_used_;
  std::optional<std::uint64_t> last_row_;
  Lambda2WarmStart lambda2_state_;  ///< The diagnostics' lambda2, from one row to the next.
  std::int64_t late_commands_ = 0;
  std::int64_t missing_connectivity_ = 0;
  std::int64_t late_frames_ = 0;
  std::int64_t incomplete_rows_ = 0;
};

/// Ticks of a run that got no row: gaps between consecutive rows, and the ticks after the last
/// row up to the run's end. Unit-testable (no DDS).
class TickGaps {
 public:
  /// A row for `tick` was written (ticks arrive increasing).
  void OnRow(std::uint64_t tick);
  /// The run ended at `last_tick`: the ticks after the last row are missing too.
  void OnEnd(std::uint64_t last_tick);
  std::int64_t missing() const { return missing_; }
  /// Inclusive [first, last] ranges of missing ticks (at most kMaxRanges; the count is exact).
  const std::vector<std::pair<std::uint64_t, std::uint64_t>>& ranges() const { return ranges_; }
  /// "3, 17-20" for messages.
  std::string Describe() const;

  static constexpr std::size_t kMaxRanges = 50;

 private:
  void Gap(std::uint64_t first, std::uint64_t last);
  std::optional<std::uint64_t> last_row_;
  std::int64_t missing_ = 0;
  std::vector<std::pair<std::uint64_t, std::uint64_t>> ranges_;
};

/// How late commands follow their frame: for Command(K, k), the time from PoseFrame(k) being
/// written to that command being written, by their DDS source timestamps (the writers' wall
/// clocks). It spans two network paths and the coordinator's and agent K's work; summary.json
/// reports it as "command_lag_ms". The recorder takes once a tick, so it cannot time arrivals
/// itself; on one host both stamps come from one clock, across hosts the lag includes their
/// offset. Unit-testable (no DDS).
class CommandLag {
 public:
  /// Frame `tick` written at `written_ns` (the first one seen counts).
  void OnFrame(std::uint64_t tick, std::int64_t written_ns);
  /// A command for `tick` written at `written_ns`; ignored when its frame was never seen
  /// here. A command stamped before its frame (clock offset) counts as 0.
  void OnCommand(std::uint64_t tick, std::int64_t written_ns);

  struct Stats {
    std::size_t count = 0;
    double p50_ms = 0, p90_ms = 0, p99_ms = 0, max_ms = 0;
  };
  /// Nearest-rank percentiles over every counted command (zeros when none), within the
  /// histogram's 1.6 %; max is exact.
  Stats Summarize() const;

 private:
  std::map<std::uint64_t, std::int64_t> frame_ns_;  ///< Recent frames only (bounded).
  runtime::LatencyHistogram lags_;                  ///< Constant memory for any run length.
};

/// The recorder process: DDS readers, the assembler and the two output files. Not copyable or
/// movable (it refers to the scenario and the bus).
class Recorder {
 public:
  /// `peers` (may be null) names intruding writers in logs.
  Recorder(runtime::Bus& bus, const Scenario& scenario, const RecorderOptions& options,
           const runtime::StopSignals& stop, const runtime::PeerWatch* peers = nullptr);
  Recorder(const Recorder&) = delete;
  Recorder& operator=(const Recorder&) = delete;
  /// Records until the run ends or a stop signal; writes summary.json. Returns the exit code:
  /// 1 when a lockstep record has gaps.
  int Run();

 private:
  void TakeAll();
  void LogMatches();
  bool Matched() const;
  void Write(const sim::TickRecord& row);
  int Finish(const char* why);
  /// The live updates applied, as `schedule:` entries ("" when none).
  std::string UpdatesYaml() const;

  const Scenario& scenario_;
  IdIndex ids_;
  RecorderOptions options_;
  const runtime::StopSignals& stop_;
  std::uint32_t controlled_ = 0;
  runtime::PoseIntake poses_;
  dds::Reader<swarm_msg_Connectivity> connectivity_reader_;
  dds::Reader<swarm_msg_Command> command_reader_;
  runtime::CommandOrigin command_origin_;
  runtime::RunEndWatch run_end_;
  dds::Reader<swarm_msg_ScenarioDoc> scenario_reader_;  ///< Only for run.mcap.
  runtime::ReadyAnnouncer ready_;
  runtime::StopLatch estop_;         ///< Logs each emergency stop event (and holds the latch).
  runtime::UpdateFollower updates_;  ///< Live updates (swarm set): rows and updates.yaml.
  dds::WaitSet waitset_;
  RowAssembler rows_;
  CommandLag lag_;
  TickGaps gaps_;
  sim::CsvLogWriter log_;
  runlog::RunFileWriter run_file_;
  sim::SummaryBuilder summary_;
  std::vector<Pose2> last_known_poses_;  ///< Fills robots missing from an incomplete frame.
  std::int64_t rows_written_ = 0;
  std::optional<runtime::RunEnd> end_;
  runtime::RateLimited bad_samples_;
  runtime::RateLimited incomplete_frames_;
  std::uint32_t matched_[3] = {0, 0, 0};
};

}  // namespace swarm::recorder
