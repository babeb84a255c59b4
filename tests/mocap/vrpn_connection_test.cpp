// The bridge's socket layer in-process: the move-only fd type, SendAvailable's partial writes
// and errors, and a VrpnConnection driven step by step against the scripted server over
// loopback (a send that fails because the peer reset the connection: dropped, said so, and
// reconnected). Times given to the connection are synthetic: it only schedules by them.
#include "swarm/mocap/vrpn_connection.hpp"

#include <fcntl.h>
#include <gtest/gtest.h>
#include <spdlog/sinks/ostream_sink.h>
#include <spdlog/spdlog.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <functional>
#include <numeric>
#include <sstream>
#include <thread>
#include <vector>

#include "swarm/mocap/socket.hpp"
#include "test_vrpn_server.hpp"

namespace swarm::mocap {
namespace {

using namespace std::chrono_literals;
using testing::TestVrpnServer;

constexpr std::int64_t kMs = 1'000'000;

/// Whether `fd` is an open descriptor of this process.
bool IsOpen(int fd) { return ::fcntl(fd, F_GETFD) != -1 || errno != EBADF; }

/// A pipe's two ends, owned.
std::pair<UniqueFd, UniqueFd> Pipe() {
  int p[2];
  if (::pipe(p) != 0) throw std::runtime_error("pipe");
  return {UniqueFd(p[0]), UniqueFd(p[1])};
}

/// A connected pair of local stream sockets, owned.
std::pair<UniqueFd, UniqueFd> SocketPair(int flags = 0) {
  int s[2];
  if (::socketpair(AF_UNIX, SOCK_STREAM | flags, 0, s) != 0) throw std::runtime_error("pair");
  return {UniqueFd(s[0]), UniqueFd(s[1])};
}

TEST(UniqueFd, OneOwnerClosesOnDestructionResetAndMoveAssignment) {
  int raw = -1;
  {
    auto [r, w] = Pipe();
    raw = w.get();
    EXPECT_TRUE(w.valid());
    UniqueFd moved(std::move(w));
    EXPECT_FALSE(w.valid());  // the moved-from holds none and closes nothing
    EXPECT_EQ(w.get(), -1);
    EXPECT_EQ(moved.get(), raw);
    EXPECT_TRUE(IsOpen(raw));
  }
  EXPECT_FALSE(IsOpen(raw)) << "destruction closes";

  auto [r1, w1] = Pipe();
  auto [r2, w2] = Pipe();
  const int first = w1.get(), second = w2.get();
  w1 = std::move(w2);  // the old descriptor closes, the new one is kept
  EXPECT_FALSE(IsOpen(first));
  EXPECT_TRUE(IsOpen(second));
  EXPECT_EQ(w1.get(), second);
  char byte = 0;
  EXPECT_EQ(::read(r1.get(), &byte, 1), 0) << "the reader of a closed pipe sees its end";

  w1 = std::move(w1);  // self-move keeps it
  EXPECT_TRUE(IsOpen(second));
  w1.reset();
  EXPECT_FALSE(IsOpen(second));
  EXPECT_FALSE(w1.valid());
}

TEST(UniqueFd, ReleaseGivesUpWithoutClosing) {
  auto [r, w] = Pipe();
  const int fd = w.release();
  EXPECT_FALSE(w.valid());
  EXPECT_TRUE(IsOpen(fd));
  UniqueFd again(fd);  // owned again, closed at the end of the test
  EXPECT_EQ(again.get(), fd);
}

TEST(SendAvailable, SendsEverythingThePeerHasRoomFor) {
  auto [a, b] = SocketPair();
  std::vector<std::uint8_t> bytes(1000);
  std::iota(bytes.begin(), bytes.end(), 0);
  const SendResult r = SendAvailable(a, bytes);
  EXPECT_EQ(r.sent, bytes.size());
  EXPECT_EQ(r.error, 0);
  std::vector<std::uint8_t> got(bytes.size());
  ASSERT_EQ(::recv(b.get(), got.data(), got.size(), MSG_WAITALL), ssize_t(got.size()));
  EXPECT_EQ(got, bytes);
}

TEST(SendAvailable, PartialWriteOnAFullSocketThenTheRestInOrder) {
  auto [a, b] = SocketPair(SOCK_NONBLOCK);
  const int small = 4096;
  setsockopt(a.get(), SOL_SOCKET, SO_SNDBUF, &small, sizeof small);
  std::vector<std::uint8_t> bytes(4 << 20);
  for (std::size_t i = 0; i < bytes.size(); ++i) bytes[i] = static_cast<std::uint8_t>(i * 7 + 3);
  const SendResult first = SendAvailable(a, bytes);
  EXPECT_EQ(first.error, 0) << "a full socket is not an error";
  ASSERT_GT(first.sent, 0u);
  ASSERT_LT(first.sent, bytes.size()) << "4 MiB do not fit a 4 KiB send buffer";

  // The rest, continued from where it stopped while the peer reads: nothing lost or repeated.
  std::vector<std::uint8_t> got;
  std::size_t sent = first.sent;
  std::uint8_t buf[65536];
  for (int round = 0; round < 100000 && got.size() < bytes.size(); ++round) {
    const ssize_t n = ::recv(b.get(), buf, sizeof buf, 0);
    if (n > 0) got.insert(got.end(), buf, buf + n);
    if (sent < bytes.size()) {
      const SendResult more = SendAvailable(a, std::span<const std::uint8_t>(bytes).subspan(sent));
      ASSERT_EQ(more.error, 0);
      sent += more.sent;
    }
  }
  EXPECT_EQ(sent, bytes.size());
  EXPECT_EQ(got, bytes);
}

TEST(SendAvailable, AClosedPeerIsAnErrorNotASignal) {
  auto [a, b] = SocketPair();
  b.reset();
  const std::vector<std::uint8_t> bytes(64, 1);
  const SendResult r = SendAvailable(a, bytes);  // SIGPIPE would end the test here
  EXPECT_EQ(r.sent, 0u);
  EXPECT_EQ(r.error, EPIPE);
}

/// spdlog's lines while it lives.
class LogCapture {
 public:
  LogCapture()
      : sink_(std::make_shared<spdlog::sinks::ostream_sink_mt>(out_)),
        previous_(spdlog::default_logger()) {
    spdlog::set_default_logger(std::make_shared<spdlog::logger>("test", sink_));
  }
  ~LogCapture() { spdlog::set_default_logger(previous_); }
  std::string text() const { return out_.str(); }

