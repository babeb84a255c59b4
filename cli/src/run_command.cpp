// `swarm run`: every process of a distributed run on this host, supervised.
//
// The world process (--world):
//   sim (default)  swarm-simworld --scenario SCENARIO: publishes the scenario, poses and the end.
//   mocap          swarm-mocap --config FILE (live: VRPN trackers and/or ROS 2 pose topics:
//                  PoseStamped, RigidBodies or NamedPoseArray). The bridge publishes poses only:
//                  the coordinator, agents and recorder get --scenario SCENARIO; the launcher
//                  watches swarm/pose and sends the bridge SIGTERM once the scenario's duration has
//                  passed since its first frame (start-up, however slow, is not counted), the
//                  bridge then publishes RunControl finished and everyone exits.
//   replay         swarm-mocap --replay LOG --speed X: a recorded log.csv or run.mcap played
//                  back as poses (real-time agents recompute the commands); the run ends at the
//                  end of the log (the bridge publishes RunControl finished). Consumers get
//                  --scenario.
// mocap and replay are real time only (no --lockstep); the bridge gets --scenario too (it
// checks that the robot ids match and publishes the scenario) and --wait-ready so no consumer
// misses the first frame. A world that rejects its input (exit 2) ends the run at once with
// exit 2.
//
// The end: every process but the world exits by itself once it sees RunControl. The launcher
// waits for them together (5 s), and for the recorder until it has written its summary (up to
// kRecorderWait, saying so when it takes long); only then is anything still running stopped,
// all at once (SIGTERM, kStopGrace, SIGKILL). Ctrl-C sends SIGTERM to every process at once
// and waits the same way, so the recorder still writes what it has.
// Secured (--keys DIR, or --secure: a fresh keystore in OUT/keys), each process joins with its
// own identity, named as it is launched.
// --view also starts swarm-view (first, with --scenario so it serves at once; it exits 2 s
// after the run ends) and prints its URL.
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "commands.hpp"
#include "interrupt.hpp"
#include "swarm/config/robot_ids.hpp"
#include "swarm/launch/group.hpp"
#include "swarm/runtime/access_policy.hpp"
#include "swarm/runtime/bus.hpp"
#include "swarm/runtime/security_config.hpp"
#include "swarm/runtime/topics.hpp"
#include "swarm/scenario/load.hpp"
#include "swarm/security/keystore.hpp"

