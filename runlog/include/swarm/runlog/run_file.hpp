#pragma once
/// @file DIR/run.mcap: a run as an MCAP file, beside the recorder's log.csv.
///
/// Channels (message encoding "json", schema encoding "jsonschema"; topics.hpp):
///   swarm/pose, swarm/connectivity, swarm/command, swarm/scenario, swarm/run_control
///       every sample the recorder took from that topic, as received;
///   swarm/log   the log.csv rows (swarm.runlog.LogRow), in the order they were written.
/// Times: log_time is the recorder's wall clock when it took the sample (ns since the epoch),
/// publish_time the writer's DDS source timestamp; a swarm/log row has the time it was
/// written as both. Attachment "scenario.yaml" (media type application/yaml): the text of the
/// first swarm/scenario sample; attachment "updates.yaml" (when the run had live updates): the
/// recorder's updates.yaml; metadata "swarm.run": scenario name, robot ids, rate, model.
/// Chunks are zstd-compressed.

#include <cstdint>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include "swarm.h"
#include "swarm/core/scenario.hpp"
#include "swarm/runlog/mcap.hpp"
#include "swarm/sim/record.hpp"

namespace swarm::runlog {

/// Topic of the log rows in run.mcap.
inline constexpr const char* kLogTopic = "swarm/log";
/// Name of the scenario attachment.
inline constexpr const char* kScenarioAttachment = "scenario.yaml";
/// Name of the live updates' attachment.
inline constexpr const char* kUpdatesAttachment = "updates.yaml";

/// Writes run.mcap as samples arrive. Not copyable; movable.
class RunFileWriter {
 public:
  /// Creates `path` (throws std::runtime_error naming it if it cannot). `scenario` must outlive
  /// the writer.
  RunFileWriter(const std::filesystem::path& path, const Scenario& scenario,
                McapWriterOptions options = {});

  /// Times in ns since the epoch; a source timestamp <= 0 (unknown) is replaced by log time.
  void Pose(const swarm_msg_PoseFrame& sample, std::int64_t log_ns, std::int64_t source_ns);
  void Connectivity(const swarm_msg_Connectivity& sample, std::int64_t log_ns,
                    std::int64_t source_ns);
  void Command(const swarm_msg_Command& sample, std::int64_t log_ns, std::int64_t source_ns);
  /// The first document is also attached as scenario.yaml.
  void ScenarioDoc(const swarm_msg_ScenarioDoc& sample, std::int64_t log_ns,
                   std::int64_t source_ns);
  void RunControl(const swarm_msg_RunControl& sample, std::int64_t log_ns, std::int64_t source_ns);
  void Row(const sim::TickRecord& row, std::int64_t log_ns);
  /// Attaches the run's live updates as updates.yaml (once, before Close()).
  void Updates(const std::string& schedule_yaml, std::int64_t log_ns);
  /// Finishes the file (summary, footer); throws std::runtime_error on a failed write.
  void Close();

  const std::filesystem::path& path() const { return path_; }

 private:
  void Put(std::uint16_t channel, std::int64_t log_ns, std::int64_t source_ns,
           const std::string& json);

  std::filesystem::path path_;
  const Scenario* scenario_;
  McapWriter mcap_;
  std::uint16_t pose_, connectivity_, command_, scenario_doc_, run_control_, log_;
  bool attached_scenario_ = false;
};

/// A bad run.mcap for replay or report (not an MCAP file, no log rows, rows that disagree):
/// "FILE: problem".
class RunFileError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// What replay and report need from a run.mcap.
struct RunFile {
  std::string scenario_yaml;          ///< The scenario.yaml attachment ("" if none).
  std::vector<int> robot_ids;         ///< Robot order of the rows.
  std::vector<sim::TickRecord> rows;  ///< swarm/log, in file order.
};

/// Reads the rows and the scenario of a run.mcap; throws McapError (a malformed file) or
/// RunFileError (no swarm/log channel or rows, a row that does not parse or names other
/// robots than the first).
RunFile ReadRunFile(const std::filesystem::path& path);

/// Writes the rows of a run.mcap as log.csv (sim::CsvLogWriter, so the same bytes the
/// recorder wrote), using its scenario attachment for the header; throws RunFileError when
/// the file has none, and what ReadRunFile and the scenario loader throw.
void WriteLogCsv(const std::filesystem::path& mcap_path, const std::filesystem::path& csv_path);

}  // namespace swarm::runlog
