#include <unistd.h>

#include <string>

#include "commands.hpp"

namespace swarm::cli {

std::string ProcessTag(const std::string& command) {
  char host[256] = {};
  ::gethostname(host, sizeof host - 1);
  return command + " pid " + std::to_string(::getpid()) + " on " + host;
}

}  // namespace swarm::cli
