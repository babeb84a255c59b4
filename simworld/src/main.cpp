// swarm-simworld: the simulated world (docs/runtime.md). Options here; the loop is World.
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>

#include "swarm/runtime/exit_codes.hpp"
#include "swarm/runtime/process_main.hpp"
#include "world.hpp"

int main(int argc, char** argv) {
  namespace rt = swarm::runtime;
  CLI::App app{
      "swarm-simworld: the simulated world; publishes swarm/scenario, swarm/pose and "
      "swarm/run_control, applies swarm/command"};
  rt::CommonOptions common;
  swarm::simworld::WorldOptions world;
  rt::AddCommonOptions(app, common, rt::ScenarioNeed::kFile);
  app.add_option("--command-timeout", world.command_timeout_s,
                 "Real time: a robot whose latest command is older than this (s, by reception "
                 "time) gets zero velocity")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_option("--command-max-age", world.command_max_age_s,
                 "Real time: a robot whose latest command answers a frame older than this (s, "
                 "in ticks behind the world's newest frame) gets zero velocity")
      ->check(CLI::Range(0.01, 10.0))
      ->capture_default_str();
  app.add_option("--wait-peers", world.wait_peers_s,
                 "Seconds to wait before frame 0 for the coordinator, every agent and the "
                 "recorder to be ready (lockstep aborts without them; real time starts anyway)")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_option("--lockstep-timeout", world.lockstep_timeout_s,
                 "Lockstep: seconds to wait for the commands (and the recorder) of one tick "
                 "before aborting")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_flag(
      "--no-recorder", [&](std::int64_t) { world.expect_recorder = false; },
      "Do not wait for a recorder (readiness, and in lockstep its progress)");
  app.add_option("--peers", world.pose_readers,
                 "Number of swarm/pose readers to wait for (default: one per expected process: "
                 "coordinator, agents, recorder)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--command-writers", world.command_writers,
                 "Number of swarm/command writers to wait for (default: one per non-scripted "
                 "robot)")
      ->check(CLI::NonNegativeNumber);
  std::string latency_out;
  app.add_option("--latency-out", latency_out,
                 "At the end, write the control-loop latency (per tick: PoseFrame(k) written -> "
                 "Command(K, k) of every non-scripted robot taken; ns, monotonic clock) as JSON "
                 "to this file: count, missed, p50, p90, p99, max, and the per-tick values");
  app.add_option("--linger", world.linger_s,
                 "Seconds to stay on the bus after publishing RunControl")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  const rt::ProcessSpec spec{"swarm-simworld", rt::ScenarioNeed::kFile, {}};
  return rt::ProcessMain(app, argc, argv, spec, common, [&](rt::ProcessContext& c) {
    world.lockstep = common.lockstep;
    world.keep_latency_per_tick = !latency_out.empty();
    swarm::simworld::World w(c.bus, c.loaded->scenario, c.loaded->doc, world, &c.stop);
    int rc = w.Run();
    if (!latency_out.empty()) {
      try {
        w.WriteLatencyJson(latency_out);
      } catch (const std::exception& e) {
        spdlog::error("{}", e.what());
        if (rc == rt::kExitOk) rc = rt::kExitFailure;
      }
    }
    return rc;
  });
}
