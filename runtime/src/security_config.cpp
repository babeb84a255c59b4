#include "swarm/runtime/security_config.hpp"

namespace swarm::runtime {

dds::Qos WithSecurity(dds::Qos qos, const security::SecurityFiles& files) {
  for (const auto& [name, value] :
       security::ParticipantProperties(files, security::DefaultPluginDir())) {
    qos.property(name, value);
  }
  return qos;
}

}  // namespace swarm::runtime
