#include "swarm/runlog/run_file.hpp"

#include <sstream>

#include "swarm/runlog/topics.hpp"
#include "swarm/scenario/load.hpp"

namespace swarm::runlog {

namespace {

std::uint16_t JsonChannel(McapWriter& mcap, const JsonSchema& schema, const char* topic) {
  return mcap.AddChannel(mcap.AddSchema(schema.name, "jsonschema", schema.text), topic, "json");
}

std::string ModelName(RobotModel m) {
  return m == RobotModel::kUnicycle ? "unicycle" : "single_integrator";
}

}  // namespace

RunFileWriter::RunFileWriter(const std::filesystem::path& path, const Scenario& scenario,
                             McapWriterOptions options)
    : path_(path), scenario_(&scenario), mcap_(path, std::move(options)) {
  pose_ = JsonChannel(mcap_, PoseFrameSchema(), "swarm/pose");
  connectivity_ = JsonChannel(mcap_, ConnectivitySchema(), "swarm/connectivity");
  command_ = JsonChannel(mcap_, CommandSchema(), "swarm/command");
  scenario_doc_ = JsonChannel(mcap_, ScenarioDocSchema(), "swarm/scenario");
  run_control_ = JsonChannel(mcap_, RunControlSchema(), "swarm/run_control");
  log_ = JsonChannel(mcap_, LogRowSchema(), kLogTopic);
  std::string ids;
  for (const RobotSpec& r : scenario.robots) {
    if (!ids.empty()) ids += ',';
    ids += std::to_string(r.id);
  }
  std::ostringstream rate;
  rate << scenario.tick_rate_hz;
  mcap_.WriteMetadata("swarm.run", {{"scenario", scenario.name},
                                    {"robot_ids", ids},
                                    {"rate_hz", rate.str()},
                                    {"model", ModelName(scenario.model)}});
}

void RunFileWriter::Put(std::uint16_t channel, std::int64_t log_ns, std::int64_t source_ns,
                        const std::string& json) {
  const auto log_time = static_cast<std::uint64_t>(std::max<std::int64_t>(log_ns, 0));
  mcap_.WriteMessage(channel, log_time,
                     source_ns > 0 ? static_cast<std::uint64_t>(source_ns) : log_time, json);
}

void RunFileWriter::Pose(const swarm_msg_PoseFrame& s, std::int64_t log_ns, std::int64_t src) {
  Put(pose_, log_ns, src, PoseFrameJson(s));
}

void RunFileWriter::Connectivity(const swarm_msg_Connectivity& s, std::int64_t log_ns,
                                 std::int64_t src) {
  Put(connectivity_, log_ns, src, ConnectivityJson(s));
}

void RunFileWriter::Command(const swarm_msg_Command& s, std::int64_t log_ns, std::int64_t src) {
  Put(command_, log_ns, src, CommandJson(s));
}

void RunFileWriter::ScenarioDoc(const swarm_msg_ScenarioDoc& s, std::int64_t log_ns,
                                std::int64_t src) {
  Put(scenario_doc_, log_ns, src, ScenarioDocJson(s));
  if (!attached_scenario_ && s.yaml != nullptr) {
    mcap_.WriteAttachment(kScenarioAttachment, "application/yaml",
                          static_cast<std::uint64_t>(std::max<std::int64_t>(log_ns, 0)), 0, s.yaml);
    attached_scenario_ = true;
  }
}

void RunFileWriter::RunControl(const swarm_msg_RunControl& s, std::int64_t log_ns,
                               std::int64_t src) {
  Put(run_control_, log_ns, src, RunControlJson(s));
}

void RunFileWriter::Row(const sim::TickRecord& row, std::int64_t log_ns) {
  Put(log_, log_ns, log_ns, LogRowJson(row, *scenario_));
}

void RunFileWriter::Updates(const std::string& schedule_yaml, std::int64_t log_ns) {
  mcap_.WriteAttachment(kUpdatesAttachment, "application/yaml",
                        static_cast<std::uint64_t>(std::max<std::int64_t>(log_ns, 0)), 0,
                        schedule_yaml);
}

void RunFileWriter::Close() { mcap_.Close(); }

RunFile ReadRunFile(const std::filesystem::path& path) {
  McapReader reader(path);
  const McapChannel* log = reader.FindChannel(kLogTopic);
  if (log == nullptr) {
    throw RunFileError(path.string() + ": no '" + kLogTopic +
                       "' channel (not a run.mcap of swarm-recorder)");
  }
  RunFile out;
  for (const McapAttachment& a : reader.attachments()) {
    if (a.name == kScenarioAttachment) out.scenario_yaml = a.data;
  }
  std::size_t index = 0;
  const std::uint16_t log_id = log->id;
  reader.ForEachMessage([&](const McapMessage& m) {
    if (m.channel_id != log_id) return;
    LogRow row;
    try {
      row = ParseLogRow(m.data);
    } catch (const std::exception& e) {
      throw RunFileError(path.string() + ": " + kLogTopic + " message " + std::to_string(index) +
                         ": " + e.what());
    }
    if (index == 0) out.robot_ids = row.ids;
    if (row.ids != out.robot_ids) {
      throw RunFileError(path.string() + ": " + kLogTopic + " message " + std::to_string(index) +
                         " (tick " + std::to_string(row.record.tick) +
                         "): its robot ids differ from the first row's");
    }
    out.rows.push_back(std::move(row.record));
    ++index;
  });
  if (out.rows.empty()) throw RunFileError(path.string() + ": no rows on '" + kLogTopic + "'");
  return out;
}

void WriteLogCsv(const std::filesystem::path& mcap_path, const std::filesystem::path& csv_path) {
  const RunFile run = ReadRunFile(mcap_path);
  if (run.scenario_yaml.empty()) {
    throw RunFileError(mcap_path.string() + ": no " + kScenarioAttachment + " attachment");
  }
  const Scenario scenario =
      LoadScenarioText(run.scenario_yaml, mcap_path.string() + " " + kScenarioAttachment);
  std::vector<int> ids;
  for (const RobotSpec& r : scenario.robots) ids.push_back(r.id);
  if (ids != run.robot_ids) {
    throw RunFileError(mcap_path.string() + ": the rows' robot ids are not the ids of its " +
                       kScenarioAttachment);
  }
  sim::CsvLogWriter csv(csv_path, scenario);
  for (const sim::TickRecord& row : run.rows) csv.Write(row);
  csv.Close();
}

}  // namespace swarm::runlog
