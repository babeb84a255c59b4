// PeerWatch: peers announce who they are in USER_DATA; a peer that leaves is seen at once, and a
// killed one when its participant lease expires; the record of events is bounded. Domains 83-85,
// loopback.
#include "swarm/runtime/peer_watch.hpp"

#include <gtest/gtest.h>
#include <signal.h>

#include <algorithm>
#include <chrono>
#include <thread>

#include "support/child.hpp"
#include "support/process.hpp"
#include "swarm/runtime/bus.hpp"
#include "swarm/runtime/clock.hpp"
#include "swarm/runtime/run_end.hpp"

namespace swarm::runtime {
namespace {

using namespace std::chrono_literals;

bool WaitFor(const PeerWatch& watch, std::size_t events, std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (watch.events().size() < events) {
    if (std::chrono::steady_clock::now() >= deadline) return false;
    std::this_thread::sleep_for(1ms);
  }
  return true;
}

/// Waits until the newest events hold one of `identity` joining (or leaving).
bool WaitForEvent(const PeerWatch& watch, const std::string& identity, bool joined,
                  std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  for (;;) {
    const std::vector<PeerWatch::Event> events = watch.events();
    if (std::any_of(events.begin(), events.end(), [&](const PeerWatch::Event& e) {
          return e.identity == identity && e.joined == joined;
        })) {
      return true;
    }
    if (std::chrono::steady_clock::now() >= deadline) return false;
    std::this_thread::sleep_for(1ms);
  }
}

TEST(PeerIdentity, NamesProcessArgumentsAndHost) {
  char arg0[] = "swarm-agent", arg1[] = "--id", arg2[] = "3";
  char* argv[] = {arg0, arg1, arg2};
  setenv("SWARM_HOST", "robot3", 1);
  const std::string id = PeerIdentity("swarm-agent", 3, argv);
  unsetenv("SWARM_HOST");
  EXPECT_EQ(id.rfind("swarm-agent --id 3 on robot3 (pid ", 0), 0u) << id;
}

TEST(PeerWatch, SeesAPeerJoinAndLeaveWithItsIdentity) {
  Bus bus(84);
  const PeerWatch watch(bus.participant());
  {
    dds::Participant other(bus.participant().domain(), dds::Qos().userdata("other peer"));
    ASSERT_TRUE(WaitFor(watch, 1, 10s));
    EXPECT_TRUE(watch.events()[0].joined);
    EXPECT_EQ(watch.events()[0].identity, "other peer");
    EXPECT_EQ(watch.present(), 1u);
  }
  ASSERT_TRUE(WaitFor(watch, 2, 10s));
  EXPECT_FALSE(watch.events()[1].joined);
  EXPECT_EQ(watch.events()[1].identity, "other peer");
  EXPECT_EQ(watch.present(), 0u);
}

// Peers that come and go for ever (restarts, a flapping link) leave a bounded record: the
// newest kKeptEvents events, while every one is counted.
TEST(PeerWatch, KeepsTheNewestEventsAndCountsEveryOne) {
  Bus bus(83);
  const PeerWatch watch(bus.participant());
  const std::size_t peers = PeerWatch::kKeptEvents / 2 + 10;
  for (std::size_t i = 0; i < peers; ++i) {
    const std::string name = "peer " + std::to_string(i);
    {
      dds::Participant other(bus.participant().domain(), dds::Qos().userdata(name));
      ASSERT_TRUE(WaitForEvent(watch, name, true, 10s)) << name << " never seen";
    }
    ASSERT_TRUE(WaitForEvent(watch, name, false, 10s)) << name << " never seen leaving";
  }
  const std::vector<PeerWatch::Event> kept = watch.events();
  // At least every join and leave; a deleted participant's last announcement, still on its way
  // through loopback, can make it reappear (and be lost after its lease) as a remote peer.
  EXPECT_GE(watch.total_events(), 2 * peers);
  ASSERT_EQ(kept.size(), PeerWatch::kKeptEvents);
  for (std::size_t i = 1; i < kept.size(); ++i) {
    EXPECT_LE(kept[i - 1].mono_ns, kept[i].mono_ns) << "event " << i << " out of order";
  }
  // The newest are the ones kept: the last peer's join, then its leave.
  const std::string last = "peer " + std::to_string(peers - 1);
  const auto join = std::find_if(kept.begin(), kept.end(), [&](const PeerWatch::Event& e) {
    return e.identity == last && e.joined;
  });
  ASSERT_NE(join, kept.end());
  EXPECT_TRUE(std::any_of(join, kept.end(), [&](const PeerWatch::Event& e) {
    return e.identity == last && !e.joined;
  }));
}

TEST(PeerWatch, AKilledPeerIsLostWhenItsLeaseExpires) {
  // Both sides on loopback with a 1 s participant lease (as deployments use).
  const std::string config =
      "<CycloneDDS><Domain id=\"any\"><General><Interfaces><NetworkInterface name=\"lo\" "
      "multicast=\"true\"/></Interfaces><AllowMulticast>spdp</AllowMulticast></General>"
      "<Discovery><LeaseDuration>1s</LeaseDuration>"
      "</Discovery></Domain></CycloneDDS>";
  dds::Participant participant(85, config);
  const PeerWatch watch(participant);
  const auto dir = testing::TestDir("peer_watch_lease");
  // An agent waiting for a scenario that never comes: alive, but silent apart from DDS.
  testing::Child agent(
      "agent",
      {"/usr/bin/env", "CYCLONEDDS_URI=" + config, "SWARM_HOST=test",
       testing::Program("swarm-agent"), "--id", "1", "--domain", "85", "--scenario-wait", "60"},
      dir / "agent.log");
  ASSERT_TRUE(WaitFor(watch, 1, 15s));
  ASSERT_TRUE(watch.events()[0].joined);
  EXPECT_NE(watch.events()[0].identity.find("swarm-agent --id 1 --domain 85"), std::string::npos)
      << watch.events()[0].identity;
  const std::int64_t killed = MonotonicNs();
  ASSERT_EQ(kill(agent.pid(), SIGKILL), 0);
  ASSERT_TRUE(WaitFor(watch, 2, 10s));
  const PeerWatch::Event lost = watch.events()[1];
  EXPECT_FALSE(lost.joined);
  const double after_s = static_cast<double>(lost.mono_ns - killed) * 1e-9;
  std::printf("killed peer noticed after %.3f s (lease 1 s)\n", after_s);
  RecordProperty("lost_after_s", std::to_string(after_s));
  EXPECT_GT(after_s, 0.5);  // the lease, not a clean leave: nothing told us
}

}  // namespace
}  // namespace swarm::runtime
