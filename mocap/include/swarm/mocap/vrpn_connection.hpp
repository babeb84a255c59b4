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

#include <poll.h>

#include <cstdint>
#include <string>
#include <vector>

#include "swarm/mocap/body_table.hpp"
#include "swarm/mocap/config.hpp"
#include "swarm/mocap/drop_log.hpp"
#include "swarm/mocap/socket.hpp"
#include "swarm/mocap/vrpn.hpp"

namespace swarm::mocap {

/// One server's connection, driven by its owner's poll() loop (Bridge::Run, or a test step by
/// step): Step, then poll PollEntry(), then OnEvents with what poll() returned. Not copyable
/// (one owner of the socket); the bridge holds each by pointer.
class VrpnConnection {
 public:
  /// `trackers`: the config's trackers on this server (host and port of the first). The first
  /// attempt is due at once.
  VrpnConnection(const std::vector<TrackerConfig>& trackers, const FrameMapping& frame,
                 double quaternion_tolerance, double reconnect_max_s);
  VrpnConnection(const VrpnConnection&) = delete;
  VrpnConnection& operator=(const VrpnConnection&) = delete;

  /// Starts a connection attempt when idle and the retry is due at `now_mono_ns`.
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

  std::string host_;
  int port_;
  std::string label_;
  std::vector<std::string> trackers_;
  std::vector<int> robots_;
  FrameMapping frame_;
  double reconnect_max_s_;
  vrpn::Session session_;
  vrpn::StreamParser parser_;
  internal::DropLog drops_;
  State state_ = State::kIdle;
  UniqueFd socket_;
  std::string cookie_;                ///< Server cookie bytes read so far.
  std::vector<std::uint8_t> outbox_;  ///< Queued bytes the socket has not taken yet.
  std::int64_t backoff_ns_;
  std::int64_t next_attempt_ns_ = 0;
  bool ever_connected_ = false;
  bool warned_unreachable_ = false;
};

}  // namespace swarm::mocap
