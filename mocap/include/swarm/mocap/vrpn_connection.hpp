#pragma once
/// @file One TCP connection to a VRPN server (HOST:PORT), shared by every tracker name the
/// config reads on it: a non-blocking connect to the configured address only, the cookie
/// exchange, our sender/type descriptions, then reports into a BodyTable.
///
/// The connection owns its socket (UniqueFd) and never throws on the network's account: a
/// refused or unreachable server, a failed send and a closed, broken or unframeable stream each
/// end in a warning naming the server and a retry. Before the handshake completes it is
/// "cannot reach" with exponential backoff from 0.1 s up to reconnect_max; once connected it is
/// "went away", its bodies are marked stale and the first retry is 0.1 s later. Sends are
/// queued and continued when the socket is writable again, so a partial write loses nothing.
///
/// What is logged, and at which level (the issue: a bridge must say why nothing arrives):
///  - A failed attempt (refused, unreachable, "not a VRPN server (bad magic)" with what the
///    server sent, an incompatible version, the server closing during the handshake, no answer
///    to the handshake within handshake_timeout) is a warning whenever its reason differs from
///    the previous attempt's (refused -> bad magic -> refused is three warnings); the same
///    reason again is debug, with a warning at most every kRepeatWarningS counting the attempts.
///  - A TCP server that accepts and never answers the cookie (an HTTP server waiting for a
///    request, a frozen process) is a failed attempt after handshake_timeout (config.hpp), then
///    retried with the backoff.
///  - kSilentBodyS after the handshake, every configured body that has sent no report is a
///    warning naming the tracker, sensor and robot, and either the server's trackers (when it
///    never described a tracker of that name), the trackers that do report (when the tracker
///    was described but sent nothing: a server built on the vrpn library describes back every
///    name a client asks for, so a misspelt name looks like this) or the sensors the tracker
///    does report; once per connection, and an info line when such a body reports after all.
///  - A report of a tracker or sensor not in the config: "dropped a report: unknown sensor S of
///    tracker 'T'" at most once a second per tracker and sensor (counted).

#include <poll.h>

#include <cstdint>
#include <set>
#include <string>
#include <vector>

#include "swarm/mocap/body_table.hpp"
#include "swarm/mocap/config.hpp"
#include "swarm/mocap/drop_log.hpp"
#include "swarm/mocap/socket.hpp"
#include "swarm/mocap/vrpn.hpp"
#include "swarm/runtime/rate_limited.hpp"

namespace swarm::mocap {

/// s after the handshake before a configured body that has not reported is warned about: a
/// tracker streams at 100 Hz or more, so a second is a hundred missed reports, and the server
/// has described its trackers long before.
inline constexpr double kSilentBodyS = 1.0;
/// s between warnings while attempts keep failing for the same reason.
inline constexpr double kRepeatWarningS = 30.0;

/// One server's connection, driven by its owner's poll() loop (Bridge::Run, or a test step by
/// step): Step, then poll PollEntry(), then OnEvents with what poll() returned. Not copyable
/// (one owner of the socket); the bridge holds each by pointer.
class VrpnConnection {
 public:
  /// `trackers`: the config's trackers on this server (host and port of the first). The first
  /// attempt is due at once. `handshake_timeout_s`: from the start of an attempt to the
  /// server's complete cookie.
  VrpnConnection(const std::vector<TrackerConfig>& trackers, const FrameMapping& frame,
                 double quaternion_tolerance, double reconnect_max_s, double handshake_timeout_s);
  VrpnConnection(const VrpnConnection&) = delete;
  VrpnConnection& operator=(const VrpnConnection&) = delete;

