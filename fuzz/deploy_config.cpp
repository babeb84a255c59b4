// Deployment files (deploy/src/deployment.cpp, through config::Reader), in a directory with a
// scenario and the example driver and bridge configs. Properties: a refusal is a ConfigError
// naming the file it is about (the deployment or its scenario); what is accepted has
// the documented shape (names, absolute normalised paths, bounds) and emits launch scripts and
// units that run only the programs they name (emitted.hpp).
#include <regex>

#include "deploy_files.hpp"
#include "emitted.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string yaml(reinterpret_cast<const char*>(data), size);
  swarm::fuzz::LoadDeployment(yaml, "lab.yaml", [](const swarm::deploy::Deployment& d) {
    static const std::regex name("[a-z0-9_-]{1,64}"), host("[A-Za-z0-9_-]{1,63}");
    FUZZ_CHECK(std::regex_match(d.name, name), "a deployment name");
    FUZZ_CHECK(d.domain >= 0 && d.domain <= 232, "a domain id");
    FUZZ_CHECK(
        d.lease_s >= 0.1 && d.lease_s <= 10 && d.spdp_interval_s >= 0.05 && d.spdp_interval_s <= 30,
        "discovery timing in bounds");
    FUZZ_CHECK(d.start_wait_s >= swarm::deploy::kMinStartWaitS &&
                   d.start_wait_s <= swarm::deploy::kMaxStartWaitS,
               "start_wait in bounds");
    for (const std::string* dir : {&d.bin_dir, &d.install_dir}) {
      FUZZ_CHECK(!dir->empty() && dir->front() == '/' && (dir->size() == 1 || dir->back() != '/'),
                 "an absolute directory without a trailing '/'");
    }
    FUZZ_CHECK(!d.hosts.empty(), "hosts");
    for (const swarm::deploy::HostSpec& h : d.hosts) {
      FUZZ_CHECK(std::regex_match(h.name, host), "a host name");
      FUZZ_CHECK(!h.run.empty(), "every host runs something");
    }
    swarm::fuzz::CheckEmitted(d);
  });
  return 0;
}
