#include "swarm/dds/config.hpp"

#include <cstdlib>

namespace swarm::dds {

const std::string& LoopbackConfigXml() {
  // Keep in step with deploy/cyclonedds-loopback.xml (tests/dds checks it). AllowMulticast spdp:
  // multicast for participant discovery only, user data unicast to each matched reader; with
  // multicast data every participant of the domain woke for every packet of the domain
  // (docs/benchmarks.md, "Issue 15").
  static const std::string xml =
      "<CycloneDDS><Domain id=\"any\"><General><Interfaces>"
      "<NetworkInterface name=\"lo\" multicast=\"true\"/>"
      "</Interfaces><AllowMulticast>spdp</AllowMulticast></General></Domain></CycloneDDS>";
  return xml;
}

std::string DefaultConfig() {
  // dds_create_domain ignores CYCLONEDDS_URI (only implicit domains read it), so read it here.
  const char* uri = std::getenv("CYCLONEDDS_URI");
  if (uri != nullptr && *uri != '\0') return uri;
  return LoopbackConfigXml();
}

}  // namespace swarm::dds
