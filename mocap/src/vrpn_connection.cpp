#include "swarm/mocap/vrpn_connection.hpp"

#include <arpa/inet.h>
#include <netdb.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <spdlog/spdlog.h>
#include <sys/socket.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <limits>
#include <map>
#include <set>

#include "swarm/runtime/clock.hpp"

namespace swarm::mocap {

namespace {

constexpr std::int64_t kMs = 1'000'000;
constexpr std::int64_t kInitialBackoff = 100 * kMs;
constexpr std::int64_t kSilentBodyNs = static_cast<std::int64_t>(kSilentBodyS * 1e9);

std::string Errno(int e) { return std::strerror(e); }

/// Tracker name -> sensor -> robot id, over every tracker on one server.
std::map<std::string, std::map<int, int>> SensorMap(const std::vector<TrackerConfig>& trackers) {
  std::map<std::string, std::map<int, int>> bodies;
  for (const auto& t : trackers) {
    for (const auto& b : t.bodies) bodies[t.name][b.sensor] = b.robot;
  }
  return bodies;
}

std::string Label(const std::vector<TrackerConfig>& trackers) {
  return trackers.front().host + ":" + std::to_string(trackers.front().port);
}

/// What a peer sent instead of a VRPN cookie, printable and quoted: "HTTP/1.1 400 Bad Requ".
std::string Printable(const std::string& bytes) {
  std::string out = "\"";
  for (const char c : bytes) {
    if (c == '\0') break;
    out += (c >= 0x20 && c < 0x7f) ? std::string(1, c) : "\\x" + fmt::format("{:02x}", c & 0xff);
  }
  return out + "\"";
}

std::string Join(const std::vector<std::string>& items) {
  std::string s;
  for (const auto& i : items) s += (s.empty() ? "" : ", ") + i;
  return s.empty() ? "none" : s;
}

}  // namespace

VrpnConnection::VrpnConnection(const std::vector<TrackerConfig>& trackers,
                               const FrameMapping& frame, double quaternion_tolerance,
                               double reconnect_max_s, double handshake_timeout_s)
    : host_(trackers.front().host),
      port_(trackers.front().port),
      label_(Label(trackers)),
      frame_(frame),
      reconnect_max_s_(reconnect_max_s),
      handshake_timeout_ns_(static_cast<std::int64_t>(handshake_timeout_s * 1e9)),
      session_(SensorMap(trackers), quaternion_tolerance),
      drops_(label_),
      backoff_ns_(kInitialBackoff),
      repeats_(static_cast<std::int64_t>(kRepeatWarningS * 1e9)) {
  for (const auto& t : trackers) {
    trackers_.push_back(t.name);
    for (const auto& b : t.bodies) {
      robots_.push_back(b.robot);
      bodies_.push_back({{t.name, b.sensor}, b.robot});
    }
  }
}

void VrpnConnection::Step(std::int64_t now) {
  if (state_ == State::kIdle && now >= next_attempt_ns_) {
    Connect(now);
  } else if ((state_ == State::kConnecting || state_ == State::kCookie) &&
             now - attempt_started_ns_ >= handshake_timeout_ns_) {
    Fail(fmt::format("no answer to the VRPN handshake within {} s (a TCP server that is not "
                     "VRPN, e.g. HTTP, or one that hangs){}",
                     handshake_timeout_ns_ / 1e9,
                     state_ == State::kCookie ? "" : "; the TCP connect itself did not complete"),
         now);
  } else if (state_ == State::kConnected && !silent_checked_ &&
             now - connected_ns_ >= kSilentBodyNs) {
    WarnSilentBodies();
  }
}

std::int64_t VrpnConnection::next_step_ns() const {
  switch (state_) {
    case State::kIdle:
      return next_attempt_ns_;
    case State::kConnecting:
    case State::kCookie:
      return attempt_started_ns_ + handshake_timeout_ns_;
    case State::kConnected:
      break;
  }
  return silent_checked_ ? std::numeric_limits<std::int64_t>::max() : connected_ns_ + kSilentBodyNs;
}

void VrpnConnection::WarnSilentBodies() {
  silent_checked_ = true;
  const std::vector<std::string> senders = session_.SenderNames();
  std::set<std::string> reporting;  // trackers with at least one report, sorted
  for (const auto& [seen, n] : session_.seen()) reporting.insert(seen.first);
  for (const auto& [key, robot] : bodies_) {
    const auto& [tracker, sensor] = key;
    if (session_.seen().count(key) != 0) continue;
    silent_.insert(robot);
    if (std::find(senders.begin(), senders.end(), tracker) == senders.end()) {
      spdlog::warn(
          "tracker server {} has no tracker named '{}' (its trackers: {}): robot {} (sensor {}) "
          "never reports; check the name in the config's address",
          label_, tracker, Join(senders), robot, sensor);
      continue;
    }
    if (reporting.count(tracker) == 0) {
      // The vrpn library's server registers every sender name a client describes and
      // describes it back, so a described name proves nothing: only reports do.
      spdlog::warn(
          "tracker server {}: tracker '{}' has sent no report {} s after connecting: robot {} "
          "(sensor {}) never reports; the server has no tracker of that name or it sees none of "
          "its bodies (trackers reporting here: {}); check the name in the config's address",
          label_, tracker, kSilentBodyS, robot, sensor, Join({reporting.begin(), reporting.end()}));
      continue;
    }
    std::vector<std::string> reported;
    for (const auto& [seen, n] : session_.seen()) {
      if (seen.first == tracker) reported.push_back(std::to_string(seen.second));
    }
    spdlog::warn(
        "tracker '{}' on {}: sensor {} (robot {}) has sent no report {} s after connecting (the "
        "tracker reports sensors: {}); the body is not tracked or its sensor number is wrong",
        tracker, label_, sensor, robot, kSilentBodyS, Join(reported));
  }
}

void VrpnConnection::NoteUnknown(std::int64_t now) {
  const auto& [tracker, sensor] = session_.last_unknown();
  const bool configured = std::find(trackers_.begin(), trackers_.end(), tracker) != trackers_.end();
  drops_.Note(configured ? fmt::format("unknown sensor {} of tracker '{}'", sensor, tracker)
                         : fmt::format("unknown sensor {} of tracker '{}' (a tracker not in the "
                                       "config; configured here: {})",
                                       sensor, tracker, Join(trackers_)),
              now);
}

pollfd VrpnConnection::PollEntry() const {
  short events = POLLIN;
  if (state_ == State::kConnecting) events = POLLOUT;
  if (!outbox_.empty()) events |= POLLOUT;
  return pollfd{state_ == State::kIdle ? -1 : socket_.get(), events, 0};
}

void VrpnConnection::OnEvents(short revents, BodyTable& bodies, std::int64_t now) {
  if (state_ == State::kIdle || revents == 0) return;
  if (state_ == State::kConnecting) {
    OnWritable(now);
    return;
  }
  if ((revents & POLLOUT) != 0 && !outbox_.empty()) {
    if (const int e = Flush(); e != 0) {
      const std::string reason = "sending: " + Errno(e);
      if (state_ == State::kConnected) {
        Drop(reason, bodies, now);
      } else {
        Fail(reason, now);
      }
      return;
    }
  }
  if ((revents & ~POLLOUT) != 0) OnReadable(bodies, now);
}

void VrpnConnection::Close() {
  socket_.reset();
  state_ = State::kIdle;
  cookie_.clear();
  outbox_.clear();
  parser_.Reset();
  session_.Reset();
}

void VrpnConnection::Connect(std::int64_t now) {
  Close();
  ++attempts_;
  attempt_started_ns_ = now;
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_port = htons(static_cast<std::uint16_t>(port_));
  if (inet_pton(AF_INET, host_.c_str(), &addr.sin_addr) != 1) {
    addrinfo hints{};
    hints.ai_family = AF_INET;
    hints.ai_socktype = SOCK_STREAM;
    addrinfo* res = nullptr;
    const int rc = getaddrinfo(host_.c_str(), nullptr, &hints, &res);
    if (rc != 0 || res == nullptr) {
      Fail(std::string("cannot resolve host: ") + gai_strerror(rc), now);
      return;
    }
    addr.sin_addr = reinterpret_cast<sockaddr_in*>(res->ai_addr)->sin_addr;
    freeaddrinfo(res);
  }
  socket_.reset(::socket(AF_INET, SOCK_STREAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0));
  if (!socket_.valid()) {
    Fail("socket: " + Errno(errno), now);
    return;
  }
  const int one = 1;
  setsockopt(socket_.get(), IPPROTO_TCP, TCP_NODELAY, &one, sizeof one);
  if (::connect(socket_.get(), reinterpret_cast<sockaddr*>(&addr), sizeof addr) == 0) {
    state_ = State::kConnecting;
    OnWritable(now);
    return;
  }
  if (errno != EINPROGRESS) {
    Fail(Errno(errno), now);
    return;
  }
  state_ = State::kConnecting;
}

void VrpnConnection::OnWritable(std::int64_t now) {
  int err = 0;
  socklen_t len = sizeof err;
  if (getsockopt(socket_.get(), SOL_SOCKET, SO_ERROR, &err, &len) != 0) err = errno;
  if (err != 0) {
    Fail(Errno(err), now);
    return;
  }
  state_ = State::kCookie;
  const std::string cookie = vrpn::MakeCookie();
  outbox_.assign(cookie.begin(), cookie.end());
  if (const int e = Flush(); e != 0) Fail("sending the cookie: " + Errno(e), now);
}

int VrpnConnection::Flush() {
  const SendResult r = SendAvailable(socket_, outbox_);
  outbox_.erase(outbox_.begin(), outbox_.begin() + static_cast<std::ptrdiff_t>(r.sent));
  return r.error;
}

void VrpnConnection::OnReadable(BodyTable& bodies, std::int64_t now) {
  std::uint8_t buf[16384];
  for (;;) {
    const ssize_t n = ::recv(socket_.get(), buf, sizeof buf, 0);
    if (n == 0) {
      Drop("connection closed by the server", bodies, now);
      return;
    }
    if (n < 0) {
      if (errno == EAGAIN || errno == EWOULDBLOCK) return;
      if (errno == EINTR) continue;
      Drop(Errno(errno), bodies, now);
      return;
    }
    std::size_t used = 0;
    if (state_ == State::kCookie) {
      used = std::min<std::size_t>(static_cast<std::size_t>(n), vrpn::kCookieSize - cookie_.size());
      cookie_.append(reinterpret_cast<const char*>(buf), used);
      if (cookie_.size() < vrpn::kCookieSize) continue;
      if (!FinishHandshake(bodies, now)) return;
    }
    if (static_cast<std::size_t>(n) > used) {
      parser_.Feed(buf + used, static_cast<std::size_t>(n) - used);
      Consume(bodies, now);
      if (state_ == State::kIdle) return;  // dropped on a framing error
    }
  }
}

bool VrpnConnection::FinishHandshake(BodyTable& bodies, std::int64_t now) {
  const std::string problem =
      vrpn::CheckCookie(reinterpret_cast<const std::uint8_t*>(cookie_.data()), cookie_.size());
  if (!problem.empty()) {
    Fail(problem + ": it sent " + Printable(cookie_), now);
    return false;
  }
  state_ = State::kConnected;
  spdlog::info("connected to tracker server {} ({}){}", label_, std::string(cookie_.c_str()),
               ever_connected_ ? ", reconnected" : "");
  ever_connected_ = true;
  last_failure_.clear();
  backoff_ns_ = kInitialBackoff;
  connected_ns_ = now;
  silent_checked_ = false;
  silent_.clear();
  // Describe what we listen to, as a mainline client does (ids are ours).
  for (std::size_t i = 0; i < trackers_.size(); ++i) {
    const auto d = vrpn::EncodeDescription(true, static_cast<std::int32_t>(i), trackers_[i]);
    outbox_.insert(outbox_.end(), d.begin(), d.end());
  }
  const auto t = vrpn::EncodeDescription(false, 0, vrpn::kPosQuatType);
  outbox_.insert(outbox_.end(), t.begin(), t.end());
  if (const int e = Flush(); e != 0) {
    Drop("sending the descriptions: " + Errno(e), bodies, now);
    return false;
  }
  return true;
}

void VrpnConnection::Consume(BodyTable& bodies, std::int64_t now) {
  vrpn::Message m;
  const std::int64_t wall = runtime::WallClockNs();
  for (;;) {
    const auto status = parser_.Next(m);
    if (status == vrpn::StreamParser::Status::kNeedMore) return;
    if (status == vrpn::StreamParser::Status::kBadFrame) {
      ++session_.counters().framing_errors;
      Drop("malformed stream (impossible message length); resynchronising", bodies, now);
      return;
    }
    const vrpn::Counters before = session_.counters();
    const auto report = session_.Handle(m);
    if (report) {
      if (silent_.erase(report->robot) != 0) {
        spdlog::info("tracker server {}: robot {} reports now", label_, report->robot);
      }
      const Pose2 pose = frame_.Map(report->report.pos, report->report.quat);
      bodies.Update(report->robot, pose, TrackerStampNs(report->time_sec, report->time_usec, wall),
                    now);
      continue;
    }
    const auto& after = session_.counters();
    const std::uint64_t deltas[4] = {after.dropped_malformed - before.dropped_malformed,
                                     after.dropped_nonfinite - before.dropped_nonfinite,
                                     after.dropped_bad_quaternion - before.dropped_bad_quaternion,
                                     after.dropped_unknown_sensor - before.dropped_unknown_sensor};
    static const char* const kWhat[3] = {"malformed message",
                                         internal::DropReason(ReportCheck::kNonFinite),
                                         internal::DropReason(ReportCheck::kBadQuaternion)};
    for (int k = 0; k < 3; ++k) {
      if (deltas[k] != 0) drops_.Note(kWhat[k], now);
    }
    if (deltas[3] != 0) NoteUnknown(now);
  }
}

void VrpnConnection::Drop(const std::string& reason, BodyTable& bodies, std::int64_t now) {
  if (state_ != State::kConnected) {
    // During the handshake (e.g. a server that closes on our cookie): a failed attempt, with
    // its backoff, not a quick reconnect.
    Fail(reason + " during the VRPN handshake", now);
    return;
  }
  Close();
  for (int id : robots_) bodies.MarkStale(id);
  backoff_ns_ = kInitialBackoff;
  next_attempt_ns_ = now + backoff_ns_;
  spdlog::warn("tracker server {} went away: {}; its {} bodies are marked stale; reconnecting",
               label_, reason, robots_.size());
}

void VrpnConnection::Fail(const std::string& reason, std::int64_t now) {
  Close();
  ++failures_;
  next_attempt_ns_ = now + backoff_ns_;
  if (reason != last_failure_) {
    // A new reason: the operator must see it, whatever came before.
    spdlog::warn("cannot reach tracker server {}: {}; retrying with backoff (up to {} s)", label_,
                 reason, reconnect_max_s_);
    last_failure_ = reason;
    repeats_ = runtime::RateLimited(static_cast<std::int64_t>(kRepeatWarningS * 1e9));
    repeats_.Count(now);
  } else if (const std::uint64_t n = repeats_.Count(now); n > 0) {
    spdlog::warn(
        "tracker server {}: still {} ({} failed attempts since the last warning); retrying", label_,
        reason, n);
  } else {
    spdlog::debug("tracker server {}: {}; next attempt in {} ms", label_, reason,
                  backoff_ns_ / kMs);
  }
  backoff_ns_ =
      std::min<std::int64_t>(backoff_ns_ * 2, static_cast<std::int64_t>(reconnect_max_s_ * 1e9));
}

}  // namespace swarm::mocap
