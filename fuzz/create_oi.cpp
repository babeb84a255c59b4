// The bytes an iRobot Create reads on its serial port, decoded as the Open Interface does for
// the driver's four commands (driver::oi::Decoder, which the fake Create of tests/driver uses).
// Properties: every byte is accounted for (opcode, Drive Direct data, or unknown) and decoding
// is the inverse of the driver's encoding (DriveDirect, StartSession).
#include <algorithm>
#include <vector>

#include "check.hpp"
#include "swarm/driver/oi.hpp"

namespace oi = swarm::driver::oi;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using Kind = oi::Decoder::Step::Kind;
  using Op = oi::Received::Op;
  oi::Decoder decoder;
  std::vector<std::uint8_t> reencoded;
  for (std::size_t i = 0; i < size; ++i) {
    const oi::Decoder::Step step = decoder.Feed(data[i]);
    if (step.kind == Kind::kUnknownOpcode) {
      FUZZ_CHECK(step.byte == data[i], "the unknown byte is the one fed");
      reencoded.push_back(step.byte);
      continue;
    }
    if (step.kind == Kind::kNeedMore) continue;
    const oi::Received& c = step.command;
    switch (c.op) {
      case Op::kStart:
        reencoded.push_back(oi::kStart);
        break;
      case Op::kSafe:
        reencoded.push_back(oi::StartSession(swarm::driver::OiMode::kSafe)[1]);
        break;
      case Op::kFull:
        reencoded.push_back(oi::StartSession(swarm::driver::OiMode::kFull)[1]);
        break;
      case Op::kDriveDirect: {
        const bool in_range = c.wheels.right_mmps >= -oi::kMaxWheelSpeedMmps &&
                              c.wheels.right_mmps <= oi::kMaxWheelSpeedMmps &&
                              c.wheels.left_mmps >= -oi::kMaxWheelSpeedMmps &&
                              c.wheels.left_mmps <= oi::kMaxWheelSpeedMmps;
        if (in_range) {
          const auto bytes = oi::DriveDirect(c.wheels);
          reencoded.insert(reencoded.end(), bytes.begin(), bytes.end());
        } else {  // the driver never sends these; the bytes are kept as they came
          reencoded.insert(reencoded.end(), data + i - 4, data + i + 1);
        }
        break;
      }
    }
  }
  const std::size_t pending = size - reencoded.size();  // an unfinished Drive Direct
  FUZZ_CHECK(pending < 5 && decoder.InCommand() == (pending > 0),
             "only an unfinished Drive Direct is pending");
  FUZZ_CHECK(pending == 0 || data[size - pending] == oi::kDriveDirect, "it starts at its opcode");
  FUZZ_CHECK(std::equal(reencoded.begin(), reencoded.end(), data),
             "decoding then encoding gives the bytes back");
  return 0;
}
