// Live updates (runtime/live_update.hpp): what the arbiter decides (the tick it gives, the
// checks against the scenario as it will stand then, refusals with their reason), the text a
// run's record keeps replaying as a schedule entry, and the follower and arbiter on in-process
// participants (sequence order, repeats, late updates, one verdict per request). DDS domain 88,
// loopback.
#include "swarm/runtime/live_update.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <map>
#include <string>
#include <thread>

#include "swarm/core/schedule.hpp"
#include "swarm/runtime/bus.hpp"
#include "swarm/runtime/topics.hpp"
#include "swarm/scenario/load.hpp"

namespace swarm::runtime {
namespace {

using namespace std::chrono_literals;

constexpr int kDomain = 88;

// Three single integrators, 10 s at 100 Hz (ticks 0 .. 1000), robot 5 scripted.
const std::string kYaml = R"(name: three
model: single_integrator
controller: bounded
parameters: {kc: 1.0, kf: 1.0, ka: 1.0, alpha: 0.01, alpha_bar: 0.1, rho1: 1.5, rho2: 2.3, R: 1.0, r: 0.45}
rate: 100
duration: 10
robots:
  - {id: 1, start: [0.0, 0.0, 0.0], goal: [0.0, 1.0]}
  - {id: 2, start: [1.0, 0.0, 0.0], goal: [1.0, 1.0]}
  - {id: 5, start: [2.0, 0.0, 0.0], motion: {v: 0.0, omega: 0.0}}
)";

Scenario Three() { return LoadScenarioText(kYaml, "three"); }

UpdateDecision Decide(const LiveScenario& live, const std::string& yaml, std::int64_t requested,
                      std::int64_t earliest = 0, std::uint32_t sequence = 1) {
  return DecideUpdate(live, UpdateAsk{"test", yaml, requested}, earliest, sequence);
}

TEST(LiveUpdate, TheTickIsTheRequestedOneOrTheEarliestAfterEveryPendingUpdate) {
  LiveScenario live(Three());
  const std::string goals = "goals: [{id: 2, goal: [3.0, 3.0]}]";
  const UpdateDecision asked = Decide(live, goals, 400, 100, 7);
  ASSERT_TRUE(asked.update) << asked.reason;
  EXPECT_EQ(asked.update->tick, 400);
  EXPECT_EQ(asked.update->sequence, 7u);
  ASSERT_EQ(asked.update->goals.size(), 1u);
  EXPECT_EQ(asked.update->goals[0].first, 1) << "robot 2 is index 1";

  const UpdateDecision soon = Decide(live, goals, 0, 150);
  ASSERT_TRUE(soon.update);
  EXPECT_EQ(soon.update->tick, 150) << "no earlier than the arbiter's earliest tick";

  live.Add(*asked.update);
  const UpdateDecision after = Decide(live, goals, 200, 150);
  ASSERT_TRUE(after.update);
  EXPECT_EQ(after.update->tick, 401) << "strictly after the pending update, as a schedule is";
}

TEST(LiveUpdate, GainsAreCheckedAgainstTheScenarioAsTheUpdatesTickWillFindIt) {
  LiveScenario live(Three());
  // rho1 = 2.5 needs rho2 > 2.5: refused now, accepted after a pending update raised rho2.
  const UpdateDecision alone = Decide(live, "gains: {rho1: 2.5}", 500);
  EXPECT_FALSE(alone.update);
  EXPECT_NE(alone.reason.find("gains.rho1 = 2.5: must be smaller than rho2 (2.3)"),
            std::string::npos)
      << alone.reason;
  const UpdateDecision raise = Decide(live, "gains: {rho2: 3.0}", 300);
  ASSERT_TRUE(raise.update) << raise.reason;
  live.Add(*raise.update);
  const UpdateDecision then = Decide(live, "gains: {rho1: 2.5}", 500);
  ASSERT_TRUE(then.update) << then.reason;
  EXPECT_EQ(then.update->controller->bump.rho1_m, 2.5);
  EXPECT_EQ(then.update->controller->bump.rho2_m, 3.0) << "a complete set, the pending one's";
  // Nothing was applied by deciding: the scenario of tick 0 still has the file's radii.
  EXPECT_EQ(live.Advance(0).controller.bump.rho2_m, 2.3);
  EXPECT_EQ(live.At(300).controller.bump.rho2_m, 3.0);
}

TEST(LiveUpdate, BadUpdatesAreRefusedWithTheReasonAndThePlace) {
  const LiveScenario live(Three());
  struct Case {
    std::string yaml;
    std::int64_t tick;
    std::string reason;
  };
  for (const Case& c : {
           Case{"goals: [{id: 9, goal: [0, 0]}]", 10,
                "test:1:14: goals[0].id = 9: no robot has this id"},
           Case{"goals: [{id: 5, goal: [0, 0]}]", 10, "scripted"},
           Case{"gains: {kf: -1}", 10, "gains.kf"},
           Case{"speed: 3", 10, "speed"},
           Case{"goals: [", 10, "YAML syntax error"},
           Case{",", 10, "found more than 2"},  // yaml-cpp's LoadAll alone would never return
           Case{"gains: {kf: 2}", 1001, "the run ends at tick 1000; tick 1001 is too late"},
       }) {
    const UpdateDecision d = Decide(live, c.yaml, c.tick);
    EXPECT_FALSE(d.update) << c.yaml;
    EXPECT_NE(d.reason.find(c.reason), std::string::npos) << c.yaml << " -> " << d.reason;
  }
  const UpdateDecision huge = Decide(live, std::string(kMaxUpdateTextBytes + 1, ' '), 10);
  EXPECT_FALSE(huge.update);
  EXPECT_NE(huge.reason.find("at most"), std::string::npos) << huge.reason;
}

TEST(LiveUpdate, ARecordedUpdateReplaysAsTheSameScheduleEntry) {
  const std::string update =
      "formation: {kind: line, spacing: 1.25, angle: 0.5}\ngains: {kf: 1.5}\n";
  const LiveScenario live(Three());
  const UpdateDecision d = Decide(live, update, 250);
  ASSERT_TRUE(d.update) << d.reason;
  const Scenario replay =
      LoadScenarioText(kYaml + "schedule:\n" + ScheduleEntryText(250, update), "replay");
  ASSERT_EQ(replay.schedule.size(), 1u);
  const ScheduledUpdate& s = replay.schedule[0];
  EXPECT_EQ(s.tick, 250);
  ASSERT_EQ(s.goals.size(), d.update->goals.size());
  for (std::size_t k = 0; k < s.goals.size(); ++k) {
    EXPECT_EQ(s.goals[k].first, d.update->goals[k].first);
    EXPECT_EQ(s.goals[k].second, d.update->goals[k].second) << "bit for bit";
  }
  EXPECT_EQ(s.controller->gains.kf, 1.5);
}

/// Publishes accepted updates as an arbiter would, for the follower.
void Publish(dds::Writer<swarm_msg_Update>& w, std::uint32_t sequence, std::int64_t tick,
             const std::string& yaml) {
  swarm_msg_Update u{};
  u.sequence_number = sequence;
  u.tick = tick;
  u.request_id = const_cast<char*>("test");
  u.source = const_cast<char*>("test");
  u.yaml = const_cast<char*>(yaml.c_str());
  w.write(u);
}

template <class F>
bool Eventually(F&& done) {
  for (int i = 0; i < 5000; ++i) {
    if (done()) return true;
    std::this_thread::sleep_for(1ms);
  }
  return false;
}

TEST(LiveUpdate, TheFollowerAddsUpdatesInSequenceOrderOnceAndCountsLateOnes) {
  Bus bus(kDomain);
  dds::Writer<swarm_msg_Update> writer(bus.update(), topics::LatchedQos());
  UpdateFollower follower(bus, "");
  LiveScenario live(Three());
  // Sequence 2 first: it waits for 1 (its checks assume 1 applied before it).
  Publish(writer, 2, 600, "gains: {rho1: 2.5}");
  ASSERT_TRUE(Eventually([&] {
    follower.Poll(live, 0);
    return follower.waiting() == 1;
  }));
  EXPECT_TRUE(follower.added().empty()) << "sequence 2 waits for sequence 1";
  Publish(writer, 1, 300, "gains: {rho2: 3.0}");
  ASSERT_TRUE(Eventually([&] {
    follower.Poll(live, 0);
    return follower.added().size() == 2;
  }));
  EXPECT_EQ(follower.added()[0].sequence, 1u);
  EXPECT_EQ(follower.added()[1].sequence, 2u);
  EXPECT_EQ(follower.refused(), 0u) << "2 is checked with 1 applied";
  Publish(writer, 1, 300, "gains: {rho2: 3.0}");  // a repeat
  Publish(writer, 3, 100, "goals: [{id: 1, goal: [5.0, 5.0]}]");
  ASSERT_TRUE(Eventually([&] {
    follower.Poll(live, 200);  // ticks 0 .. 199 computed: tick 100 has passed
    return follower.added().size() == 3;
  }));
  EXPECT_EQ(follower.late(), 1u);
  EXPECT_EQ(live.Advance(200).robots[0].goal_m->x(), 5.0) << "a late update applies at once";
  EXPECT_EQ(live.Advance(600).controller.bump.rho1_m, 2.5);
  ASSERT_EQ(live.applied().size(), 3u);
  EXPECT_EQ(live.applied()[0].at_tick, 200) << "late: applied at the next tick computed";
}

TEST(LiveUpdate, TheArbiterAnswersEachRequestOnceAndPublishesAcceptedUpdates) {
  Bus bus(kDomain);
  UpdateArbiter arbiter(bus);
  dds::Writer<swarm_msg_UpdateRequest> requests(bus.update_request(), topics::LatchedQos());
  dds::Reader<swarm_msg_UpdateVerdict> verdicts(bus.update_status(), topics::LatchedQos());
  UpdateFollower follower(bus, "");
  LiveScenario arbiter_live(Three()), follower_live(Three());
  const auto request = [&](const char* id, const char* yaml, std::int64_t tick) {
    swarm_msg_UpdateRequest r{};
    r.request_id = const_cast<char*>(id);
    r.source = const_cast<char*>(id);
    r.yaml = const_cast<char*>(yaml);
    r.requested_tick = tick;
    requests.write(r);
  };
  request("good", "goals: [{id: 1, goal: [4.0, 0.0]}]", 0);
  request("bad", "gains: {r: 2.0}", 0);
  request("good", "goals: [{id: 1, goal: [4.0, 0.0]}]", 0);  // the same request again
  std::size_t answered = 0;
  ASSERT_TRUE(Eventually([&] {
    answered += arbiter.Poll(arbiter_live, 40);
    return answered >= 2;
  }));
  std::map<std::string, swarm_msg_UpdateVerdict> seen;
  std::map<std::string, std::string> reasons;
  ASSERT_TRUE(Eventually([&] {
    verdicts.take([&](const swarm_msg_UpdateVerdict& v, const dds_sample_info_t&) {
      seen[v.request_id] = v;
      reasons[v.request_id] = v.reason;
    });
    return seen.size() == 2;
  }));
  EXPECT_TRUE(seen["good"].accepted);
  EXPECT_EQ(seen["good"].sequence_number, 1u);
  EXPECT_EQ(seen["good"].tick, 40) << "the earliest tick the arbiter was given";
  EXPECT_FALSE(seen["bad"].accepted);
  EXPECT_EQ(seen["bad"].tick, -1);
  EXPECT_NE(reasons["bad"].find("gains.r"), std::string::npos) << reasons["bad"];
  EXPECT_EQ(arbiter.accepted(), 1u);
  std::this_thread::sleep_for(50ms);
  EXPECT_EQ(arbiter.Poll(arbiter_live, 40), 0u) << "a repeated request is not answered again";

  ASSERT_TRUE(Eventually([&] {
    follower.Poll(follower_live, 0);
    return follower.added().size() == 1;
  }));
  EXPECT_EQ(follower.added()[0].tick, 40);
  EXPECT_EQ(follower_live.Advance(40).robots[0].goal_m->x(), 4.0);
  EXPECT_EQ(arbiter_live.Advance(40).robots[0].goal_m->x(), 4.0) << "the arbiter applies it too";
}

TEST(LiveUpdate, TheArbiterAnswersQueuedRequestsInTheOrderTheyWereWritten) {
  Bus bus(kDomain);
  dds::Reader<swarm_msg_UpdateVerdict> verdicts(bus.update_status(), topics::LatchedQos());
  LiveScenario live(Three());
  // Queued before the arbiter exists, as by `swarm set` before `swarm run`: one writer per
  // request, the newest writer writing first, so the latched samples reach the arbiter in
  // another order than they were written (per writer, as it matches them).
  constexpr int kRequests = 8;
  std::vector<dds::Writer<swarm_msg_UpdateRequest>> writers;
  for (int i = 0; i < kRequests; ++i)
    writers.emplace_back(bus.update_request(), topics::LatchedQos());
  for (int i = 0; i < kRequests; ++i) {
    const std::string id = "r" + std::to_string(i);
    swarm_msg_UpdateRequest r{};
    r.request_id = const_cast<char*>(id.c_str());
    r.source = r.request_id;
    r.yaml = const_cast<char*>("goals: [{id: 1, goal: [4.0, 0.0]}]");
    r.requested_tick = 100;
    writers[static_cast<std::size_t>(kRequests - 1 - i)].write(r);
    std::this_thread::sleep_for(1ms);  // distinct source timestamps
  }
  UpdateArbiter arbiter(bus);
  std::size_t answered = 0;
  ASSERT_TRUE(Eventually([&] {
    answered += arbiter.Poll(live, 40);
    return answered == kRequests;
  }));
  std::map<std::string, swarm_msg_UpdateVerdict> seen;
  ASSERT_TRUE(Eventually([&] {
    verdicts.take([&](const swarm_msg_UpdateVerdict& v, const dds_sample_info_t&) {
      seen[v.request_id] = v;
    });
    return seen.size() == kRequests;
  }));
  for (int i = 0; i < kRequests; ++i) {
    const swarm_msg_UpdateVerdict& v = seen["r" + std::to_string(i)];
    EXPECT_TRUE(v.accepted);
    EXPECT_EQ(v.sequence_number, static_cast<std::uint32_t>(i + 1)) << "written " << i + 1 << "th";
    EXPECT_EQ(v.tick, 100 + i) << "the requested tick, then each after the one before";
  }
}

}  // namespace
}  // namespace swarm::runtime
