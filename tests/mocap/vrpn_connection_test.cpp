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
#include <limits>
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

/// How often `needle` occurs in `text`.
std::size_t Count(const std::string& text, const std::string& needle) {
  std::size_t n = 0;
  for (auto at = text.find(needle); at != std::string::npos; at = text.find(needle, at + 1)) ++n;
  return n;
}

/// The tracker `name` on 127.0.0.1:`port` with `bodies`.
TrackerConfig Tracker(const std::string& name, int port, std::vector<BodyConfig> bodies) {
  return TrackerConfig{name + "@127.0.0.1:" + std::to_string(port), name, "127.0.0.1", port,
                       std::move(bodies)};
}

class VrpnConnectionTest : public ::testing::Test {
 protected:
  static constexpr int kRobot = 7;
  static constexpr double kHandshakeTimeoutS = 2.0;

  /// `trackers(port)`: the config's trackers on the scripted server's port; by default
  /// Tracker0 sensor 0 as robot kRobot.
  explicit VrpnConnectionTest(
      const std::function<std::vector<TrackerConfig>(int)>& trackers =
          [](int port) {
            return std::vector{Tracker("Tracker0", port, {BodyConfig{0, kRobot}})};
          },
      std::vector<int> robots = {kRobot})
      : connection_(trackers(server_.port()), FrameMapping{}, 0.01, 0.5, kHandshakeTimeoutS),
        bodies_(std::move(robots), 50 * kMs) {}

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

namespace swarm::mocap {
namespace {

// Reasons name what a peer sent, so their number is capped: past kMaxReasons distinct ones,
// new ones share one rate-limited line; a known reason keeps its own.
TEST(DropLog, NamesAtMostKMaxReasonsThenSharesOneLine) {
  LogCapture log;
  internal::DropLog drops("src");
  const std::size_t n = internal::DropLog::kMaxReasons;
  for (std::size_t i = 0; i < n + 50; ++i) drops.Note("sensor " + std::to_string(i), 0);
  drops.Note("sensor 0", 2'000'000'000);  // a known reason, a second later: its own line
  const std::string text = log.text();
  EXPECT_EQ(Count(text, "src: dropped a report: sensor "), n + 1) << text;
  EXPECT_EQ(Count(text, "src: dropped a report: sensor 0 "), 2u);
  EXPECT_EQ(Count(text, std::string("src: dropped a report: ") + internal::DropLog::kOtherReasons),
            1u);
  EXPECT_EQ(Count(text, "sensor " + std::to_string(n) + " "), 0u);
}

// Tracker1 is not on the server at all, and Tracker0's sensor 2 never reports: each is named at
// warning level, with what the server does have, once a connection, kSilentBodyS after the
// handshake (not before); reports of trackers and sensors not in the config name them.
class VrpnConnectionSilentBodiesTest : public VrpnConnectionTest {
 protected:
  VrpnConnectionSilentBodiesTest()
      : VrpnConnectionTest(
            [](int port) {
              return std::vector{Tracker("Tracker0", port, {BodyConfig{0, 7}, BodyConfig{2, 9}}),
                                 Tracker("Tracker1", port, {BodyConfig{0, 8}})};
            },
            {7, 8, 9}) {}
};

TEST_F(VrpnConnectionSilentBodiesTest, TrackersAndSensorsThatNeverReportAreNamedAtWarning) {
  ASSERT_TRUE(ConnectAndHandshake()) << log_.text();
  const std::int64_t connected = now_;
  server_.SendPose(0, {1.0, 2.0, 0.0}, {0, 0, 0, 1});  // robot 7
  server_.SendPose(5, {1.0, 2.0, 0.0}, {0, 0, 0, 1});  // sensor not configured
  server_.SendPose(0, {1.0, 2.0, 0.0}, {0, 0, 0, 1}, 0, 0,
                   TestVrpnServer::kOtherSender);  // tracker not configured
  ASSERT_TRUE(PumpUntil([&] {
    return connection_.counters().reports + connection_.counters().dropped_unknown_sensor == 3;
  })) << log_.text();
  EXPECT_EQ(connection_.counters().dropped_unknown_sensor, 2u);
  std::string log = log_.text();
  EXPECT_EQ(Count(log, "[warning] " + connection_.label() +
                           ": dropped a report: unknown sensor 5 of tracker 'Tracker0' (counted"),
            1u)
      << log;
  EXPECT_EQ(Count(log, "[warning] " + connection_.label() +
                           ": dropped a report: unknown sensor 0 of tracker 'Other0' (a tracker "
                           "not in the config; configured here: Tracker0, Tracker1)"),
            1u)
      << log;

  // Not before kSilentBodyS after the handshake.
  const std::int64_t grace = static_cast<std::int64_t>(kSilentBodyS * 1e9);
  EXPECT_EQ(connection_.next_step_ns(), connected + grace);
  now_ = connected + grace - 1;
  connection_.Step(now_);
  EXPECT_EQ(log_.text().find("never reports"), std::string::npos) << log_.text();
  now_ = connected + grace;
  connection_.Step(now_);
  connection_.Step(now_ + grace);  // once a connection
  log = log_.text();
  const std::string no_tracker = "[warning] tracker server " + connection_.label() +
                                 " has no tracker named 'Tracker1' (its trackers: VRPN Control, "
                                 "Tracker0, Other0): robot 8 (sensor 0) never reports";
  const std::string no_sensor = "[warning] tracker 'Tracker0' on " + connection_.label() +
                                ": sensor 2 (robot 9) has sent no report 1 s after connecting "
                                "(the tracker reports sensors: 0, 5)";
  EXPECT_EQ(Count(log, no_tracker), 1u) << log;
  EXPECT_EQ(Count(log, no_sensor), 1u) << log;
  EXPECT_EQ(Count(log, "robot 7"), 0u) << "robot 7 reports: " << log;
  EXPECT_EQ(connection_.next_step_ns(), std::numeric_limits<std::int64_t>::max());

  // Sensor 2 shows up after all: said once, at info.
  server_.SendPose(2, {3.0, 2.0, 0.0}, {0, 0, 0, 1});
  ASSERT_TRUE(PumpUntil([&] { return connection_.counters().reports == 2; })) << log_.text();
  EXPECT_EQ(
      Count(log_.text(), "[info] tracker server " + connection_.label() + ": robot 9 reports now"),
      1u)
      << log_.text();

  // A new connection checks again.
  server_.DropClient();
  ASSERT_TRUE(PumpUntil([&] { return connection_.idle(); }));
  now_ += 100 * kMs;
  ASSERT_TRUE(ConnectAndHandshake()) << log_.text();
  server_.SendPose(0, {1.0, 2.0, 0.0}, {0, 0, 0, 1});  // after the descriptions: all read
  ASSERT_TRUE(PumpUntil([&] { return connection_.counters().reports == 3; })) << log_.text();
  now_ += grace;
  connection_.Step(now_);
  EXPECT_EQ(Count(log_.text(), no_tracker), 2u) << log_.text();
  EXPECT_EQ(Count(log_.text(), "robot 9) has sent no report"), 2u) << log_.text();
  EXPECT_EQ(Count(log_.text(), "robot 7"), 0u) << log_.text();
}

// The same config against a server that describes back every sender name its client describes,
// as the real vrpn_server does (checked with scripts/vrpn-real-check.sh): Tracker1 is then
// "described" though the server has no such tracker. It is still named at warning as never
// reporting, with the trackers that do report, not as a tracker whose sensor number is wrong;
// and again on a new connection, where the server lists the name it registered among its own.
TEST_F(VrpnConnectionSilentBodiesTest, ANameTheServerDescribesBackButNeverReportsIsNamed) {
  server_.EchoSenders();
  const std::string misnamed = "[warning] tracker server " + connection_.label() +
                               ": tracker 'Tracker1' has sent no report 1 s after connecting: "
                               "robot 8 (sensor 0) never reports; the server has no tracker of "
                               "that name or it sees none of its bodies (trackers reporting "
                               "here: Tracker0)";
  const std::int64_t grace = static_cast<std::int64_t>(kSilentBodyS * 1e9);
  for (int connection = 1; connection <= 2; ++connection) {
    ASSERT_TRUE(ConnectAndHandshake()) << log_.text();
    EXPECT_EQ(server_.echoed(), std::vector<std::string>{"Tracker1"});
    // After the echo on the same stream: read once this report is.
    server_.SendPose(0, {1.0, 2.0, 0.0}, {0, 0, 0, 1});
    ASSERT_TRUE(PumpUntil([&] {
      return connection_.counters().reports == std::uint64_t(connection);
    })) << log_.text();
    now_ += grace;
    connection_.Step(now_);
    const std::string log = log_.text();
    EXPECT_EQ(Count(log, misnamed), std::size_t(connection)) << log;
    EXPECT_EQ(Count(log, "robot 9) has sent no report"), std::size_t(connection)) << log;
    EXPECT_EQ(Count(log, "has no tracker named"), 0u) << log;
    EXPECT_EQ(Count(log, "robot 8) has sent no report"), 0u) << "not a sensor problem: " << log;
    server_.DropClient();
    ASSERT_TRUE(PumpUntil([&] { return connection_.idle(); }));
    now_ += 100 * kMs;
  }
}

// A TCP server that accepts and reads our cookie but never answers: each attempt ends
// handshake_timeout after it began (not before), at warning the first time and at debug while
// the reason stays the same, and the retries follow the backoff (0.1, 0.2, 0.4 s).
TEST_F(VrpnConnectionTest, AServerThatNeverAnswersTheHandshakeTimesOutAndRetries) {
  spdlog::default_logger()->set_level(spdlog::level::debug);
  testing::NotVrpnServer silent;
  VrpnConnection connection({Tracker("Tracker0", silent.port(), {BodyConfig{0, kRobot}})},
                            FrameMapping{}, 0.01, 2.0, kHandshakeTimeoutS);
  const std::int64_t timeout = static_cast<std::int64_t>(kHandshakeTimeoutS * 1e9);
  const std::string label = connection.label();
  std::vector<std::int64_t> retry_after;
  for (int attempt = 1; attempt <= 3; ++attempt) {
    connection.Step(now_);
    ASSERT_EQ(connection.attempts(), std::uint64_t(attempt));
    ASSERT_FALSE(connection.idle());
    const std::int64_t started = now_;
    // Until the cookie is out; the server reads it and stays silent.
    for (int i = 0; i < 200 && (connection.PollEntry().events & POLLOUT) != 0; ++i) {
      pollfd p = connection.PollEntry();
      if (::poll(&p, 1, 10) > 0) connection.OnEvents(p.revents, bodies_, now_);
    }
    ASSERT_TRUE(silent.ServeUntilReceived(attempt * vrpn::kCookieSize));
    pollfd p = connection.PollEntry();
    EXPECT_EQ(::poll(&p, 1, 20), 0) << "the server sent nothing";
    EXPECT_EQ(connection.next_step_ns(), started + timeout);
    now_ = started + timeout - 1;
    connection.Step(now_);
    EXPECT_FALSE(connection.idle()) << "not before handshake_timeout";
    now_ = started + timeout;
    connection.Step(now_);
    ASSERT_TRUE(connection.idle());
    EXPECT_EQ(connection.failures(), std::uint64_t(attempt));
    retry_after.push_back(connection.next_attempt_ns() - now_);
    now_ = connection.next_attempt_ns();
  }
  EXPECT_EQ(retry_after, (std::vector<std::int64_t>{100 * kMs, 200 * kMs, 400 * kMs}));
  EXPECT_EQ(silent.clients(), 3u);
  EXPECT_EQ(silent.received(), vrpn::MakeCookie() + vrpn::MakeCookie() + vrpn::MakeCookie());
  const std::string log = log_.text();
  const std::string why = "no answer to the VRPN handshake within 2 s";
  EXPECT_EQ(Count(log, "[warning] cannot reach tracker server " + label + ": " + why), 1u) << log;
  EXPECT_EQ(Count(log, "[debug] tracker server " + label + ": " + why), 2u) << log;
}

// The reason changes from attempt to attempt: refused, then an HTTP server on the port (bad
// magic, twice), refused again, then the VRPN server. Every change is a warning, in order; the
// repeat is debug; the attempts follow the backoff, which the connection resets.
TEST_F(VrpnConnectionTest, EveryChangeOfWhyAnAttemptFailsIsAWarning) {
  spdlog::default_logger()->set_level(spdlog::level::debug);
  const int port = server_.port();
  server_.Close();  // nothing listens: refused
  VrpnConnection connection({Tracker("Tracker0", port, {BodyConfig{0, kRobot}})}, FrameMapping{},
                            0.01, 2.0, kHandshakeTimeoutS);
  const auto attempt = [&](const std::function<void()>& serve) {
    now_ = std::max(now_, connection.next_attempt_ns());
    connection.Step(now_);
    for (int i = 0; i < 200 && !connection.idle() && !connection.connected(); ++i) {
      serve();
      pollfd p = connection.PollEntry();
      if (::poll(&p, 1, 10) > 0) connection.OnEvents(p.revents, bodies_, now_);
    }
  };
  attempt([] {});
  ASSERT_TRUE(connection.idle());
  {
    testing::NotVrpnServer http("HTTP/1.1 400 Bad Request\r\nContent-Length: 0\r\n\r\n", port);
    attempt([&] { http.Serve(); });
    ASSERT_TRUE(connection.idle());
    attempt([&] { http.Serve(); });
    ASSERT_TRUE(connection.idle());
    EXPECT_EQ(http.clients(), 2u);
  }
  attempt([] {});
  ASSERT_TRUE(connection.idle());
  EXPECT_EQ(connection.failures(), 4u);
  server_.Reopen();
  bool accepted = false;
  std::thread vrpn([&] { accepted = server_.Accept(2s); });
  attempt([] {});
  vrpn.join();
  EXPECT_TRUE(accepted);
  EXPECT_TRUE(connection.connected()) << log_.text();
  EXPECT_EQ(connection.attempts(), 5u);

  const std::string log = log_.text();
  const std::string label = connection.label();
  const std::string refused =
      "[warning] cannot reach tracker server " + label + ": " + std::strerror(ECONNREFUSED);
  const std::string magic = "[warning] cannot reach tracker server " + label +
                            ": not a VRPN server (bad magic): it sent \"HTTP/1.1 400 Bad Request\"";
  const std::size_t first = log.find(refused);
  const std::size_t second = log.find(magic);
  const std::size_t third = log.find(refused, first + 1);
  ASSERT_NE(first, std::string::npos) << log;
  ASSERT_NE(second, std::string::npos) << log;
  ASSERT_NE(third, std::string::npos) << log;
  EXPECT_LT(first, second);
  EXPECT_LT(second, third);
  EXPECT_EQ(Count(log, refused), 2u) << log;
  EXPECT_EQ(Count(log, magic), 1u) << log;
  EXPECT_EQ(Count(log, "[debug] tracker server " + label + ": not a VRPN server (bad magic)"), 1u)
      << log;
  EXPECT_EQ(Count(log, "[warning]"), 3u) << log;
  EXPECT_GT(log.find("connected to tracker server " + label), third) << log;
}

}  // namespace
}  // namespace swarm::mocap
