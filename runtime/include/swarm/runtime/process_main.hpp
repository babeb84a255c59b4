#pragma once
/// @file The main every runtime process shares: flags, stop signals, logging, its input files
/// checked before it joins DDS, the Bus, peer logging, the scenario, exit statuses.

#include <CLI/CLI.hpp>
#include <functional>
#include <optional>
#include <string>

#include "swarm/runtime/bus.hpp"
#include "swarm/runtime/options.hpp"
#include "swarm/runtime/scenario_source.hpp"
#include "swarm/runtime/signals.hpp"

namespace swarm::runtime {

class PeerWatch;

/// What a process is, for ProcessMain.
struct ProcessSpec {
  std::string name;  ///< e.g. "swarm-agent": the logger's name and the peer identity.
  ScenarioNeed scenario = ScenarioNeed::kFileOrTopic;
  /// Runs after the flags are parsed, logging is set up and a --scenario file is loaded (the
  /// argument; empty without one), before joining DDS: load and check the process's own input
  /// files here (a config::ConfigError gives exit 2 with its message).
  std::function<void(const std::optional<LoadedScenario>& scenario)> prepare;
};

/// Everything a process body gets.
struct ProcessContext {
  Bus& bus;
  StopSignals& stop;
  const PeerWatch& peers;
  const CommonOptions& common;
  /// The scenario; empty only for ScenarioNeed::kOptionalFile without --scenario.
  std::optional<LoadedScenario> loaded;
  const Scenario& scenario() const { return loaded->scenario; }
};

/// A process's work once it has its context; returns the exit status (exit_codes.hpp).
using ProcessBody = std::function<int(ProcessContext& context)>;

/// Parses `app` (bad flags: exit 2; --help: exit 0), blocks the stop signals, sets up logging,
/// loads a given scenario file (a bad file: exit 2 with the loader's message), runs
/// spec.prepare, joins the domain with the process's identity and a PeerWatch, otherwise waits for
/// the scenario on the topic (none in time: exit 1), then runs `body`. Bad input anywhere
/// (config::ConfigError) gives exit 2; any other exception is logged and gives exit 1.
int ProcessMain(CLI::App& app, int argc, char** argv, const ProcessSpec& spec,
                const CommonOptions& common, const ProcessBody& body);

}  // namespace swarm::runtime
