// The process kit's pieces that need no process of their own: the rate limiter, the latency
// histogram, the id table, the readiness handshake, the robots an agent controls and the pose
// intake (both on one in-process
// bus). DDS domains 86-89, loopback.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <limits>
#include <random>
#include <thread>
#include <vector>

#include "swarm/dds/dds.hpp"
#include "swarm/msg/messages.hpp"
#include "swarm/runtime/bus.hpp"
#include "swarm/runtime/clock.hpp"
#include "swarm/runtime/latency_histogram.hpp"
#include "swarm/runtime/pose_intake.hpp"
#include "swarm/runtime/rate_limited.hpp"
#include "swarm/runtime/ready.hpp"
#include "swarm/runtime/scenario_source.hpp"
#include "swarm/runtime/topics.hpp"
#include "swarm/runtime/wire.hpp"

namespace swarm::runtime {
namespace {

using namespace std::chrono_literals;
constexpr std::int64_t kSecond = 1'000'000'000;

TEST(RateLimited, FirstEventAtOnceThenAtMostOneLineAnInterval) {
  RateLimited r(kSecond);
  EXPECT_EQ(r.Count(0, 0), 0u);   // nothing happened: no line
  EXPECT_EQ(r.Count(10, 1), 1u);  // the first event is reported at once
  EXPECT_EQ(r.Count(20, 3), 0u);  // within the interval: counted, not reported
  EXPECT_EQ(r.Count(kSecond - 1, 1), 0u);
  EXPECT_EQ(r.Count(kSecond + 10, 0), 4u);  // the tail is reported when due
  EXPECT_EQ(r.Count(kSecond + 20, 0), 0u);
  EXPECT_EQ(r.total(), 5u);
}

TEST(LatencyHistogram, QuantilesWithinItsResolutionOfTheExactOnes) {
  std::mt19937_64 rng(7);
  std::lognormal_distribution<double> dist(std::log(500'000.0), 1.0);  // ~0.5 ms, wide
  LatencyHistogram h;
  std::vector<std::int64_t> all;
  for (int i = 0; i < 20000; ++i) {
    const auto v = static_cast<std::int64_t>(dist(rng));
    h.Add(v);
    all.push_back(v);
  }
  std::sort(all.begin(), all.end());
  for (double q : {0.01, 0.5, 0.9, 0.99, 0.999}) {
    const std::int64_t exact = all[static_cast<std::size_t>(std::ceil(q * all.size())) - 1];
    EXPECT_NEAR(static_cast<double>(h.Quantile(q)), static_cast<double>(exact), exact * 0.016)
        << "q = " << q;
  }
  EXPECT_EQ(h.count(), all.size());
  EXPECT_EQ(h.min(), all.front());
  EXPECT_EQ(h.max(), all.back());
  EXPECT_EQ(h.Quantile(1.0), all.back());  // clamped to the exact max
}

TEST(LatencyHistogram, SmallValuesAreExactAndHugeOnesCountInTheLastBucket) {
  LatencyHistogram h;
  for (std::int64_t v = 0; v < 64; ++v) h.Add(v);
  EXPECT_EQ(h.Quantile(0.5), 31);
  EXPECT_EQ(h.Quantile(1.0), 63);
  LatencyHistogram big;
  big.Add(std::numeric_limits<std::int64_t>::max());
  big.Add(-5);  // clock glitch: counted as 0
  EXPECT_EQ(big.count(), 2u);
  EXPECT_EQ(big.Quantile(1.0), std::numeric_limits<std::int64_t>::max());
}

TEST(IdIndex, MapsDenseAndSparseIdsAndNothingElse) {
  Scenario s;
  for (int id : {3, 0, 7, 100000, 12}) s.robots.push_back(RobotSpec{id, {}, {}, {}});
  const IdIndex ids(s);
  for (std::size_t k = 0; k < s.robots.size(); ++k) {
    EXPECT_EQ(ids(s.robots[k].id), static_cast<int>(k));
    EXPECT_EQ(ids(s.robots[k].id), s.IndexOf(s.robots[k].id));
  }
  for (int id : {-1, 1, 8, 99999, 100001, std::numeric_limits<int>::max()}) {
    EXPECT_EQ(ids(id), std::nullopt) << id;
  }
}

TEST(Wire, PosesOutsideTheArenaAreDroppedLikeNonFiniteOnes) {
  Scenario s;
  for (int id : {1, 2}) s.robots.push_back(RobotSpec{id, {}, {}, {}});
  msg::PoseFrame f = MakePoseFrame(s, 3, 0, {{0, 0, 0}, {1, 1, 0}});
  f.poses[0].x_m = 1e300;
  f.poses[1].y_m = -(kArenaLimitM + 1);
  const FrameReading r = ReadPoseFrame(s, IdIndex(s), f);
  EXPECT_EQ(r.dropped_nonfinite, 2);
  EXPECT_FALSE(r.present[0]);
  EXPECT_FALSE(r.present[1]);
  f.poses[1].y_m = -kArenaLimitM;  // the limit itself is inside
  EXPECT_TRUE(ReadPoseFrame(s, IdIndex(s), f).present[1]);
}

/// Two robots 1 m apart: connected, one edge, in transition (rho1 < 1 m < rho2).
Scenario TwoRobots() {
  Scenario s;
  s.controller.bump = {0.8, 2.3};  // the defaults (0, 0) break the bump's invariant
  s.robots.push_back(RobotSpec{1, {0.0, 0.0, 0.0}, {}, {}});
  s.robots.push_back(RobotSpec{2, {1.0, 0.0, 0.0}, {}, {}});
  return s;
}

TEST(Wire, ConnectivityCarriesTheStepFactorBitForBit) {
  const Scenario s = TwoRobots();
  const ConnectivityTerms terms =
      ComputeConnectivityTerms(PositionsOf({s.robots[0].start, s.robots[1].start}), s.controller);
  std::mt19937_64 rng(16);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::uniform_int_distribution<int> count(0, 60);
  std::vector<StepScale> steps{{}, {0.0, 1.0, 0, 0, true}, {1.0, 0.0, 41, 41, false}};
  for (int trial = 0; trial < 200; ++trial) {
    const int shortenings = count(rng);
    steps.push_back({unit(rng), std::ldexp(1.0, -shortenings), shortenings,
                     std::uniform_int_distribution<int>(0, shortenings)(rng), true});
  }
  for (const StepScale& step : steps) {
    const auto r = ReadConnectivity(IdIndex(s), MakeConnectivity(s, 5, 0, terms, 0.5, step));
    ASSERT_TRUE(r);
    EXPECT_EQ(r->step.saturation, step.saturation);
    EXPECT_EQ(r->step.guard, step.guard);
    EXPECT_EQ(r->step.shortenings, step.shortenings);
    EXPECT_EQ(r->step.connectivity_shortenings, step.connectivity_shortenings);
    EXPECT_EQ(r->step.feasible, step.feasible);
    EXPECT_EQ(r->step.Factor(), step.Factor());
    EXPECT_EQ(r->terms.edges.size(), terms.edges.size());
  }
  // A sample that says nothing about the step (a default one) scales nothing.
  msg::Connectivity plain;
  EXPECT_EQ(ReadConnectivity(IdIndex(s), plain)->step.Factor(), 1.0);
}

TEST(Wire, ConnectivityWithAStepOutOfRangeIsDropped) {
  const Scenario s = TwoRobots();
  const double inf = std::numeric_limits<double>::infinity();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const auto read = [&](const swarm_msg_StepScale& step) {
    msg::Connectivity c;
    c.step = step;
    return ReadConnectivity(IdIndex(s), c).has_value();
  };
  for (double bad : {-1e-300, -1.0, std::nextafter(1.0, 2.0), 2.0, inf, -inf, nan}) {
    EXPECT_FALSE(read({bad, 1.0, 0, 0, true})) << "saturation " << bad;
    EXPECT_FALSE(read({1.0, bad, 0, 0, true})) << "guard " << bad;
  }
  EXPECT_FALSE(read({1.0, 1.0, -1, 0, true})) << "negative shortenings";
  EXPECT_FALSE(read({1.0, 1.0, 0, -1, true})) << "negative connectivity shortenings";
  EXPECT_FALSE(read({1.0, 0.5, 1, 2, true})) << "more connectivity shortenings than shortenings";
  // The ends of the ranges are factors the coordinator does publish.
  EXPECT_TRUE(read({0.0, 0.0, 3, 3, false}));
  EXPECT_TRUE(read({1.0, 1.0, 0, 0, true}));
}

/// Polls `done` every millisecond up to `timeout`.
template <class F>
bool Eventually(F&& done, std::chrono::milliseconds timeout = 10s) {
  return dds::internal::PollUntil(std::forward<F>(done), timeout);
}

TEST(Ready, TheWorldSeesWhoIsReadyAndTheRecordersProgress) {
  Bus world(86);
  Bus peer(world.participant().domain());
  ReadyBoard board(world);
  Scenario s;
  s.robots = {RobotSpec{4, {}, {}, {}}, RobotSpec{9, {}, {}, ScriptedMotion{}}};
  const std::vector<ReadyKey> expected = ExpectedReady(s, /*recorder=*/true);
  ASSERT_EQ(expected.size(), 3u);  // coordinator, agent 4 (9 is scripted), recorder
  EXPECT_EQ(DescribeKeys(expected), "coordinator, agent 4 and recorder");

  ReadyAnnouncer agent(peer, {kRoleAgent, 4});
  ReadyAnnouncer recorder(peer, {kRoleRecorder, -1});
  agent.Poll(1, /*matched=*/false);  // not matched yet: says nothing
  EXPECT_FALSE(agent.announced());
  agent.Poll(2, true);
  recorder.Poll(2, true);
  ASSERT_TRUE(Eventually([&] {
    board.Take();
    return board.Missing(expected) == std::vector<ReadyKey>{{kRoleCoordinator, -1}};
  }));
  EXPECT_EQ(board.ThroughTick({kRoleRecorder, -1}), -1);
  recorder.Progress(5);
  recorder.Progress(3);  // never backwards
  ASSERT_TRUE(Eventually([&] {
    board.Take();
    return board.ThroughTick({kRoleRecorder, -1}) == 5;
  }));
}

// An agent process of several robots announces each of them (one instance per robot on one
// writer); a board that joins after the announcement still gets every one (transient-local).
TEST(Ready, OneAnnouncerOfSeveralRobotsIsEachOfThemReady) {
  Bus peer(89);
  Scenario s;
  for (int id = 1; id <= 5; ++id) s.robots.push_back(RobotSpec{id, {}, {}, {}});
  ReadyAnnouncer agents(peer, {{kRoleAgent, 2}, {kRoleAgent, 3}, {kRoleAgent, 5}});
  agents.Poll(1, true);
  EXPECT_TRUE(agents.announced());
  Bus world(peer.participant().domain());
  ReadyBoard board(world);
  const std::vector<ReadyKey> want{{kRoleCoordinator, -1}, {kRoleAgent, 1}, {kRoleAgent, 4}};
  ASSERT_TRUE(Eventually([&] {
    board.Take();
    return board.Missing(ExpectedReady(s, /*recorder=*/false)) == want;
  })) << DescribeKeys(board.Missing(ExpectedReady(s, false)));
}

TEST(ControlledRobotIndices, IndicesInOrderOrTheFirstReason) {
  Scenario s;
  s.name = "four";
  s.robots = {RobotSpec{10, {}, {}, {}}, RobotSpec{11, {}, {}, {}},
              RobotSpec{12, {}, {}, ScriptedMotion{}}, RobotSpec{13, {}, {}, {}}};
  EXPECT_EQ(ControlledRobotIndices(s, {13, 10}, "").indices, (std::vector<int>{3, 0}));
  const RobotIndices twice = ControlledRobotIndices(s, {10, 11, 10}, "");
  EXPECT_TRUE(twice.indices.empty());
  EXPECT_EQ(twice.error, "robot id 10 is listed twice");
  const RobotIndices unknown = ControlledRobotIndices(s, {10, 14}, "");
  EXPECT_TRUE(unknown.indices.empty());
  EXPECT_NE(unknown.error.find("robot id 14 is not a robot of scenario 'four'"), std::string::npos)
      << unknown.error;
  const RobotIndices scripted = ControlledRobotIndices(s, {11, 12}, "it runs no agent");
  EXPECT_TRUE(scripted.indices.empty());
  EXPECT_NE(
      scripted.error.find("robot id 12 of scenario 'four' is a scripted robot: it runs no agent"),
      std::string::npos)
      << scripted.error;
}

/// A scenario of two robots, 100 Hz, `ticks` ticks.
Scenario TwoRobots(std::int64_t ticks) {
  Scenario s;
  s.robots = {RobotSpec{1, {0, 0, 0}, {}, {}}, RobotSpec{2, {1, 0, 0}, {}, {}}};
  s.tick_rate_hz = 100;
  s.duration_s = static_cast<double>(ticks) / 100.0;
  return s;
}

struct IntakeRig {
  explicit IntakeRig(int domain, bool lockstep)
      : s(TwoRobots(1000)),
        world_bus(domain),
        other_bus(world_bus.participant().domain()),
        consumer_bus(world_bus.participant().domain()),
        world(world_bus.pose(), topics::PoseQos(topics::kTickWriterDepth)),
        intake(consumer_bus, s, 256, lockstep) {
    EXPECT_TRUE(world.wait_for_subscriptions(1, 10s));
    EXPECT_TRUE(intake.reader().wait_for_publications(1, 10s));
  }
  void Send(dds::Writer<swarm_msg_PoseFrame>& w, std::uint64_t tick) {
    w.write(msg::WireView(MakePoseFrame(s, tick, 0, {{0, 0, 0}, {1, 0, 0}})));
  }
  /// Takes until `n` accepted frames or the timeout; their ticks.
  std::vector<std::uint64_t> Accepted(std::size_t n) {
    std::vector<std::uint64_t> ticks;
    Eventually([&] {
      intake.Take(MonotonicNs(), [&](FrameReading&& r) { ticks.push_back(r.tick); });
      return ticks.size() >= n;
    });
    return ticks;
  }
  Scenario s;
  Bus world_bus, other_bus, consumer_bus;
  dds::Writer<swarm_msg_PoseFrame> world;
  PoseIntake intake;
};

TEST(PoseIntake, FollowsOneWorldAndDropsAnotherWritersFrames) {
  IntakeRig rig(87, /*lockstep=*/true);
  rig.Send(rig.world, 0);
  ASSERT_EQ(rig.Accepted(1), std::vector<std::uint64_t>{0});
  dds::Writer<swarm_msg_PoseFrame> intruder(rig.other_bus.pose(),
                                            topics::PoseQos(topics::kTickWriterDepth));
  ASSERT_TRUE(Eventually([&] { return rig.intake.matched() == 2; }));
  rig.Send(intruder, 1);
  rig.Send(intruder, 2);
  ASSERT_TRUE(Eventually([&] {
    rig.intake.Take(MonotonicNs(), [](FrameReading&&) { ADD_FAILURE() << "intruder accepted"; });
    return rig.intake.drops().foreign_writer == 2;
  }));
  rig.Send(rig.world, 1);
  EXPECT_EQ(rig.Accepted(1), std::vector<std::uint64_t>{1});
}

TEST(PoseIntake, TicksBeyondTheRunOrFarAheadAreDroppedAndTheNextFramesStillCount) {
  IntakeRig rig(88, /*lockstep=*/false);
  rig.Send(rig.world, 0);
  rig.Send(rig.world, 1);
  ASSERT_EQ(rig.Accepted(2), (std::vector<std::uint64_t>{0, 1}));
  rig.Send(rig.world, 1'000'000'000'000'000'000ULL);  // beyond the run's 1000 ticks
  rig.Send(rig.world, 900);                           // within the run, but 899 ticks at once
  rig.Send(rig.world, 2);                             // the world goes on
  rig.Send(rig.world, 3);
  EXPECT_EQ(rig.Accepted(2), (std::vector<std::uint64_t>{2, 3}));
  EXPECT_EQ(rig.intake.drops().beyond_run, 1u);
  EXPECT_EQ(rig.intake.drops().too_far_ahead, 1u);
}

}  // namespace
}  // namespace swarm::runtime