  /// Starts a connection attempt when idle and the retry is due at `now_mono_ns`; ends one
  /// whose handshake is overdue; warns about bodies that have not reported (kSilentBodyS).
  void Step(std::int64_t now_mono_ns);
  /// What to poll() for: the socket and its events; fd -1 while idle (nothing to wait for
  /// until next_attempt_ns()).
  pollfd PollEntry() const;
  /// poll() reported `revents` on the socket: the connect's outcome, queued sends, the
  /// handshake and reports (into `bodies`; a server that went away: its bodies marked stale).
  void OnEvents(short revents, BodyTable& bodies, std::int64_t now_mono_ns);

  bool idle() const { return state_ == State::kIdle; }
  /// The handshake is complete: reports are being read.
  bool connected() const { return state_ == State::kConnected; }
  /// When the next attempt is due (monotonic ns), while idle.
  std::int64_t next_attempt_ns() const { return next_attempt_ns_; }
  /// When Step has something to do next (monotonic ns): the next attempt while idle, the
  /// handshake's deadline during it, the silent-body check once connected (INT64_MAX: nothing).
  std::int64_t next_step_ns() const;
  /// Connection attempts started so far.
  std::uint64_t attempts() const { return attempts_; }
  /// Attempts that failed before the handshake completed.
  std::uint64_t failures() const { return failures_; }
  /// "host:port", as every message names the server.
  const std::string& label() const { return label_; }
  /// The tracker (sender) names read on this server, in config order.
  const std::vector<std::string>& trackers() const { return trackers_; }
  /// The robot of every body of those trackers.
  const std::vector<int>& robots() const { return robots_; }
  const vrpn::Counters& counters() const { return session_.counters(); }

 private:
  enum class State { kIdle, kConnecting, kCookie, kConnected };
  void Connect(std::int64_t now);
  void OnWritable(std::int64_t now);
  void OnReadable(BodyTable& bodies, std::int64_t now);
  /// The server's cookie is complete: checks it and sends our descriptions; false when that
  /// closed the connection.
  bool FinishHandshake(BodyTable& bodies, std::int64_t now);
  void Consume(BodyTable& bodies, std::int64_t now);
  /// Sends what the outbox holds, as far as the socket takes it: 0, or the errno of a failure.
  int Flush();
  /// A server that was connected went away (or its stream broke): bodies stale, quick retry.
  void Drop(const std::string& reason, BodyTable& bodies, std::int64_t now);
  /// No connection came about: retry with backoff.
  void Fail(const std::string& reason, std::int64_t now);
  void Close();
  /// The configured bodies without a report kSilentBodyS after the handshake: one warning each.
  void WarnSilentBodies();
  /// A report of a (tracker, sensor) that was not configured: names it (rate-limited).
  void NoteUnknown(std::int64_t now);

  std::string host_;
  int port_;
  std::string label_;
  std::vector<std::string> trackers_;
  std::vector<int> robots_;
  std::vector<std::pair<vrpn::TrackerSensor, int>> bodies_;  ///< (tracker, sensor) -> robot
  FrameMapping frame_;
  double reconnect_max_s_;
  std::int64_t handshake_timeout_ns_;
  vrpn::Session session_;
  vrpn::StreamParser parser_;
  internal::DropLog drops_;
  State state_ = State::kIdle;
  UniqueFd socket_;
  std::string cookie_;                ///< Server cookie bytes read so far.
  std::vector<std::uint8_t> outbox_;  ///< Queued bytes the socket has not taken yet.
  std::int64_t backoff_ns_;
  std::int64_t next_attempt_ns_ = 0;
  std::int64_t attempt_started_ns_ = 0;
  std::int64_t connected_ns_ = 0;
  bool ever_connected_ = false;
  bool silent_checked_ = false;   ///< WarnSilentBodies ran on this connection.
  std::set<int> silent_;          ///< Robots warned about as silent, not yet reported.
  std::string last_failure_;      ///< Reason of the previous failed attempt ("": none).
  runtime::RateLimited repeats_;  ///< Attempts failing for last_failure_ again.
  std::uint64_t attempts_ = 0;
  std::uint64_t failures_ = 0;
};

}  // namespace swarm::mocap
