#pragma once
/// @file The client side of the VRPN wire protocol, as far as a tracker client needs it: the
/// magic-cookie handshake, message framing, sender/type descriptions and tracker position
/// reports. Pure (no sockets): bytes in, validated structs out, so every rule is unit-tested.
///
/// Wire facts (verified against vrpn/vrpn and its protocol notes in vrpn/vrpn-rs):
///  - Everything is big-endian ("network order").                    (vrpn-rs Protocol.md)
///  - TCP, default port 3883. The client sends its cookie, the server answers with its own;
///    a cookie is "vrpn: ver. MM.mm  L" (two spaces, L = remote-log mode digit) padded with
///    NULs to 24 bytes; only the major version must match (07).  (Protocol.md, cookie.rs)
///  - Header: five 32-bit fields: length, time seconds, time microseconds, sender id, type id,
///    then 4 bytes (an unused sequence number) to pad it to 24. `length` = 24 + UNpadded body
///    length; the body is then padded with zeros to a multiple of 8.    (Protocol.md)
///  - System types are negative: -1 sender description, -2 type description (-3 UDP,
///    -4 log, ...); the header's sender field carries the id being described and the body is
///    int32 (strlen + 1) followed by the name and its NUL.   (vrpn_Connection.h, descriptions.rs,
///    length_prefixed.rs)
///  - Ids are chosen by each side: a client maps names, never numbers.
///  - "vrpn_Tracker Pos_Quat" body (vrpn_Tracker.C encode_to): int32 sensor, int32 padding
///    (the sensor again), 3 doubles position, 4 doubles quaternion in the order x, y, z, w
///    (vrpn-rs math.rs: vector part then scalar): 64 bytes.

#include <array>
#include <cstddef>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace swarm::mocap::vrpn {

inline constexpr int kDefaultPort = 3883;
inline constexpr std::size_t kCookieSize = 24;
inline constexpr std::size_t kHeaderSize = 24;
inline constexpr int kMajorVersion = 7;
inline constexpr int kMinorVersion = 35;
inline constexpr std::int32_t kSenderDescription = -1;
inline constexpr std::int32_t kTypeDescription = -2;
inline constexpr const char* kPosQuatType = "vrpn_Tracker Pos_Quat";
inline constexpr std::size_t kPosQuatBodySize = 64;
/// Largest message accepted (mainline's TCP buffer is 64000 bytes); longer is a framing error.
inline constexpr std::uint32_t kMaxMessageLength = 64000;

/// Our cookie: "vrpn: ver. 07.35  0" (no remote logging), NUL-padded to kCookieSize bytes.
std::string MakeCookie();
/// Checks a peer's cookie (exactly kCookieSize bytes); an empty string when compatible,
/// otherwise why not.
std::string CheckCookie(const std::uint8_t* data, std::size_t size);

/// One framed message.
struct Message {
  std::int32_t sender = 0;
  std::int32_t type = 0;
  std::int32_t time_sec = 0;
  std::int32_t time_usec = 0;
  std::vector<std::uint8_t> body;  ///< Unpadded.
};

/// One framed message, header and padded body, ready to send.
std::vector<std::uint8_t> EncodeMessage(const Message& message);
/// A sender (is_sender) or type description of `id` as `name`.
std::vector<std::uint8_t> EncodeDescription(bool is_sender, std::int32_t id,
                                            const std::string& name);

/// A tracker position report.
struct PosQuat {
  std::int32_t sensor = 0;
  std::array<double, 3> pos{};   ///< Tracker frame, the server's unit (metres for VICON etc.).
  std::array<double, 4> quat{};  ///< x, y, z, w.
};
std::vector<std::uint8_t> EncodePosQuat(const PosQuat& report);
/// nullopt unless the body is exactly kPosQuatBodySize bytes (values are not checked here).
std::optional<PosQuat> DecodePosQuat(const std::vector<std::uint8_t>& body);
/// The name of a description body; nullopt when malformed.
std::optional<std::string> DecodeDescription(const std::vector<std::uint8_t>& body);

