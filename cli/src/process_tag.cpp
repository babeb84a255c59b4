#include <unistd.h>

#include <string>

#include "commands.hpp"
#include "swarm/runtime/security_config.hpp"
#include "swarm/security/check.hpp"
#include "swarm/security/keystore.hpp"

namespace swarm::cli {

std::string ProcessTag(const std::string& command) {
  char host[256] = {};
  ::gethostname(host, sizeof host - 1);
  return command + " pid " + std::to_string(::getpid()) + " on " + host;
}

void AddOperatorKeys(CLI::App& command, std::string& keys_dir) {
  command
      .add_option("--keys", keys_dir,
                  "Secured domain: the keystore DIR of `swarm keys` (joins as its operator "
                  "identity, estop)")
      ->check(CLI::ExistingDirectory);
}

dds::Qos OperatorQos(const std::string& keys_dir) {
  if (keys_dir.empty()) return {};
  const security::SecurityFiles files = security::Keystore(keys_dir).files("estop");
  security::CheckSecurityFiles(files);
  return runtime::WithSecurity({}, files);
}

}  // namespace swarm::cli
