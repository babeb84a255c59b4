// `swarm deploy DEPLOYMENT --emit DIR [--secure [--keys KEYSTORE] [--data sign|encrypt]
// [--days N]]`: per-host launch scripts, systemd units and Cyclone DDS configurations of a
// deployment across hosts (deploy/include/swarm/deploy/*.hpp); secured, also the keystore's
// identities and each host's key directory (keys.hpp).
#include <algorithm>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <variant>

#include "commands.hpp"
#include "swarm/config/robot_ids.hpp"
#include "swarm/deploy/emit.hpp"
#include "swarm/deploy/keys.hpp"
#include "swarm/driver/config.hpp"
#include "swarm/mocap/config.hpp"

namespace swarm::cli {
namespace {

namespace fs = std::filesystem;

struct DeployOptions {
  std::string deployment;
  std::string emit_dir;
  bool secure = false;
  std::string keys_dir;  // default: EMIT_DIR/keystore
  std::string data = "encrypt";
  int days = security::kDefaultIdentityDays;
};

/// The keystore of a secured emit: --keys, or DIR/keystore beside the host directories. It
/// holds the CA keys, so it must not be inside a host's directory (copied to that host).
fs::path KeystoreDir(const DeployOptions& o, const deploy::Deployment& d) {
  const fs::path emit = fs::weakly_canonical(fs::absolute(o.emit_dir));
  const fs::path keys = fs::weakly_canonical(
      fs::absolute(o.keys_dir.empty() ? emit / "keystore" : fs::path(o.keys_dir)));
  for (const deploy::HostSpec& h : d.hosts) {
    const fs::path host = emit / h.name;
    const auto [at, _] = std::mismatch(host.begin(), host.end(), keys.begin(), keys.end());
    if (at == host.end()) {
      throw security::SecurityError(
          "keystore '" + keys.string() + "' is inside host " + h.name + "'s directory '" +
          host.string() + "', which is copied to that host with the CA keys" +
          (o.keys_dir.empty() ? " (a host named 'keystore'): give --keys DIR"
                              : ": give another --keys"));
    }
  }
  return keys;
}

/// "2027-12-24" (UTC).
std::string Date(security::Clock::time_point t) {
  const std::time_t tt = security::Clock::to_time_t(t);
  std::tm tm{};
  gmtime_r(&tt, &tm);
  char buf[16];
  std::strftime(buf, sizeof buf, "%Y-%m-%d", &tm);
  return buf;
}

/// Secured, a process's ROS 2 side (a driver's cmd_vel, the bridge's tracking nodes) must be
/// in another domain than the swarm's: those nodes are not secured, so the secured domain would
/// refuse them (and no permissions grant their topics). `ros_domain`: the config's ROS_DOMAIN_ID
/// (nullopt: the swarm's).
void CheckRosDomain(const deploy::Deployment& d, const deploy::ProcessSpec& p, const char* field,
                    std::optional<int> ros_domain) {
  if (ros_domain.value_or(d.domain) != d.domain) return;
  throw deploy::ConfigError(
      p.config.string(), field, ros_domain ? std::to_string(*ros_domain) : "",
      "--secure: ROS 2 nodes cannot join the secured swarm domain " + std::to_string(d.domain) +
          ": give their ROS_DOMAIN_ID, different from the deployment's domain");
}

/// The config files the deployment names, loaded as their processes will load them, so a bad
/// one fails here rather than on a robot; the bridge's robots must be the scenario's.
/// `secure`: also CheckRosDomain.
void CheckProcessConfigs(const deploy::Deployment& d, bool secure) {
  for (const deploy::HostSpec& h : d.hosts) {
    for (const deploy::ProcessSpec& p : h.run) {
      if (p.kind == deploy::ProcessSpec::Kind::kDriver) {
        const driver::DriverConfig config = driver::LoadDriverConfigFile(p.config.string());
        const auto* ros = std::get_if<driver::CmdVelConfig>(&config.robot);
        if (secure && ros != nullptr) CheckRosDomain(d, p, "ros2_cmd_vel.domain", ros->domain);
      } else if (p.kind == deploy::ProcessSpec::Kind::kMocap) {
        const mocap::BridgeConfig config = mocap::LoadBridgeConfigFile(p.config.string());
        std::vector<int> want;
        for (const RobotSpec& r : d.scenario.robots) want.push_back(r.id);
        std::sort(want.begin(), want.end());
        if (config.RobotIds() != want) {
          throw deploy::ConfigError(
              p.config.string(), "", "",
              "its robots are not the scenario's (" + d.scenario_file.string() + ")");
        }
        if (secure && !config.ros2.bodies.empty()) {
          CheckRosDomain(d, p, "ros2.domain", config.ros2.domain);
        }
      }
    }
  }
}

int RunDeploy(const DeployOptions& o) {
  deploy::Deployment d;
  std::optional<security::Keystore> store;
  deploy::IssuedKeys issued;
  try {
    d = deploy::LoadDeploymentFile(o.deployment);
    CheckProcessConfigs(d, o.secure);
    if (o.secure) {
      store.emplace(KeystoreDir(o, d));
      issued =
          deploy::IssueDeploymentKeys(*store, d, security::ParseDataProtection(o.data), o.days);
    }
  } catch (const deploy::ConfigError& e) {
    std::fprintf(stderr, "swarm deploy: %s\n", e.what());
    return kExitBadInput;
  } catch (const security::SecurityError& e) {
    std::fprintf(stderr, "swarm deploy: --secure: %s\n", e.what());
    return kExitBadInput;
  }
  int files = deploy::EmitAll(d, o.emit_dir, o.secure);
  if (store) {
    for (const deploy::HostSpec& h : d.hosts) {
      files +=
          deploy::WriteHostKeys(*store, h, fs::path(o.emit_dir) / h.name / deploy::kHostKeyDir);
    }
  }
  std::printf("swarm deploy: %s (scenario %s, domain %d, lease %g s): %d files in %s\n",
              d.name.c_str(), d.scenario.name.c_str(), d.domain, d.lease_s, files,
              o.emit_dir.c_str());
  if (store) {
    std::printf(
        "secured: keystore %s (%s; holds the CA keys: keep it on this computer), topic data "
        "%s, %zu identities valid until %s (UTC); each host's keys in HOST/%s, the "
        "operator's (swarm estop/set --keys) in the keystore\n",
        store->dir().c_str(), issued.new_keystore ? "created" : "existing CAs kept", o.data.c_str(),
        issued.identities.size(), Date(issued.validity.not_after).c_str(), deploy::kHostKeyDir);
  }
  for (const deploy::HostSpec& h : d.hosts) {
    std::string run;
    for (const deploy::ProcessSpec& p : h.run) {
      run += std::string(run.empty() ? "" : ", ") + deploy::KindName(p.kind) +
             (p.ids.empty() ? "" : " " + config::DescribeRobotIds(p.ids));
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
      "DIR/HOST/{launch.sh, cyclonedds.xml, systemd units, config files, README.txt}; with "
      "--secure also DIR/HOST/keys (that host's DDS Security identities).");
  cmd->add_option("deployment", opt->deployment, "Deployment file (YAML)")->required();
  cmd->add_option("--emit", opt->emit_dir, "Output directory (created; files replaced)")
      ->required();
  auto* secure = cmd->add_flag(
      "--secure", opt->secure,
      "Secured domain (DDS Security): issue one identity per process (CN=PROCESS,OU=HOST,"
      "O=DEPLOYMENT) and a governance into the keystore (created when new, its CAs kept "
      "otherwise), write DIR/HOST/keys with only that host's identities and the CA "
      "certificates, and start every process with --keys and --identity");
  cmd->add_option("--keys", opt->keys_dir,
                  "--secure: the keystore (default DIR/keystore; it holds the CA keys and stays "
                  "on this computer)")
      ->needs(secure);
  cmd->add_option("--data", opt->data, "--secure: topic data protection")
      ->check(CLI::IsMember({"sign", "encrypt"}))
      ->capture_default_str()
      ->needs(secure);
  cmd->add_option("--days", opt->days,
                  "--secure: days the identities and permissions are valid (re-emit and copy "
                  "the keys before then)")
      ->check(CLI::PositiveNumber)
      ->capture_default_str()
      ->needs(secure);
  return [opt, cmd]() -> int { return cmd->parsed() ? RunDeploy(*opt) : -1; };
}

}  // namespace swarm::cli
