// `swarm deploy DEPLOYMENT --emit DIR`: per-host launch scripts, systemd units and Cyclone DDS
// configurations of a deployment across hosts (deploy/include/swarm/deploy/*.hpp).
#include <algorithm>
#include <cstdio>
#include <memory>
#include <string>

#include "commands.hpp"
#include "swarm/deploy/emit.hpp"
#include "swarm/driver/config.hpp"
#include "swarm/mocap/config.hpp"

namespace swarm::cli {
namespace {

struct DeployOptions {
  std::string deployment;
  std::string emit_dir;
};

/// The config files the deployment names, loaded as their processes will load them, so a bad
/// one fails here rather than on a robot; the bridge's robots must be the scenario's.
void CheckProcessConfigs(const deploy::Deployment& d) {
  for (const deploy::HostSpec& h : d.hosts) {
    for (const deploy::ProcessSpec& p : h.run) {
      if (p.kind == deploy::ProcessSpec::Kind::kDriver) {
        driver::LoadDriverConfigFile(p.config.string());
      } else if (p.kind == deploy::ProcessSpec::Kind::kMocap) {
        std::vector<int> want;
        for (const RobotSpec& r : d.scenario.robots) want.push_back(r.id);
        std::sort(want.begin(), want.end());
        if (mocap::LoadBridgeConfigFile(p.config.string()).RobotIds() != want) {
          throw deploy::ConfigError(
              p.config.string(), "", "",
              "its robots are not the scenario's (" + d.scenario_file.string() + ")");
        }
      }
    }
  }
}

int RunDeploy(const DeployOptions& o) {
  deploy::Deployment d;
  try {
    d = deploy::LoadDeploymentFile(o.deployment);
    CheckProcessConfigs(d);
  } catch (const deploy::ConfigError& e) {
    std::fprintf(stderr, "swarm deploy: %s\n", e.what());
    return kExitBadInput;
  }
  const int files = deploy::EmitAll(d, o.emit_dir);
  std::printf("swarm deploy: %s (scenario %s, domain %d, lease %g s): %d files in %s\n",
              d.name.c_str(), d.scenario.name.c_str(), d.domain, d.lease_s, files,
              o.emit_dir.c_str());
  for (const deploy::HostSpec& h : d.hosts) {
    std::string run;
    for (const deploy::ProcessSpec& p : h.run) {
      run += std::string(run.empty() ? "" : ", ") + deploy::KindName(p.kind) +
             (p.id >= 0 ? " " + std::to_string(p.id) : "");
    }
    std::printf("  %-12s %-15s %-8s %s\n", h.name.c_str(), h.address.c_str(), h.interface.c_str(),
                run.c_str());
  }
  return kExitOk;
}

}  // namespace

CommandMain AddDeployCommand(CLI::App& app) {
  auto opt = std::make_shared<DeployOptions>();
  CLI::App* cmd = app.add_subcommand(
      "deploy",
      "Check a deployment file (which processes run on which host) and write, per host, "
      "DIR/HOST/{launch.sh, cyclonedds.xml, systemd units, config files, README.txt}.");
  cmd->add_option("deployment", opt->deployment, "Deployment file (YAML)")->required();
  cmd->add_option("--emit", opt->emit_dir, "Output directory (created; files replaced)")
      ->required();
  return [opt, cmd]() -> int { return cmd->parsed() ? RunDeploy(*opt) : -1; };
}

}  // namespace swarm::cli
