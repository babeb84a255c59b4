// The view's server over real loopback sockets (view/foxglove_server.hpp): its page over HTTP,
// the WebSocket handshake with and without foxglove.websocket.v1, and a client that stops
// reading, whose frames are dropped (counted) instead of piling up in memory. The test's
// client speaks raw TCP, so it can misbehave.
#include "swarm/view/foxglove_server.hpp"

#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <chrono>
#include <fstream>
#include <thread>

#include "support/files.hpp"

namespace swarm::view {
namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;

/// A raw TCP connection to 127.0.0.1:port; closes on destruction.
class Raw {
 public:
  explicit Raw(std::uint16_t port) : fd_(::socket(AF_INET, SOCK_STREAM, 0)) {
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_port = htons(port);
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    EXPECT_EQ(::connect(fd_, reinterpret_cast<sockaddr*>(&a), sizeof a), 0);
    timeval tv{30, 0};  // a loaded machine may take seconds; the test bounds itself here
    ::setsockopt(fd_, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof tv);
  }
  ~Raw() { ::close(fd_); }
  Raw(const Raw&) = delete;
  Raw& operator=(const Raw&) = delete;

  void Send(const std::string& s) {
    ASSERT_EQ(::send(fd_, s.data(), s.size(), MSG_NOSIGNAL), static_cast<ssize_t>(s.size()));
  }
  /// Reads until `end` is seen (or the peer closes / 30 s pass); returns what arrived up to and
  /// including `end` (all of it if `end` never came). Bytes after `end` that one recv brought
  /// (e.g. the first frames behind the handshake's head) stay for the next call.
  std::string ReadUntil(const std::string& end) {
    char buf[4096];
    while (pending_.find(end) == std::string::npos) {
      const ssize_t n = ::recv(fd_, buf, sizeof buf, 0);
      if (n <= 0) break;
      pending_.append(buf, static_cast<std::size_t>(n));
    }
    const std::size_t at = pending_.find(end);
    const std::size_t take = at == std::string::npos ? pending_.size() : at + end.size();
    std::string got = pending_.substr(0, take);
    pending_.erase(0, take);
    return got;
  }
  /// The HTTP upgrade request, offering `protocol` if not empty; returns the response head.
  std::string Handshake(const std::string& protocol) {
    std::string req =
        "GET / HTTP/1.1\r\nHost: 127.0.0.1\r\nUpgrade: websocket\r\nConnection: Upgrade\r\n"
        "Sec-WebSocket-Key: dGhlIHNhbXBsZSBub25jZQ==\r\nSec-WebSocket-Version: 13\r\n";
    if (!protocol.empty()) req += "Sec-WebSocket-Protocol: " + protocol + "\r\n";
    Send(req + "\r\n");
    return ReadUntil("\r\n\r\n");
  }
  /// A masked text frame (clients must mask), payload shorter than 126 bytes.
  void SendText(const std::string& payload) {
    std::string f = {'\x81', static_cast<char>(0x80 | payload.size()), 1, 2, 3, 4};
    for (std::size_t i = 0; i < payload.size(); ++i)
      f.push_back(static_cast<char>(payload[i] ^ f[2 + i % 4]));
    Send(f);
  }

