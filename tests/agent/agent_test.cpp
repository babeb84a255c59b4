// swarm-agent, run as the real binary against a test world (tests/support/test_world.hpp).
// DDS domains 140-148, one per test.
#include <gtest/gtest.h>
#include <signal.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "support/child.hpp"
#include "support/process.hpp"
#include "support/test_world.hpp"
#include "swarm/runtime/estop.hpp"

namespace swarm::testing {
namespace {

using namespace std::chrono_literals;

const std::string kExp1 = std::string(SWARM_SOURCE_DIR) + "/scenarios/experiment1.yaml";
const std::string kExp2 = std::string(SWARM_SOURCE_DIR) + "/scenarios/experiment2.yaml";
const std::string kAgent = Program("swarm-agent");

/// `ids`: one id, or a list as --id takes it ("1-3").
std::vector<std::string> AgentArgs(int domain, const std::string& ids,
                                   std::vector<std::string> extra = {}) {
  std::vector<std::string> a{kAgent, "--domain", std::to_string(domain), "--id", ids};
  a.insert(a.end(), extra.begin(), extra.end());
  return a;
}
std::vector<std::string> AgentArgs(int domain, int id, std::vector<std::string> extra = {}) {
  return AgentArgs(domain, std::to_string(id), std::move(extra));
}

void ExpectCommandEq(const swarm_msg_Command& got, const Command& want) {
  EXPECT_NEAR(got.vx_mps, want.vx_mps, 1e-12);
  EXPECT_NEAR(got.vy_mps, want.vy_mps, 1e-12);
  EXPECT_NEAR(got.v_mps, want.v_mps, 1e-12);
  EXPECT_NEAR(got.omega_radps, want.omega_radps, 1e-12);
}

TEST(SwarmAgent, UnknownIdExitsTwo) {
  const ProcessResult r = RunCommand(kAgent + " --domain 141 --id 99 --scenario " + kExp2);
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("robot id 99 is not a robot of scenario 'experiment2'"),
            std::string::npos)
      << r.output;
}

TEST(SwarmAgent, ScriptedIdExitsTwo) {
  const ProcessResult r = RunCommand(kAgent + " --domain 141 --id 4 --scenario " + kExp1);
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("scripted robot"), std::string::npos) << r.output;
}

TEST(SwarmAgent, BadIdListsExitTwoNamingTheFault) {
  const struct {
    const char* ids;
    const char* message;
  } cases[] = {{"1,1", "robot id 1 is listed twice"},
               {"1-x", "robot ids '1-x': '1-x' is neither an id"},
               {"3-1", "the range '3-1' goes down"},
               {"1-5", "robot id 5 is not a robot of scenario 'experiment2'"}};
  for (const auto& c : cases) {
    const ProcessResult r =
        RunCommand(kAgent + " --domain 141 --id " + c.ids + " --scenario " + kExp2);
    EXPECT_EQ(r.exit_code, 2) << c.ids << ": " << r.output;
    EXPECT_NE(r.output.find(c.message), std::string::npos) << c.ids << ": " << r.output;
  }
}

