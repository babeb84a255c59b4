#include "swarm/deploy/deployment.hpp"

#include <arpa/inet.h>

#include <algorithm>
#include <map>
#include <regex>
#include <set>

#include "swarm/config/robot_ids.hpp"
#include "swarm/scenario/load.hpp"

namespace swarm::deploy {
namespace {

namespace fs = std::filesystem;
using Kind = ProcessSpec::Kind;

const std::map<std::string, Kind> kKinds = {
    {"coordinator", Kind::kCoordinator}, {"simworld", Kind::kSimworld}, {"mocap", Kind::kMocap},
    {"recorder", Kind::kRecorder},       {"agent", Kind::kAgent},       {"driver", Kind::kDriver}};

class Parser {
 public:
  explicit Parser(const fs::path& file)
      : file_(fs::absolute(file)), reader_(file.string()), root_(config::Reader::LoadFile(file)) {}

  Deployment Parse() {
    reader_.Fields(root_, "",
                   {"name", "scenario", "domain", "lease", "spdp_interval", "bin_dir",
                    "install_dir", "start_wait", "hosts"});
    Deployment d;
    d.source = file_;
    const YAML::Node name = reader_.Required(root_, "name", "name");
    d.name = reader_.String(name, "name");
    if (!std::regex_match(d.name, std::regex("[a-z0-9_-]{1,64}"))) {
      reader_.Fail(name, "name", config::Render(name),
                   "must match [a-z0-9_-]{1,64} (it names files and systemd units)");
    }
    const YAML::Node scenario = reader_.Required(root_, "scenario", "scenario");
    d.scenario_file = File(scenario, "scenario");
    d.scenario = LoadScenarioFile(d.scenario_file.string());
    if (root_["domain"]) d.domain = reader_.DomainId(root_["domain"], "domain");
    if (root_["lease"]) d.lease_s = reader_.InRange(root_["lease"], "lease", 0.1, 10.0);
    if (root_["spdp_interval"]) {
      d.spdp_interval_s = reader_.InRange(root_["spdp_interval"], "spdp_interval", 0.05, 30.0);
    }
    if (const YAML::Node bin = root_["bin_dir"]) {
      d.bin_dir = AbsoluteDir(bin, "bin_dir", false);
      if (d.bin_dir.find_first_of("\"'\\") != std::string::npos) {
        reader_.Fail(bin, "bin_dir", config::Render(bin),
                     "must not contain quotes or '\\': systemd refuses such a program path");
      }
    }
    if (root_["install_dir"]) {
      d.install_dir = AbsoluteDir(root_["install_dir"], "install_dir", true);
    }
    if (root_["start_wait"]) {
      d.start_wait_s =
          reader_.InRange(root_["start_wait"], "start_wait", kMinStartWaitS, kMaxStartWaitS);
    }
    const YAML::Node hosts = reader_.Sequence(reader_.Required(root_, "hosts", "hosts"), "hosts");
    std::set<std::string> names, addresses;
    for (std::size_t i = 0; i < hosts.size(); ++i) {
      const std::string f = "hosts[" + std::to_string(i) + "]";
      d.hosts.push_back(Host(hosts[i], f));
      if (!names.insert(d.hosts.back().name).second) {
        reader_.Fail(hosts[i]["name"], f + ".name", d.hosts.back().name, "is used twice");
      }
      if (!addresses.insert(d.hosts.back().address).second) {
        reader_.Fail(hosts[i]["address"], f + ".address", d.hosts.back().address, "is used twice");
      }
    }
    CheckProcesses(d, hosts);
    return d;
  }

 private:
  fs::path File(const YAML::Node& node, const std::string& field) const {
    const fs::path p = reader_.String(node, field);
    const fs::path full = p.is_absolute() ? p : file_.parent_path() / p;
    // The error_code overloads: a path the OS refuses (e.g. ENAMETOOLONG, found by
    // fuzz/deploy_config) is bad input like a missing file, not an exception.
    std::error_code ec;
    const fs::file_status st = fs::status(full, ec);
    if (!fs::is_regular_file(st)) {
      const bool missing = !ec || st.type() == fs::file_type::not_found;
      reader_.Fail(node, field, config::Render(node),
                   missing ? "no such file (" + full.string() + ")"
                           : "cannot be read (" + full.string() + "): " + ec.message());
    }
    fs::path canonical = fs::weakly_canonical(full, ec);
    if (ec) reader_.Fail(node, field, config::Render(node), "cannot be resolved: " + ec.message());
    return canonical;
  }

  /// A string that goes into launch scripts and units, where it is quoted (emit.cpp): refused
  /// only when no quoting carries it (control characters; the Reader refuses invalid UTF-8 in
  /// the whole file) or it is too long.
  std::string Word(const YAML::Node& node, const std::string& field) const {
    const std::string s = reader_.String(node, field);
    if (s.size() > kMaxWordBytes) {
      reader_.Fail(node, field, config::Render(node),
                   "is " + std::to_string(s.size()) + " bytes long; at most " +
                       std::to_string(kMaxWordBytes) + " (PATH_MAX, with room for file names)");
    }
    const auto control = std::find_if(s.begin(), s.end(), [](char c) {
      return static_cast<unsigned char>(c) < 0x20 || c == 0x7F;
    });
    if (control != s.end()) {
      reader_.Fail(node, field, config::Render(node),
                   "contains a control character (code " +
                       std::to_string(static_cast<unsigned char>(*control)) +
                       "), which launch scripts and systemd units cannot carry");
    }
    return s;
  }

