// swarm-mocap: publishes swarm/pose in place of swarm-simworld, from one of two sources:
//
//   swarm-mocap --config FILE          live: a motion-capture system over VRPN and/or the
//                                      ROS 2 pose topics of tracking nodes (PoseStamped,
//                                      RigidBodies or NamedPoseArray; config.hpp, bridge.hpp,
//                                      ros2_source.hpp); PoseFrames at the config's rate, own
//                                      ticks
//   swarm-mocap --replay LOG.csv [--speed X]
//                                      replay: a recorded log.csv (the recorder's / `swarm sim`'s
//                                      format, replay.hpp) played at the recorded rate times X
//                                      (X > 0, default 1): one PoseFrame per row, the row's tick,
//                                      poses and time (stamp); robot ids from the x_ID columns
//
// The ROS 2 source's readers join the config's ros2.domain (the tracking nodes' ROS_DOMAIN_ID):
// without one, or when it is --domain, they share the run's participant; otherwise they get a
// second participant on that domain. Both use the same Cyclone configuration (loopback only
// unless CYCLONEDDS_URI is set: tracking nodes on another host need it). A config with only
// ROS 2 bodies opens no TCP connection.
//
// Exactly one of --config / --replay. Common options:
//   --scenario FILE     optional: loaded (a bad file: exit 2), its robot ids must be exactly the
//                       source's (config bodies / log columns; otherwise exit 2), and it is
//                       published latched on swarm/scenario, so consumers may do without
//                       --scenario. Without it nothing is published there: give --scenario to
//                       the coordinator, agents and recorder (`swarm run --world mocap|replay`
//                       does).
//   --wait-ready        with --scenario: before the first frame, wait up to --wait-peers S
//                       (default 10 s) until the coordinator, every agent and the recorder
//                       (not with --no-recorder) say they are ready (runtime/ready.hpp), then
//                       start anyway with a warning naming who is missing. `swarm run` and
//                       `swarm deploy` pass it.
//   --wait-readers N    before the first frame, wait up to --wait-peers S until N swarm/pose
//                       readers have matched, for readers that take no part in the readiness
//                       handshake; then wait --settle S more (default 0.25 s): a writer counts a
//                       reader as matched before that reader has matched the writer
//                       (docs/runtime.md), so without it their first frames can be lost.
//   --linger S          after publishing RunControl, stay S (default 0.5 s) on the bus so every
//                       reader receives it (matched readers acknowledge), then exit.
// End of a run (RunControl on swarm/run_control, latched, runtime::RunState):
//   replay: after the last row (plus one recorded period / X) RunControl{last tick, finished};
//           SIGINT/SIGTERM before that: RunControl{last published tick, aborted}.
//   live:   a live session has no end of its own; SIGINT/SIGTERM ends it normally:
//           RunControl{last published tick, finished}, so the coordinator, agents and recorder
//           exit 0 (`swarm run --world mocap` sends SIGTERM after the scenario's duration).
// Exit: 0 finished or stopped, 1 runtime failure, 2 bad flags, config, log or scenario file
// (the message names the file, line and field/column).
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <optional>
#include <set>
#include <thread>

#include "swarm/mocap/bridge.hpp"
#include "swarm/mocap/config.hpp"
#include "swarm/mocap/replay.hpp"
#include "swarm/runtime/exit_codes.hpp"
#include "swarm/runtime/peer_watch.hpp"
#include "swarm/runtime/process_main.hpp"
#include "swarm/runtime/world_link.hpp"

