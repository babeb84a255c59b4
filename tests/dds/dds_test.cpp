// Tests of the RAII layer over Cyclone DDS and of the wire types.
// Domain ids: one per TEST, 100-199 (see each test); all waits are bounded.

#include "swarm/dds/dds.hpp"

#include <gtest/gtest.h>
#include <sys/types.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <optional>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "swarm.h"
#include "swarm/dds/listener.hpp"
#include "swarm/msg/messages.hpp"
#include "swarm/runtime/topics.hpp"

namespace swarm::dds {
namespace {

// The runtime's QoS profiles are the realistic QoS to test the layer with.
namespace topics = runtime::topics;

using namespace std::chrono_literals;
using msg::FromWire;
using msg::WireView;

constexpr Duration kMatchTimeout = 10s;
constexpr Duration kDataTimeout = 10s;

/// Topic names unique to this process, on top of the per-test domain id.
std::string Unique(const std::string& name) { return name + "_" + std::to_string(::getpid()); }

/// Every test pins loopback explicitly, whatever the environment says.
Participant MakeParticipant(dds_domainid_t id) { return Participant(id, LoopbackConfigXml()); }

/// Waits on `ws` until `reader` has data or the timeout passes; true when it has data.
template <class T>
bool WaitForData(const Participant& p, const Reader<T>& reader, Duration timeout) {
  WaitSet ws(p);
  ws.attach(reader, 1);
  return !ws.wait(timeout).timed_out();
}

/// Counts failures reported through the log sink (failed deletes in destructors).
std::atomic<int> g_logged{0};
void CountingSink(const char*) noexcept { ++g_logged; }

// Domain 101.
TEST(DdsTest, PoseFrameRoundTripWith32Poses) {
  const Participant p = MakeParticipant(101);
  const Topic<swarm_msg_PoseFrame> topic(p, Unique(topics::kPose), &swarm_msg_PoseFrame_desc,
                                         topics::PoseQos(1));
  Writer<swarm_msg_PoseFrame> writer(topic, topics::PoseQos(topics::kTickWriterDepth));
  Reader<swarm_msg_PoseFrame> reader(topic, topics::PoseQos(16));
  ASSERT_TRUE(writer.wait_for_subscriptions(1, kMatchTimeout));

  msg::PoseFrame sent{42, 1'700'000'000'123'456'789, {}};
  for (int k = 0; k < 32; ++k) {
    sent.poses.push_back(swarm_msg_RobotPose{k, 0.5 * k, -1.25 * k, 0.01 * k, k % 5 != 3});
  }
  const swarm_msg_PoseFrame wire = WireView(sent);
  writer.write(wire);

  ASSERT_TRUE(WaitForData(p, reader, kDataTimeout));
  const std::vector<msg::PoseFrame> got =
      reader.take_as([](const swarm_msg_PoseFrame& s) { return FromWire(s); });
  ASSERT_EQ(got.size(), 1u);
  EXPECT_EQ(got[0].tick, sent.tick);
  EXPECT_EQ(got[0].stamp_ns, sent.stamp_ns);
  ASSERT_EQ(got[0].poses.size(), 32u);
  for (int k = 0; k < 32; ++k) {
    const auto& a = got[0].poses[k];
    const auto& b = sent.poses[k];
    EXPECT_EQ(a.id, b.id);
    EXPECT_EQ(a.x_m, b.x_m);
    EXPECT_EQ(a.y_m, b.y_m);
    EXPECT_EQ(a.theta_rad, b.theta_rad);
    EXPECT_EQ(a.valid, b.valid) << "pose " << k;
  }
  // Taken: nothing is left.
  EXPECT_EQ(reader.take([](const swarm_msg_PoseFrame&, const dds_sample_info_t&) {}), 0u);
}

// Domain 102.
TEST(DdsTest, CommandIsKeyedPerRobot) {
  const Participant p = MakeParticipant(102);
  const Topic<swarm_msg_Command> topic(p, Unique(topics::kCommand), &swarm_msg_Command_desc,
                                       topics::CommandQos(1));
  Writer<swarm_msg_Command> writer(topic, topics::CommandQos(topics::kTickWriterDepth));
  Reader<swarm_msg_Command> reader(topic, topics::CommandQos(1));  // newest per robot
  ASSERT_TRUE(writer.wait_for_subscriptions(1, kMatchTimeout));

  for (int id = 0; id < 4; ++id) {
    writer.write(swarm_msg_Command{id, 7, 0.1 * id, -0.2 * id, 0.3, -0.4});
  }
  writer.write(swarm_msg_Command{2, 8, 9.0, 9.0, 9.0, 9.0});  // replaces robot 2's tick 7

  // Wait until robot 2's second command is in (keep-last 1 per instance: 4 samples).
  std::vector<swarm_msg_Command> got;
  const auto deadline = std::chrono::steady_clock::now() + kDataTimeout;
  while (got.size() < 4 && std::chrono::steady_clock::now() < deadline) {
    WaitForData(p, reader, 100ms);
    std::this_thread::sleep_for(20ms);  // let the whole burst land before taking
    for (const auto& c : reader.take_copies()) {
      std::erase_if(got, [&](const swarm_msg_Command& g) { return g.robot_id == c.robot_id; });
      got.push_back(c);
    }
  }
  ASSERT_EQ(got.size(), 4u);
  for (const auto& c : got) {
    if (c.robot_id == 2) {
      EXPECT_EQ(c.tick, 8u);
      EXPECT_EQ(c.vx_mps, 9.0);
    } else {
      EXPECT_EQ(c.tick, 7u);
      EXPECT_DOUBLE_EQ(c.vx_mps, 0.1 * c.robot_id);
      EXPECT_DOUBLE_EQ(c.vy_mps, -0.2 * c.robot_id);
      EXPECT_EQ(c.v_mps, 0.3);
      EXPECT_EQ(c.omega_radps, -0.4);
    }
  }
}

// Domain 103.
TEST(DdsTest, TransientLocalScenarioReachesLateReader) {
  const Participant pub = MakeParticipant(103);
  const std::string name = Unique(topics::kScenario);
  const Topic<swarm_msg_ScenarioDoc> pub_topic(pub, name, &swarm_msg_ScenarioDoc_desc,
                                               topics::LatchedQos());
  Writer<swarm_msg_ScenarioDoc> writer(pub_topic, topics::LatchedQos());
  const msg::ScenarioDoc old_doc{"old", "robots: []\n"};
  const msg::ScenarioDoc doc{"square4", "name: square4\nrobots:\n  - {x: 0.0, y: 0.0}\n"};
  writer.write(WireView(old_doc));
  writer.write(WireView(doc));  // keep-last 1: only this one is kept for late joiners
  ASSERT_EQ(writer.matched_subscriptions(), 0u);

  // The late joiner: its own participant (and topic) in the same domain, created after the
  // writes.
  const Participant sub(pub.domain());
  const Topic<swarm_msg_ScenarioDoc> sub_topic(sub, name, &swarm_msg_ScenarioDoc_desc,
                                               topics::LatchedQos());
  Reader<swarm_msg_ScenarioDoc> reader(sub_topic, topics::LatchedQos());
  ASSERT_TRUE(WaitForData(sub, reader, kDataTimeout));
  const auto got = reader.take_as([](const swarm_msg_ScenarioDoc& s) { return FromWire(s); });
  ASSERT_EQ(got.size(), 1u);
  EXPECT_EQ(got[0].name, doc.name);
  EXPECT_EQ(got[0].yaml, doc.yaml);
}

// Domain 104.
TEST(DdsTest, NegativeReturnCodeThrowsErrorWithRetcodeText) {
  // A bad call: dds_write on a handle that was never an entity.
  try {
    Check(dds_write(123456, nullptr), "dds_write");
    FAIL() << "no throw";
  } catch (const Error& e) {
    EXPECT_EQ(e.call(), "dds_write");
    EXPECT_LT(e.code(), 0);
    EXPECT_NE(std::string(e.what()).find("dds_write"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(dds_strretcode(-e.code())), std::string::npos) << e.what();
  }

  const Participant p = MakeParticipant(104);
  // A keep-last depth of zero is refused before reaching Cyclone.
  EXPECT_THROW(Qos().keep_last(0), Error);
  // Cyclone refuses an empty topic name.
  try {
    Topic<swarm_msg_RunControl> bad(p, "", &swarm_msg_RunControl_desc);
    FAIL() << "empty topic name accepted";
  } catch (const Error& e) {
    EXPECT_EQ(e.call(), "dds_create_topic");
    EXPECT_EQ(e.code(), DDS_RETCODE_BAD_PARAMETER) << e.what();
    EXPECT_NE(std::string(e.what()).find("Bad Parameter"), std::string::npos) << e.what();
  }
  // A second Domain with the same id in one process.
  try {
    Domain again(104, LoopbackConfigXml());
    FAIL() << "second domain 104 accepted";
  } catch (const Error& e) {
    EXPECT_EQ(e.call(), "dds_create_domain");
    EXPECT_EQ(e.code(), DDS_RETCODE_PRECONDITION_NOT_MET) << e.what();
    EXPECT_NE(std::string(e.what()).find("already exists"), std::string::npos) << e.what();
  }
}

// Domain 105.
TEST(DdsTest, MovedFromObjectsDoNotDoubleDelete) {
  g_logged = 0;
  SetLogSink(&CountingSink);
  dds_entity_t writer_handle = 0;
  {
    Participant p0 = MakeParticipant(105);
    Participant p = std::move(p0);  // moved-from participant owns nothing
    EXPECT_EQ(p0.handle(), 0);      // NOLINT(bugprone-use-after-move): the point of the test
    Topic<swarm_msg_RunControl> t0(p, Unique(topics::kRunControl), &swarm_msg_RunControl_desc,
                                   topics::LatchedQos());
    Topic<swarm_msg_RunControl> t = std::move(t0);
    Writer<swarm_msg_RunControl> w0(t, topics::LatchedQos());
    writer_handle = w0.handle();
    Writer<swarm_msg_RunControl> w1(std::move(w0));
    EXPECT_EQ(w0.handle(), 0);  // NOLINT
    EXPECT_EQ(w1.handle(), writer_handle);
    Writer<swarm_msg_RunControl> w2(t, topics::LatchedQos());
    const dds_entity_t w2_handle = w2.handle();
    w2 = std::move(w1);  // deletes w2's old writer, takes w1's
    EXPECT_EQ(w2.handle(), writer_handle);
    EXPECT_LT(dds_get_parent(w2_handle), 0) << "move-assignment must delete the old writer";
    w2.write(swarm_msg_RunControl{3, 1});  // the moved-to writer still works
    Reader<swarm_msg_RunControl> r0(t, topics::LatchedQos());
    Reader<swarm_msg_RunControl> r(std::move(r0));
    WaitSet ws0(p);
    WaitSet ws(std::move(ws0));
    ws.attach(r, 7);
    EXPECT_TRUE(ws.wait(kDataTimeout).contains(7));
    const auto got = r.take_copies();
    ASSERT_EQ(got.size(), 1u);
    EXPECT_EQ(got[0].state, 1);
  }  // reverse order: reader, writers, topics, participants, domain
  EXPECT_EQ(g_logged.load(), 0) << "a destructor's dds_delete failed (double delete?)";
  EXPECT_LT(dds_get_parent(writer_handle), 0) << "writer outlived its owner";

  // The failure path is logged, not thrown: destroy a parent before its child.
  {
    std::optional<Participant> p(MakeParticipant(105));
    GuardCondition g(*p);
    p.reset();  // deletes the guard condition with it; g's own delete must fail and log
  }
  EXPECT_EQ(g_logged.load(), 1);
  SetLogSink(nullptr);
}

// Domain 106.
TEST(DdsTest, ExclusiveOwnershipStrongerWriterWinsThenWeakerTakesOver) {
  const Participant p = MakeParticipant(106);
  const Topic<swarm_msg_Connectivity> topic(
      p, Unique(topics::kConnectivity), &swarm_msg_Connectivity_desc, topics::ConnectivityQos(1));
  Writer<swarm_msg_Connectivity> weak(
      topic, topics::ConnectivityQos(topics::kTickWriterDepth).ownership_strength(10));
  std::optional<Writer<swarm_msg_Connectivity>> strong;
  strong.emplace(topic, topics::ConnectivityQos(topics::kTickWriterDepth).ownership_strength(20));
  Reader<swarm_msg_Connectivity> reader(topic, topics::ConnectivityQos(64));
  ASSERT_TRUE(reader.wait_for_publications(2, kMatchTimeout));

  auto sample = [](uint64_t tick) {
    swarm_msg_Connectivity c{};
    c.tick = tick;
    c.connected = true;
    c.log_det_m = 1.5;
    return c;
  };
  // Ticks 2000+k from the primary (strength 20), 1000+k from the standby (strength 10).
  std::vector<uint64_t> seen;
  auto collect = [&] {
    reader.take(
        [&](const swarm_msg_Connectivity& c, const dds_sample_info_t&) { seen.push_back(c.tick); });
  };
  for (uint64_t k = 0; k < 20; ++k) {
    strong->write(sample(2000 + k));
    weak.write(sample(1000 + k));
  }
  // Every primary sample arrives (reliable, depth 64); wait for the last one.
  const auto deadline = std::chrono::steady_clock::now() + kDataTimeout;
  while ((seen.empty() || seen.back() != 2019) && std::chrono::steady_clock::now() < deadline) {
    WaitForData(p, reader, 100ms);
    collect();
  }
  std::this_thread::sleep_for(50ms);  // anything of the standby's still in flight
  collect();
  ASSERT_FALSE(seen.empty());
  EXPECT_EQ(seen.back(), 2019u);
  for (uint64_t t : seen) EXPECT_GE(t, 2000u) << "standby sample accepted while primary alive";
  EXPECT_EQ(seen.size(), 20u);

  // The primary goes away: the standby's samples now arrive.
  strong.reset();
  seen.clear();
  const auto deadline2 = std::chrono::steady_clock::now() + kDataTimeout;
  for (uint64_t k = 100; seen.empty() && std::chrono::steady_clock::now() < deadline2; ++k) {
    weak.write(sample(1000 + k));
    WaitForData(p, reader, 10ms);
    collect();
  }
  ASSERT_FALSE(seen.empty()) << "standby never took over";
  for (uint64_t t : seen) EXPECT_GE(t, 1100u);
}

// Domain 107.
TEST(DdsTest, WaitSetTimeoutIsAReturnValue) {
  const Participant p = MakeParticipant(107);
  const Topic<swarm_msg_PoseFrame> topic(p, Unique(topics::kPose), &swarm_msg_PoseFrame_desc);
  Reader<swarm_msg_PoseFrame> reader(topic, topics::PoseQos(1));
  GuardCondition guard(p);
  WaitSet ws(p);
  ws.attach(reader, 1);
  ws.attach(guard, 2);
  const auto t0 = std::chrono::steady_clock::now();
  WaitResult r;
  ASSERT_NO_THROW(r = ws.wait(50ms));
  const auto elapsed = std::chrono::steady_clock::now() - t0;
  EXPECT_TRUE(r.timed_out());
  EXPECT_GE(elapsed, 45ms);
  // An empty waitset times out too.
  WaitSet empty(p);
  EXPECT_TRUE(empty.wait(1ms).timed_out());
}

// Domain 108.
TEST(DdsTest, GuardConditionWakesWaitingWaitSet) {
  const Participant p = MakeParticipant(108);
  GuardCondition guard(p);
  const Topic<swarm_msg_PoseFrame> topic(p, Unique(topics::kPose), &swarm_msg_PoseFrame_desc);
  Reader<swarm_msg_PoseFrame> reader(topic, topics::PoseQos(1));
  WaitSet ws(p);
  ws.attach(reader, 1);
  ws.attach(guard, 99);

  std::thread waker([&] {
    std::this_thread::sleep_for(50ms);
    guard.trigger();
  });
  const WaitResult r = ws.wait(30s);
  waker.join();
  ASSERT_FALSE(r.timed_out());
  EXPECT_TRUE(r.contains(99));
  EXPECT_FALSE(r.contains(1));
  EXPECT_TRUE(guard.take());  // reports and resets
  EXPECT_FALSE(guard.take());
  EXPECT_TRUE(ws.wait(1ms).timed_out());  // reset: no longer wakes
}

// Domain 109.
TEST(DdsTest, DefaultConfigIsLoopbackUnlessCyclonedsUriIsSet) {
  const char* saved = std::getenv("CYCLONEDDS_URI");
  const std::optional<std::string> restore =
      saved ? std::optional<std::string>(saved) : std::nullopt;
  ::unsetenv("CYCLONEDDS_URI");
  EXPECT_EQ(DefaultConfig(), LoopbackConfigXml());
  EXPECT_NE(LoopbackConfigXml().find("<NetworkInterface name=\"lo\""), std::string::npos);
  const std::string mine =
      "<General><Interfaces><NetworkInterface name=\"lo\" multicast=\"true\"/></Interfaces>"
      "</General>";
  ::setenv("CYCLONEDDS_URI", mine.c_str(), 1);
  EXPECT_EQ(DefaultConfig(), mine);
  {
    const Participant p(109);  // with the variable's configuration
    EXPECT_GT(p.handle(), 0);
  }
  if (restore) {
    ::setenv("CYCLONEDDS_URI", restore->c_str(), 1);
  } else {
    ::unsetenv("CYCLONEDDS_URI");
  }
}

/// Socket inodes of this process ("socket:[123]" links in /proc/self/fd).
std::set<std::string> OwnSocketInodes() {
  std::set<std::string> inodes;
  for (const auto& e : std::filesystem::directory_iterator("/proc/self/fd")) {
    std::error_code ec;
    const std::string target = std::filesystem::read_symlink(e.path(), ec).string();
    if (!ec && target.rfind("socket:[", 0) == 0) inodes.insert(target.substr(8, target.size() - 9));
  }
  return inodes;
}

/// Local addresses (hex "AABBCCDD:PORT" as in /proc/net/udp) of this process's UDP sockets.
std::vector<std::string> OwnUdpLocalAddresses(const char* table) {
  const std::set<std::string> inodes = OwnSocketInodes();
  std::vector<std::string> out;
  std::ifstream in(table);
  std::string line;
  std::getline(in, line);  // header
  while (std::getline(in, line)) {
    std::istringstream f(line);
    std::string sl, local, remote, st, queues, tr, retr, uid, timeout, inode;
    f >> sl >> local >> remote >> st >> queues >> tr >> retr >> uid >> timeout >> inode;
    if (inodes.count(inode)) out.push_back(local);
  }
  return out;
}

// Domain 110.
TEST(DdsTest, DefaultParticipantStaysOnLoopback) {
  const char* saved = std::getenv("CYCLONEDDS_URI");
  const std::optional<std::string> restore =
      saved ? std::optional<std::string>(saved) : std::nullopt;
  ::unsetenv("CYCLONEDDS_URI");
  const std::string trace_file =
      (std::filesystem::temp_directory_path() / Unique("swarm_dds_trace_110")).string() + ".log";
  {
    // The default configuration, plus tracing (a second fragment) to see what Cyclone chose.
    const Participant p(110, DefaultConfig() +
                                 ",<Tracing><Category>config,discovery</Category>"
                                 "<OutputFile>" +
                                 trace_file + "</OutputFile></Tracing>");
    const Topic<swarm_msg_PoseFrame> topic(p, Unique(topics::kPose), &swarm_msg_PoseFrame_desc);
    Writer<swarm_msg_PoseFrame> writer(topic, topics::PoseQos(1));

    // UDP sockets: the transmit socket is bound to 127.0.0.1; Cyclone binds its receive
    // sockets to INADDR_ANY (hard-coded in ddsi_udp.c); nothing is bound to another address
    // and nothing uses IPv6.
    const std::vector<std::string> v4 = OwnUdpLocalAddresses("/proc/self/net/udp");
    ASSERT_FALSE(v4.empty());
    int loopback = 0;
    for (const std::string& a : v4) {
      const std::string ip = a.substr(0, a.find(':'));
      EXPECT_TRUE(ip == "0100007F" || ip == "00000000") << "socket bound to " << a;
      loopback += ip == "0100007F";
    }
    EXPECT_GE(loopback, 1) << "no socket bound to 127.0.0.1";
    EXPECT_TRUE(OwnUdpLocalAddresses("/proc/self/net/udp6").empty());
  }
  if (restore) ::setenv("CYCLONEDDS_URI", restore->c_str(), 1);

  // The trace: lo is the only selected interface and the only own address is 127.0.0.1.
  std::ifstream in(trace_file);
  ASSERT_TRUE(in.good()) << trace_file;
  std::string line;
  bool selected = false, ownip = false;
  while (std::getline(in, line)) {
    if (line.find("selected interfaces:") != std::string::npos) {
      selected = true;
      EXPECT_NE(line.find("selected interfaces: lo "), std::string::npos) << line;
      EXPECT_EQ(line.find(','), std::string::npos) << "more than one interface: " << line;
    }
    if (line.find("ownip:") != std::string::npos) {
      ownip = true;
      EXPECT_NE(line.find("ownip: udp/127.0.0.1"), std::string::npos) << line;
    }
  }
  EXPECT_TRUE(selected);
  EXPECT_TRUE(ownip);
  std::filesystem::remove(trace_file);
}

// No domain: the built-in loopback configuration is the shipped file's, and both send user data
// unicast (multicast for discovery only; docs/benchmarks.md, "Issue 15").
TEST(DdsTest, LoopbackConfigIsTheShippedFile) {
  std::ifstream in(std::string(SWARM_SOURCE_DIR) + "/deploy/cyclonedds-loopback.xml");
  ASSERT_TRUE(in.good());
  std::string line, config;
  while (std::getline(in, line)) {
    if (line.rfind("<CycloneDDS>", 0) == 0) config = line;
  }
  EXPECT_EQ(config, LoopbackConfigXml());
  EXPECT_NE(config.find("<AllowMulticast>spdp</AllowMulticast>"), std::string::npos) << config;
}

/// What a DataAvailable callback saw: the ticks it took.
struct Seen {
  std::mutex mu;
  std::condition_variable cv;
  std::vector<std::uint64_t> ticks;

  /// Waits (bounded) until `n` ticks are in.
  bool WaitFor(std::size_t n) {
    std::unique_lock lock(mu);
    return cv.wait_for(lock, kDataTimeout, [&] { return ticks.size() >= n; });
  }
};

/// A command writer and reader on one participant, a topic of their own, the lockstep depth.
struct CommandPair {
  explicit CommandPair(dds_domainid_t domain)
      : participant(MakeParticipant(domain)),
        topic(participant, Unique(topics::kCommand), &swarm_msg_Command_desc,
              topics::CommandQos(1)),
        writer(topic, topics::CommandQos(topics::kTickWriterDepth)),
        reader(topic, topics::CommandQos(topics::kTickWriterDepth)) {}
  Participant participant;
  Topic<swarm_msg_Command> topic;
  Writer<swarm_msg_Command> writer;
  Reader<swarm_msg_Command> reader;
};

// Domain 112.
// The writer is in this process, so Cyclone delivers on the writing thread here; across
// processes it is the receive thread (bench/tick_profile.sh counts its wake-ups).
TEST(DdsTest, DataAvailableTakesEachArrivalUntilDestroyed) {
  CommandPair pair(112);
  const Participant& p = pair.participant;
  Writer<swarm_msg_Command>& writer = pair.writer;
  Reader<swarm_msg_Command>& reader = pair.reader;
  ASSERT_TRUE(writer.wait_for_subscriptions(1, kMatchTimeout));
  // One sample before the listener: it does not call the callback, Drain() does.
  writer.write(swarm_msg_Command{1, 0, 0, 0, 0, 0});
  ASSERT_TRUE(WaitForData(p, reader, kDataTimeout));
  EXPECT_GT(dds_triggered(reader.read_condition()), 0);  // its read condition

  Seen seen;
  std::optional<DataAvailable> listener;
  listener.emplace(reader, [&] {
    const std::lock_guard lock(seen.mu);
    for (const swarm_msg_Command& c : reader.take_copies()) seen.ticks.push_back(c.tick);
    seen.cv.notify_all();
  });
  {
    const std::lock_guard lock(seen.mu);
    EXPECT_TRUE(seen.ticks.empty()) << "called for a sample that arrived before it";
  }
  listener->Drain();
  ASSERT_TRUE(seen.WaitFor(1));
  EXPECT_EQ(dds_triggered(reader.read_condition()), 0);
  for (std::uint64_t k = 1; k <= 4; ++k) writer.write(swarm_msg_Command{1, k, 0, 0, 0, 0});
  ASSERT_TRUE(seen.WaitFor(5));
  {
    const std::lock_guard lock(seen.mu);
    EXPECT_EQ(seen.ticks, (std::vector<std::uint64_t>{0, 1, 2, 3, 4}));
  }
  listener->Rethrow();  // nothing thrown

  listener.reset();  // removed: the next sample stays in the reader
  writer.write(swarm_msg_Command{1, 5, 0, 0, 0, 0});
  ASSERT_TRUE(WaitForData(p, reader, kDataTimeout));
  const std::vector<swarm_msg_Command> left = reader.take_copies();
  ASSERT_EQ(left.size(), 1u);
  EXPECT_EQ(left[0].tick, 5u);
  const std::lock_guard lock(seen.mu);
  EXPECT_EQ(seen.ticks.size(), 5u);
}

// Domain 113.
TEST(DdsTest, DataAvailableKeepsTheCallbacksExceptionForItsOwner) {
  CommandPair pair(113);
  Writer<swarm_msg_Command>& writer = pair.writer;
  Reader<swarm_msg_Command>& reader = pair.reader;
  ASSERT_TRUE(writer.wait_for_subscriptions(1, kMatchTimeout));
  g_logged = 0;
  SetLogSink(&CountingSink);
  Seen seen;
  const DataAvailable listener(reader, [&] {
    const std::lock_guard lock(seen.mu);
    for (const swarm_msg_Command& c : reader.take_copies()) seen.ticks.push_back(c.tick);
    seen.cv.notify_all();
    throw std::runtime_error("tick " + std::to_string(seen.ticks.back()) + " refused");
  });
  // Rethrown on this thread once kept (the callback keeps it just after it was seen to run).
  const auto rethrown = [&]() -> std::string {
    const auto deadline = std::chrono::steady_clock::now() + kDataTimeout;
    while (std::chrono::steady_clock::now() < deadline) {
      try {
        listener.Rethrow();
      } catch (const std::runtime_error& e) {
        return e.what();
      }
      std::this_thread::sleep_for(1ms);
    }
    return "nothing rethrown";
  };
  writer.write(swarm_msg_Command{1, 7, 0, 0, 0, 0});
  ASSERT_TRUE(seen.WaitFor(1));
  EXPECT_EQ(rethrown(), "tick 7 refused");
  writer.write(swarm_msg_Command{1, 8, 0, 0, 0, 0});
  ASSERT_TRUE(seen.WaitFor(2));             // still called after it threw
  EXPECT_EQ(rethrown(), "tick 7 refused");  // the first is kept
  EXPECT_EQ(g_logged.load(), 1);
  SetLogSink(nullptr);
}

// Domain 114.
// An agent waiting for its peers sleeps until a match changes instead of polling; its data still
// goes to the listener, and a match once read does not wake it again.
TEST(DdsTest, AttachMatchedWakesOnEachMatchChangeOnly) {
  const Participant p = MakeParticipant(114);
  const Topic<swarm_msg_Command> topic(p, Unique(topics::kCommand), &swarm_msg_Command_desc,
                                       topics::CommandQos(1));
  Reader<swarm_msg_Command> reader(topic, topics::CommandQos(topics::kTickWriterDepth));
  Seen seen;
  DataAvailable listener(reader, [&] {
    const std::lock_guard lock(seen.mu);
    for (const swarm_msg_Command& c : reader.take_copies()) seen.ticks.push_back(c.tick);
    seen.cv.notify_all();
  });
  WaitSet ws(p);
  ws.attach_matched(reader, 7);
  EXPECT_TRUE(ws.wait(20ms).timed_out()) << "no writer yet";

  std::optional<Writer<swarm_msg_Command>> writer;
  writer.emplace(topic, topics::CommandQos(topics::kTickWriterDepth));
  const WaitResult matched = ws.wait(kMatchTimeout);
  ASSERT_FALSE(matched.timed_out());
  EXPECT_TRUE(matched.contains(7));
  EXPECT_EQ(reader.matched_publications(), 1u);
  EXPECT_TRUE(ws.wait(20ms).timed_out()) << "read once, the match no longer wakes it";

  ASSERT_TRUE(writer->wait_for_subscriptions(1, kMatchTimeout));
  writer->write(swarm_msg_Command{1, 3, 0, 0, 0, 0});
  ASSERT_TRUE(seen.WaitFor(1)) << "the listener still gets the data";
  EXPECT_TRUE(ws.wait(20ms).timed_out()) << "data does not wake the waitset";
  listener.Rethrow();

  writer.reset();
  ASSERT_FALSE(ws.wait(kMatchTimeout).timed_out()) << "the writer's end wakes it";
  EXPECT_EQ(reader.matched_publications(), 0u);
  EXPECT_TRUE(ws.wait(20ms).timed_out());
}

// ctest runs this executable's TESTs side by side; support/dds_isolation.cpp puts each TEST's
// name into the discovery tag, so two TESTs on one domain id never meet.
TEST(DdsTestIsolation, EachTestsDiscoveryTagNamesTheTest) {
  const char* uri = std::getenv("CYCLONEDDS_URI");
  if (uri == nullptr) GTEST_SKIP() << "CYCLONEDDS_URI is unset: not run by ctest";
  const std::string tag_end = ".DdsTestIsolation.EachTestsDiscoveryTagNamesTheTest</Tag>";
  EXPECT_NE(std::string(uri).find(tag_end), std::string::npos) << uri;
}

}  // namespace
}  // namespace swarm::dds