  /// An absolute directory on the hosts, lexically normalised, without a trailing '/'.
  /// `in_uri`: it becomes part of CYCLONEDDS_URI, whose file list is comma-separated.
  std::string AbsoluteDir(const YAML::Node& node, const std::string& field, bool in_uri) const {
    const std::string s = Word(node, field);
    if (s.front() != '/') {
      reader_.Fail(node, field, config::Render(node), "must be an absolute path on the hosts");
    }
    if (in_uri && s.find(',') != std::string::npos) {
      reader_.Fail(
          node, field, config::Render(node),
          "must not contain ',': CYCLONEDDS_URI separates configuration files with commas");
    }
    std::string normal = fs::path(s).lexically_normal().string();
    while (normal.size() > 1 && normal.back() == '/') normal.pop_back();
    return normal;
  }

  HostSpec Host(const YAML::Node& node, const std::string& field) const {
    reader_.Fields(node, field, {"name", "address", "interface", "xmit_loss_permille", "run"});
    HostSpec h;
    const YAML::Node name = reader_.Required(node, "name", field + ".name");
    h.name = reader_.String(name, field + ".name");
    if (!std::regex_match(h.name, std::regex("[A-Za-z0-9_-]{1,63}"))) {
      reader_.Fail(name, field + ".name", config::Render(name),
                   "must match [A-Za-z0-9_-]{1,63} (a host name label; it names directories)");
    }
    const YAML::Node address = reader_.Required(node, "address", field + ".address");
    h.address = reader_.String(address, field + ".address");
    in_addr parsed{};
    if (inet_pton(AF_INET, h.address.c_str(), &parsed) != 1) {
      reader_.Fail(address, field + ".address", config::Render(address),
                   "must be a dotted IPv4 address");
    }
    const YAML::Node iface = reader_.Required(node, "interface", field + ".interface");
    h.interface = reader_.String(iface, field + ".interface");
    if (!std::regex_match(h.interface, std::regex("[A-Za-z0-9_.:-]{1,15}"))) {
      reader_.Fail(iface, field + ".interface", config::Render(iface),
                   "is not an interface name ([A-Za-z0-9_.:-]{1,15})");
    }
    if (node["xmit_loss_permille"]) {
      h.xmit_loss_permille =
          reader_.IntInRange(node["xmit_loss_permille"], field + ".xmit_loss_permille", 0, 999);
    }
    const YAML::Node run =
        reader_.Sequence(reader_.Required(node, "run", field + ".run"), field + ".run");
    for (std::size_t i = 0; i < run.size(); ++i) {
      h.run.push_back(Process(run[i], field + ".run[" + std::to_string(i) + "]"));
    }
    return h;
  }

  ProcessSpec Process(const YAML::Node& node, const std::string& field) const {
    reader_.Fields(node, field, {"process", "id", "config", "out", "strength", "args"});
    const YAML::Node kind = reader_.Required(node, "process", field + ".process");
    const std::string k =
        reader_.OneOf(kind, field + ".process",
                      {"coordinator", "simworld", "mocap", "recorder", "agent", "driver"});
    ProcessSpec p;
    p.kind = kKinds.at(k);
    const bool has_id = p.kind == Kind::kAgent || p.kind == Kind::kDriver;
    const bool has_config = p.kind == Kind::kMocap || p.kind == Kind::kDriver;
    const auto allow = [&](const char* key, bool allowed) {
      if (node[key] && !allowed) {
        reader_.Fail(node[key], field + "." + key, config::Render(node[key]),
                     "does not apply to process " + k);
      }
      if (!node[key] && allowed && std::string(key) != "out" && std::string(key) != "strength") {
        reader_.Fail(node, field + "." + key, "", "is required for process " + k);
      }
    };
    allow("id", has_id);
    allow("config", has_config);
    allow("out", p.kind == Kind::kRecorder);
    allow("strength", p.kind == Kind::kCoordinator);
    if (p.kind == Kind::kDriver) p.ids = {reader_.Int(node["id"], field + ".id")};
    if (p.kind == Kind::kAgent) {
      const YAML::Node id = node["id"];
      const config::RobotIds parsed = config::ParseRobotIds(reader_.String(id, field + ".id"));
      if (!parsed.error.empty()) reader_.Fail(id, field + ".id", config::Render(id), parsed.error);
      p.ids = parsed.ids;
    }
    if (has_config) p.config = File(node["config"], field + ".config");
    if (node["out"]) p.out = Word(node["out"], field + ".out");
    if (p.kind == Kind::kRecorder && p.out.empty()) p.out = "run";
    if (node["strength"]) {
      p.strength = reader_.IntInRange(node["strength"], field + ".strength", 1, 1 << 30);
    }
    if (node["args"]) {
      const YAML::Node args = reader_.Sequence(node["args"], field + ".args");
      for (std::size_t i = 0; i < args.size(); ++i) {
        p.args.push_back(Word(args[i], field + ".args[" + std::to_string(i) + "]"));
      }
    }
    return p;
  }