namespace {

using namespace swarm;

std::string IdList(const std::set<int>& ids) {
  std::string s;
  for (int id : ids) s += (s.empty() ? "" : ", ") + std::to_string(id);
  return "{" + s + "}";
}

struct Options {
  std::string config_file, replay_file;
  double speed = 1.0;
  bool wait_ready = false;
  bool expect_recorder = true;
  int wait_readers = 0;
  double wait_peers_s = 10.0;
  double linger_s = 0.5;
  double settle_s = 0.25;
};

/// Before the first frame: the readiness handshake and/or a count of pose readers.
void WaitForConsumers(runtime::WorldLink& link, const Options& o,
                      const std::optional<runtime::LoadedScenario>& loaded,
                      const runtime::StopSignals& stop) {
  if (!o.wait_ready && o.wait_readers == 0) return;
  const std::vector<runtime::ReadyKey> expected =
      o.wait_ready ? runtime::ExpectedReady(loaded->scenario, o.expect_recorder)
                   : std::vector<runtime::ReadyKey>{};
  const runtime::ReadyWait wait =
      link.WaitUntilReady(expected, static_cast<std::uint32_t>(o.wait_readers), o.wait_peers_s,
                          [&] { return stop.Requested(); });
  if (wait.stopped) return;
  if (!wait.complete) {
    spdlog::warn("after {} s: {} of {} swarm/pose readers matched, not ready: {}; starting anyway",
                 o.wait_peers_s, wait.pose_readers, o.wait_readers,
                 wait.missing.empty() ? "none" : runtime::DescribeKeys(wait.missing));
    return;
  }
  spdlog::info("{} swarm/pose readers matched{}", wait.pose_readers,
               expected.empty() ? "" : ", " + runtime::DescribeKeys(expected) + " ready");
  if (o.wait_ready) return;  // the ready processes have matched on their side
  const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(o.settle_s);
  while (!stop.Requested() && std::chrono::steady_clock::now() < until) {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
}

/// The flags of both modes and their rules.
void AddOptions(CLI::App& app, runtime::CommonOptions& common, Options& o) {
  runtime::AddCommonOptions(app, common, runtime::ScenarioNeed::kOptionalFile);
  auto* config_opt =
      app.add_option("--config", o.config_file,
                     "Live: bridge config file (YAML: VRPN trackers and/or ROS 2 topics; fields in "
                     "mocap/include/swarm/mocap/config.hpp)");
  auto* replay_opt = app.add_option("--replay", o.replay_file,
                                    "Replay: a recorded log.csv (swarm sim / swarm-recorder "
                                    "format) or run.mcap (swarm-recorder); "
                                    "mocap/include/swarm/mocap/replay.hpp");
  config_opt->excludes(replay_opt);
  app.add_option("--speed", o.speed,
                 "Replay: playback speed, a multiple of the recorded rate (> 0)")
      ->check(CLI::PositiveNumber)
      ->needs(replay_opt)
      ->capture_default_str();
  auto* wait_ready =
      app.add_flag("--wait-ready", o.wait_ready,
                   "Before the first frame, wait for the coordinator, every agent and the "
                   "recorder to be ready (needs --scenario)");
  app.add_flag(
         "--no-recorder", [&o](std::int64_t) { o.expect_recorder = false; },
         "--wait-ready: do not wait for a recorder")
      ->needs(wait_ready);
  app.add_option("--wait-readers", o.wait_readers,
                 "Before the first frame, wait for this many swarm/pose readers to match")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  app.add_option("--wait-peers", o.wait_peers_s, "Seconds to wait for --wait-ready/--wait-readers")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  app.add_option("--settle", o.settle_s,
                 "Seconds to wait after --wait-readers matched, before the first frame")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  app.add_option("--linger", o.linger_s, "Seconds to wait for readers to acknowledge RunControl")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  app.callback([&] {
    if (o.config_file.empty() && o.replay_file.empty()) {
      throw CLI::RequiredError("one of --config (live) or --replay (log file)");
    }
    if (common.lockstep) {
      throw CLI::ValidationError("--lockstep",
                                 "refused: a tracker or a log does not wait for commands");
    }
    if (o.wait_ready && common.scenario_file.empty()) {
      throw CLI::ValidationError("--wait-ready", "needs --scenario (it names the agents)");
    }
  });
}

/// The source of either mode, loaded before joining DDS.
struct Source {
  mocap::BridgeConfig config;  ///< Live.
  mocap::ReplayLog log;        ///< Replay.
};

/// Loads the config or the log; with a scenario, its robot ids must be the source's. Throws
/// ConfigError naming the file.
void LoadSource(const Options& o, const std::string& scenario_file,
                const std::optional<runtime::LoadedScenario>& loaded, Source& source) {
  const bool replay = !o.replay_file.empty();
  std::set<int> source_ids;
  if (replay) {
    source.log = mocap::LoadReplayLogFile(o.replay_file);
    source_ids.insert(source.log.robot_ids.begin(), source.log.robot_ids.end());
  } else {
    source.config = mocap::LoadBridgeConfigFile(o.config_file);
    const auto ids = source.config.RobotIds();
    source_ids.insert(ids.begin(), ids.end());
  }
  if (!loaded) return;
  std::set<int> scenario_ids;
  for (const RobotSpec& r : loaded->scenario.robots) scenario_ids.insert(r.id);
  if (scenario_ids != source_ids) {
    throw config::ConfigError(scenario_file, "", "",
                              "robot ids " + IdList(scenario_ids) + " are not the " +
                                  (replay ? "log's " : "config's ") + IdList(source_ids) + " (" +
                                  (replay ? o.replay_file : o.config_file) + ")");
  }
}

/// Plays the log; kFinished after the last row (and one recorded period), kAborted on a stop.
runtime::RunState Replay(const Options& o, const mocap::ReplayLog& log, int domain,
                         const mocap::Bridge::Publish& publish, const runtime::StopSignals& stop) {
  spdlog::info("replaying {} rows of {} robots from {} ({:.3f} s recorded) at speed {}, domain {}",
               log.rows.size(), log.robot_ids.size(), o.replay_file, log.Span(), o.speed, domain);
  const std::size_t played =
      mocap::PlayReplay(log, o.speed, publish, [&] { return stop.Requested(); });
  if (played < log.rows.size()) {
    spdlog::info("stop signal {}: {} of {} rows published", stop.signal_number(), played,
                 log.rows.size());
    return runtime::RunState::kAborted;
  }
  // One recorded period after the last row, so the last frame's commands can arrive first.
  const double period = log.rows.size() > 1 ? log.Span() / double(log.rows.size() - 1) : 0.0;
  std::this_thread::sleep_for(std::chrono::duration<double>(period / o.speed));
  spdlog::info("end of log: {} rows published", played);
  return runtime::RunState::kFinished;
}

/// Runs the bridge until a stop signal (a live session's normal end).
void Live(const mocap::BridgeConfig& config, runtime::ProcessContext& c, int domain,
          const std::string& identity, const mocap::Bridge::Publish& publish) {
  spdlog::info("publishing {} robots at {} Hz, domain {}; stale after {} s",
               config.RobotIds().size(), config.rate_hz, domain, config.stale_after_s);
  // The tracking nodes' own domain, when it is not the run's.
  std::optional<dds::Participant> ros2_domain;
  if (!config.ros2.bodies.empty() && config.ros2.domain.value_or(domain) != domain) {
    ros2_domain.emplace(*config.ros2.domain, std::nullopt,
                        dds::Qos().userdata(identity + " [ROS 2 domain " +
                                            std::to_string(*config.ros2.domain) + "]"));
  }
  mocap::Bridge bridge(config, publish, ros2_domain ? &*ros2_domain : &c.bus.participant());
  bridge.Run([&] { return c.stop.Requested(); });
  spdlog::info("stop signal {}: ending the run after {} frames", c.stop.signal_number(),
               bridge.frames());
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "swarm-mocap: publishes swarm/pose in place of swarm-simworld, from a "
      "motion-capture system (VRPN and/or ROS 2 PoseStamped, RigidBodies or NamedPoseArray, "
      "--config) or a recorded log.csv "
      "(--replay)"};
  runtime::CommonOptions common;
  Options o;
  AddOptions(app, common, o);
  Source source;
  // Bad input (config, log, scenario, ids that differ) ends here, before joining DDS.
  const runtime::ProcessSpec spec{"swarm-mocap", runtime::ScenarioNeed::kOptionalFile,
                                  [&](const std::optional<runtime::LoadedScenario>& loaded) {
                                    LoadSource(o, common.scenario_file, loaded, source);
                                  }};
  return runtime::ProcessMain(app, argc, argv, spec, common, [&](runtime::ProcessContext& c) {
    std::optional<msg::ScenarioDoc> doc;
    if (c.loaded) doc = c.loaded->doc;
    runtime::WorldLink link(c.bus, doc);
    WaitForConsumers(link, o, c.loaded, c.stop);

    std::optional<std::uint64_t> last_tick;
    const mocap::Bridge::Publish publish = [&](const msg::PoseFrame& frame) {
      link.Publish(frame);
      last_tick = frame.tick;
    };
    runtime::RunState end = runtime::RunState::kFinished;
    if (!o.replay_file.empty()) {
      end = Replay(o, source.log, common.domain, publish, c.stop);
    } else {
      Live(source.config, c, common.domain, runtime::PeerIdentity("swarm-mocap", argc, argv),
           publish);
    }
    spdlog::info("publishing RunControl {{tick {}, {}}}", last_tick.value_or(0),
                 end == runtime::RunState::kFinished ? "finished" : "aborted");
    link.End(last_tick.value_or(0), end, o.linger_s);
    return runtime::kExitOk;
  });
}