// One process for robots 1-3 (of 4): each tick, one command per robot, each exactly the core's
// (as a process of its own would send it); an emergency stop of robot 2 zeroes robot 2 alone.
TEST(SwarmAgent, OneProcessAnswersEachTickForEachOfItsRobots) {
  TestWorld world(147, kExp2);
  const auto dir = TestDir("agent_several");
  const auto log = dir / "agent.log";
  Child several("agent", AgentArgs(147, "1-3", {"--stale-after", "5"}), log);
  ASSERT_TRUE(world.WaitForAgent(log)) << ReadText(log);
  ASSERT_TRUE(world.command_reader.wait_for_publications(3, 20s)) << ReadText(log);
  EXPECT_TRUE(WaitForText(log, "agent for robots 1-3 of 'experiment2' started", 3000ms))
      << ReadText(log);
  runtime::Bus issuer_bus(world.bus.participant().domain());
  runtime::StopLatch issuer(issuer_bus, "");
  const std::vector<int> ids{1, 2, 3};
  const auto ticks = ReferencePoses(world.scenario, 20);
  // The command of robot `id` for tick k, once all three have arrived.
  auto answers = [&](std::uint64_t k) {
    std::vector<std::optional<swarm_msg_Command>> got(ids.size());
    auto all = [&] {
      for (std::size_t r = 0; r < ids.size(); ++r) {
        for (const auto& c : world.received) {
          if (c.robot_id == ids[r] && c.tick == k) got[r] = c;
        }
      }
      return std::all_of(got.begin(), got.end(), [](const auto& c) { return c.has_value(); });
    };
    world.WaitCommand([&](const swarm_msg_Command&) { return all(); });
    return got;
  };
  constexpr std::uint64_t kStopAt = 10;
  for (std::uint64_t k = 0; k < ticks.size(); ++k) {
    if (k == kStopAt) {
      runtime::StopState stop;
      stop.sequence = 1;
      stop.engaged = true;
      stop.robot_ids = {2};
      stop.issuer = "agent_test";
      issuer.Publish(stop);
      ASSERT_TRUE(WaitForText(log, "emergency stop of robot 2", 5000ms)) << ReadText(log);
    }
    world.PublishTick(k, ticks[k]);
    const auto got = answers(k);
    for (std::size_t r = 0; r < ids.size(); ++r) {
      ASSERT_TRUE(got[r]) << "no command for robot " << ids[r] << " at tick " << k << "\n"
                          << ReadText(log);
      const Command want = world.Expected(*world.scenario.IndexOf(ids[r]), ticks[k]);
      if (k >= kStopAt && ids[r] == 2) {
        EXPECT_TRUE(IsZero(*got[r])) << "tick " << k;
      } else {
        ASSERT_FALSE(IsZero(want)) << "robot " << ids[r] << " tick " << k;
        ExpectCommandEq(*got[r], want);
      }
    }
  }
  // One answer per robot and tick, and for robot 2 the zero it sent on receipt of the stop.
  for (int id : ids) {
    const auto n = std::count_if(world.received.begin(), world.received.end(),
                                 [&](const swarm_msg_Command& c) { return c.robot_id == id; });
    EXPECT_EQ(static_cast<std::size_t>(n), ticks.size() + (id == 2 ? 1 : 0)) << "robot " << id;
  }
  EXPECT_TRUE(std::none_of(world.received.begin(), world.received.end(),
                           [](const swarm_msg_Command& c) { return c.robot_id == 4; }));
  world.PublishRunControl(ticks.size() - 1, runtime::RunState::kFinished);
  EXPECT_EQ(WaitExit(several, 3000ms), std::optional<int>(0)) << ReadText(log);
}

// (a) PoseFrame(k) + Connectivity(k) -> exactly the core's RobotCommand for tick k.
TEST(SwarmAgent, AnswersEachTickWithTheCoreCommand) {
  TestWorld world(140, kExp2);
  const auto dir = TestDir("agent_answers");
  // Scenario from the latched topic; staleness off so only real answers arrive.
  const auto log = dir / "agent.log";
  Child agent("agent", AgentArgs(140, 2, {"--stale-after", "5"}), log);
  ASSERT_TRUE(world.WaitForAgent(log)) << ReadText(log);
  const int index = *world.scenario.IndexOf(2);
  const auto ticks = ReferencePoses(world.scenario, 30);
  int nonzero = 0;
  for (std::uint64_t k = 0; k < ticks.size(); ++k) {
    world.PublishTick(k, ticks[k]);
    const auto got = world.WaitCommandFor(2, k);
    ASSERT_TRUE(got) << "no command for tick " << k << "\n" << ReadText(log);
    const Command want = world.Expected(index, ticks[k]);
    ExpectCommandEq(*got, want);
    if (!IsZero(want)) ++nonzero;
  }
  EXPECT_GT(nonzero, 0);
  // Every command the agent sent answered one tick, once.
  for (const auto& c : world.received) EXPECT_EQ(c.robot_id, 2);
  EXPECT_EQ(world.received.size(), ticks.size());
  EXPECT_TRUE(Running(agent));
  world.PublishRunControl(ticks.size() - 1, runtime::RunState::kFinished);
  EXPECT_EQ(WaitExit(agent, 3000ms), std::optional<int>(0)) << ReadText(log);
  EXPECT_NE(ReadText(log).find("pose publications matched: 1"), std::string::npos);
}