  void CheckProcesses(const Deployment& d, const YAML::Node& hosts) const {
    std::map<Kind, int> count;
    std::map<int, int> agents, drivers;
    std::set<int> strengths;
    for (std::size_t h = 0; h < d.hosts.size(); ++h) {
      for (std::size_t i = 0; i < d.hosts[h].run.size(); ++i) {
        const ProcessSpec& p = d.hosts[h].run[i];
        const YAML::Node node = hosts[h]["run"][i];
        const std::string f = "hosts[" + std::to_string(h) + "].run[" + std::to_string(i) + "]";
        ++count[p.kind];
        if (p.kind == Kind::kCoordinator && !strengths.insert(p.strength).second) {
          reader_.Fail(node, f + ".strength", std::to_string(p.strength),
                       "two coordinators with one strength: give the standby a lower one");
        }
        for (int id : p.ids) {
          // A list names the robot at fault; a single id is the value itself.
          const std::string value = config::Render(node["id"]);
          const std::string robot_of =
              p.ids.size() > 1 ? "robot " + std::to_string(id) + " " : std::string();
          const auto robot = std::find_if(d.scenario.robots.begin(), d.scenario.robots.end(),
                                          [&](const RobotSpec& r) { return r.id == id; });
          if (robot == d.scenario.robots.end()) {
            reader_.Fail(node["id"], f + ".id", value,
                         robot_of + "is not a robot of the scenario " + d.scenario_file.string());
          }
          if (p.kind == Kind::kAgent && robot->script) {
            reader_.Fail(node["id"], f + ".id", value,
                         robot_of + "is a scripted robot: it has no agent");
          }
          auto& seen = p.kind == Kind::kAgent ? agents : drivers;
          if (seen.contains(id)) {
            reader_.Fail(node["id"], f + ".id", value,
                         robot_of + "has a second " + KindName(p.kind));
          }
          seen[id] = static_cast<int>(h);
        }
      }
    }
    const int worlds = count[Kind::kSimworld] + count[Kind::kMocap];
    if (worlds != 1) {
      reader_.Fail(root_["hosts"], "hosts", std::to_string(worlds) + " world processes",
                   "need exactly one simworld or mocap");
    }
    if (count[Kind::kCoordinator] == 0) {
      reader_.Fail(root_["hosts"], "hosts", "", "no host runs a coordinator");
    }
    if (count[Kind::kRecorder] > 1) {
      reader_.Fail(root_["hosts"], "hosts", std::to_string(count[Kind::kRecorder]) + " recorders",
                   "at most one recorder");
    }
    for (const RobotSpec& r : d.scenario.robots) {
      if (!r.script && !agents.contains(r.id)) {
        reader_.Fail(root_["hosts"], "hosts", "robot " + std::to_string(r.id),
                     "no host runs its agent");
      }
    }
    for (const auto& [id, host] : drivers) {
      if (!agents.contains(id)) {
        reader_.Fail(hosts[host], "hosts[" + std::to_string(host) + "]",
                     "driver " + std::to_string(id), "has no agent (scripted robot?)");
      }
    }
  }

  fs::path file_;
  config::Reader reader_;
  YAML::Node root_;
};

}  // namespace

const char* ProgramName(Kind kind) {
  switch (kind) {
    case Kind::kCoordinator:
      return "swarm-coordinator";
    case Kind::kSimworld:
      return "swarm-simworld";
    case Kind::kMocap:
      return "swarm-mocap";
    case Kind::kRecorder:
      return "swarm-recorder";
    case Kind::kAgent:
      return "swarm-agent";
    case Kind::kDriver:
      return "swarm-driver";
  }
  return "?";
}

// The program name after its "swarm-" prefix.
const char* KindName(Kind kind) {
  return ProgramName(kind) + std::char_traits<char>::length("swarm-");
}

std::string ProcessName(const ProcessSpec& p) {
  std::string name = KindName(p.kind);
  if (!p.ids.empty()) name += "-" + config::DescribeRobotIds(p.ids);
  if (p.kind == Kind::kCoordinator && p.strength != 100) name += "-" + std::to_string(p.strength);
  return name;
}

const HostSpec& Deployment::WorldHost() const {
  for (const HostSpec& h : hosts) {
    for (const ProcessSpec& p : h.run) {
      if (p.kind == Kind::kSimworld || p.kind == Kind::kMocap) return h;
    }
  }
  throw std::logic_error("deployment without a world process");  // LoadDeploymentFile refuses
}

int Deployment::MaxProcessesPerHost() const {
  std::size_t most = 0;
  for (const HostSpec& h : hosts) most = std::max(most, h.run.size());
  return static_cast<int>(most);
}

Deployment LoadDeploymentFile(const std::filesystem::path& path) { return Parser(path).Parse(); }

}  // namespace swarm::deploy