/// Incremental framing of a TCP byte stream.
class StreamParser {
 public:
  enum class Status { kMessage, kNeedMore, kBadFrame };
  void Feed(const std::uint8_t* data, std::size_t size);
  /// kMessage: `out` holds the next message. kBadFrame: the length field is impossible
  /// (< 24 or > kMaxMessageLength); the stream cannot be resynchronised, the caller must drop
  /// the connection. kNeedMore: wait for more bytes.
  Status Next(Message& out);
  void Reset() {
    buffer_.clear();
    offset_ = 0;
  }
  std::size_t buffered() const { return buffer_.size() - offset_; }

 private:
  std::vector<std::uint8_t> buffer_;
  std::size_t offset_ = 0;
};

/// Counters of everything a session received and did not publish.
struct Counters {
  std::uint64_t reports = 0;                 ///< Accepted position reports.
  std::uint64_t dropped_malformed = 0;       ///< Bad body length, bad description.
  std::uint64_t dropped_nonfinite = 0;       ///< NaN/inf in position or quaternion.
  std::uint64_t dropped_bad_quaternion = 0;  ///< | |q| - 1 | > tolerance.
  std::uint64_t dropped_unknown_sensor = 0;  ///< Sensor (or tracker name) not in the config.
  std::uint64_t framing_errors = 0;          ///< Impossible length field: connection dropped.
  std::uint64_t ignored = 0;                 ///< Other message types (ping, velocity, ...).
  std::uint64_t Dropped() const {
    return dropped_malformed + dropped_nonfinite + dropped_bad_quaternion + dropped_unknown_sensor;
  }
};

/// A validated report for a configured body.
struct BodyReport {
  int robot = 0;
  PosQuat report;  ///< Quaternion normalised.
  std::int32_t time_sec = 0;
  std::int32_t time_usec = 0;
};

/// A tracker name and sensor number, as a report carries them.
using TrackerSensor = std::pair<std::string, int>;

/// What one connection's messages mean: maps the server's sender/type ids to names from its
/// descriptions and turns Pos_Quat messages of configured (tracker, sensor) pairs into
/// BodyReports. Everything else is dropped and counted. Reset() on every new connection (the
/// counters stay; what the server described and sent is forgotten).
class Session {
 public:
  /// Most distinct (tracker, sensor) pairs seen() keeps per connection: a server cannot grow it
  /// without bound.
  static constexpr std::size_t kMaxSeen = 1024;

  /// bodies: tracker name -> (sensor -> robot id).
  Session(std::map<std::string, std::map<int, int>> bodies, double quaternion_tolerance);
  void Reset();
  /// A report to publish, or nullopt (counted in counters()).
  std::optional<BodyReport> Handle(const Message& message);
  Counters& counters() { return counters_; }
  const Counters& counters() const { return counters_; }
  /// The sender names the server described since Reset, in the order of its ids.
  std::vector<std::string> SenderNames() const;
  /// Every (tracker, sensor) of a Pos_Quat report since Reset, configured or not, well-formed
  /// or not (up to kMaxSeen pairs). A sender never described is the tracker "#ID".
  const std::map<TrackerSensor, std::uint64_t>& seen() const { return seen_; }
  /// The (tracker, sensor) of the last report dropped as an unknown sensor.
  const TrackerSensor& last_unknown() const { return last_unknown_; }

 private:
  std::map<std::string, std::map<int, int>> bodies_;
  double tolerance_;
  std::map<std::int32_t, std::string> senders_;
  std::map<std::int32_t, std::string> types_;
  std::map<TrackerSensor, std::uint64_t> seen_;
  TrackerSensor last_unknown_;
  Counters counters_;
};

}  // namespace swarm::mocap::vrpn
