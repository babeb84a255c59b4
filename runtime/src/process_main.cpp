#include "swarm/runtime/process_main.hpp"

#include <spdlog/spdlog.h>

#include <cstdlib>
#include <cstring>
#include <exception>

#include "swarm/config/error.hpp"
#include "swarm/runtime/exit_codes.hpp"
#include "swarm/runtime/malloc_tuning.hpp"
#include "swarm/runtime/peer_watch.hpp"
#include "swarm/runtime/security_config.hpp"
#include "swarm/security/check.hpp"
#include "swarm/security/keystore.hpp"

namespace swarm::runtime {

namespace {
/// The participant QoS of a process with --keys (its files checked first: a bad one throws
/// security::SecurityError naming it), and the first log line: whether the domain is secured.
dds::Qos SecurityQos(const CommonOptions& common) {
  if (common.keys_dir.empty()) {
    const char* uri = std::getenv("CYCLONEDDS_URI");
    if (uri != nullptr && std::strstr(uri, "Security") != nullptr) {
      spdlog::info("domain {}: secured by the configuration in CYCLONEDDS_URI", common.domain);
    } else {
      spdlog::info("domain {}: not secured (no --keys): any participant can join", common.domain);
    }
    return {};
  }
  const security::SecurityFiles files = security::Keystore(common.keys_dir).files(common.identity);
  const security::CheckedIdentity checked = security::CheckSecurityFiles(files);
  spdlog::info("domain {}: secured as {} (topic data {}), keystore {}", common.domain,
               checked.subject, checked.data_protection, common.keys_dir);
  return WithSecurity({}, files);
}
}  // namespace

int ProcessMain(CLI::App& app, int argc, char** argv, const ProcessSpec& spec,
                const CommonOptions& common, const ProcessBody& body) {
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? kExitOk : kExitBadInput;
  }
  BlockStopSignals();  // before the Bus starts Cyclone's threads
  TuneMalloc();
  try {
    InitLogging(spec.name, common.log_level);
    std::optional<LoadedScenario> loaded;
    if (!common.scenario_file.empty()) loaded = LoadScenarioDoc(common.scenario_file);
    if (spec.prepare) spec.prepare(loaded);
    Bus bus(common.domain, PeerIdentity(spec.name, argc, argv), SecurityQos(common));
    const PeerWatch peers(bus.participant());
    StopSignals stop(bus.participant());
    if (!loaded && spec.scenario == ScenarioNeed::kFileOrTopic) {
      loaded = ReceiveScenario(bus, common.scenario_wait_s, stop);
      if (!loaded) return stop.Requested() ? kExitOk : kExitFailure;
    }
    if (loaded) {
      spdlog::info("scenario '{}': {} robots, domain {}{}", loaded->scenario.name,
                   loaded->scenario.robots.size(), common.domain,
                   common.lockstep ? ", lockstep" : "");
    }
    ProcessContext context{bus, stop, peers, common, std::move(loaded)};
    const int rc = body(context);
    if (stop.signal_number() != 0) spdlog::info("stopped by signal {}", stop.signal_number());
    return rc;
  } catch (const config::ConfigError& e) {
    spdlog::error("{}", e.what());
    return kExitBadInput;
  } catch (const security::SecurityError& e) {
    spdlog::error("cannot join the secured domain: {}", e.what());
    return kExitBadInput;
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return kExitFailure;
  }
}

}  // namespace swarm::runtime
