// swarm/connectivity samples from the network: Cyclone's decoding (cdr.hpp), then
// ReadConnectivity (runtime/src/wire.cpp). Properties: an accepted sample has finite terms
// (log D may be -inf: disconnected), a step factor in [0, 1], one edge per wire edge, each
// between two different robots of the scenario in index order, with the resistance it carried.
#include <cmath>

#include "swarm/msg/messages.hpp"
#include "swarm/runtime/wire.hpp"
#include "wire.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static swarm::fuzz::CdrReader reader(&swarm_msg_Connectivity_desc);
  const swarm::Scenario& scenario = swarm::fuzz::WireScenario();
  reader.Read<swarm_msg_Connectivity>(data, size, [&](const swarm_msg_Connectivity& wire) {
    const swarm::msg::Connectivity sample = swarm::msg::FromWire(wire);
    FUZZ_CHECK(sample.edges.size() == wire.edges._length, "FromWire copies every edge");
    const auto reading = swarm::runtime::ReadConnectivity(swarm::fuzz::WireIds(), sample);
    if (!reading) return;
    const swarm::ConnectivityTerms& terms = reading->terms;
    FUZZ_CHECK(!std::isnan(terms.log_det_m) && std::isfinite(terms.beta) &&
                   std::isfinite(terms.log_det_scale),
               "accepted terms are numbers");
    const double factor = reading->step.Factor();
    FUZZ_CHECK(factor >= 0.0 && factor <= 1.0, "an accepted step factor is in [0, 1]");
    FUZZ_CHECK(0 <= reading->step.connectivity_shortenings &&
                   reading->step.connectivity_shortenings <= reading->step.shortenings,
               "shortenings counted consistently");
    FUZZ_CHECK(terms.edges.size() == sample.edges.size(), "every edge kept");
    const int n = static_cast<int>(scenario.robots.size());
    for (std::size_t e = 0; e < terms.edges.size(); ++e) {
      const swarm::EdgeFactor& f = terms.edges[e];
      FUZZ_CHECK(0 <= f.i && f.i < f.j && f.j < n, "an edge joins two robots, in index order");
      FUZZ_CHECK(std::isfinite(f.resistance) && f.resistance == sample.edges[e].resistance,
                 "the resistance carried");
      const int a = scenario.robots[f.i].id, b = scenario.robots[f.j].id;
      FUZZ_CHECK((a == sample.edges[e].i && b == sample.edges[e].j) ||
                     (a == sample.edges[e].j && b == sample.edges[e].i),
                 "the robots the wire edge named");
    }
  });
  return 0;
}