 private:
  int fd_;
  std::string pending_;  // received, not yet returned by ReadUntil
};

fs::path WebDir(const fs::path& dir) {
  fs::create_directories(dir / "web");
  std::ofstream(dir / "web" / "index.html") << "<html>swarm</html>";
  std::ofstream(dir / "web" / "view.js") << "let x = 1;";
  return dir / "web";
}

ServerOptions Options(const fs::path& web) {
  ServerOptions o;
  o.port = 0;
  o.web_dir = web;
  return o;
}

TEST(FoxgloveServer, ServesThePageAndOnlyItsFiles) {
  const fs::path dir = testing::TestDir("view_server_http");
  FoxgloveServer server(Options(WebDir(dir)), {{"/a", "A", "{}"}});
  auto get = [&](const std::string& path) {
    Raw c(server.port());
    c.Send("GET " + path + " HTTP/1.1\r\nHost: x\r\nConnection: close\r\n\r\n");
    return c.ReadUntil("\r\n\r\n\x01");  // reads to the end of the response
  };
  const std::string index = get("/");
  EXPECT_NE(index.find("200"), std::string::npos) << index;
  EXPECT_NE(index.find("text/html"), std::string::npos);
  EXPECT_NE(index.find("<html>swarm</html>"), std::string::npos);
  EXPECT_NE(get("/view.js?v=2").find("text/javascript"), std::string::npos);
  EXPECT_NE(get("/missing.js").find("404"), std::string::npos);
  EXPECT_NE(get("/../../etc/passwd").find("404"), std::string::npos);
  EXPECT_GE(server.stats().http_requests, 4u);
  fs::remove_all(dir);
}

TEST(FoxgloveServer, HandshakeNeedsTheSubprotocol) {
  const fs::path dir = testing::TestDir("view_server_ws");
  FoxgloveServer server(Options(WebDir(dir)), {{"/a", "A", "{}"}});
  {
    Raw c(server.port());
    const std::string head = c.Handshake("");
    EXPECT_EQ(head.find("101"), std::string::npos) << head;
  }
  Raw c(server.port());
  const std::string head = c.Handshake("json, foxglove.websocket.v1");
  EXPECT_NE(head.find("101"), std::string::npos) << head;
  EXPECT_NE(head.find("Sec-WebSocket-Protocol: foxglove.websocket.v1"), std::string::npos) << head;
  // serverInfo then advertise, as text frames.
  const std::string frames = c.ReadUntil("\"advertise\"");
  EXPECT_NE(frames.find("\"serverInfo\""), std::string::npos);
  EXPECT_EQ(server.stats().rejected, 1u);
  fs::remove_all(dir);
}

TEST(FoxgloveServer, AClientThatStopsReadingGetsFramesDroppedNotBuffered) {
  const fs::path dir = testing::TestDir("view_server_slow");
  ServerOptions o = Options(WebDir(dir));
  o.max_buffered_bytes = 64 << 10;
  FoxgloveServer server(o, {{"/a", "A", "{}"}});
  Raw slow(server.port());
  ASSERT_NE(slow.Handshake("foxglove.websocket.v1").find("101"), std::string::npos);
  slow.SendText(R"({"op":"subscribe","subscriptions":[{"id":1,"channelId":1}]})");
  for (int i = 0; i < 500 && !server.HasSubscribers(0); ++i) std::this_thread::sleep_for(2ms);
  ASSERT_TRUE(server.HasSubscribers(0));
  // The client reads nothing more. 3000 frames of 32 KiB = 94 MiB offered; the kernel's socket
  // buffers hold a few MiB and the server at most 64 KiB more, so most must be dropped.
  constexpr int kFrames = 3000;
  const std::string payload(32 << 10, 'x');
  for (int i = 0; i < kFrames; ++i) {
    server.Publish(0, static_cast<std::uint64_t>(i), payload);
    if (i % 16 == 0) std::this_thread::sleep_for(1ms);  // let the I/O thread keep pace
  }
  ServerStats s;
  for (int i = 0; i < 500; ++i) {  // until every frame is accounted for
    s = server.stats();
    if (s.frames_sent + s.frames_dropped >= kFrames) break;
    std::this_thread::sleep_for(5ms);
  }
  EXPECT_EQ(s.frames_sent + s.frames_dropped, static_cast<std::size_t>(kFrames));
  EXPECT_GT(s.frames_dropped, static_cast<std::size_t>(kFrames) / 2) << "sent " << s.frames_sent;
  EXPECT_EQ(s.clients, 1u);
  fs::remove_all(dir);
}

TEST(FoxgloveServer, BadAddressOrBusyPortIsAnError) {
  ServerOptions o;
  o.port = 0;
  o.bind_address = "not-an-address";
  EXPECT_THROW(FoxgloveServer(o, {}), std::runtime_error);
  o.bind_address = "127.0.0.1";
  FoxgloveServer first(o, {});
  o.port = first.port();
  try {
    FoxgloveServer second(o, {});
    ADD_FAILURE() << "a second server on the same port";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(std::to_string(first.port())), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace swarm::view
