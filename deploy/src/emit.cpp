#include "swarm/deploy/emit.hpp"

#include <fstream>
#include <iomanip>
#include <set>
#include <sstream>
#include <string_view>

#include "swarm/config/robot_ids.hpp"

namespace swarm::deploy {
namespace {

namespace fs = std::filesystem;
using Kind = ProcessSpec::Kind;

/// One command-line word: literal text, or a path inside the host's directory, which the
/// launch script resolves beside itself and a unit under install_dir/HOST.
struct Arg {
  std::string text;
  bool host_path = false;
};

std::string Ms(double s) { return std::to_string(static_cast<long long>(s * 1000 + 0.5)) + "ms"; }

std::string Number(double x) {
  std::ostringstream o;
  o << std::setprecision(15) << x;
  return o.str();
}

/// True when no character of `s` is special to bash or to systemd's unquoting.
bool Inert(const std::string& s) {
  return !s.empty() && s.find_first_not_of(
                           "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz"
                           "0123456789_-.,/:=@+") == std::string::npos;
}

/// One bash word that is `s` literally: as it is when every character is inert, else in single
/// quotes (inside which nothing is special but the quote itself, written '\'').
std::string ShellQuote(const std::string& s) {
  if (Inert(s)) return s;
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

/// `s` with systemd's specifier character escaped ("%" -> "%%"), for unit settings that expand
/// specifiers but take no quotes (WorkingDirectory=).
std::string UnitLiteral(const std::string& s) {
  std::string out;
  for (char c : s) out += c == '%' ? std::string("%%") : std::string(1, c);
  return out;
}

/// One word of a unit setting that systemd unquotes (ExecStart=, Environment=; systemd.syntax(7)
/// "Quoting") and reads back as `s`: as it is when inert, else in double quotes with '\\' and '"'
/// escaped; '%' doubled (specifiers, expanded everywhere) and, for `variables` (a command
/// line's arguments, not its program: systemd.service(5) "Command lines"), '$' doubled. Quoted,
/// a lone ";" is no command separator.
std::string UnitQuote(const std::string& s, bool variables) {
  if (Inert(s)) return s;
  std::string out = "\"";
  for (char c : s) {
    if (c == '\\' || c == '"') out += '\\';
    if (c == '%' || (variables && c == '$')) out += c;
    out += c;
  }
  return out + "\"";
}

/// `s` for a comment line of an emitted file (a bash or unit comment, an XML comment): only
/// inert characters, no newline that would end the comment and no "--" that ends XML's.
std::string CommentSafe(const std::string& s) {
  std::string out;
  for (char c : s) {
    const bool inert = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                       std::string_view("._+,@=/:() ").find(c) != std::string_view::npos ||
                       (c == '-' && (out.empty() || out.back() != '-'));
    out += inert ? c : '_';
  }
  return out;
}

std::string ConfigFileName(const ProcessSpec& p) {
  return p.kind == Kind::kMocap ? "mocap.yaml" : "driver-" + std::to_string(p.ids.at(0)) + ".yaml";
}

/// How many processes read swarm/pose (the world waits for them) and write swarm/command.
std::pair<int, int> PoseReadersAndCommandWriters(const Deployment& d) {
  int readers = 0, writers = 0;
  for (const HostSpec& h : d.hosts) {
    for (const ProcessSpec& p : h.run) {
      if (p.kind == Kind::kAgent) writers += static_cast<int>(p.ids.size());  // one per robot
      if (p.kind != Kind::kSimworld && p.kind != Kind::kMocap) ++readers;
    }
  }
  return {readers, writers};
}

bool HasRecorder(const Deployment& d) {
  for (const HostSpec& h : d.hosts)
    for (const ProcessSpec& p : h.run)
      if (p.kind == Kind::kRecorder) return true;
  return false;
}

std::vector<Arg> Arguments(const Deployment& d, const ProcessSpec& p, bool secured) {
  std::vector<Arg> a{{"--domain", false}, {std::to_string(d.domain), false}};
  const std::string wait = Number(d.start_wait_s);
  const auto [readers, writers] = PoseReadersAndCommandWriters(d);
  switch (p.kind) {
    case Kind::kCoordinator:
      a.insert(a.end(), {{"--scenario-wait", false},
                         {wait, false},
                         {"--strength", false},
                         {std::to_string(p.strength), false}});
      break;
    case Kind::kSimworld:
      a.insert(a.end(), {{"--scenario", false},
                         {"scenario.yaml", true},
                         {"--wait-peers", false},
                         {wait, false},
                         {"--peers", false},
                         {std::to_string(readers), false},
                         {"--command-writers", false},
                         {std::to_string(writers), false}});
      if (!HasRecorder(d)) a.push_back({"--no-recorder", false});
      break;
    case Kind::kMocap:
      a.insert(a.end(), {{"--config", false},
                         {ConfigFileName(p), true},
                         {"--scenario", false},
                         {"scenario.yaml", true},
                         {"--wait-ready", false},
                         {"--wait-peers", false},
                         {wait, false}});
      if (!HasRecorder(d)) a.push_back({"--no-recorder", false});
      break;
    case Kind::kRecorder:
      a.insert(a.end(), {{"--scenario-wait", false},
                         {wait, false},
                         {"--out", false},
                         {p.out, p.out.front() != '/'}});
      break;
    case Kind::kAgent:
      a.insert(a.end(), {{"--scenario-wait", false},
                         {wait, false},
                         {"--id", false},
                         {config::DescribeRobotIds(p.ids), false}});
      break;
    case Kind::kDriver:
      a.insert(a.end(), {{"--scenario-wait", false},
                         {wait, false},
                         {"--id", false},
                         {std::to_string(p.ids.at(0)), false},
                         {"--config", false},
                         {ConfigFileName(p), true}});
      break;
  }
  if (secured) {
    a.insert(
        a.end(),
        {{"--keys", false}, {kHostKeyDir, true}, {"--identity", false}, {ProcessName(p), false}});
  }
  for (const std::string& extra : p.args) a.push_back({extra, false});
  return a;
}

/// One comment line saying where the file came from; `comment` starts it. No "--" (XML
/// comments end at one), no character that could end the line.
std::string Header(const Deployment& d, const HostSpec& h, const char* comment) {
  std::ostringstream o;
  o << " Generated by swarm deploy from " << d.source.filename().string() << " for host " << h.name
    << " (" << h.address << " on " << h.interface << ") of deployment " << d.name
    << ". Do not edit: change the deployment and emit again.";
  return comment + CommentSafe(o.str()) + "\n";
}

std::string LaunchScript(const Deployment& d, const HostSpec& h, bool secured) {
  std::ostringstream o;
  o << "#!/usr/bin/env bash\n" << Header(d, h, "#");
  o << R"SH(#
# Starts this host's processes, logs each to logs/<process>.log (SWARM_LOG_DIR overrides),
# forwards SIGINT/SIGTERM to them, stops the others when one fails, and exits with the first
# non-zero status (0 when every process finished or was stopped).
set -u
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
)SH";
  o << "bin=" << ShellQuote(d.bin_dir) << "\n";
  o << R"SH([[ -n "${SWARM_BIN_DIR:-}" ]] && bin=$SWARM_BIN_DIR
logs="${SWARM_LOG_DIR:-$here/logs}"
if [[ $here == *,* ]]; then
  # Cyclone DDS reads CYCLONEDDS_URI as a comma-separated list of files.
  echo "launch: $here has a ',' in its path, which CYCLONEDDS_URI cannot name: move it" >&2
  exit 2
fi
export CYCLONEDDS_URI="file://$here/cyclonedds.xml"
cd "$here"  # relative paths in process arguments are inside this directory (as for systemd)
)SH";
  o << "export SWARM_HOST=" << h.name << "  # names this host in peers' logs\n";
  o << R"SH(mkdir -p "$logs"

declare -A names=()
start() {
  local name=$1
  shift
  "$@" >"$logs/$name.log" 2>&1 &
  names[$!]=$name
  echo "launch: started $name (pid $!)"
}
stop_all() {
  for pid in "${!names[@]}"; do kill -TERM "$pid" 2>/dev/null; done
}
trap stop_all INT TERM
trap stop_all EXIT  # also if this script itself fails: never leave a process behind

)SH";
  for (const ProcessSpec& p : h.run) {
    o << "start " << ProcessName(p) << " \"$bin/" << ProgramName(p.kind) << "\"";
    for (const Arg& a : Arguments(d, p, secured)) {
      o << " " << (a.host_path ? "\"$here\"/" + ShellQuote(a.text) : ShellQuote(a.text));
    }
    o << "\n";
  }
  o << R"SH(
status=0
while ((${#names[@]} > 0)); do
  done_pid=
  wait -n -p done_pid "${!names[@]}"
  rc=$?
  [[ -z "${done_pid:-}" ]] && continue  # a signal interrupted the wait: the trap forwarded it
  name=${names[$done_pid]}
  unset "names[$done_pid]"
  echo "launch: $name exited with status $rc"
  if ((rc != 0)); then
    ((status == 0)) && status=$rc
    stop_all
  fi
done
exit "$status"
)SH";
  return o.str();
}

std::string UnitName(const Deployment& d, const ProcessSpec& p) {
  return "swarm-" + d.name + "-" + ProcessName(p) + ".service";
}

std::string Unit(const Deployment& d, const HostSpec& h, const ProcessSpec& p, bool secured) {
  const std::string root = d.install_dir + "/" + h.name;
  std::ostringstream o;
  o << Header(d, h, "#");
  // Names are [A-Za-z0-9_-] (deployment.cpp); paths and arguments may hold anything systemd
  // can quote.
  o << "[Unit]\nDescription=swarm " << ProcessName(p) << " (deployment " << d.name << ", host "
    << h.name << ")\nAfter=network-online.target\nWants=network-online.target\nPartOf=swarm-"
    << d.name << ".target\n\n[Service]\nType=simple\nEnvironment="
    << UnitQuote("CYCLONEDDS_URI=file://" + root + "/cyclonedds.xml", false)
    << "\nEnvironment=SWARM_HOST=" << h.name << "\nWorkingDirectory=" << UnitLiteral(root)
    << "\nExecStart=" << UnitQuote(d.bin_dir + "/" + ProgramName(p.kind), false);
  for (const Arg& a : Arguments(d, p, secured)) {
    o << " " << UnitQuote(a.host_path ? root + "/" + a.text : a.text, true);
  }
  // The processes zero their robot's command and leave DDS on SIGTERM (exit 0).
  o << "\nKillSignal=SIGTERM\nTimeoutStopSec=5\nRestart=no\n\n[Install]\nWantedBy=swarm-" << d.name
    << ".target\n";
  return o.str();
}

std::string Target(const Deployment& d, const HostSpec& h) {
  std::ostringstream o;
  o << Header(d, h, "#") << "[Unit]\nDescription=swarm deployment " << d.name << " on host "
    << h.name << "\nWants=";
  for (std::size_t i = 0; i < h.run.size(); ++i) o << (i ? " " : "") << UnitName(d, h.run[i]);
  o << "\n\n[Install]\nWantedBy=multi-user.target\n";
  return o.str();
}

std::string Readme(const Deployment& d, const HostSpec& h, bool secured) {
  std::ostringstream o;
  o << Header(d, h, "#") << "\nProcesses on this host:\n";
  for (const ProcessSpec& p : h.run) o << "  " << ProcessName(p) << "\n";
  o << "\nBy hand:   ./launch.sh          (Ctrl-C stops every process; logs in logs/)\n"
    << "systemd:   copy this directory to " << d.install_dir << "/" << h.name
    << ", then\n           cp systemd/* /etc/systemd/system/ && systemctl daemon-reload\n"
    << "           systemctl start swarm-" << d.name << ".target\n"
    << "DDS:       cyclonedds.xml (interface " << h.interface << ", unicast peers, lease "
    << Number(d.lease_s) << " s)\n";
  if (secured) {
    o << "Security:  " << kHostKeyDir
      << "/ (DDS Security: the CA certificates, the governance and this host's identities,\n"
         "           each process joins as its own name; key.pem files are private keys, mode\n"
         "           0600: copy with modes kept, e.g. rsync -a or scp -rp, and to no other host)\n";
  }
  return o.str();
}

std::string ReadFile(const fs::path& p) {
  std::ifstream in(p);
  if (!in) throw ConfigError(p.string(), "", "", "cannot read the file");
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace

std::string CycloneConfigXml(const Deployment& d, const HostSpec& host) {
  std::ostringstream o;
  o << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<!--" << Header(d, host, "")
    << "  Only interface " << CommentSafe(host.interface)
    << "; no multicast (unreliable over Wi-Fi): participants find each other at the\n"
       "  unicast peer addresses, on the ports of participant indices 0.."
    << d.MaxProcessesPerHost() + 1
    << " (the busiest host's processes plus one for a tool).\n"
       "  Lease: a peer that stops talking (lost link, dead host) is dropped after it.\n-->\n";
  o << "<CycloneDDS>\n  <Domain id=\"any\">\n    <General>\n      <Interfaces>\n"
    << "        <NetworkInterface name=\"" << host.interface << "\"/>\n      </Interfaces>\n"
    << "      <AllowMulticast>false</AllowMulticast>\n    </General>\n    <Discovery>\n"
    << "      <ParticipantIndex>auto</ParticipantIndex>\n"
    << "      <MaxAutoParticipantIndex>" << d.MaxProcessesPerHost() + 1
    << "</MaxAutoParticipantIndex>\n      <Peers>\n";
  for (const HostSpec& h : d.hosts) o << "        <Peer address=\"" << h.address << "\"/>\n";
  o << "      </Peers>\n      <LeaseDuration>" << Ms(d.lease_s) << "</LeaseDuration>\n"
    << "      <SPDPInterval>" << Ms(d.spdp_interval_s) << "</SPDPInterval>\n"
    << "    </Discovery>\n";
  if (host.xmit_loss_permille > 0) {
    o << "    <Internal>\n      <Test>\n        <XmitLossiness>" << host.xmit_loss_permille
      << "</XmitLossiness>\n      </Test>\n    </Internal>\n";
  }
  o << "  </Domain>\n</CycloneDDS>\n";
  return o.str();
}

HostFiles EmitHost(const Deployment& d, const HostSpec& host, bool secured) {
  HostFiles files;
  files["cyclonedds.xml"] = CycloneConfigXml(d, host);
  files["launch.sh"] = LaunchScript(d, host, secured);
  files["README.txt"] = Readme(d, host, secured);
  files["systemd/swarm-" + d.name + ".target"] = Target(d, host);
  for (const ProcessSpec& p : host.run) {
    files["systemd/" + UnitName(d, p)] = Unit(d, host, p, secured);
    if (!p.config.empty()) files[ConfigFileName(p)] = ReadFile(p.config);
    if (p.kind == Kind::kSimworld || p.kind == Kind::kMocap) {
      files["scenario.yaml"] = ReadFile(d.scenario_file);
    }
  }
  return files;
}

int EmitAll(const Deployment& d, const fs::path& dir, bool secured) {
  int written = 0;
  for (const HostSpec& host : d.hosts) {
    for (const auto& [rel, text] : EmitHost(d, host, secured)) {
      const fs::path path = dir / host.name / rel;
      fs::create_directories(path.parent_path());
      std::ofstream out(path, std::ios::trunc);
      out << text;
      if (!out.flush()) throw std::runtime_error(path.string() + ": cannot write");
      if (rel == "launch.sh") {
        fs::permissions(path,
                        fs::perms::owner_exec | fs::perms::group_exec | fs::perms::others_exec,
                        fs::perm_options::add);
      }
      ++written;
    }
  }
  return written;
}

}  // namespace swarm::deploy
