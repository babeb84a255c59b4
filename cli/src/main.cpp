// `swarm`: the single entry point of the runtime, one subcommand per job.
#include <cstdio>
#include <exception>
#include <vector>

#include "commands.hpp"
#include "swarm/runtime/malloc_tuning.hpp"
#include "swarm/scenario/load.hpp"
#include "swarm/security/pki.hpp"

int main(int argc, char** argv) {
  using namespace swarm::cli;
  swarm::runtime::TuneMalloc();  // swarm sim and the in-process runs allocate as the processes do
  CLI::App app{"swarm: connectivity-preserving multi-robot control runtime"};
  app.require_subcommand(1);
  std::vector<CommandMain> commands{
      AddSimCommand(app),    AddRunCommand(app),  AddReportCommand(app),
      AddDeployCommand(app), AddViewCommand(app), AddScenarioCommand(app),
      AddEStopCommand(app),  AddSetCommand(app),  AddKeysCommand(app)};
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? kExitOk : kExitBadInput;
  }
  try {
    for (const CommandMain& command : commands) {
      if (const int rc = command(); rc >= 0) return rc;
    }
  } catch (const swarm::ScenarioError& e) {
    std::fprintf(stderr, "swarm: %s\n", e.what());
    return kExitBadInput;
  } catch (const swarm::security::SecurityError& e) {
    std::fprintf(stderr, "swarm: cannot join the secured domain: %s\n", e.what());
    return kExitBadInput;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "swarm: %s\n", e.what());
    return kExitFailure;
  }
  return kExitFailure;
}
