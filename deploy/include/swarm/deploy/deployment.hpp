#pragma once
/// @file A deployment: which runtime processes run on which host, and how the hosts reach each
/// other over DDS. `swarm deploy FILE --emit DIR` turns it into per-host files (emit.hpp).
///
/// ```yaml
/// name: lab                        # [a-z0-9_-]{1,64}: names units (swarm-lab-*.service)
/// scenario: experiment2.yaml       # relative to this file; copied to the world's host
/// domain: 0                        # DDS domain id of the run (0-232)
/// lease: 1.0                       # s, participant lease: a lost host is noticed within it
/// spdp_interval: 0.5               # s, participant announcements (rediscovery after a loss)
/// bin_dir: /usr/local/bin          # where the swarm-* programs are on every host
/// install_dir: /opt/swarm          # systemd units expect DIR/<host> copied to install_dir/<host>
///                                  # (no ',': it becomes part of CYCLONEDDS_URI)
/// start_wait: 120                  # s the world waits for its readers, consumers for the
///                                  # scenario, 1..3600
/// hosts:
///   - name: base                   # [A-Za-z0-9_-]{1,63}
///     address: 192.168.1.10        # IPv4 address of `interface` on that host (unicast peer)
///     interface: wlan0             # the only interface Cyclone DDS uses there
///     run:
///       - {process: coordinator}
///       - {process: simworld}      # or {process: mocap, config: mocap.yaml}
///       - {process: recorder, out: run}   # relative: inside the host's directory
///   - name: robot1
///     address: 192.168.1.11
///     interface: wlan0
///     xmit_loss_permille: 0        # optional fault injection (Internal/Test/XmitLossiness)
///     run:
///       - {process: agent, id: 1}
///       - {process: driver, id: 1, config: create2.yaml}
///       # any process also takes `args: [--log-level, debug]`, appended to its command line
///   - name: simhost                # many simulated robots on one computer: one agent process
///     ...                          # for robots 5 to 20 (swarm-agent --id 5-20)
///     run:
///       - {process: agent, id: 5-20}
/// ```
/// Rules (each violation is a ConfigError naming file, line, field and value): exactly one
/// world (simworld or mocap); at most one recorder; coordinators need distinct `strength`
/// (default 100, a standby runs lower); one agent per robot the scenario does not script and
/// none for others (an agent's `id` is one id or a list such as 1-16 or 1,3,5-8: it controls
/// each); at most one driver per robot, only for robots with an agent; host names and
/// addresses unique; config files exist (paths relative to the deployment file).
/// Paths and arguments that end up in launch.sh and the units (bin_dir, install_dir, out, args)
/// may hold any character those can quote (spaces, quotes, $, `, ;, %, \): emit.cpp quotes
/// them for bash and for systemd; refused are control characters (a newline), invalid UTF-8
/// and more than kMaxWordBytes.

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "swarm/config/yaml_reader.hpp"
#include "swarm/core/scenario.hpp"

namespace swarm::deploy {

using config::ConfigError;

/// start_wait bounds, s: processes on slower hosts need a moment to start; beyond an hour a
/// host that never comes up keeps the others waiting instead of failing.
inline constexpr double kMinStartWaitS = 1.0;
inline constexpr double kMaxStartWaitS = 3600.0;
/// Longest path or argument, bytes: PATH_MAX (4096) less room for the file names under it.
inline constexpr std::size_t kMaxWordBytes = 3840;

/// One process on a host.
struct ProcessSpec {
  enum class Kind { kCoordinator, kSimworld, kMocap, kRecorder, kAgent, kDriver };
  Kind kind = Kind::kAgent;
  std::vector<int> ids;           ///< Robot ids: an agent's (one or more), a driver's (one).
  std::filesystem::path config;   ///< Absolute source path (mocap, driver), else empty.
  std::string out;                ///< Recorder output directory as given (host-relative).
  int strength = 100;             ///< Coordinator ownership strength.
  std::vector<std::string> args;  ///< Further arguments, appended as given.
};

/// The program name of a kind ("swarm-agent", ...) and the short name used in file names.
const char* ProgramName(ProcessSpec::Kind kind);
const char* KindName(ProcessSpec::Kind kind);

/// The process's name on its host: "agent-1", "agent-5-20", "coordinator", "coordinator-50" (a
/// standby). It
/// names its log, its unit and, secured, its identity (keys.hpp).
std::string ProcessName(const ProcessSpec& p);

/// One computer.
struct HostSpec {
  std::string name;
  std::string address;    ///< Dotted IPv4.
  std::string interface;  ///< Network interface name.
  int xmit_loss_permille = 0;
  std::vector<ProcessSpec> run;
};

struct Deployment {
  std::string name;
  std::filesystem::path source;         ///< The deployment file.
  std::filesystem::path scenario_file;  ///< Absolute.
  Scenario scenario;
  int domain = 0;
  double lease_s = 1.0;
  double spdp_interval_s = 0.5;
  std::string bin_dir = "/usr/local/bin";
  std::string install_dir = "/opt/swarm";
  double start_wait_s = 120.0;
  std::vector<HostSpec> hosts;

  /// The host running the world process.
  const HostSpec& WorldHost() const;
  /// Most processes (DDS participants) on one host.
  int MaxProcessesPerHost() const;
};

/// Loads and checks a deployment file; throws ConfigError (or ScenarioError for a bad
/// scenario file).
Deployment LoadDeploymentFile(const std::filesystem::path& path);

}  // namespace swarm::deploy
