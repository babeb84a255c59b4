#include "swarm/mocap/vrpn.hpp"

#include <cstdio>
#include <cstring>
#include <utility>
#include <vector>

#include "swarm/mocap/config.hpp"

namespace swarm::mocap::vrpn {
namespace {

constexpr const char* kMagicPrefix = "vrpn: ver. ";

void PutU32(std::vector<std::uint8_t>& out, std::uint32_t v) {
  out.push_back(static_cast<std::uint8_t>(v >> 24));
  out.push_back(static_cast<std::uint8_t>(v >> 16));
  out.push_back(static_cast<std::uint8_t>(v >> 8));
  out.push_back(static_cast<std::uint8_t>(v));
}
void PutI32(std::vector<std::uint8_t>& out, std::int32_t v) {
  PutU32(out, static_cast<std::uint32_t>(v));
}
void PutF64(std::vector<std::uint8_t>& out, double d) {
  std::uint64_t v = 0;
  std::memcpy(&v, &d, sizeof v);
  PutU32(out, static_cast<std::uint32_t>(v >> 32));
  PutU32(out, static_cast<std::uint32_t>(v));
}
std::uint32_t GetU32(const std::uint8_t* p) {
  return (std::uint32_t{p[0]} << 24) | (std::uint32_t{p[1]} << 16) | (std::uint32_t{p[2]} << 8) |
         std::uint32_t{p[3]};
}
std::int32_t GetI32(const std::uint8_t* p) { return static_cast<std::int32_t>(GetU32(p)); }
double GetF64(const std::uint8_t* p) {
  const std::uint64_t v = (std::uint64_t{GetU32(p)} << 32) | GetU32(p + 4);
  double d = 0;
  std::memcpy(&d, &v, sizeof d);
  return d;
}
std::size_t Padded(std::size_t n) { return (n + 7) / 8 * 8; }

}  // namespace

std::string MakeCookie() {
  char text[32];
  std::snprintf(text, sizeof text, "%s%02d.%02d  0", kMagicPrefix, kMajorVersion, kMinorVersion);
  std::string cookie(text);
  cookie.resize(kCookieSize, '\0');
  return cookie;
}

std::string CheckCookie(const std::uint8_t* data, std::size_t size) {
  if (size != kCookieSize) return "cookie of " + std::to_string(size) + " bytes";
  const std::size_t prefix = std::strlen(kMagicPrefix);
  if (std::memcmp(data, kMagicPrefix, prefix) != 0) return "not a VRPN server (bad magic)";
  const auto digit = [](std::uint8_t c) { return c >= '0' && c <= '9'; };
  const std::uint8_t* v = data + prefix;
  if (!digit(v[0]) || !digit(v[1]) || v[2] != '.' || !digit(v[3]) || !digit(v[4])) {
    return "malformed VRPN version in cookie";
  }
  const int major = (v[0] - '0') * 10 + (v[1] - '0');
  if (major != kMajorVersion) {
    return "incompatible VRPN major version " + std::to_string(major) + " (need " +
           std::to_string(kMajorVersion) + ")";
  }
  return "";
}

std::vector<std::uint8_t> EncodeMessage(const Message& m) {
  std::vector<std::uint8_t> out;
  out.reserve(kHeaderSize + Padded(m.body.size()));
  PutU32(out, static_cast<std::uint32_t>(kHeaderSize + m.body.size()));
  PutI32(out, m.time_sec);
  PutI32(out, m.time_usec);
  PutI32(out, m.sender);
  PutI32(out, m.type);
  PutU32(out, 0);  // sequence number / header padding
  out.insert(out.end(), m.body.begin(), m.body.end());
  out.resize(kHeaderSize + Padded(m.body.size()), 0);
  return out;
}

std::vector<std::uint8_t> EncodeDescription(bool is_sender, std::int32_t id,
                                            const std::string& name) {
  Message m;
  m.sender = id;
  m.type = is_sender ? kSenderDescription : kTypeDescription;
  PutU32(m.body, static_cast<std::uint32_t>(name.size() + 1));
  m.body.insert(m.body.end(), name.begin(), name.end());
  m.body.push_back(0);
  return EncodeMessage(m);
}

std::vector<std::uint8_t> EncodePosQuat(const PosQuat& r) {
  std::vector<std::uint8_t> body;
  PutI32(body, r.sensor);
  PutI32(body, r.sensor);  // alignment padding, as vrpn_Tracker::encode_to
  for (double p : r.pos) PutF64(body, p);
  for (double q : r.quat) PutF64(body, q);
  return body;
}

std::optional<PosQuat> DecodePosQuat(const std::vector<std::uint8_t>& body) {
  if (body.size() != kPosQuatBodySize) return std::nullopt;
  PosQuat r;
  r.sensor = GetI32(body.data());
  for (int i = 0; i < 3; ++i) r.pos[i] = GetF64(body.data() + 8 + 8 * i);
  for (int i = 0; i < 4; ++i) r.quat[i] = GetF64(body.data() + 32 + 8 * i);
  return r;
}

std::optional<std::string> DecodeDescription(const std::vector<std::uint8_t>& body) {
  if (body.size() < 5) return std::nullopt;
  const std::uint32_t n = GetU32(body.data());
  if (n < 2 || n > body.size() - 4) return std::nullopt;  // at least one char and the NUL
  if (body[4 + n - 1] != 0) return std::nullopt;
  std::string name(reinterpret_cast<const char*>(body.data() + 4), n - 1);
  if (name.find('\0') != std::string::npos) return std::nullopt;
  return name;
}

void StreamParser::Feed(const std::uint8_t* data, std::size_t size) {
  if (offset_ > 0 && offset_ == buffer_.size()) {
    buffer_.clear();
    offset_ = 0;
  } else if (offset_ > 65536) {
    buffer_.erase(buffer_.begin(), buffer_.begin() + static_cast<std::ptrdiff_t>(offset_));
    offset_ = 0;
  }
  buffer_.insert(buffer_.end(), data, data + size);
}

StreamParser::Status StreamParser::Next(Message& out) {
  const std::size_t available = buffer_.size() - offset_;
  if (available < 4) return Status::kNeedMore;
  const std::uint8_t* p = buffer_.data() + offset_;
  const std::uint32_t length = GetU32(p);
  if (length < kHeaderSize || length > kMaxMessageLength) return Status::kBadFrame;
  const std::size_t body = length - kHeaderSize;
  const std::size_t total = kHeaderSize + Padded(body);
  if (available < total) return Status::kNeedMore;
  out.time_sec = GetI32(p + 4);
  out.time_usec = GetI32(p + 8);
  out.sender = GetI32(p + 12);
  out.type = GetI32(p + 16);
  out.body.assign(p + kHeaderSize, p + kHeaderSize + body);
  offset_ += total;
  return Status::kMessage;
}

Session::Session(std::map<std::string, std::map<int, int>> bodies, double quaternion_tolerance)
    : bodies_(std::move(bodies)), tolerance_(quaternion_tolerance) {}

void Session::Reset() {
  senders_.clear();
  types_.clear();
  seen_.clear();
}

std::vector<std::string> Session::SenderNames() const {
  std::vector<std::string> names;
  for (const auto& [id, name] : senders_) names.push_back(name);
  return names;
}

std::optional<BodyReport> Session::Handle(const Message& m) {
  if (m.type == kSenderDescription || m.type == kTypeDescription) {
    const auto name = DecodeDescription(m.body);
    if (!name) {
      ++counters_.dropped_malformed;
      return std::nullopt;
    }
    (m.type == kSenderDescription ? senders_ : types_)[m.sender] = *name;
    return std::nullopt;
  }
  const auto type = types_.find(m.type);
  if (type == types_.end() || type->second != kPosQuatType) {
    ++counters_.ignored;  // system messages, pings, velocity, undescribed types
    return std::nullopt;
  }
  auto report = DecodePosQuat(m.body);
  if (!report) {
    ++counters_.dropped_malformed;
    return std::nullopt;
  }
  const auto sender = senders_.find(m.sender);
  const TrackerSensor key{
      sender == senders_.end() ? "#" + std::to_string(m.sender) : sender->second, report->sensor};
  if (seen_.size() < kMaxSeen || seen_.count(key) != 0) ++seen_[key];
  const auto tracker = sender == senders_.end() ? bodies_.end() : bodies_.find(sender->second);
  const auto body = tracker == bodies_.end() ? std::map<int, int>::const_iterator()
                                             : tracker->second.find(report->sensor);
  if (tracker == bodies_.end() || body == tracker->second.end()) {
    ++counters_.dropped_unknown_sensor;
    last_unknown_ = key;
    return std::nullopt;
  }
  switch (CheckReport(report->pos, report->quat, tolerance_)) {
    case ReportCheck::kNonFinite:
      ++counters_.dropped_nonfinite;
      return std::nullopt;
    case ReportCheck::kBadQuaternion:
      ++counters_.dropped_bad_quaternion;
      return std::nullopt;
    case ReportCheck::kAccepted:
      break;
  }
  ++counters_.reports;
  return BodyReport{body->second, *report, m.time_sec, m.time_usec};
}

}  // namespace swarm::mocap::vrpn
