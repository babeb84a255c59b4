#pragma once
/// @file The `swarm` subcommands. Each registers itself on the app and returns a runner that
/// yields the process exit status.

#include <CLI/CLI.hpp>
#include <functional>
#include <string>

#include "swarm/dds/qos.hpp"
#include "swarm/runtime/exit_codes.hpp"

namespace swarm::cli {

/// "COMMAND pid N on HOST": who issued a stop or an update, in other processes' logs.
std::string ProcessTag(const std::string& command);

/// Adds --keys DIR to an operator command (swarm estop, swarm set): it then joins a secured
/// domain with the keystore's operator identity, "estop".
void AddOperatorKeys(CLI::App& command, std::string& keys_dir);

/// The participant QoS of an operator command: secured with the operator identity of
/// `keys_dir` (its files checked: throws security::SecurityError naming a bad one), or plain
/// when `keys_dir` is empty.
dds::Qos OperatorQos(const std::string& keys_dir);

/// Exit status of a finished command.
using CommandMain = std::function<int()>;

// Exit codes shared by every subcommand and process.
using runtime::kExitBadInput;
using runtime::kExitFailure;
using runtime::kExitInterrupted;
using runtime::kExitOk;

/// `swarm sim SCENARIO --out DIR`: the in-process reference runner.
CommandMain AddSimCommand(CLI::App& app);

/// `swarm run SCENARIO --out DIR [--lockstep] [--domain ID] [--secure | --keys DIR]`: the
/// distributed runtime on this host.
CommandMain AddRunCommand(CLI::App& app);

/// `swarm report [--out DIR] [--runner run|sim] [--quick]`: every shipped scenario and the
/// formation sweep, then the figures and the results page with the claims table.
CommandMain AddReportCommand(CLI::App& app);

/// `swarm deploy DEPLOYMENT --emit DIR [--secure [--keys KEYSTORE]]`: per-host files of a
/// deployment across hosts, secured with per-host key directories.
CommandMain AddDeployCommand(CLI::App& app);

/// `swarm scenario grid|random N -o FILE [...]`: a generated scenario file (many robots,
/// connected at the start).
CommandMain AddScenarioCommand(CLI::App& app);

/// `swarm view [--domain D] [--port P] [--bind ADDR]`: swarm-view, the run live in a browser
/// and in Foxglove.
CommandMain AddViewCommand(CLI::App& app);

/// `swarm estop [--domain D] [--reason TEXT] [--robots 1,2] [--release] [--timeout S]`: the
/// emergency stop (swarm/estop), confirmed by the processes of the domain.
CommandMain AddEStopCommand(CLI::App& app);

/// `swarm set [--domain D] goals FILE|--formation KIND` and `swarm set ... gains k=v ...`:
/// new goals or gains for a running swarm, checked and scheduled by its coordinator.
CommandMain AddSetCommand(CLI::App& app);

/// `swarm keys init DIR` and `swarm keys issue DIR --scenario FILE`: the DDS Security CAs,
/// governance, identities and permissions of a secured run.
CommandMain AddKeysCommand(CLI::App& app);

}  // namespace swarm::cli
