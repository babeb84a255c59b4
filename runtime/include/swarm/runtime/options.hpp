#pragma once
/// @file The command-line options every runtime process takes, and its logging.

#include <CLI/CLI.hpp>
#include <string>

namespace swarm::runtime {

/// Options every process takes.
struct CommonOptions {
  int domain = 0;                 ///< DDS domain id of the run.
  std::string scenario_file;      ///< Empty: wait for the scenario on swarm/scenario.
  double scenario_wait_s = 10.0;  ///< How long to wait for it.
  bool lockstep = false;          ///< Deterministic lockstep instead of wall-clock ticks.
  std::string log_level = "info";
  /// A secured domain (DDS Security): the keystore of `swarm keys` and this process's identity
  /// in it (identities/NAME). Both empty: not secured, unless CYCLONEDDS_URI configures it.
  std::string keys_dir;
  std::string identity;
};

/// How a process gets its scenario (ProcessSpec::scenario).
enum class ScenarioNeed {
  kFileOrTopic,   ///< --scenario FILE, or else the latched swarm/scenario topic.
  kFile,          ///< --scenario FILE is required (the world: it publishes the scenario).
  kOptionalFile,  ///< --scenario FILE may be given; nothing is waited for without it.
};

/// Adds --domain, --scenario (required for kFile), --scenario-wait (kFileOrTopic only),
/// --lockstep, --log-level, --keys and --identity.
void AddCommonOptions(CLI::App& app, CommonOptions& options,
                      ScenarioNeed need = ScenarioNeed::kFileOrTopic);

/// Sets the default spdlog logger to stderr with the process name, at `level`
/// (trace, debug, info, warn, error); throws std::invalid_argument on an unknown level.
void InitLogging(const std::string& process_name, const std::string& level);

}  // namespace swarm::runtime
