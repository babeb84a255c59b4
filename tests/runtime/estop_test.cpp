// The emergency stop's pieces (runtime/estop.hpp): how `swarm estop` derives the next state, the
// --robots parser, the order of states, and the latch on in-process participants (a state
// outlives its issuer through the holders that adopted it). DDS domain 81, loopback.
#include "swarm/runtime/estop.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <optional>
#include <string>
#include <thread>
#include <variant>
#include <vector>

#include "swarm/runtime/bus.hpp"

namespace swarm::runtime {
namespace {

using namespace std::chrono_literals;
using Ids = std::vector<std::int32_t>;

StopState Next(const StopState& current, bool release, Ids ids, std::int64_t now_ns = 5) {
  const auto next = NextStop(current, StopRequest{release, std::move(ids), "why", "me", now_ns});
  EXPECT_TRUE(std::holds_alternative<StopState>(next)) << std::get<std::string>(next);
  return std::get<StopState>(next);
}

TEST(EStop, StopsAddUpAndReleasesTakeAway) {
  const StopState none;
  const StopState some = Next(none, false, {3, 1});
  EXPECT_TRUE(some.engaged);
  EXPECT_EQ(some.robot_ids, (Ids{1, 3}));
  const StopState more = Next(Next(none, false, {1, 3}), false, {2, 3});
  EXPECT_EQ(more.robot_ids, (Ids{1, 2, 3}));
  for (int id : {1, 2, 3}) EXPECT_TRUE(more.Stops(id)) << id;
  EXPECT_FALSE(more.Stops(4));

  const StopState all = Next(more, false, {});
  EXPECT_TRUE(all.robot_ids.empty());
  EXPECT_TRUE(all.Stops(4) && all.Stops(-1));
  EXPECT_TRUE(Next(all, false, {7}).robot_ids.empty());  // every robot stays every robot

  const StopState less = Next(more, true, {1, 3});
  EXPECT_EQ(less.robot_ids, (Ids{2}));
  EXPECT_TRUE(less.engaged);
  EXPECT_FALSE(Next(less, true, {2}).engaged);  // none left: released
  EXPECT_FALSE(Next(all, true, {}).engaged);
  EXPECT_FALSE(Next(all, true, {}).Stops(1));
  const auto refused = NextStop(all, StopRequest{true, {2}, "", "me", 5});
  ASSERT_TRUE(std::holds_alternative<std::string>(refused));
  EXPECT_NE(std::get<std::string>(refused).find("every robot is stopped"), std::string::npos);
}

TEST(EStop, SequencesOrderAfterTheCurrentAndByTime) {
  StopState current;
  current.sequence = 100;
  EXPECT_EQ(Next(current, false, {}, 50).sequence, 101u);     // above the current one
  EXPECT_EQ(Next(current, false, {}, 5000).sequence, 5000u);  // or the clock, when later
  StopState a = Next(current, false, {}), b = a;
  b.issuer = "zz";
  EXPECT_TRUE(b.NewerThan(a));  // ties broken by the issuer
  EXPECT_FALSE(a.NewerThan(b));
  EXPECT_FALSE(a.NewerThan(a));
  StopState zero;
  zero.issuer = "zzz";
  EXPECT_FALSE(zero.NewerThan(StopState{}));  // "no stop known" never replaces anything
}

/// Polls `latch` until `done()` or 10 s.
template <class F>
bool PollUntil(StopLatch& latch, F&& done) {
  const auto deadline = std::chrono::steady_clock::now() + 10s;
  while (!done()) {
    latch.Poll();
    if (std::chrono::steady_clock::now() > deadline) return false;
    std::this_thread::sleep_for(1ms);
  }
  return true;
}

TEST(EStop, TheLatchOutlivesItsIssuer) {
  Bus holder_bus(81);
  StopLatch holder(holder_bus, "holder");
  {
    Bus issuer_bus(holder_bus.participant().domain());
    StopLatch issuer(issuer_bus, "");
    ASSERT_TRUE(PollUntil(issuer, [&] { return issuer.heard_other(); }));
    issuer.Publish(Next(issuer.state(), false, {2}));
    ASSERT_TRUE(PollUntil(holder, [&] { return holder.Stops(2); }));
    EXPECT_FALSE(holder.Stops(1));
  }  // the issuer exits
  Bus late_bus(holder_bus.participant().domain());
  StopLatch late(late_bus, "late");
  ASSERT_TRUE(PollUntil(late, [&] { return late.Stops(2); }));  // from the holder's history
  EXPECT_EQ(late.state().issuer, "me");
  EXPECT_EQ(late.state().reason, "why");

  // A newer release from the late joiner reaches the holder; repeats change nothing.
  const StopState release = Next(late.state(), true, {});
  late.Publish(release);
  late.Publish(release);
  ASSERT_TRUE(PollUntil(holder, [&] { return !holder.state().engaged; }));
  EXPECT_EQ(holder.state().sequence, release.sequence);
  std::this_thread::sleep_for(20ms);
  EXPECT_FALSE(holder.Poll());
}

}  // namespace
}  // namespace swarm::runtime
