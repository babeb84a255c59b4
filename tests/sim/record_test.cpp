// SummaryBuilder's saturation, guard and chatter measures on hand-made tick records.

#include "swarm/sim/record.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>
#include <vector>

namespace swarm::sim {
namespace {

// Two controlled robots and a scripted one, 100 Hz for 0.99 s: 100 records, a tail of 10.
Scenario Three(RobotModel model) {
  Scenario s;
  s.name = "three";
  s.model = model;
  s.robots = {RobotSpec{1, Pose2{0.0, 0.0, 0.0}, Eigen::Vector2d(1.0, 0.0), std::nullopt},
              RobotSpec{2, Pose2{1.0, 0.0, 0.0}, Eigen::Vector2d(2.0, 0.0), std::nullopt},
              RobotSpec{3, Pose2{0.5, 1.0, 0.0}, std::nullopt, ScriptedMotion{0.3, 0.0}}};
  s.controller.bump = {0.7, 2.3};
  s.controller.avoidance = {0.7, 0.4};
  s.limits.v_max_mps = 0.5;
  s.limits.omega_max_radps = 4.0;
  s.duration_s = 0.99;
  return s;
}

TickRecord Row(const Scenario& s, std::int64_t tick, std::vector<Command> applied) {
  TickRecord r;
  r.tick = tick;
  r.t_s = static_cast<double>(tick) * s.TickPeriod();
  for (const RobotSpec& robot : s.robots) r.poses.push_back(robot.start);
  r.applied = std::move(applied);
  r.log_det_m = 0.0;
  r.lambda2 = 1.0;
  r.min_pair_distance_m = 1.0;
  return r;
}

Command SI(double vx, double vy) { return {vx, vy, 0.0, 0.0}; }

TEST(SummaryBuilder, ChatterAndSettledOverTheLastTenPercent) {
  const Scenario s = Three(RobotModel::kSingleIntegrator);
  ASSERT_EQ(s.TickCount() + 1, 100);
  for (std::int64_t last_fast : {89, 90}) {
    SummaryBuilder b(s);
    for (std::int64_t k = 0; k < 100; ++k) {
      // Robot 1 flips between +-0.5 m/s up to last_fast, then rests; robot 2 rests; the script
      // keeps driving at 0.3 m/s and does not count.
      const double v = k <= last_fast ? (k % 2 == 0 ? 0.5 : -0.5) : 0.0;
      b.Add(Row(s, k, {SI(v, 0.0), SI(0.0, 0.0), SI(0.3, 0.0)}));
    }
    const Summary sum = b.Finish();
    EXPECT_EQ(sum.limited_ticks, last_fast + 1);
    if (last_fast == 89) {
      // Tail = ticks 90..99, all at rest; tick 90's change from tick 89 is outside it.
      EXPECT_TRUE(sum.settled);
      EXPECT_EQ(sum.tail_max_speed_mps, 0.0);
      EXPECT_EQ(sum.chatter_mps, 0.0);
    } else {
      // Tick 90 moves at 0.5 m/s; tick 91's change of 0.5 (of robot 1; 0 of robot 2) is in.
      EXPECT_FALSE(sum.settled);
      EXPECT_EQ(sum.tail_max_speed_mps, 0.5);
      EXPECT_DOUBLE_EQ(sum.chatter_mps, 0.25 / 9.0);
    }
  }
}

TEST(SummaryBuilder, ADivergedRunHasNotSettled) {
  const Scenario s = Three(RobotModel::kSingleIntegrator);
  SummaryBuilder b(s);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (std::int64_t k = 0; k < 100; ++k) {
    b.Add(Row(s, k, {SI(k < 95 ? 0.0 : nan, 0.0), SI(0.0, 0.0), SI(0.3, 0.0)}));
  }
  EXPECT_FALSE(b.Finish().settled);
}

TEST(SummaryBuilder, UnicycleVelocityIsInTheWorldFrame) {
  const Scenario s = Three(RobotModel::kUnicycle);
  SummaryBuilder b(s);
  for (std::int64_t k = 0; k < 100; ++k) {
    TickRecord r =
        Row(s, k, {Command{0.0, 0.0, 1e-4, 3.0}, Command{}, Command{0.0, 0.0, 0.3, 0.0}});
    r.poses[0].theta_rad = k % 2 == 0 ? 0.0 : M_PI;  // v along +x, then along -x
    b.Add(r);
  }
  const Summary sum = b.Finish();
  EXPECT_TRUE(sum.settled) << "turning on the spot and 0.1 mm/s do not count";
  EXPECT_NEAR(sum.chatter_mps, 1e-4, 1e-12);  // |2e-4| for robot 1, 0 for robot 2
  EXPECT_EQ(sum.limited_ticks, 0);
}

TEST(SummaryBuilder, CountsTheStepFactor) {
  Scenario s = Three(RobotModel::kSingleIntegrator);
  s.saturation = SaturationMode::kCommon;
  s.guard = {true, 0.25, false};
  SummaryBuilder b(s);
  for (std::int64_t k = 0; k < 100; ++k) {
    TickRecord r = Row(s, k, {SI(0.0, 0.0), SI(0.0, 0.0), SI(0.0, 0.0)});
    if (k < 30) r.step.saturation = 0.5;
    if (k % 10 == 0) r.step = {0.5, 0.125, 3, 2, true};
    if (k == 50) r.step = {1.0, 0.0, 40, 40, false};
    b.Add(r);
  }
  const Summary sum = b.Finish();
  EXPECT_EQ(sum.saturated_ticks, 30 + 6);  // ticks 0-29 and 30, 40, 60, 70, 80, 90
  EXPECT_EQ(sum.guard_shortened_ticks, 10);
  EXPECT_EQ(sum.guard_connectivity_ticks, 10);
  EXPECT_EQ(sum.guard_shortenings, 9 * 3 + 40);
  EXPECT_EQ(sum.guard_infeasible_ticks, 1);
  EXPECT_EQ(sum.min_step_factor, 0.0);

  const nlohmann::json j = nlohmann::json::parse(SummaryJson(sum, s));
  EXPECT_EQ(j["saturation"], "common");
  EXPECT_EQ(j["guard"]["margin"], 0.25);
  EXPECT_EQ(j["guard"]["descent"], false);
  EXPECT_EQ(j["guard_shortenings"], sum.guard_shortenings);
  EXPECT_EQ(j["settled"], true);
  s.guard.enabled = false;
  EXPECT_TRUE(nlohmann::json::parse(SummaryJson(sum, s))["guard"].is_null());
}

TEST(GoalHull, LargestDistanceOfThePointsToTheHull) {
  const std::vector<Eigen::Vector2d> square{{0, 0}, {2, 0}, {2, 2}, {0, 2}, {1, 1}};
  EXPECT_EQ(MaxDistanceToConvexHull({}, square), 0.0);
  EXPECT_EQ(MaxDistanceToConvexHull({{1.0, 0.5}, {0.0, 2.0}}, square), 0.0);  // inside, on it
  EXPECT_NEAR(MaxDistanceToConvexHull({{1.0, 0.5}, {3.0, 1.0}, {-1.0, -1.0}}, square),
              std::sqrt(2.0), 1e-12);
  // A degenerate hull (a segment, a point): the distance to the points' outline.
  EXPECT_NEAR(MaxDistanceToConvexHull({{1.0, 1.0}}, {{0, 0}, {2, 0}}), 1.0, 1e-12);
  EXPECT_NEAR(MaxDistanceToConvexHull({{3.0, 4.0}}, {{0, 0}}), 5.0, 1e-12);
}

}  // namespace
}  // namespace swarm::sim
