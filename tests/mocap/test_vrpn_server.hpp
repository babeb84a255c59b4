#pragma once
// A scripted VRPN tracker server for the bridge's tests: loopback TCP only, the cookie
// exchange, sender/type descriptions with ids deliberately different from the client's, then
// whatever the test sends (Pos_Quat reports, other message types, raw garbage). It can drop its
// client (or reset it), close entirely (the server "goes away") and listen again on the same
// port. EchoSenders() makes it describe back the client's sender names, as the real
// vrpn_server does.
#include <arpa/inet.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cstring>
#include <stdexcept>
#include <string>
#include <vector>

#include "swarm/mocap/vrpn.hpp"

namespace swarm::testing {

/// A listening TCP socket on 127.0.0.1:`port` (0: any free port) with `flags` (SOCK_NONBLOCK
/// ...) and SO_REUSEADDR, so a closed server's port can be listened on again; sets `bound` to
/// its port. Throws on failure.
inline int ListenLoopback(int port, int flags, int& bound) {
  const int fd = ::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC | flags, 0);
  if (fd < 0) throw std::runtime_error("socket");
  const int one = 1;
  setsockopt(fd, SOL_SOCKET, SO_REUSEADDR, &one, sizeof one);
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  addr.sin_port = htons(static_cast<std::uint16_t>(port));
  if (::bind(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr) != 0 || ::listen(fd, 8) != 0) {
    const std::string why = std::strerror(errno);
    ::close(fd);
    throw std::runtime_error("bind/listen: " + why);
  }
  socklen_t len = sizeof addr;
  getsockname(fd, reinterpret_cast<sockaddr*>(&addr), &len);
  bound = ntohs(addr.sin_port);
  return fd;
}

class TestVrpnServer {
 public:
  static constexpr std::int32_t kTrackerSender = 5;  // "Tracker0"
  static constexpr std::int32_t kOtherSender = 9;    // "Other0" (not in any config)
  static constexpr std::int32_t kPosQuatType = 3;
  static constexpr std::int32_t kPingType = 4;

  /// Listens on 127.0.0.1:`port` (0: any free port).
  explicit TestVrpnServer(int port = 0) { Listen(port); }
  ~TestVrpnServer() { Close(); }
  TestVrpnServer(const TestVrpnServer&) = delete;
  TestVrpnServer& operator=(const TestVrpnServer&) = delete;

  int port() const { return port_; }
  bool connected() const { return client_ >= 0; }

  /// Accepts one client and does the handshake; false on timeout.
  bool Accept(std::chrono::milliseconds timeout) {
    DropClient();
    pollfd p{listen_, POLLIN, 0};
    if (::poll(&p, 1, static_cast<int>(timeout.count())) <= 0) return false;
    client_ = ::accept(listen_, nullptr, nullptr);
    if (client_ < 0) return false;
    const int one = 1;
    setsockopt(client_, IPPROTO_TCP, TCP_NODELAY, &one, sizeof one);
    timeval tv{2, 0};
    setsockopt(client_, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof tv);
    setsockopt(client_, SOL_SOCKET, SO_SNDTIMEO, &tv, sizeof tv);
    char cookie[mocap::vrpn::kCookieSize];
    std::size_t got = 0;
    while (got < sizeof cookie) {
      const ssize_t n = ::recv(client_, cookie + got, sizeof cookie - got, 0);
      if (n <= 0) {
        DropClient();
        return false;
      }
      got += static_cast<std::size_t>(n);
    }
    client_cookie_.assign(cookie, sizeof cookie);
    // Cookie and descriptions in one Send: its Drain cannot eat the client's answer to them.
    const std::string ours = mocap::vrpn::MakeCookie();
    std::vector<std::uint8_t> out(ours.begin(), ours.end());
    for (const auto& d :
         {mocap::vrpn::EncodeDescription(true, 0, "VRPN Control"),
          mocap::vrpn::EncodeDescription(true, kTrackerSender, "Tracker0"),
          mocap::vrpn::EncodeDescription(true, kOtherSender, "Other0"),
          mocap::vrpn::EncodeDescription(false, kPosQuatType, mocap::vrpn::kPosQuatType),
          mocap::vrpn::EncodeDescription(false, kPingType, "vrpn_Base ping_message")}) {
      out.insert(out.end(), d.begin(), d.end());
    }
    for (std::size_t i = 0; i < echoed_.size(); ++i) AppendEcho(i, out);
    Send(out);
    return !echo_ || EchoClientSenders();
  }

  /// From now on, behave as a server built on the vrpn library (vrpn_Connection::
  /// register_sender): Accept reads the client's descriptions and describes back, with a new
  /// id, every sender name it does not have; such a name stays registered, so later clients
  /// find it among the first descriptions, as the real vrpn_server does until it restarts.
  void EchoSenders() { echo_ = true; }
  /// The names registered that way, in order.
  const std::vector<std::string>& echoed() const { return echoed_; }

  const std::string& client_cookie() const { return client_cookie_; }

  /// One Pos_Quat report of `sender` with header time (sec, usec).
  void SendPose(std::int32_t sensor, std::array<double, 3> pos, std::array<double, 4> quat,
                std::int32_t sec = 0, std::int32_t usec = 0, std::int32_t sender = kTrackerSender) {
    mocap::vrpn::Message m;
    m.sender = sender;
    m.type = kPosQuatType;
    m.time_sec = sec;
    m.time_usec = usec;
    m.body = mocap::vrpn::EncodePosQuat({sensor, pos, quat});
    Send(mocap::vrpn::EncodeMessage(m));
  }
  /// A framed message of any type and body.
  void SendMessage(std::int32_t sender, std::int32_t type, std::vector<std::uint8_t> body) {
    mocap::vrpn::Message m;
    m.sender = sender;
    m.type = type;
    m.body = std::move(body);
    Send(mocap::vrpn::EncodeMessage(m));
  }
  /// Raw bytes (false if the client is gone).
  bool Send(const std::vector<std::uint8_t>& bytes) {
    if (client_ < 0) return false;
    Drain();
    std::size_t sent = 0;
    while (sent < bytes.size()) {
      const ssize_t n = ::send(client_, bytes.data() + sent, bytes.size() - sent, MSG_NOSIGNAL);
      if (n <= 0) {
        DropClient();
        return false;
      }
      sent += static_cast<std::size_t>(n);
    }
    return true;
  }

