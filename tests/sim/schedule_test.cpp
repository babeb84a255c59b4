// A scheduled change of formation (scenarios/experiment2_reform.yaml) in the reference runner:
// experiment 2 reaches its square, the update at t = 25 s switches goals and alpha_bar, the
// robots reach the new square, and connectivity and avoidance hold at every tick. The lockstep
// processes write the same log.csv byte for byte (tests/integration/lockstep_test.cpp).

#include <gtest/gtest.h>

#include <cmath>

#include "support/scenario_runs.hpp"

namespace swarm::sim {
namespace {

double MaxGoalError(const TickRecord& r, const std::vector<Eigen::Vector2d>& goals) {
  double worst = 0.0;
  for (std::size_t k = 0; k < goals.size(); ++k) {
    worst = std::max(worst, (Eigen::Vector2d(r.poses[k].x_m, r.poses[k].y_m) - goals[k]).norm());
  }
  return worst;
}

TEST(Schedule, Experiment2ReachesItsSquareThenTheScheduledOne) {
  const Scenario s = testing::Shipped("experiment2_reform");
  ASSERT_EQ(s.schedule.size(), 1u);
  const ScheduledUpdate& u = s.schedule[0];
  ASSERT_EQ(u.tick, 2500);
  ASSERT_EQ(u.goals.size(), 4u);
  std::vector<Eigen::Vector2d> before, after;
  for (const RobotSpec& r : s.robots) before.push_back(*r.goal_m);
  after = before;
  for (const auto& [k, g] : u.goals) after[static_cast<std::size_t>(k)] = g;

  const testing::Run run = testing::RunAll(s);
  ASSERT_EQ(run.records.size(), static_cast<std::size_t>(s.TickCount() + 1));
  for (const TickRecord& r : run.records) {
    ASSERT_GT(r.lambda2, 0.0) << "tick " << r.tick;
    ASSERT_TRUE(std::isfinite(r.log_det_m)) << "D = 0 at tick " << r.tick;
    ASSERT_GT(r.min_pair_distance_m, s.controller.avoidance.r_m) << "tick " << r.tick;
  }
  // The first square, reached before the update (and not yet left at its tick).
  EXPECT_LT(MaxGoalError(run.records[2499], before), 1e-6);
  EXPECT_LT(MaxGoalError(run.records[2500], before), 1e-6);
  // The new one, reached exactly (its D is above the new alpha_bar: Remark 1).
  EXPECT_GT(MaxGoalError(run.records[2600], after), 0.01);
  EXPECT_LT(MaxGoalError(run.records.back(), after), 1e-9);
  EXPECT_LT(*run.summary.max_final_goal_error_m, 1e-9);  // against the new goals
  EXPECT_EQ(run.summary.collisions, 0);
  EXPECT_EQ(run.summary.disconnected_ticks, 0);
  ASSERT_EQ(run.summary.updates.size(), 1u);
  EXPECT_EQ(run.summary.updates[0].tick, 2500);
  EXPECT_EQ(run.summary.updates[0].goals, 4);
  EXPECT_TRUE(run.summary.updates[0].gains);
  RecordProperty("min_lambda2", std::to_string(run.summary.min_lambda2));
  RecordProperty("min_det_m", std::to_string(run.summary.min_det_m));
}

TEST(Schedule, NothingChangesBeforeTheUpdatesTick) {
  // experiment2_reform is experiment 2 plus a schedule: the same ticks, bit for bit, up to it.
  const testing::Run plain = testing::RunAll(testing::Shipped("experiment2"));
  const testing::Run scheduled = testing::RunAll(testing::Shipped("experiment2_reform"));
  for (std::size_t t = 0; t <= 2500; ++t) {
    for (std::size_t k = 0; k < 4; ++k) {
      ASSERT_EQ(plain.records[t].poses[k].x_m, scheduled.records[t].poses[k].x_m) << t;
      ASSERT_EQ(plain.records[t].poses[k].theta_rad, scheduled.records[t].poses[k].theta_rad) << t;
    }
  }
  // From the update's tick on the commands differ (the poses one tick later).
  EXPECT_NE(plain.records[2501].poses[0].x_m, scheduled.records[2501].poses[0].x_m);
}

}  // namespace
}  // namespace swarm::sim