namespace swarm::cli {
namespace {

namespace fs = std::filesystem;
using std::chrono::milliseconds;

/// How long the others may take to exit after the world ended the run.
constexpr milliseconds kPeerExitWait{5000};
/// How long the recorder may take to write its log and summary after the run ended.
constexpr milliseconds kRecorderWait{60000};

struct RunOptions {
  std::string scenario;
  std::string out_dir;
  bool lockstep = false;
  int domain = 0;
  double timeout_s = 0.0;     // 0: derived from the scenario's duration
  std::string world = "sim";  // sim, mocap or replay
  std::string mocap_config;
  std::string replay_log;
  double speed = 1.0;
  bool view = false;
  int view_port = 8765;
  std::string keys_dir;  // a secured domain: the keystore of `swarm keys`
  bool secure = false;   // a secured domain with a fresh keystore in OUT/keys
  int robots_per_agent = 1;
};

// The runtime's programs sit beside this one (build/bin or the install prefix's bin).
fs::path ProgramDir() { return fs::read_symlink("/proc/self/exe").parent_path(); }

struct Launch {
  std::string name;
  std::vector<std::string> argv;
};

std::vector<Launch> Plan(const Scenario& s, const RunOptions& o, const fs::path& out) {
  const std::string bin = ProgramDir().string() + "/";
  const std::vector<std::string> common = {"--domain", std::to_string(o.domain)};
  auto with = [&](std::vector<std::string> argv) {
    argv.insert(argv.end(), common.begin(), common.end());
    if (o.lockstep) argv.emplace_back("--lockstep");
    return argv;
  };
  // Consumers first, the world last: in lockstep it waits for all of them anyway.
  // Without simworld nobody publishes the scenario document: consumers read the file.
  auto consumer = [&](std::vector<std::string> argv) {
    argv = with(std::move(argv));
    if (o.world != "sim") argv.insert(argv.end(), {"--scenario", o.scenario});
    return argv;
  };
  std::vector<Launch> plan;
  if (o.view) {
    plan.push_back({"view", with({bin + "swarm-view", "--scenario", o.scenario, "--port",
                                  std::to_string(o.view_port), "--exit-after-run", "2"})});
  }
  plan.push_back({"recorder", consumer({bin + "swarm-recorder", "--out", out.string()})});
  plan.push_back({"coordinator", consumer({bin + "swarm-coordinator"})});
  const std::vector<std::vector<int>> agents = runtime::AgentGroups(s, o.robots_per_agent);
  for (const std::vector<int>& ids : agents) {
    plan.push_back({runtime::AgentName(ids),
                    consumer({bin + "swarm-agent", "--id", config::DescribeRobotIds(ids)})});
  }
  if (o.world == "sim") {
    std::vector<std::string> argv = {bin + "swarm-simworld", "--scenario", o.scenario};
    // Its default counts a pose reader per robot's agent; here: recorder, coordinator, agents.
    if (o.robots_per_agent > 1)
      argv.insert(argv.end(), {"--peers", std::to_string(2 + agents.size())});
    plan.push_back({"simworld", with(std::move(argv))});
  } else {
    std::vector<std::string> argv = {bin + "swarm-mocap"};
    if (o.world == "mocap") {
      argv.insert(argv.end(), {"--config", o.mocap_config});
    } else {
      std::ostringstream speed;
      speed.precision(17);
      speed << o.speed;
      argv.insert(argv.end(), {"--replay", o.replay_log, "--speed", speed.str()});
    }
    argv.insert(argv.end(), {"--scenario", o.scenario, "--wait-ready"});
    plan.push_back({"mocap", with(std::move(argv))});
  }
  // Secured: each process joins with its own identity, named as it is launched (the names
  // `swarm keys issue` gives: runtime/access_policy.hpp ScenarioIdentities).
  if (!o.keys_dir.empty()) {
    for (Launch& l : plan)
      l.argv.insert(l.argv.end(), {"--keys", o.keys_dir, "--identity", l.name});
  }
  return plan;
}

std::string ReadFile(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// The last non-empty line of a log file (a rejected input's message).
std::string LastLine(const fs::path& p) {
  std::istringstream in(ReadFile(p));
  std::string line, last;
  while (std::getline(in, line)) {
    if (!line.empty()) last = line;
  }
  return last;
}

/// --secure: a fresh keystore OUT/keys for `scenario` (replacing an older one there), every
/// identity of a run issued; returns its path.
fs::path FreshKeystore(const Scenario& scenario, int robots_per_agent, const fs::path& out) {
  const fs::path keys = fs::absolute(out / "keys");
  fs::remove_all(keys);
  const security::Keystore store(keys);
  security::InitKeystore(store, scenario.name, security::kDefaultCaDays);
  runtime::IssueScenarioKeys(store, scenario, security::DataProtection::kEncrypt,
                             security::kDefaultIdentityDays, robots_per_agent);
  return keys;
}

int RunDistributed(RunOptions o) {
  if (o.world == "sim" && (!o.mocap_config.empty() || !o.replay_log.empty())) {
    std::fprintf(stderr,
                 "swarm run: --mocap-config needs --world mocap, --replay --world replay\n");
    return kExitBadInput;
  }
  if (o.world == "mocap" && (o.mocap_config.empty() || !o.replay_log.empty())) {
    std::fprintf(stderr, "swarm run: --world mocap needs --mocap-config FILE (and no --replay)\n");
    return kExitBadInput;
  }
  if (o.world == "replay" && (o.replay_log.empty() || !o.mocap_config.empty())) {
    std::fprintf(stderr,
                 "swarm run: --world replay needs --replay LOG.csv or run.mcap (and no "
                 "--mocap-config)\n");
    return kExitBadInput;
  }
  if (o.world != "sim" && o.lockstep) {
    std::fprintf(stderr,
                 "swarm run: --lockstep needs --world sim (a tracker or a log does not "
                 "wait for commands)\n");
    return kExitBadInput;
  }
  if (o.world != "replay" && o.speed != 1.0) {
    std::fprintf(stderr, "swarm run: --speed needs --world replay\n");
    return kExitBadInput;
  }
  const Scenario scenario = LoadScenarioFile(o.scenario);
  const fs::path out = o.out_dir;
  const fs::path logs = out / "processes";
  fs::create_directories(logs);
  if (o.secure) {
    o.keys_dir = FreshKeystore(scenario, o.robots_per_agent, out).string();
    std::fprintf(stderr,
                 "swarm run: secured (topic data encrypted) with a fresh keystore in %s: one "
                 "identity per process; it holds the CA keys too (reuse it with --keys, or "
                 "delete it)\n",
                 o.keys_dir.c_str());
  }
  CatchInterrupts();

  // Replay: the log is assumed about as long as the scenario (else give --timeout).
  const double timeout_s =
      o.timeout_s > 0
          ? o.timeout_s
          : (o.lockstep ? 60.0 + scenario.duration_s * 2.0
                        : 30.0 + scenario.duration_s * 1.5 / (o.world == "replay" ? o.speed : 1.0));
  const std::vector<Launch> plan = Plan(scenario, o, out);
  // A keystore issued for another grouping (or scenario) lacks some identity: say which before
  // anything starts.
  if (!o.keys_dir.empty()) {
    const security::Keystore store(o.keys_dir);
    for (const Launch& l : plan) {
      if (fs::exists(store.identity_dir(l.name))) continue;
      std::fprintf(stderr,
                   "swarm run: --keys %s has no identity '%s' (issue one for this run: swarm keys "
                   "issue %s --scenario %s --robots-per-agent %d)\n",
                   o.keys_dir.c_str(), l.name.c_str(), o.keys_dir.c_str(), o.scenario.c_str(),
                   o.robots_per_agent);
      return kExitBadInput;
    }
  }
  launch::ChildGroup group;
  for (const Launch& l : plan) {
    const launch::Child& c = group.Start(l.name, l.argv, logs / (l.name + ".log"));
    std::fprintf(stderr, "swarm run: started %s (pid %d)\n", l.name.c_str(), c.pid());
  }
  if (o.view) {
    std::fprintf(stderr, "swarm run: watch at http://127.0.0.1:%d/ (Foxglove: ws://127.0.0.1:%d)\n",
                 o.view_port, o.view_port);
  }
  const std::size_t world = group.size() - 1;  // Plan: the world last
  std::size_t recorder = 0;
  std::vector<std::size_t> others;
  for (std::size_t i = 0; i < world; ++i) {
    if (group[i].name() == "recorder") {
      recorder = i;
    } else {
      others.push_back(i);
    }
  }

  bool failed = false;
  std::vector<bool> reported(group.size(), false);
  const auto report = [&](std::size_t i, const launch::ExitStatus& st) {
    if (reported[i]) return;
    reported[i] = true;
    if (st.Ok() || Interrupted()) return;
    failed = true;
    std::fprintf(stderr, "swarm run: %s ended with %s (see %s)\n", group[i].name().c_str(),
                 st.Describe().c_str(), (logs / (group[i].name() + ".log")).c_str());
  };

  // The world ends the run; every other process exits when it sees the end on run_control.
  const auto start = std::chrono::steady_clock::now();
  bool world_stopped = false;  // --world mocap: SIGTERM sent after the scenario's duration
  // --world mocap: the launcher's own view of swarm/pose, to time the session from frame 0.
  std::optional<runtime::Bus> watch_bus;
  std::optional<dds::Reader<swarm_msg_PoseFrame>> first_frame;
  std::optional<std::chrono::steady_clock::time_point> first_frame_at;
  if (o.world == "mocap") {
    watch_bus.emplace(
        o.domain, "swarm run (session timer)",
        o.keys_dir.empty()
            ? dds::Qos()
            : runtime::WithSecurity({}, security::Keystore(o.keys_dir).files("launcher")));
    first_frame.emplace(watch_bus->pose(), runtime::topics::PoseQos(1));
  }
  bool world_rejected = false;  // the world exited 2: bad input
  while (!Interrupted()) {
    for (std::size_t i = 0; i < world; ++i) {
      if (auto st = group[i].Poll()) report(i, *st);
    }
    if (auto st = group[world].Poll()) {
      world_rejected = st->signal == 0 && st->code == kExitBadInput;
      report(world, *st);
      break;
    }
    const auto now = std::chrono::steady_clock::now();
    const auto elapsed = now - start;
    if (first_frame && !first_frame_at &&
        first_frame->take([](const swarm_msg_PoseFrame&, const dds_sample_info_t&) {}) > 0) {
      first_frame_at = now;
    }
    if (first_frame_at && !world_stopped &&
        now - *first_frame_at > std::chrono::duration<double>(scenario.duration_s)) {
      std::fprintf(stderr, "swarm run: %.3g s elapsed; stopping the bridge (SIGTERM)\n",
                   scenario.duration_s);
      group[world].Signal(SIGTERM);
      world_stopped = true;
    }
    if (elapsed > std::chrono::duration<double>(timeout_s)) {
      std::fprintf(stderr, "swarm run: no end after %.0f s; stopping every process\n", timeout_s);
      failed = true;
      break;
    }
    std::this_thread::sleep_for(milliseconds(20));
  }
  if (Interrupted()) std::fprintf(stderr, "swarm run: interrupted; stopping every process\n");
  if (world_rejected) {
    std::fprintf(stderr, "swarm run: %s rejected its input: %s\n", group[world].name().c_str(),
                 LastLine(logs / (group[world].name() + ".log")).c_str());
  }

  // Ctrl-C or a rejected input: everyone at once. Otherwise they see the end themselves.
  if (Interrupted() || world_rejected) {
    for (launch::Child& c : group.children()) c.Signal(SIGTERM);
  }
  group.WaitAll(others, Interrupted() || world_rejected ? launch::kStopGrace : kPeerExitWait);
  if (!group.WaitAll({recorder}, milliseconds(2000))) {
    std::fprintf(stderr, "swarm run: waiting up to %lld s for the recorder to finish writing %s\n",
                 static_cast<long long>(kRecorderWait.count() / 1000), out.c_str());
    if (!group.WaitAll({recorder}, kRecorderWait)) {
      std::fprintf(stderr, "swarm run: the recorder did not finish within %lld s; stopping it\n",
                   static_cast<long long>(kRecorderWait.count() / 1000));
    }
  }
  const std::vector<launch::ExitStatus> ended = group.StopAll(launch::kStopGrace);
  for (std::size_t i = 0; i < ended.size(); ++i) report(i, ended[i]);
  if (Interrupted()) return kExitInterrupted;
  if (world_rejected) return kExitBadInput;

  const fs::path summary = out / "summary.json";
  if (!fs::exists(summary)) {
    std::fprintf(stderr, "swarm run: the recorder wrote no %s\n", summary.c_str());
    return kExitFailure;
  }
  std::printf("%s", ReadFile(summary).c_str());
  return failed ? kExitFailure : kExitOk;
}

}  // namespace

CommandMain AddRunCommand(CLI::App& app) {
  auto opt = std::make_shared<RunOptions>();
  CLI::App* cmd = app.add_subcommand(
      "run",
      "Run a scenario as separate processes over DDS on this host (the world, "
      "coordinator, one agent per robot or per --robots-per-agent robots, recorder); writes "
      "DIR/log.csv, "
      "DIR/summary.json and DIR/processes/*.log; prints the summary. The world is "
      "swarm-simworld (--world sim, default), or swarm-mocap: live motion capture "
      "(--world mocap --mocap-config FILE; the run lasts the scenario's duration, then "
      "the bridge is stopped and ends the run) or a recorded log.csv played back "
      "(--world replay --replay LOG.csv|run.mcap [--speed X]; the run ends with the "
      "log). With swarm-mocap every process reads the scenario file and the run is real "
      "time.");
  cmd->add_option("scenario", opt->scenario, "Scenario file (YAML)")->required();
  cmd->add_option("--out", opt->out_dir, "Output directory (created)")->required();
  cmd->add_flag("--lockstep", opt->lockstep,
                "Deterministic lockstep (the world waits for every command of a tick)");
  auto* keys = cmd->add_option("--keys", opt->keys_dir,
                               "Secured domain: the keystore DIR of `swarm keys init` / `swarm "
                               "keys issue --scenario` (each process joins with its own "
                               "identity in DIR/identities)")
                   ->check(CLI::ExistingDirectory);
  cmd->add_flag("--secure", opt->secure,
                "Secured domain with a fresh keystore for the scenario in OUT/keys (replaced if "
                "there; topic data encrypted): like `swarm keys init` + `issue` then --keys")
      ->excludes(keys);
  cmd->add_option("--domain", opt->domain, "DDS domain id (give parallel runs different ids)")
      ->check(CLI::Range(0, 232))
      ->capture_default_str();
  cmd->add_option("--world", opt->world,
                  "Pose source: sim (swarm-simworld), mocap (VRPN or ROS 2 tracking via "
                  "swarm-mocap, needs --mocap-config) or replay (a log.csv or run.mcap via "
                  "swarm-mocap, needs --replay)")
      ->check(CLI::IsMember({"sim", "mocap", "replay"}))
      ->capture_default_str();
  cmd->add_option(
      "--mocap-config", opt->mocap_config,
      "--world mocap: the bridge's config (YAML, mocap/include/swarm/mocap/config.hpp); "
      "its robot ids must be the scenario's");
  cmd->add_option("--replay", opt->replay_log,
                  "--world replay: a log.csv written by swarm sim or swarm run, or a run.mcap of "
                  "swarm run (its robot ids must be the scenario's)");
  cmd->add_option("--speed", opt->speed,
                  "--world replay: playback speed, a multiple of the recorded rate (> 0)")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  cmd->add_flag("--view", opt->view,
                "Also start swarm-view (the page and Foxglove's WebSocket on 127.0.0.1) and "
                "print its URL");
  cmd->add_option("--view-port", opt->view_port, "--view: its TCP port")
      ->check(CLI::Range(1, 65535))
      ->capture_default_str();
  cmd->add_option("--robots-per-agent", opt->robots_per_agent,
                  "Robots per agent process (swarm-agent --id A-B): fewer processes and DDS "
                  "participants for many robots on one host (docs/runtime.md); --keys needs "
                  "identities issued with the same --robots-per-agent")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  cmd->add_option("--timeout", opt->timeout_s,
                  "Wall-clock limit in seconds (default: from the scenario's duration, divided by "
                  "--speed for --world replay; give it to replay a log longer than the scenario)")
      ->check(CLI::NonNegativeNumber);
  return [opt, cmd]() -> int { return cmd->parsed() ? RunDistributed(*opt) : -1; };
}

}  // namespace swarm::cli
