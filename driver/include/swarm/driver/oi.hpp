#pragma once
/// @file The bytes of the iRobot Create / Create 2 Open Interface (OI) the driver sends, from
/// the public OI specifications (Create OI v2; Create 2 OI, based on the Roomba 600):
///
///   Start         [128]                  OI on; Passive mode (also from Safe or Full)
///   Safe          [131]                  Safe mode: the robot's cliff / wheel-drop / charger
///                                        reflexes stay on (it stops and drops to Passive)
///   Full          [132]                  Full mode: no reflexes
///   Drive Direct  [145] [R hi] [R lo] [L hi] [L lo]
///                                        right, then left wheel velocity, mm/s, each a 16-bit
///                                        two's-complement integer, high byte first, -500..500
///
/// Both robots have these four; Stop [173] exists on the Create 2 only, so the driver ends a
/// session with Start (back to Passive), which both accept.

#include <array>
#include <cstddef>
#include <cstdint>

#include "swarm/driver/config.hpp"

namespace swarm::driver::oi {

inline constexpr std::uint8_t kStart = 128;
inline constexpr std::uint8_t kSafe = 131;
inline constexpr std::uint8_t kFull = 132;
inline constexpr std::uint8_t kDriveDirect = 145;
/// The OI's wheel velocity range, mm/s (either sign).
inline constexpr int kMaxWheelSpeedMmps = 500;

/// Wheel velocities as Drive Direct takes them, mm/s, forward positive.
struct WheelSpeeds {
  std::int16_t right_mmps = 0;
  std::int16_t left_mmps = 0;
  friend bool operator==(const WheelSpeeds&, const WheelSpeeds&) = default;
};

/// A unicycle command's wheel speeds for a differential drive of wheelbase b (wheel to wheel):
/// v_r = v + omega b/2, v_l = v - omega b/2. When either exceeds `max_wheel_speed_mps` (which
/// must be in (0, 0.5]) both are scaled by the same factor, so the turning radius v/omega is
/// kept and only the speed along the path drops; this is also what keeps them in the OI's range.
/// Rounded to the nearest mm/s. Inputs must be finite.
WheelSpeeds WheelSpeedsFor(double v_mps, double omega_radps, double wheelbase_m,
                           double max_wheel_speed_mps);

/// Start, then the mode opcode: what opens a driving session.
std::array<std::uint8_t, 2> StartSession(OiMode mode);

/// Drive Direct with these speeds (big-endian, right first).
std::array<std::uint8_t, 5> DriveDirect(WheelSpeeds speeds);

/// Drive Direct 0 0, then Start: stop and return to Passive mode, ending a session.
std::array<std::uint8_t, 6> EndSession();

/// One command as the robot receives it.
struct Received {
  enum class Op { kStart, kSafe, kFull, kDriveDirect };
  Op op = Op::kStart;
  WheelSpeeds wheels;  ///< kDriveDirect only; as sent, so possibly outside the OI's range.
};

/// The robot's side of the byte stream, for the four commands above: what the Open Interface
/// makes of each byte it reads (tests' fake Create and fuzz/ use it). Copyable.
class Decoder {
 public:
  /// What one byte completed.
  struct Step {
    enum class Kind {
      kNeedMore,       ///< Inside a Drive Direct.
      kCommand,        ///< `command` is complete.
      kUnknownOpcode,  ///< `byte` is no opcode of the four (the driver never sends it).
    };
    Kind kind = Kind::kNeedMore;
    Received command;
    std::uint8_t byte = 0;
  };
  Step Feed(std::uint8_t byte);
  /// True after a Drive Direct opcode until its four data bytes are in.
  bool InCommand() const { return in_drive_; }

 private:
  bool in_drive_ = false;
  std::array<std::uint8_t, 4> drive_{};  ///< The Drive Direct's data bytes so far.
  std::size_t drive_bytes_ = 0;          ///< How many.
};

}  // namespace swarm::driver::oi