  void DropClient() {
    if (client_ >= 0) ::close(client_);
    client_ = -1;
  }
  /// Drops the client with a TCP reset (SO_LINGER 0) instead of an orderly close: what was
  /// sent stays readable on the client's side, its next send fails (ECONNRESET or EPIPE).
  void ResetClient() {
    if (client_ < 0) return;
    const linger hard{1, 0};
    setsockopt(client_, SOL_SOCKET, SO_LINGER, &hard, sizeof hard);
    DropClient();
  }
  /// The server goes away: client and listener closed.
  void Close() {
    DropClient();
    if (listen_ >= 0) ::close(listen_);
    listen_ = -1;
  }
  /// Listens again on the same port.
  void Reopen() {
    Close();
    Listen(port_);
  }

 private:
  static constexpr std::int32_t kFirstEchoSender = 20;

  void Listen(int port) { listen_ = ListenLoopback(port, 0, port_); }
  void AppendEcho(std::size_t i, std::vector<std::uint8_t>& out) const {
    const auto d =
        mocap::vrpn::EncodeDescription(true, kFirstEchoSender + std::int32_t(i), echoed_[i]);
    out.insert(out.end(), d.begin(), d.end());
  }
  /// Reads the client's descriptions up to its (last) type description, then describes back
  /// the sender names it lacks; false if the client sent none within the receive timeout.
  bool EchoClientSenders() {
    mocap::vrpn::StreamParser parser;
    mocap::vrpn::Message m;
    std::vector<std::uint8_t> out;
    for (bool types = false; !types;) {
      std::uint8_t buf[4096];
      const ssize_t n = ::recv(client_, buf, sizeof buf, 0);
      if (n <= 0) return false;
      parser.Feed(buf, std::size_t(n));
      while (parser.Next(m) == mocap::vrpn::StreamParser::Status::kMessage) {
        types = types || m.type == mocap::vrpn::kTypeDescription;
        const auto name = mocap::vrpn::DecodeDescription(m.body);
        if (m.type != mocap::vrpn::kSenderDescription || !name || *name == "Tracker0" ||
            *name == "Other0" ||
            std::find(echoed_.begin(), echoed_.end(), *name) != echoed_.end()) {
          continue;
        }
        echoed_.push_back(*name);
        AppendEcho(echoed_.size() - 1, out);
      }
    }
    return out.empty() || Send(out);
  }
  /// Reads and discards what the client sent (its descriptions).
  void Drain() {
    std::uint8_t buf[4096];
    while (client_ >= 0 && ::recv(client_, buf, sizeof buf, MSG_DONTWAIT) > 0) {
    }
  }

  int listen_ = -1;
  int client_ = -1;
  int port_ = 0;
  std::string client_cookie_;
  bool echo_ = false;
  std::vector<std::string> echoed_;
};

/// A TCP server on loopback that is not a VRPN server: it accepts, reads what each client
/// sends and either stays silent (a frozen server, an HTTP server waiting for a request) or
/// answers every client with `reply` (an HTTP server's error page) and keeps the connection
/// open. Driven by the test: Serve() does what is pending, without blocking.
class NotVrpnServer {
 public:
  /// Listens on 127.0.0.1:`port` (0: any free port).
  explicit NotVrpnServer(std::string reply = "", int port = 0)
      : reply_(std::move(reply)), listen_(ListenLoopback(port, SOCK_NONBLOCK, port_)) {}
  ~NotVrpnServer() {
    for (int c : clients_) ::close(c);
    ::close(listen_);
  }
  NotVrpnServer(const NotVrpnServer&) = delete;
  NotVrpnServer& operator=(const NotVrpnServer&) = delete;

  int port() const { return port_; }
  /// Accepts pending clients (answering each with the reply) and reads what they sent.
  void Serve() {
    for (;;) {
      const int c = ::accept4(listen_, nullptr, nullptr, SOCK_NONBLOCK | SOCK_CLOEXEC);
      if (c < 0) break;
      clients_.push_back(c);
      if (!reply_.empty()) ::send(c, reply_.data(), reply_.size(), MSG_NOSIGNAL);
    }
    char buf[4096];
    for (int c : clients_) {
      ssize_t n = 0;
      while ((n = ::recv(c, buf, sizeof buf, 0)) > 0) received_.append(buf, std::size_t(n));
    }
  }
  /// Serves until `bytes` bytes were received in all or 2 s passed (a bound only).
  bool ServeUntilReceived(std::size_t bytes) {
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(2);
    while (received_.size() < bytes && std::chrono::steady_clock::now() < deadline) {
      Serve();
      ::usleep(1000);
    }
    return received_.size() >= bytes;
  }
  std::size_t clients() const { return clients_.size(); }
  /// Everything the clients sent, in order of arrival per client.
  const std::string& received() const { return received_; }

 private:
  std::string reply_;
  int port_ = 0;  // before listen_: its initializer sets it
  int listen_ = -1;
  std::vector<int> clients_;
  std::string received_;
};

}  // namespace swarm::testing