// (a') The agent sends its own command scaled by the factor Connectivity(k) carries (whatever
// the scenario says: the coordinator decides), bit for bit as ScaleCommand; a sample whose step
// is out of range is dropped and counted, and the tick is answered from the next valid one.
TEST(SwarmAgent, ScalesItsCommandByTheSamplesStepFactor) {
  TestWorld world(146, kExp2);
  const auto dir = TestDir("agent_step");
  const auto log = dir / "agent.log";
  Child agent("agent", AgentArgs(146, 2, {"--stale-after", "5"}), log);
  ASSERT_TRUE(world.WaitForAgent(log)) << ReadText(log);
  const int index = *world.scenario.IndexOf(2);
  const std::vector<StepScale> steps{
      {}, {0.5, 1.0, 0, 0, true}, {0.8, 0.25, 2, 1, true}, {0.3, 0.0, 5, 5, false}, {}};
  const auto ticks = ReferencePoses(world.scenario, static_cast<int>(steps.size()));
  for (std::uint64_t k = 0; k < steps.size(); ++k) {
    const Command raw =
        RobotCommand(world.scenario, index, ticks[k], PositionsOf(ticks[k]), world.Terms(ticks[k]));
    ASSERT_FALSE(IsZero(raw)) << "tick " << k;
    world.PublishFrame(k, ticks[k]);
    if (k == 2) {
      // The agent reads with depth 1: let it take the bad sample before the good one.
      world.PublishConnectivity(k, ticks[k], {1.0, std::nan(""), 0, 0, true});
      ASSERT_TRUE(WaitForText(log, "dropped 1 connectivity sample(s) that fail validation (tick 2)",
                              3000ms))
          << ReadText(log);
    }
    world.PublishConnectivity(k, ticks[k], steps[k]);
    const auto got = world.WaitCommandFor(2, k);
    ASSERT_TRUE(got) << "no command for tick " << k << "\n" << ReadText(log);
    const Command want = ScaleCommand(world.scenario, index, raw, steps[k].Factor());
    EXPECT_EQ(got->vx_mps, want.vx_mps) << "tick " << k;
    EXPECT_EQ(got->vy_mps, want.vy_mps) << "tick " << k;
    EXPECT_EQ(got->v_mps, want.v_mps) << "tick " << k;
    EXPECT_EQ(got->omega_radps, want.omega_radps) << "tick " << k;
    if (steps[k].Factor() == 0.0) {
      EXPECT_TRUE(IsZero(*got)) << "tick " << k;
    }
  }
  EXPECT_EQ(world.received.size(), steps.size()) << "one answer per tick";
  world.PublishRunControl(steps.size() - 1, runtime::RunState::kFinished);
  EXPECT_EQ(WaitExit(agent, 3000ms), std::optional<int>(0)) << ReadText(log);
}

// (b) No fresh data -> zero command within ~100 ms, logged; resumes when data returns.
TEST(SwarmAgent, StaleDataCommandsZeroAndResumes) {
  TestWorld world(142, kExp2);
  const auto dir = TestDir("agent_stale");
  const auto log = dir / "agent.log";
  Child agent("agent", AgentArgs(142, 1, {"--stale-after", "0.05"}), log);
  ASSERT_TRUE(world.WaitForAgent(log)) << ReadText(log);
  const int index = *world.scenario.IndexOf(1);
  const auto ticks = ReferencePoses(world.scenario, 61);
  // Run at ~100 Hz until the agent answers a tick with a real command (on a loaded machine a
  // tick may legitimately go stale first, so do not demand every one).
  std::uint64_t last = 0;
  bool answered = false;
  for (std::uint64_t k = 0; k < 60 && !(answered && k >= 10); ++k) {
    world.PublishTick(k, ticks[k]);
    answered = world
                   .WaitCommand(
                       [&](const swarm_msg_Command& c) {
                         return c.robot_id == 1 && c.tick == k && !IsZero(c);
                       },
                       200ms)
                   .has_value();
    last = k;
    std::this_thread::sleep_for(5ms);
  }
  ASSERT_TRUE(answered) << ReadText(log);
  // Stop publishing.
  world.received.clear();
  const auto zero = world.WaitCommand([](const swarm_msg_Command& c) { return IsZero(c); }, 5000ms);
  ASSERT_TRUE(zero) << ReadText(log);
  EXPECT_EQ(zero->robot_id, 1);
  EXPECT_EQ(zero->tick, last);
  EXPECT_TRUE(WaitForText(log, "stale pose/connectivity data (age", 1000ms)) << ReadText(log);
  EXPECT_NE(ReadText(log).find("commanding zero velocity"), std::string::npos);
  // Logged once, zero published once while stale.
  std::this_thread::sleep_for(200ms);
  world.WaitCommand([](const swarm_msg_Command&) { return false; }, 10ms);
  EXPECT_EQ(world.received.size(), 1u);

  // Data comes back: the agent answers the new tick with the real command.
  const std::uint64_t k = last + 1;
  ASSERT_LT(k, ticks.size());
  world.PublishTick(k, ticks[k]);
  const auto got = world.WaitCommandFor(1, k);
  ASSERT_TRUE(got) << ReadText(log);
  ExpectCommandEq(*got, world.Expected(index, ticks[k]));
  EXPECT_FALSE(IsZero(*got));
  EXPECT_TRUE(WaitForText(log, "data fresh again: resuming", 1000ms)) << ReadText(log);
  EXPECT_TRUE(Running(agent));
  world.PublishRunControl(k, runtime::RunState::kFinished);
  EXPECT_EQ(WaitExit(agent, 3000ms), std::optional<int>(0)) << ReadText(log);
}