 private:
  std::ostringstream out_;
  std::shared_ptr<spdlog::sinks::ostream_sink_mt> sink_;
  std::shared_ptr<spdlog::logger> previous_;
};

class VrpnConnectionTest : public ::testing::Test {
 protected:
  static constexpr int kRobot = 7;

  VrpnConnectionTest()
      : connection_({Tracker()}, FrameMapping{}, 0.01, 0.5), bodies_({kRobot}, 50 * kMs) {}

  TrackerConfig Tracker() const {
    return TrackerConfig{"Tracker0@127.0.0.1:" + std::to_string(server_.port()),
                         "Tracker0",
                         "127.0.0.1",
                         server_.port(),
                         {BodyConfig{0, kRobot}}};
  }

  /// Polls the connection's socket and hands it what poll() says, until `done` or 2 s (real
  /// time, a bound only) or the connection goes idle.
  bool PumpUntil(const std::function<bool()>& done) {
    for (int i = 0; i < 200 && !done(); ++i) {
      if (connection_.idle()) return false;
      pollfd p = connection_.PollEntry();
      if (::poll(&p, 1, 10) > 0) connection_.OnEvents(p.revents, bodies_, now_);
    }
    return done();
  }

  /// Connects and completes the handshake against the server (accepting on a thread).
  bool ConnectAndHandshake() {
    connection_.Step(now_);
    bool accepted = false;
    std::thread server([&] { accepted = server_.Accept(2s); });
    const bool connected = PumpUntil([&] { return connection_.connected(); });
    server.join();
    return accepted && connected;
  }

  bool RobotValid() { return bodies_.Frame(0, now_, 0).poses.at(0).valid; }

