#include "swarm/driver/oi.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>

namespace swarm::driver::oi {
namespace {

std::int16_t Mmps(double mps) {
  const long mmps = std::lround(mps * 1000.0);
  assert(std::abs(mmps) <= kMaxWheelSpeedMmps);
  return static_cast<std::int16_t>(mmps);
}

}  // namespace

WheelSpeeds WheelSpeedsFor(double v_mps, double omega_radps, double wheelbase_m,
                           double max_wheel_speed_mps) {
  assert(std::isfinite(v_mps) && std::isfinite(omega_radps));
  assert(wheelbase_m > 0 && max_wheel_speed_mps > 0 &&
         max_wheel_speed_mps * 1000.0 <= kMaxWheelSpeedMmps);
  double right = v_mps + omega_radps * wheelbase_m / 2.0;
  double left = v_mps - omega_radps * wheelbase_m / 2.0;
  const double fastest = std::max(std::abs(right), std::abs(left));
  if (fastest > max_wheel_speed_mps) {
    const double scale = max_wheel_speed_mps / fastest;
    right *= scale;
    left *= scale;
  }
  return {Mmps(right), Mmps(left)};
}

std::array<std::uint8_t, 2> StartSession(OiMode mode) {
  return {kStart, mode == OiMode::kSafe ? kSafe : kFull};
}

std::array<std::uint8_t, 5> DriveDirect(WheelSpeeds speeds) {
  assert(std::abs(speeds.right_mmps) <= kMaxWheelSpeedMmps &&
         std::abs(speeds.left_mmps) <= kMaxWheelSpeedMmps);
  // Two's complement, high byte first (the conversion to uint16 is modulo 2^16).
  const auto r = static_cast<std::uint16_t>(speeds.right_mmps);
  const auto l = static_cast<std::uint16_t>(speeds.left_mmps);
  return {kDriveDirect, static_cast<std::uint8_t>(r >> 8), static_cast<std::uint8_t>(r & 0xFF),
          static_cast<std::uint8_t>(l >> 8), static_cast<std::uint8_t>(l & 0xFF)};
}

std::array<std::uint8_t, 6> EndSession() {
  const auto stop = DriveDirect({});
  return {stop[0], stop[1], stop[2], stop[3], stop[4], kStart};
}

Decoder::Step Decoder::Feed(std::uint8_t byte) {
  Step step;
  if (in_drive_) {
    drive_[drive_bytes_++] = byte;
    if (drive_bytes_ < drive_.size()) return step;
    // Big-endian two's complement: the conversion from uint16 is modulo 2^16.
    const auto word = [&](std::size_t i) {
      return static_cast<std::int16_t>(static_cast<std::uint16_t>(drive_[i] << 8 | drive_[i + 1]));
    };
    in_drive_ = false;
    drive_bytes_ = 0;
    step.kind = Step::Kind::kCommand;
    step.command = {Received::Op::kDriveDirect, {word(0), word(2)}};
    return step;
  }
  step.kind = Step::Kind::kCommand;
  switch (byte) {
    case kStart:
      step.command.op = Received::Op::kStart;
      return step;
    case kSafe:
      step.command.op = Received::Op::kSafe;
      return step;
    case kFull:
      step.command.op = Received::Op::kFull;
      return step;
    case kDriveDirect:
      in_drive_ = true;
      step.kind = Step::Kind::kNeedMore;
      return step;
    default:
      step.kind = Step::Kind::kUnknownOpcode;
      step.byte = byte;
      return step;
  }
}

}  // namespace swarm::driver::oi
