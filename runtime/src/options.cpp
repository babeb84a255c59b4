#include "swarm/runtime/options.hpp"

#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include <stdexcept>

namespace swarm::runtime {

void AddCommonOptions(CLI::App& app, CommonOptions& o, ScenarioNeed need) {
  app.add_option("--domain", o.domain, "DDS domain id of the run")
      ->check(CLI::Range(0, 232))
      ->capture_default_str();
  auto* scenario = app.add_option(
      "--scenario", o.scenario_file,
      need == ScenarioNeed::kFileOrTopic
          ? "Scenario file (YAML); without it the scenario is taken from the swarm/scenario topic"
          : "Scenario file (YAML)");
  if (need == ScenarioNeed::kFile) scenario->required();
  if (need == ScenarioNeed::kFileOrTopic) {
    app.add_option("--scenario-wait", o.scenario_wait_s,
                   "Seconds to wait for the scenario on swarm/scenario")
        ->check(CLI::PositiveNumber)
        ->capture_default_str();
  }
  app.add_flag("--lockstep", o.lockstep,
               "Lockstep mode: the world steps only when every command of the tick arrived");
  app.add_option("--log-level", o.log_level, "trace, debug, info, warn or error")
      ->check(CLI::IsMember({"trace", "debug", "info", "warn", "error"}))
      ->capture_default_str();
  auto* keys = app.add_option("--keys", o.keys_dir,
                              "Join a secured domain (DDS Security) with the keystore DIR of "
                              "`swarm keys` (needs --identity)");
  auto* identity = app.add_option("--identity", o.identity,
                                  "This process's identity in the keystore (e.g. coordinator, "
                                  "agent-3): DIR/identities/NAME");
  keys->needs(identity);
  identity->needs(keys);
}

void InitLogging(const std::string& process_name, const std::string& level) {
  auto logger = spdlog::stderr_color_mt(process_name);
  logger->set_pattern("[%H:%M:%S.%e] [%n] [%^%l%$] %v");
  const auto lvl = spdlog::level::from_str(level);
  if (lvl == spdlog::level::off && level != "off") {
    throw std::invalid_argument("unknown log level '" + level + "'");
  }
  logger->set_level(lvl);
  spdlog::set_default_logger(logger);
}

}  // namespace swarm::runtime
