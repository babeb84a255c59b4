// swarm-agent --id K: robot K's controller as a process; --id 1-16: the controllers of robots
// 1 to 16 in one process (docs/runtime.md).
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>

#include "agent.hpp"
#include "swarm/config/robot_ids.hpp"
#include "swarm/runtime/exit_codes.hpp"
#include "swarm/runtime/process_main.hpp"
#include "swarm/runtime/scenario_source.hpp"

int main(int argc, char** argv) {
  namespace rt = swarm::runtime;
  CLI::App app{
      "swarm-agent: the controller of one robot, or of several in one process; answers "
      "PoseFrame(k) + Connectivity(k) with Command(K, k) on swarm/command for each robot K"};
  rt::CommonOptions common;
  swarm::agent::AgentOptions options;
  std::string ids;
  rt::AddCommonOptions(app, common);
  app.add_option("--id", ids,
                 "Scenario robot id(s) this agent controls: K, a range A-B, or a list such as "
                 "1,3,5-8 (several robots share this process's DDS participant)")
      ->required();
  app.add_option("--stale-after", options.stale_after_s,
                 "Seconds after which pose/connectivity data is stale (zero command)")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  const rt::ProcessSpec spec{"swarm-agent", rt::ScenarioNeed::kFileOrTopic, {}};
  return rt::ProcessMain(app, argc, argv, spec, common, [&](rt::ProcessContext& c) {
    const swarm::config::RobotIds parsed = swarm::config::ParseRobotIds(ids);
    if (!parsed.error.empty()) {
      spdlog::error("--id: {}", parsed.error);
      return rt::kExitBadInput;
    }
    const auto check = rt::ControlledRobotIndices(c.scenario(), parsed.ids,
                                                  "simworld applies its script, it runs no agent");
    if (!check.error.empty()) {
      spdlog::error("{}", check.error);
      return rt::kExitBadInput;
    }
    options.lockstep = common.lockstep;
    swarm::agent::Agent agent(c.bus, c.scenario(), check.indices, options, c.stop, &c.peers);
    return agent.Run();
  });
}
