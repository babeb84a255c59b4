// Tests for swarm/core/scenario.hpp: the run model's helpers and one world tick.

#include "swarm/core/scenario.hpp"

#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <vector>

namespace swarm {
namespace {

constexpr double kPi = std::numbers::pi;

Scenario ThreeRobots(RobotModel model) {
  Scenario s;
  s.name = "three";
  s.model = model;
  s.robots = {
      RobotSpec{7, Pose2{0.0, 0.0, 0.0}, Eigen::Vector2d(1.0, 0.0), std::nullopt},
      RobotSpec{3, Pose2{1.5, 0.0, kPi / 2.0}, std::nullopt, std::nullopt},
      RobotSpec{12, Pose2{0.75, 1.2, kPi / 3.0}, std::nullopt, ScriptedMotion{0.3, 0.25}},
  };
  s.controller.bump = {0.7, 2.3};
  s.controller.connectivity = {0.0, 1.0};
  s.controller.avoidance = {0.7, 0.4};
  s.controller.gains = {1.0, 1.0, 0.1};
  return s;
}

TEST(Scenario, TickCountAndSubsteps) {
  Scenario s;
  s.tick_rate_hz = 100.0;
  s.integration_step_s = 0.01;
  s.duration_s = 10.0;
  EXPECT_DOUBLE_EQ(s.TickPeriod(), 0.01);
  EXPECT_EQ(s.TickCount(), 1000);
  EXPECT_EQ(s.SubstepsPerTick(), 1);
  s.integration_step_s = 0.001;
  EXPECT_EQ(s.SubstepsPerTick(), 10);
  s.integration_step_s = 0.0025;
  EXPECT_EQ(s.SubstepsPerTick(), 4);
  s.tick_rate_hz = 30.0;
  s.duration_s = 0.1;  // 3 ticks, not 2.9999...
  EXPECT_EQ(s.TickCount(), 3);
  s.tick_rate_hz = 100.0;
  s.duration_s = 0.29;  // 28.999999999999996 rounds to 29
  EXPECT_EQ(s.TickCount(), 29);
  s.duration_s = 0.0;
  EXPECT_EQ(s.TickCount(), 0);
}

TEST(Scenario, IndexOf) {
  const Scenario s = ThreeRobots(RobotModel::kSingleIntegrator);
  EXPECT_EQ(s.IndexOf(7), 0);
  EXPECT_EQ(s.IndexOf(3), 1);
  EXPECT_EQ(s.IndexOf(12), 2);
  EXPECT_EQ(s.IndexOf(0), std::nullopt);
  EXPECT_EQ(s.IndexOf(-1), std::nullopt);
  EXPECT_EQ(Scenario{}.IndexOf(0), std::nullopt);
}

TEST(Scenario, PositionsOfAndInitialState) {
  const Scenario s = ThreeRobots(RobotModel::kUnicycle);
  const SwarmState st = InitialState(s);
  EXPECT_EQ(st.tick, 0);
  ASSERT_EQ(st.poses.size(), 3u);
  for (std::size_t k = 0; k < 3; ++k) {
    EXPECT_EQ(st.poses[k].x_m, s.robots[k].start.x_m);
    EXPECT_EQ(st.poses[k].y_m, s.robots[k].start.y_m);
    EXPECT_EQ(st.poses[k].theta_rad, s.robots[k].start.theta_rad);
  }
  const Positions x = PositionsOf(st.poses);
  ASSERT_EQ(x.cols(), 3);
  EXPECT_EQ(x.col(1), Eigen::Vector2d(1.5, 0.0));
  EXPECT_EQ(x.col(2), Eigen::Vector2d(0.75, 1.2));
  EXPECT_EQ(PositionsOf({}).cols(), 0);
}

TEST(Scenario, ScriptedRobotCommands) {
  for (RobotModel model : {RobotModel::kUnicycle, RobotModel::kSingleIntegrator}) {
    const Scenario s = ThreeRobots(model);
    SwarmState st = InitialState(s);
    // Move the scripted robot off its start heading: a single integrator still uses the start.
    st.poses[2].theta_rad = 0.0;
    const Positions x = PositionsOf(st.poses);
    const ConnectivityTerms terms = ComputeConnectivityTerms(x, s.controller);
    const Command c = RobotCommand(s, 2, st.poses, x, terms);
    if (model == RobotModel::kUnicycle) {
      EXPECT_EQ(c.v_mps, 0.3);
      EXPECT_EQ(c.omega_radps, 0.25);
      EXPECT_EQ(c.vx_mps, 0.0);
      EXPECT_EQ(c.vy_mps, 0.0);
    } else {
      EXPECT_NEAR(c.vx_mps, 0.3 * std::cos(kPi / 3.0), 1e-15);
      EXPECT_NEAR(c.vy_mps, 0.3 * std::sin(kPi / 3.0), 1e-15);
      EXPECT_EQ(c.v_mps, 0.0);
      EXPECT_EQ(c.omega_radps, 0.0);
    }
  }
}

TEST(Scenario, ControlledRobotCommandsFollowTheController) {
  for (RobotModel model : {RobotModel::kUnicycle, RobotModel::kSingleIntegrator}) {
    const Scenario s = ThreeRobots(model);
    const SwarmState st = InitialState(s);
    const Positions x = PositionsOf(st.poses);
    const ConnectivityTerms terms = ComputeConnectivityTerms(x, s.controller);
    for (int k : {0, 1}) {
      const Eigen::Vector2d grad = PotentialGradient(k, x, s.robots[k].goal_m, s.controller, terms);
      const Command c = RobotCommand(s, k, st.poses, x, terms);
      const Command expected = model == RobotModel::kUnicycle
                                   ? UnicycleCommand(grad, st.poses[k].theta_rad, s.unicycle)
                                   : SingleIntegratorCommand(grad);
      EXPECT_EQ(c.vx_mps, expected.vx_mps);
      EXPECT_EQ(c.vy_mps, expected.vy_mps);
      EXPECT_EQ(c.v_mps, expected.v_mps);
      EXPECT_EQ(c.omega_radps, expected.omega_radps);
    }
  }
}

TEST(Scenario, RobotCommandFromALocalIndexIsTheSame) {
  for (RobotModel model : {RobotModel::kUnicycle, RobotModel::kSingleIntegrator}) {
    Scenario s = ThreeRobots(model);
    s.controller.law = ConnectivityLaw::kLambda2Max;  // every term active
    s.controller.gains.ka = 1.0;
    s.robots[1].start = {0.9, 0.3, 0.2};  // within R of robot 0
    const SwarmState st = InitialState(s);
    const Positions x = PositionsOf(st.poses);
    const ConnectivityTerms terms = ComputeConnectivityTerms(x, s.controller);
    const LocalIndex index = BuildLocalIndex(x, s.controller, terms);
    for (int k = 0; k < 3; ++k) {
      const Command want = RobotCommand(s, k, st.poses, x, terms);
      const Command got = RobotCommand(s, k, st.poses, x, terms, index);
      EXPECT_EQ(got.vx_mps, want.vx_mps);
      EXPECT_EQ(got.vy_mps, want.vy_mps);
      EXPECT_EQ(got.v_mps, want.v_mps);
      EXPECT_EQ(got.omega_radps, want.omega_radps);
      EXPECT_NE(std::hypot(want.vx_mps + want.v_mps, want.vy_mps + want.omega_radps), 0.0);
    }
  }
}

// A grid of robots 1 m apart with goals, at and above the sparse path's size (and one robot
// sent to infinity, as a diverged run's): RobotCommands is RobotCommand for each, bit for bit.
TEST(Scenario, RobotCommandsOfTheWholeSwarmAreEachRobotsCommand) {
  for (RobotModel model : {RobotModel::kUnicycle, RobotModel::kSingleIntegrator}) {
    for (const int n : {int(kSparseGraphMinRobots) - 1, int(kSparseGraphMinRobots), 100}) {
      Scenario s = ThreeRobots(model);
      s.controller.law = ConnectivityLaw::kLambda2Max;
      s.robots.clear();
      for (int k = 0; k < n; ++k) {
        const double x = k % 10;
        const double y = k / 10;
        s.robots.push_back(RobotSpec{k + 1, Pose2{x, y, 0.1 * k},
                                     Eigen::Vector2d(1.1 * x + 0.2, 1.1 * y), std::nullopt});
      }
      SwarmState st = InitialState(s);
      for (const bool diverged : {false, true}) {
        if (diverged) st.poses[3].x_m = std::numeric_limits<double>::infinity();
        const Positions x = PositionsOf(st.poses);
        const ConnectivityTerms terms = ComputeConnectivityTerms(x, s.controller);
        const std::vector<Command> all = RobotCommands(s, st.poses, x, terms);
        ASSERT_EQ(all.size(), st.poses.size());
        for (int k = 0; k < n; ++k) {
          const Command want = RobotCommand(s, k, st.poses, x, terms);
          // Bit for bit, NaN included (a diverged run's commands).
          EXPECT_EQ(std::bit_cast<std::uint64_t>(all[k].vx_mps),
                    std::bit_cast<std::uint64_t>(want.vx_mps));
          EXPECT_EQ(std::bit_cast<std::uint64_t>(all[k].vy_mps),
                    std::bit_cast<std::uint64_t>(want.vy_mps));
          EXPECT_EQ(std::bit_cast<std::uint64_t>(all[k].v_mps),
                    std::bit_cast<std::uint64_t>(want.v_mps));
          EXPECT_EQ(std::bit_cast<std::uint64_t>(all[k].omega_radps),
                    std::bit_cast<std::uint64_t>(want.omega_radps));
        }
      }
    }
  }
}

TEST(Scenario, StepWorldAdvancesTickAndAppliesLimits) {
  Scenario s = ThreeRobots(RobotModel::kSingleIntegrator);
  s.limits.v_max_mps = 0.5;
  s.limits.dead_zone_v_mps = 0.01;
  s.integration_step_s = 0.0025;  // 4 sub-steps
  SwarmState st = InitialState(s);
  std::vector<Command> cmds(3);
  cmds[0].vx_mps = 3.0;  // speed 5, clipped to 0.5 along the same direction: (0.3, 0.4)
  cmds[0].vy_mps = 4.0;
  cmds[1].vx_mps = 0.005;  // dead zone
  cmds[2].vx_mps = -0.2;
  const std::vector<Command> applied = StepWorld(s, cmds, st);
  EXPECT_EQ(st.tick, 1);
  ASSERT_EQ(applied.size(), 3u);
  EXPECT_NEAR(applied[0].vx_mps, 0.3, 1e-15);
  EXPECT_NEAR(applied[0].vy_mps, 0.4, 1e-15);
  EXPECT_EQ(applied[1].vx_mps, 0.0);
  EXPECT_EQ(applied[2].vx_mps, -0.2);
  EXPECT_NEAR(st.poses[0].x_m, 0.003, 1e-15);
  EXPECT_NEAR(st.poses[0].y_m, 0.004, 1e-15);
  EXPECT_EQ(st.poses[1].x_m, 1.5);
  EXPECT_NEAR(st.poses[2].x_m, 0.75 - 0.002, 1e-15);
  StepWorld(s, cmds, st);
  EXPECT_EQ(st.tick, 2);
  EXPECT_NEAR(st.poses[0].x_m, 0.006, 1e-15);
}

TEST(Scenario, StepWorldUnicycleCircle) {
  // The scripted robot of experiment 1 driven tick by tick for one full period.
  Scenario s = ThreeRobots(RobotModel::kUnicycle);
  s.limits.v_max_mps = 0.5;
  s.limits.omega_max_radps = 4.0;
  s.integration_step_s = 0.002;  // 5 sub-steps
  SwarmState st = InitialState(s);
  const double period = 2.0 * kPi / 0.25;
  const Pose2 start = st.poses[2];
  const Eigen::Vector2d centre(start.x_m - 1.2 * std::sin(start.theta_rad),
                               start.y_m + 1.2 * std::cos(start.theta_rad));
  std::vector<Command> cmds(3);
  const Positions x0 = PositionsOf(st.poses);
  cmds[2] = RobotCommand(s, 2, st.poses, x0, ComputeConnectivityTerms(x0, s.controller));
  cmds[1].omega_radps = 10.0;                                        // clipped to 4 rad/s
  const std::int64_t ticks = std::llround(period * s.tick_rate_hz);  // 2513 ticks ~ period
  double worst = 0.0;
  for (std::int64_t t = 0; t < ticks; ++t) {
    const std::vector<Command> applied = StepWorld(s, cmds, st);
    EXPECT_EQ(applied[1].omega_radps, 4.0);
    worst = std::max(
        worst, std::abs((Eigen::Vector2d(st.poses[2].x_m, st.poses[2].y_m) - centre).norm() - 1.2));
  }
  EXPECT_EQ(st.tick, ticks);
  EXPECT_LT(worst, 1e-11);
  // 2513 ticks is 25.13 s against a period of 25.1327 s: 2.7 mm of arc short of the start.
  const double missing = (period - ticks * s.TickPeriod()) * 0.3;
  EXPECT_NEAR(std::hypot(st.poses[2].x_m - start.x_m, st.poses[2].y_m - start.y_m),
              std::abs(missing), 1e-6);
  EXPECT_EQ(st.poses[1].x_m, 1.5);  // turning on the spot
}

}  // namespace
}  // namespace swarm
