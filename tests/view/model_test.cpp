// What swarm view shows (view/model.hpp, messages.hpp), without DDS: wire checks on the way in,
// invalid and stale robots, edges and transition edges, the achieved rate, a new run on the same
// domain, and every channel's message is JSON that names what it shows.
#include "swarm/view/model.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>

#include "swarm/core/bump.hpp"
#include "swarm/scenario/load.hpp"
#include "swarm/view/messages.hpp"

namespace swarm::view {
namespace {

using nlohmann::json;

/// Three single integrators on a line: 1 and 2 within rho1, 2 and 3 in transition; 3 scripted.
const std::string kLineYaml = R"(name: line
model: single_integrator
controller: bounded
parameters: {kc: 1.0, kf: 1.0, ka: 0.1, alpha: 0.0, alpha_bar: 1.0, rho1: 0.7, rho2: 2.3, R: 0.7, r: 0.4}
rate: 100
duration: 10
robots:
  - {id: 1, start: [0.0, 0.0, 0.0], goal: [1.0, 1.0]}
  - {id: 2, start: [0.5, 0.0, 0.0], goal: [2.0, 1.0]}
  - {id: 5, start: [2.0, 0.0, 0.0], motion: {v: 0.0, omega: 0.0}}
)";

Scenario Line() { return LoadScenarioText(kLineYaml, "line"); }

msg::PoseFrame Frame(std::uint64_t tick, std::vector<swarm_msg_RobotPose> poses) {
  return msg::PoseFrame{tick, static_cast<std::int64_t>(tick) * 10'000'000, std::move(poses)};
}

std::vector<swarm_msg_RobotPose> Start() {
  return {{1, 0.0, 0.0, 0.0, true}, {2, 0.5, 0.0, 0.0, true}, {5, 2.0, 0.0, 0.0, true}};
}

constexpr std::int64_t kMs = 1'000'000;

TEST(ViewModel, InvalidAndMissingRobotsAreMarkedAndBadEntriesCounted) {
  const Scenario s = Line();
  ViewModel m(s);
  auto poses = Start();
  poses[1].valid = false;
  poses[2].x_m = std::numeric_limits<double>::quiet_NaN();
  poses.push_back({99, 1.0, 1.0, 0.0, true});  // not a robot of the scenario
  m.OnPoseFrame(Frame(0, poses), 0);
  EXPECT_FALSE(m.robots()[0].invalid);
  EXPECT_TRUE(m.robots()[1].invalid);
  EXPECT_TRUE(m.robots()[2].invalid);
  EXPECT_EQ(m.robots()[2].pose.x_m, 2.0) << "an invalid robot keeps its last pose";
  EXPECT_EQ(m.Status(0).dropped_entries, 2u);
  m.OnPoseFrame(Frame(1, {{1, 0.1, 0.0, 0.0, true}}), 10 * kMs);
  EXPECT_TRUE(m.robots()[1].invalid) << "missing from the frame";
  EXPECT_EQ(m.robots()[0].pose.x_m, 0.1);
}

TEST(ViewModel, RobotsWithoutRecentCommandsAreStaleScriptedNever) {
  const Scenario s = Line();
  ViewModel m(s, 0.5);  // 50 ticks at 100 Hz
  m.OnCommand(swarm_msg_Command{1, 0, 0.3, 0.4, 0.0, 0.0});
  m.OnCommand(swarm_msg_Command{2, 0, 0.1, 0.0, 0.0, 0.0});
  m.OnPoseFrame(Frame(10, Start()), 0);
  EXPECT_FALSE(m.robots()[0].stale);
  EXPECT_DOUBLE_EQ(m.robots()[0].v_mps, 0.5) << "|(0.3, 0.4)|, as log.csv logs it";
  m.OnCommand(swarm_msg_Command{2, 45, 0.1, 0.0, 0.0, 0.0});
  m.OnPoseFrame(Frame(60, Start()), 10 * kMs);
  EXPECT_TRUE(m.robots()[0].stale);
  EXPECT_FALSE(m.robots()[1].stale);
  EXPECT_FALSE(m.robots()[2].stale) << "scripted robots get no commands";
  m.OnCommand(swarm_msg_Command{1, 60, std::numeric_limits<double>::infinity(), 0, 0, 0});
  EXPECT_TRUE(m.robots()[0].stale) << "a non-finite command is dropped";
  m.OnCommand(swarm_msg_Command{7, 60, 0, 0, 0, 0});
  EXPECT_EQ(m.Status(0).dropped_entries, 2u);
}

TEST(ViewModel, EdgesCarryWeightsAndTransitionFlags) {
  const Scenario s = Line();
  ViewModel m(s);
  m.OnPoseFrame(Frame(0, Start()), 0);
  const std::vector<EdgeState> e = m.Edges();
  ASSERT_EQ(e.size(), 3u);  // 1-2 at 0.5, 1-5 at 2.0, 2-5 at 1.5: all below rho2 = 2.3
  for (const EdgeState& edge : e) {
    EXPECT_EQ(edge.transition, InTransition(edge.distance_m, s.controller.bump));
    EXPECT_DOUBLE_EQ(edge.weight, EdgeWeight(edge.distance_m, s.controller.bump));
    EXPECT_GT(edge.weight, 0.0);
  }
  EXPECT_FALSE(e[0].transition);
  EXPECT_EQ(e[0].weight, 1.0);
  EXPECT_TRUE(e[2].transition);
  EXPECT_DOUBLE_EQ(m.metrics().min_pair_distance_m, 0.5);
}

TEST(ViewModel, RateIsTicksPerSecondAndANewRunStartsOver) {
  const Scenario s = Line();
  ViewModel m(s);
  for (std::uint64_t k = 0; k <= 100; ++k)
    m.OnPoseFrame(Frame(k, Start()), static_cast<std::int64_t>(k) * 5 * kMs);
  EXPECT_NEAR(m.Status(500 * kMs).rate_hz, 200.0, 1e-9);
  EXPECT_EQ(m.Status(500 * kMs).state, "running");
  m.OnRunControl(swarm_msg_RunControl{100, 1});
  EXPECT_EQ(m.Status(500 * kMs).state, "finished");
  EXPECT_TRUE(m.ended());
  m.OnPoseFrame(Frame(0, Start()), 600 * kMs);
  EXPECT_EQ(m.Status(600 * kMs).state, "running") << "ticks went back: a new run";
  EXPECT_EQ(m.tick(), 0u);
}

TEST(ViewMessages, RobotStateWaitsForTheFirstFrameRunAndScenarioDoNot) {
  const Scenario s = Line();
  ViewModel m(s);
  // A command of tick 0 can arrive before frame 0: it changes the model, but no channel may
  // show robot poses of a tick no frame has reported.
  m.OnCommand(swarm_msg_Command{1, 0, 0.1, 0.0, 0.0, 0.0});
  ASSERT_TRUE(m.TakeChanged());
  for (std::size_t c = 0; c < kChannelCount; ++c) {
    const auto channel = static_cast<Channel>(c);
    EXPECT_EQ(ChannelReady(channel, m), channel == kRunChannel || channel == kScenarioChannel)
        << ViewChannels()[c].topic;
  }
  m.OnPoseFrame(Frame(0, Start()), 0);
  for (std::size_t c = 0; c < kChannelCount; ++c) {
    EXPECT_TRUE(ChannelReady(static_cast<Channel>(c), m)) << ViewChannels()[c].topic;
  }
  EXPECT_FALSE(m.robots()[0].invalid);
}

TEST(ViewMessages, EveryChannelIsJsonOfTheModel) {
  const Scenario s = Line();
  ViewModel m(s);
  m.OnPoseFrame(Frame(3, Start()), 0);
  m.OnCommand(swarm_msg_Command{1, 3, 0.1, 0.0, 0.0, 0.0});
  const std::vector<ChannelSpec> channels = ViewChannels();
  ASSERT_EQ(channels.size(), kChannelCount);
  for (std::size_t c = 0; c < kChannelCount; ++c) {
    const json schema = json::parse(channels[c].schema);
    EXPECT_EQ(schema["type"], "object") << channels[c].topic;
    EXPECT_EQ(schema["title"], channels[c].schema_name);
    const json msg = json::parse(ChannelMessage(static_cast<Channel>(c), m, 1'500'000'000, 0));
    EXPECT_TRUE(msg.is_object()) << channels[c].topic;
    for (const auto& [key, value] : msg.items()) {
      EXPECT_TRUE(schema["properties"].contains(key)) << channels[c].topic << " ." << key;
    }
  }
  const json scene = json::parse(ChannelMessage(kSceneChannel, m, 1'500'000'000, 0));
  ASSERT_EQ(scene["entities"].size(), 3u);
  EXPECT_EQ(scene["entities"][0]["id"], "robots");
  EXPECT_EQ(scene["entities"][0]["arrows"].size(), 3u);
  EXPECT_EQ(scene["entities"][0]["timestamp"]["sec"], 1);
  EXPECT_EQ(scene["entities"][0]["timestamp"]["nsec"], 500'000'000);
  EXPECT_EQ(scene["entities"][1]["spheres"].size(), 2u) << "two robots have goals";
  const json frame = json::parse(ChannelMessage(kFrameChannel, m, 0, 0));
  EXPECT_EQ(frame["tick"], 3);
  EXPECT_EQ(frame["robots"].size(), 3u);
  EXPECT_EQ(frame["robots"][2][3], 4) << "robot 5 is scripted";
  EXPECT_EQ(frame["edges"].size(), 3u);
  const json scenario = json::parse(ChannelMessage(kScenarioChannel, m, 0, 0));
  EXPECT_EQ(scenario["parameters"]["rho2_m"], 2.3);
  EXPECT_TRUE(scenario["robots"][2]["goal_m"].is_null());
  const json robots = json::parse(ChannelMessage(kRobotsChannel, m, 0, 0));
  EXPECT_EQ(robots["robots"][0]["v_mps"], 0.1);
}

}  // namespace
}  // namespace swarm::view

namespace swarm::view {
namespace {

TEST(ViewModel, ShowsAScheduledUpdatesGoalsFromItsTickOn) {
  const Scenario s = LoadScenarioText(
      kLineYaml + "schedule:\n  - {tick: 50, goals: [{id: 2, goal: [8.0, -3.0]}]}\n", "line");
  ViewModel m(s);
  // The arena holds the scheduled goal from the start.
  EXPECT_GE(m.arena().max_x_m, 8.0);
  EXPECT_LE(m.arena().min_y_m, -3.0);
  m.OnPoseFrame(Frame(49, Start()), 0);
  EXPECT_EQ(*m.robots()[1].goal_m, Eigen::Vector2d(2.0, 1.0));
  m.OnPoseFrame(Frame(50, Start()), 10 * kMs);
  EXPECT_EQ(*m.robots()[1].goal_m, Eigen::Vector2d(8.0, -3.0));
  EXPECT_EQ(*m.robots()[0].goal_m, Eigen::Vector2d(1.0, 1.0));
  EXPECT_FALSE(m.robots()[2].goal_m);
  // The scene's goal spheres are the new goals.
  const std::string scene = json::parse(ChannelMessage(kSceneChannel, m, 0, 0)).dump();
  EXPECT_NE(scene.find(R"("position":{"x":8,"y":-3,"z":0})"), std::string::npos) << scene;
  // A new run on the domain (ticks back to 0) starts from the scenario's goals again.
  m.OnPoseFrame(Frame(0, Start()), 20 * kMs);
  EXPECT_EQ(*m.robots()[1].goal_m, Eigen::Vector2d(2.0, 1.0));
}

TEST(ViewModel, ShowsALiveUpdatesGoalsFromItsTickOnAndMakesRoomForThem) {
  const Scenario s = Line();
  ViewModel m(s);
  EXPECT_LT(m.arena().max_x_m, 9.0);
  ScheduledUpdate u;
  u.tick = 30;
  u.sequence = 1;
  u.goals = {{1, Eigen::Vector2d(9.0, -4.0)}};
  m.live().Add(u);  // as the view's UpdateFollower adds what swarm/update brings
  m.OnPoseFrame(Frame(29, Start()), 0);
  EXPECT_EQ(*m.robots()[1].goal_m, Eigen::Vector2d(2.0, 1.0));
  m.OnPoseFrame(Frame(30, Start()), 10 * kMs);
  EXPECT_EQ(*m.robots()[1].goal_m, Eigen::Vector2d(9.0, -4.0));
  EXPECT_GE(m.arena().max_x_m, 9.0);
  EXPECT_LE(m.arena().min_y_m, -4.0);
}

}  // namespace
}  // namespace swarm::view
