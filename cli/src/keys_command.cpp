// `swarm keys`: the DDS Security keystore of a secured run (security/, runtime/access_policy).
//   swarm keys init DIR [--org NAME] [--days N]      an identity CA and a permissions CA
//   swarm keys issue DIR --scenario FILE [--data sign|encrypt] [--days N]
//                    [--robots-per-agent K]
//                                                   governance + one identity per process
// Prints paths and subjects only: private keys are written 0600 and never printed.
#include <cstdio>
#include <memory>
#include <string>

#include "commands.hpp"
#include "swarm/runtime/access_policy.hpp"
#include "swarm/scenario/load.hpp"
#include "swarm/security/keystore.hpp"

namespace swarm::cli {
namespace {

struct KeysOptions {
  std::string dir;
  std::string organization = "swarm";
  std::string scenario;
  std::string data = "encrypt";
  int ca_days = security::kDefaultCaDays;
  int identity_days = security::kDefaultIdentityDays;
  int robots_per_agent = 1;
};

int Init(const KeysOptions& o) {
  const security::Keystore store(o.dir);
  security::InitKeystore(store, o.organization, o.ca_days);
  std::printf("identity CA:    %s\npermissions CA: %s\n(CA keys, mode 0600: keep them here)\n",
              store.identity_ca_cert().c_str(), store.permissions_ca_cert().c_str());
  return kExitOk;
}

int Issue(const KeysOptions& o) {
  const Scenario scenario = LoadScenarioFile(o.scenario);
  const security::Keystore store(o.dir);
  const auto ids = runtime::IssueScenarioKeys(
      store, scenario, security::ParseDataProtection(o.data), o.identity_days, o.robots_per_agent);
  std::printf("governance: %s (topic data %s)\n", store.governance().c_str(), o.data.c_str());
  for (const runtime::ProcessIdentity& id : ids) {
    std::printf("%-12s %s  %s\n", id.name.c_str(), runtime::Subject(id, scenario.name).c_str(),
                store.identity_dir(id.name).c_str());
  }
  return kExitOk;
}

/// Runs `f`; key material problems (an existing keystore, a missing CA, a bad subject) are bad
/// input: exit 2 with the message.
template <class F>
int Guarded(F&& f) {
  try {
    return f();
  } catch (const security::SecurityError& e) {
    std::fprintf(stderr, "swarm keys: %s\n", e.what());
    return kExitBadInput;
  }
}

}  // namespace

CommandMain AddKeysCommand(CLI::App& app) {
  auto o = std::make_shared<KeysOptions>();
  CLI::App* keys = app.add_subcommand("keys", "DDS Security keys and policy of a secured run");
  keys->require_subcommand(1);
  CLI::App* init =
      keys->add_subcommand("init", "Create DIR with an identity CA and a permissions CA");
  init->add_option("dir", o->dir, "Keystore directory (created)")->required();
  init->add_option("--org", o->organization, "Organization (O=) of the CA subjects")
      ->capture_default_str();
  init->add_option("--days", o->ca_days, "Days the CA certificates are valid")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  CLI::App* issue = keys->add_subcommand(
      "issue",
      "Write the governance document and one identity (key, certificate, signed permissions) "
      "per process of the scenario into DIR/identities/");
  issue->add_option("dir", o->dir, "Keystore directory (from swarm keys init)")->required();
  issue->add_option("--scenario", o->scenario, "Scenario file (YAML)")->required();
  issue->add_option("--data", o->data, "Topic data protection")
      ->check(CLI::IsMember({"sign", "encrypt"}))
      ->capture_default_str();
  issue->add_option("--days", o->identity_days, "Days the identities and permissions are valid")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  issue
      ->add_option("--robots-per-agent", o->robots_per_agent,
                   "Agent identities for this many robots each (agent-1-16 may command robots "
                   "1 to 16), as `swarm run --robots-per-agent`")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  return [o, init, issue]() -> int {
    if (init->parsed()) return Guarded([&] { return Init(*o); });
    if (issue->parsed()) return Guarded([&] { return Issue(*o); });
    return -1;
  };
}

}  // namespace swarm::cli