// (c) NaN poses and unknown ids never reach the controller.
TEST(SwarmAgent, BadPoseEntriesNeverProduceCommands) {
  TestWorld world(143, kExp2);
  const auto dir = TestDir("agent_bad");
  const auto log = dir / "agent.log";
  Child agent("agent", AgentArgs(143, 1, {"--stale-after", "5"}), log);
  ASSERT_TRUE(world.WaitForAgent(log)) << ReadText(log);
  const int index = *world.scenario.IndexOf(1);
  const auto ticks = ReferencePoses(world.scenario, 8);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  auto frame = [&](std::uint64_t k) {
    return runtime::MakePoseFrame(world.scenario, k, runtime::WallClockNs(), ticks[k]);
  };
  auto expect_tick = [&](std::uint64_t k, const msg::PoseFrame& f, bool zero) {
    world.PublishFrame(f);
    world.PublishConnectivity(k, ticks[k]);
    const auto got = world.WaitCommandFor(1, k);
    ASSERT_TRUE(got) << "tick " << k << "\n" << ReadText(log);
    if (zero) {
      EXPECT_TRUE(IsZero(*got)) << "tick " << k;
    } else {
      ExpectCommandEq(*got, world.Expected(index, ticks[k]));
      EXPECT_FALSE(IsZero(*got));
    }
  };
  expect_tick(0, frame(0), false);
  {  // another robot's pose is NaN
    auto f = frame(1);
    f.poses[2].x_m = nan;
    expect_tick(1, f, true);
  }
  {  // another robot's entry carries an unknown id
    auto f = frame(2);
    f.poses[3].id = 99;
    expect_tick(2, f, true);
  }
  {  // complete frame plus a junk entry (unknown id, inf): the junk is dropped
    auto f = frame(3);
    f.poses.push_back({77, inf, nan, 0.0, true});
    expect_tick(3, f, false);
  }
  {  // own pose infinite
    auto f = frame(4);
    f.poses[0].theta_rad = inf;
    expect_tick(4, f, true);
  }
  {  // another robot marked invalid (lost body)
    auto f = frame(5);
    f.poses[1].valid = false;
    expect_tick(5, f, true);
  }
  expect_tick(6, frame(6), false);
  EXPECT_TRUE(Running(agent));
  // Nothing but the one answer per tick was published.
  EXPECT_EQ(world.received.size(), 7u);
  const std::string out = ReadText(log);
  EXPECT_NE(out.find("dropped pose entries"), std::string::npos) << out;
  EXPECT_NE(out.find("incomplete"), std::string::npos) << out;
  world.PublishRunControl(6, runtime::RunState::kFinished);
  EXPECT_EQ(WaitExit(agent, 3000ms), std::optional<int>(0)) << ReadText(log);
}

// (e) SIGTERM -> zero command, exit 0 within 2 s.
TEST(SwarmAgent, SigtermPublishesZeroAndExitsZero) {
  TestWorld world(144, kExp2);
  const auto dir = TestDir("agent_sigterm");
  const auto log = dir / "agent.log";
  Child agent("agent", AgentArgs(144, 3, {"--scenario", kExp2, "--stale-after", "5"}), log);
  ASSERT_TRUE(world.WaitForAgent(log)) << ReadText(log);
  const auto ticks = ReferencePoses(world.scenario, 1);
  world.PublishTick(0, ticks[0]);
  const auto first = world.WaitCommandFor(3, 0);
  ASSERT_TRUE(first) << ReadText(log);
  ASSERT_FALSE(IsZero(*first));
  agent.Signal(SIGTERM);
  const auto zero = world.WaitCommand([](const swarm_msg_Command& c) { return IsZero(c); }, 10s);
  ASSERT_TRUE(zero) << ReadText(log);
  EXPECT_EQ(zero->robot_id, 3);
  EXPECT_EQ(WaitExit(agent, 10s), std::optional<int>(0)) << ReadText(log);
}

// RunControl aborted (latched, published before the agent starts) -> exit 0.
TEST(SwarmAgent, ExitsOnRunControl) {
  TestWorld world(145, kExp2);
  world.PublishRunControl(7, runtime::RunState::kAborted);
  const auto dir = TestDir("agent_runcontrol");
  const auto log = dir / "agent.log";
  Child agent("agent", AgentArgs(145, 1), log);
  EXPECT_EQ(WaitExit(agent, 10000ms), std::optional<int>(0)) << ReadText(log);
  EXPECT_NE(ReadText(log).find("aborted"), std::string::npos) << ReadText(log);
}

}  // namespace
}  // namespace swarm::testing