  LogCapture log_;
  TestVrpnServer server_;
  VrpnConnection connection_;
  BodyTable bodies_;
  std::int64_t now_ = 1'000 * kMs;
};

TEST_F(VrpnConnectionTest, ConnectsDescribesItselfAndDeliversReports) {
  ASSERT_TRUE(ConnectAndHandshake()) << log_.text();
  EXPECT_EQ(connection_.label(), "127.0.0.1:" + std::to_string(server_.port()));
  EXPECT_EQ(server_.client_cookie(), vrpn::MakeCookie());
  server_.SendPose(0, {1.0, 2.0, 0.0}, {0, 0, 0, 1});
  EXPECT_TRUE(PumpUntil([&] { return RobotValid(); })) << log_.text();
  EXPECT_EQ(connection_.counters().reports, 1u);
  const std::string log = log_.text();
  EXPECT_NE(log.find("connected to tracker server " + connection_.label()), std::string::npos);
  EXPECT_EQ(log.find("reconnected"), std::string::npos) << log;
}

TEST_F(VrpnConnectionTest, AFailedSendDropsTheConnectionSaysSoAndReconnects) {
  // The handshake up to our descriptions: the cookie goes out, the server answers, then resets
  // the connection before we have read its answer, so sending the descriptions fails.
  connection_.Step(now_);
  ASSERT_TRUE(PumpUntil([&] { return (connection_.PollEntry().events & POLLOUT) == 0; }))
      << "the cookie was sent: " << log_.text();
  ASSERT_TRUE(server_.Accept(2s));
  server_.ResetClient();
  pollfd reset{connection_.PollEntry().fd, 0, 0};  // only POLLERR/POLLHUP: the reset arrived
  ASSERT_EQ(::poll(&reset, 1, 2000), 1);
  pollfd p = connection_.PollEntry();
  ASSERT_EQ(::poll(&p, 1, 0), 1);
  connection_.OnEvents(p.revents, bodies_, now_);

  EXPECT_TRUE(connection_.idle());
  EXPECT_FALSE(RobotValid());
  const std::string dropped = log_.text();
  const std::string went_away =
      "tracker server " + connection_.label() + " went away: sending the descriptions: ";
  ASSERT_NE(dropped.find(went_away), std::string::npos) << dropped;
  EXPECT_NE(dropped.find("reconnecting"), std::string::npos) << dropped;
  EXPECT_TRUE(dropped.find(std::strerror(ECONNRESET)) != std::string::npos ||
              dropped.find(std::strerror(EPIPE)) != std::string::npos)
      << dropped;

  // The quick retry of a server that was reached: 0.1 s later, not before.
  EXPECT_EQ(connection_.next_attempt_ns(), now_ + 100 * kMs);
  now_ += 99 * kMs;
  connection_.Step(now_);
  EXPECT_TRUE(connection_.idle());
  now_ += kMs;
  ASSERT_TRUE(ConnectAndHandshake()) << log_.text();
  const std::string log = log_.text();
  EXPECT_NE(log.find(", reconnected", log.find(went_away)), std::string::npos) << log;
  server_.SendPose(0, {1.0, 2.0, 0.0}, {0, 0, 0, 1});
  EXPECT_TRUE(PumpUntil([&] { return RobotValid(); })) << log_.text();
}

TEST_F(VrpnConnectionTest, AClosedStreamMarksTheBodiesStaleAndRetries) {
  ASSERT_TRUE(ConnectAndHandshake());
  server_.SendPose(0, {1.0, 2.0, 0.0}, {0, 0, 0, 1});
  ASSERT_TRUE(PumpUntil([&] { return RobotValid(); }));
  server_.DropClient();
  EXPECT_TRUE(PumpUntil([&] { return connection_.idle(); }));
  EXPECT_FALSE(RobotValid());
  EXPECT_NE(log_.text().find("went away: connection closed by the server; its 1 bodies are "
                             "marked stale; reconnecting"),
            std::string::npos)
      << log_.text();
}

}  // namespace
}  // namespace swarm::mocap
