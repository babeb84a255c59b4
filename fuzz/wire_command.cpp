// swarm/command samples from the network: Cyclone's decoding (cdr.hpp, a keyed type), then
// ReadCommand (runtime/src/wire.cpp). Property: a command is accepted exactly when all four
// velocities are finite, and then carries them unchanged.
#include <cmath>

#include "swarm/runtime/wire.hpp"
#include "wire.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static swarm::fuzz::CdrReader reader(&swarm_msg_Command_desc);
  reader.Read<swarm_msg_Command>(data, size, [](const swarm_msg_Command& wire) {
    const auto command = swarm::runtime::ReadCommand(wire);
    const bool finite = std::isfinite(wire.vx_mps) && std::isfinite(wire.vy_mps) &&
                        std::isfinite(wire.v_mps) && std::isfinite(wire.omega_radps);
    FUZZ_CHECK(command.has_value() == finite, "accepted exactly when finite");
    if (command) {
      FUZZ_CHECK(command->vx_mps == wire.vx_mps && command->vy_mps == wire.vy_mps &&
                     command->v_mps == wire.v_mps && command->omega_radps == wire.omega_radps,
                 "the velocities carried");
    }
  });
  return 0;
}
