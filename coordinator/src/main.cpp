// swarm-coordinator: the global connectivity terms (docs/runtime.md). Options here; the loop is
// Coordinator.
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>

#include "coordinator.hpp"
#include "swarm/runtime/process_main.hpp"

int main(int argc, char** argv) {
  namespace rt = swarm::runtime;
  CLI::App app{
      "swarm-coordinator: publishes swarm/connectivity (log D, beta, edge resistances, "
      "lambda2) for every swarm/pose frame"};
  rt::CommonOptions common;
  swarm::coordinator::CoordinatorOptions options;
  rt::AddCommonOptions(app, common);
  app.add_option("--strength", options.strength,
                 "Ownership strength on swarm/connectivity (the strongest live coordinator is "
                 "heard; a second one of the same strength refuses to start: run a standby with "
                 "a lower one)")
      ->capture_default_str();
  app.add_option(
         "--rival-wait", options.rival_wait_s,
         "Seconds after the start to keep looking for other coordinators of the same strength")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  app.add_option("--update-lead", options.update_lead_ticks,
                 "Fewest ticks between the newest frame and the tick a live update (swarm set) "
                 "is given: time for it to reach every agent")
      ->check(CLI::Range(1, 1000000))
      ->capture_default_str();
  const rt::ProcessSpec spec{"swarm-coordinator", rt::ScenarioNeed::kFileOrTopic, {}};
  return rt::ProcessMain(app, argc, argv, spec, common, [&](rt::ProcessContext& c) {
    options.lockstep = common.lockstep;
    swarm::coordinator::Coordinator coordinator(c.bus, c.scenario(), options, &c.stop, &c.peers);
    return coordinator.Run();
  });
}
