// Tests for swarm/core/step_scale.hpp: common saturation, the per-robot application of the
// swarm-wide factor, and the discrete connectivity guard.

#include "swarm/core/step_scale.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <random>

#include "random_config.hpp"
#include "swarm/core/graph.hpp"
#include "swarm/core/scenario.hpp"

namespace swarm {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

Command SI(double vx, double vy) { return {vx, vy, 0.0, 0.0}; }
Command Uni(double v, double w) { return {0.0, 0.0, v, w}; }

// Robot k at (x_k, 0), heading 0, goal far along +-x: the pair is pulled apart.
Scenario Line(RobotModel model, std::vector<double> xs, std::vector<double> goals) {
  Scenario s;
  s.name = "line";
  s.model = model;
  for (std::size_t k = 0; k < xs.size(); ++k) {
    s.robots.push_back(RobotSpec{static_cast<int>(k), Pose2{xs[k], 0.0, 0.0},
                                 Eigen::Vector2d(goals[k], 0.0), std::nullopt});
  }
  s.controller.bump = {0.7, 2.3};
  s.controller.connectivity = {0.0, 1.0};
  s.controller.avoidance = {0.7, 0.4};
  s.controller.gains = {1.0, 1.0, 0.1};
  s.limits.v_max_mps = 0.5;
  s.limits.omega_max_radps = 4.0;
  s.tick_rate_hz = 100.0;
  s.integration_step_s = 0.01;
  return s;
}

double LogDetOf(const Scenario& s, const std::vector<Pose2>& poses) {
  return LogDetM(Laplacian(PositionsOf(poses), s.controller.bump));
}

TEST(CommonSaturation, FastestControlledRobotSetsTheFactor) {
  Scenario s = Line(RobotModel::kSingleIntegrator, {0.0, 1.0, 2.0}, {0.0, 0.0, 0.0});
  EXPECT_EQ(CommonSaturation(s, {SI(0.1, 0.0), SI(0.3, -0.4), SI(0.0, 0.2)}), 1.0);
  EXPECT_DOUBLE_EQ(CommonSaturation(s, {SI(0.1, 0.0), SI(3.0, -4.0), SI(0.0, 2.0)}), 0.1);
  EXPECT_EQ(CommonSaturation(s, {SI(0.1, 0.0), SI(kInf, 0.0), SI(0.0, 2.0)}), 0.0);
  s.robots[1].script = ScriptedMotion{5.0, 0.0};  // scripted robots neither count nor scale
  EXPECT_DOUBLE_EQ(CommonSaturation(s, {SI(0.1, 0.0), SI(3.0, -4.0), SI(0.0, 2.0)}), 0.25);
  s.limits = ActuatorLimits{};  // no limits: nothing to fit
  EXPECT_EQ(CommonSaturation(s, {SI(1e9, 0.0), SI(3.0, -4.0), SI(0.0, 2.0)}), 1.0);
}

TEST(CommonSaturation, UnicycleFitsSpeedAndTurnRate) {
  const Scenario s = Line(RobotModel::kUnicycle, {0.0, 1.0}, {0.0, 0.0});
  EXPECT_EQ(CommonSaturation(s, {Uni(0.5, -4.0), Uni(-0.2, 1.0)}), 1.0);
  EXPECT_DOUBLE_EQ(CommonSaturation(s, {Uni(-1.0, 0.0), Uni(0.2, 1.0)}), 0.5);
  EXPECT_DOUBLE_EQ(CommonSaturation(s, {Uni(0.1, -16.0), Uni(0.6, 1.0)}), 0.25);
}

TEST(ScaleCommand, FactorOneIsTheRawCommandBitForBit) {
  const Scenario s = Line(RobotModel::kSingleIntegrator, {0.0, 1.0}, {0.0, 0.0});
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-10.0, 10.0);
  for (int t = 0; t < 100; ++t) {
    const Command raw{u(rng), u(rng), u(rng), u(rng)};
    const Command out = ScaleCommand(s, 0, raw, 1.0);
    EXPECT_EQ(out.vx_mps, raw.vx_mps);
    EXPECT_EQ(out.vy_mps, raw.vy_mps);
    EXPECT_EQ(out.v_mps, raw.v_mps);
    EXPECT_EQ(out.omega_radps, raw.omega_radps);
  }
}

TEST(ScaleCommand, ScalesControlledRobotsKeepsScriptsAndInfinities) {
  Scenario s = Line(RobotModel::kUnicycle, {0.0, 1.0}, {0.0, 0.0});
  const Command c = ScaleCommand(s, 0, Uni(0.4, -2.0), 0.25);
  EXPECT_EQ(c.v_mps, 0.1);
  EXPECT_EQ(c.omega_radps, -0.5);
  const Command inf = ScaleCommand(s, 0, SI(kInf, 2.0), 0.5);
  EXPECT_EQ(inf.vx_mps, kInf);  // the actuators clip it to v_max
  EXPECT_EQ(inf.vy_mps, 1.0);
  const Command stop = ScaleCommand(s, 0, SI(kInf, 2.0), 0.0);
  EXPECT_EQ(stop.vx_mps, 0.0);  // 0 * inf would be NaN: factor 0 stands still
  EXPECT_EQ(stop.vy_mps, 0.0);
  s.robots[1].script = ScriptedMotion{0.3, 0.25};
  const Command script = ScaleCommand(s, 1, Uni(0.3, 0.25), 0.0);
  EXPECT_EQ(script.v_mps, 0.3);
  EXPECT_EQ(script.omega_radps, 0.25);
}

// Scaling v and omega by one factor keeps the turn radius: a unicycle under s (v, omega) for T
// follows the same arc as under (v, omega) for s T.
TEST(ScaleCommand, UnicycleTraversesTheUnscaledArcForAShorterTime) {
  const Scenario s = Line(RobotModel::kUnicycle, {0.0, 1.0}, {0.0, 0.0});
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int t = 0; t < 200; ++t) {
    const Pose2 p{u(rng), u(rng), 3.0 * u(rng)};
    const Command raw = Uni(2.0 * u(rng), 8.0 * u(rng));
    const double f = 0.5 * (1.0 + u(rng));
    const Pose2 a = Integrate(p, ScaleCommand(s, 0, raw, f), s.model, 0.01);
    const Pose2 b = Integrate(p, raw, s.model, f * 0.01);
    EXPECT_NEAR(a.x_m, b.x_m, 1e-15);
    EXPECT_NEAR(a.y_m, b.y_m, 1e-15);
    EXPECT_NEAR(WrapAngle(a.theta_rad - b.theta_rad), 0.0, 1e-15);
  }
}

// The prediction is the world's own arithmetic: its last sub-step is StepWorld's pose, bit for
// bit, and the minimum over sub-steps is no larger.
TEST(PredictTick, MatchesTheWorldStep) {
  for (RobotModel model : {RobotModel::kSingleIntegrator, RobotModel::kUnicycle}) {
    Scenario s = Line(model, {0.0, 1.5, 2.9}, {-30.0, 1.5, 40.0});
    s.limits.v_max_mps = 40.0;
    s.integration_step_s = 0.0025;  // 4 sub-steps
    SwarmState st = InitialState(s);
    st.poses[2].theta_rad = 0.3;
    for (double factor : {1.0, 0.5, 0.01}) {
      const Positions x = PositionsOf(st.poses);
      const ConnectivityTerms terms = ComputeConnectivityTerms(x, s.controller);
      std::vector<Command> raw, sent;
      for (int k = 0; k < 3; ++k) {
        raw.push_back(RobotCommand(s, k, st.poses, x, terms));
        sent.push_back(ScaleCommand(s, k, raw.back(), factor));
      }
      SwarmState next = st;
      StepWorld(s, sent, next);
      const TickPrediction predicted = PredictTick(s, st.poses, raw, factor);
      EXPECT_LE(predicted.min_log_det_m, LogDetOf(s, next.poses));
      // Sub-step by sub-step the same states:
      std::vector<Pose2> poses = st.poses;
      const std::vector<Command> actuated = ActuatedCommands(s, sent);
      double lowest = kInf;
      for (int i = 0; i < 4; ++i) {
        AdvanceSubstep(s, actuated, poses);
        lowest = std::min(lowest, LogDetOf(s, poses));
      }
      EXPECT_EQ(predicted.min_log_det_m, lowest);
      for (int k = 0; k < 3; ++k) {
        EXPECT_EQ(poses[k].x_m, next.poses[k].x_m);
        EXPECT_EQ(poses[k].y_m, next.poses[k].y_m);
        EXPECT_EQ(predicted.end[k].x_m, next.poses[k].x_m);
        EXPECT_EQ(predicted.end[k].y_m, next.poses[k].y_m);
        EXPECT_EQ(predicted.end[k].theta_rad, next.poses[k].theta_rad);
      }
    }
  }
}

TEST(ComputeStepScale, DefaultsComputeNothing) {
  const Scenario s = Line(RobotModel::kSingleIntegrator, {0.0, 2.2}, {-50.0, 50.0});
  const SwarmState st = InitialState(s);
  const StepScale scale =
      ComputeStepScale(s, st.poses, ComputeConnectivityTerms(PositionsOf(st.poses), s.controller));
  EXPECT_EQ(scale.saturation, 1.0);
  EXPECT_EQ(scale.guard, 1.0);
  EXPECT_EQ(scale.shortenings, 0);
  EXPECT_TRUE(scale.feasible);
}

TEST(ComputeStepScale, CommonSaturationPutsTheFastestAtTheLimit) {
  Scenario s = Line(RobotModel::kSingleIntegrator, {0.0, 1.0, 2.0}, {-5.0, 1.0, 12.0});
  s.saturation = SaturationMode::kCommon;
  const SwarmState st = InitialState(s);
  const Positions x = PositionsOf(st.poses);
  const ConnectivityTerms terms = ComputeConnectivityTerms(x, s.controller);
  const StepScale scale = ComputeStepScale(s, st.poses, terms);
  EXPECT_EQ(scale.guard, 1.0);
  double fastest = 0.0;
  for (int k = 0; k < 3; ++k) {
    const Command c = ScaleCommand(s, k, RobotCommand(s, k, st.poses, x, terms), scale.Factor());
    fastest = std::max(fastest, std::hypot(c.vx_mps, c.vy_mps));
  }
  EXPECT_LT(scale.saturation, 0.1);
  EXPECT_NEAR(fastest, s.limits.v_max_mps, 1e-15);
}

// Without the connectivity term (kc = 0) and without limits, one 100 Hz step towards goals 100 m
// apart tears a 2.2 m pair apart (rho2 = 2.3 m). The guard halves the step until it does not.
TEST(ComputeStepScale, GuardShortensAStepThatWouldDisconnect) {
  for (RobotModel model : {RobotModel::kSingleIntegrator, RobotModel::kUnicycle}) {
    Scenario s = Line(model, {0.0, 2.2}, {-50.0, 50.0});
    s.robots[0].start.theta_rad = std::numbers::pi;  // unicycles face their goals
    s.controller.gains.kc = 0.0;
    s.limits = ActuatorLimits{};
    s.guard.enabled = true;
    const SwarmState st = InitialState(s);
    const ConnectivityTerms terms = ComputeConnectivityTerms(PositionsOf(st.poses), s.controller);
    const std::vector<Command> raw{RobotCommand(s, 0, st.poses, PositionsOf(st.poses), terms),
                                   RobotCommand(s, 1, st.poses, PositionsOf(st.poses), terms)};
    ASSERT_EQ(PredictTick(s, st.poses, raw, 1.0).min_log_det_m, -kInf);
    const StepScale scale = ComputeStepScale(s, st.poses, terms);
    EXPECT_TRUE(scale.feasible);
    EXPECT_GT(scale.shortenings, 0);
    EXPECT_EQ(scale.connectivity_shortenings, scale.shortenings);
    EXPECT_EQ(scale.guard, std::ldexp(1.0, -scale.shortenings));
    EXPECT_GT(PredictTick(s, st.poses, raw, scale.Factor()).min_log_det_m, -kInf);
    EXPECT_EQ(PredictTick(s, st.poses, raw, 2.0 * scale.Factor()).min_log_det_m, -kInf)
        << "the largest safe halving";
  }
}

// Without limits, near rho2 the barrier asks for speeds of 1e20 m/s and more; a step of a
// nanometre is still safe, and the guard finds it instead of freezing the swarm.
TEST(ComputeStepScale, GuardFindsAStepForAstronomicalCommands) {
  Scenario s = Line(RobotModel::kSingleIntegrator, {0.0, 2.26}, {-50.0, 50.0});
  s.limits = ActuatorLimits{};
  s.guard.enabled = true;
  const SwarmState st = InitialState(s);
  const Positions x = PositionsOf(st.poses);
  const ConnectivityTerms terms = ComputeConnectivityTerms(x, s.controller);
  const Command raw = RobotCommand(s, 0, st.poses, x, terms);
  ASSERT_GT(std::abs(raw.vx_mps), 1e20);
  const StepScale scale = ComputeStepScale(s, st.poses, terms);
  EXPECT_TRUE(scale.feasible);
  EXPECT_GT(scale.guard, 0.0);
  EXPECT_GT(scale.shortenings, 60);
  const TickPrediction next =
      PredictTick(s, st.poses, {raw, RobotCommand(s, 1, st.poses, x, terms)}, scale.Factor());
  EXPECT_GT(next.max_travel_m, kMinGuardTravelM);
  EXPECT_GT(next.min_log_det_m, LogDetOf(s, st.poses)) << "the barrier pulls the pair together";
}

TEST(ComputeStepScale, GuardKeepsTheMargin) {
  Scenario s = Line(RobotModel::kSingleIntegrator, {0.0, 1.7}, {-50.0, 50.0});
  s.controller.gains.kc = 0.0;
  s.guard = {true, 0.05};
  SwarmState st = InitialState(s);
  const double floor = std::log(0.05);
  ASSERT_GT(LogDetOf(s, st.poses), floor);
  int shortened = 0;
  for (int tick = 0; tick < 300; ++tick) {
    const Positions x = PositionsOf(st.poses);
    const ConnectivityTerms terms = ComputeConnectivityTerms(x, s.controller);
    const StepScale scale = ComputeStepScale(s, st.poses, terms);
    ASSERT_TRUE(scale.feasible);
    shortened += scale.shortenings > 0 ? 1 : 0;
    std::vector<Command> sent;
    for (int k = 0; k < 2; ++k) {
      sent.push_back(ScaleCommand(s, k, RobotCommand(s, k, st.poses, x, terms), scale.Factor()));
    }
    StepWorld(s, sent, st);
    ASSERT_GT(LogDetOf(s, st.poses), floor) << "tick " << tick;
  }
  EXPECT_GT(shortened, 0);
}

// Started inside the margin, the guard lets D rise but never fall.
TEST(ComputeStepScale, InsideTheMarginDoesNotFallFurther) {
  Scenario s = Line(RobotModel::kSingleIntegrator, {0.0, 2.0}, {-50.0, 50.0});
  s.controller.gains.kc = 0.0;
  s.guard = {true, 0.5};
  SwarmState st = InitialState(s);
  const double start = LogDetOf(s, st.poses);
  ASSERT_LT(start, std::log(0.5));
  const Positions x = PositionsOf(st.poses);
  const ConnectivityTerms terms = ComputeConnectivityTerms(x, s.controller);
  const StepScale scale = ComputeStepScale(s, st.poses, terms);
  EXPECT_TRUE(scale.feasible);
  EXPECT_EQ(scale.guard, 0.0) << "every step apart lowers D";
  // Goals towards each other raise D: no shortening.
  s.robots[0].goal_m = Eigen::Vector2d(1.0, 0.0);
  s.robots[1].goal_m = Eigen::Vector2d(1.0, 0.0);
  const StepScale closer = ComputeStepScale(s, st.poses, terms);
  EXPECT_EQ(closer.shortenings, 0);
}

// A scripted robot leaving at speed cannot be slowed: not even a zero step saves the edge.
TEST(ComputeStepScale, ScriptedRobotsCanMakeItInfeasible) {
  Scenario s = Line(RobotModel::kUnicycle, {0.0, 2.2}, {0.0, 0.0});
  s.robots[1].goal_m.reset();
  s.robots[1].script = ScriptedMotion{20.0, 0.0};  // 0.2 m a tick: past rho2 = 2.3 m
  s.limits = ActuatorLimits{};
  s.controller.gains.kc = 0.0;  // robot 0 has no reason to follow
  s.guard.enabled = true;
  const SwarmState st = InitialState(s);
  const StepScale scale =
      ComputeStepScale(s, st.poses, ComputeConnectivityTerms(PositionsOf(st.poses), s.controller));
  EXPECT_FALSE(scale.feasible);
  EXPECT_EQ(scale.guard, 0.0);
  EXPECT_EQ(scale.shortenings, 1) << "robot 0 has nothing to shorten: straight to a zero step";
  EXPECT_EQ(scale.connectivity_shortenings, 1);
}

// SwarmPotential is the V whose gradient the controller follows, for both connectivity laws.
TEST(SwarmPotential, GradientIsPotentialGradient) {
  std::mt19937 rng(3);
  for (ConnectivityLaw law : {ConnectivityLaw::kBounded, ConnectivityLaw::kLambda2Max}) {
    for (int trial = 0; trial < 20; ++trial) {
      const Positions x =
          test::RandomConnectedConfig(rng, 5, test::kTableOne, {0.05, 0.6, 0.5, 0.05});
      ASSERT_EQ(x.cols(), 5);
      Scenario s = Line(RobotModel::kSingleIntegrator, {0, 0, 0, 0, 0}, {1, 2, 3, 4, 5});
      s.robots[3].goal_m.reset();
      s.controller.law = law;
      s.controller.connectivity = {0.0, 50.0};  // the barrier acts
      s.controller.gains = {1.3, 0.7, 0.2};
      std::vector<Pose2> poses;
      for (int k = 0; k < 5; ++k) poses.push_back({x(0, k), x(1, k), 0.0});
      const ConnectivityTerms terms = ComputeConnectivityTerms(x, s.controller);
      const auto v = [&](const Positions& y) {
        std::vector<Pose2> p;
        for (int k = 0; k < 5; ++k) p.push_back({y(0, k), y(1, k), 0.0});
        return SwarmPotential(s, p);
      };
      for (int k = 0; k < 5; ++k) {
        const Eigen::Vector2d analytic =
            PotentialGradient(k, x, s.robots[k].goal_m, s.controller, terms);
        const Eigen::Vector2d fd = test::FiniteDifferenceGradient(v, x, k, 1e-5);
        EXPECT_TRUE(test::GradientMatches(analytic, fd, 1e-5, 1e-6))
            << "robot " << k << ": " << analytic.transpose() << " vs " << fd.transpose();
      }
    }
  }
}

// Remark 2's far goals at 100 Hz: without descent V rises on some ticks (the saturated limit
// cycle); with it V never rises, tick after tick.
TEST(ComputeStepScale, DescentNeverRaisesThePotential) {
  for (RobotModel model : {RobotModel::kSingleIntegrator, RobotModel::kUnicycle}) {
    for (bool descent : {false, true}) {
      Scenario s = Line(model, {-0.6, 0.6, 0.6, -0.6}, {-3.0, 7.0, 7.0, -3.0});
      for (int k = 0; k < 4; ++k) {
        s.robots[k].start.y_m = k == 0 || k == 1 ? -0.6 : 0.6;
        s.robots[k].goal_m->y() = k == 0 || k == 1 ? -4.0 : 6.0;
      }
      s.guard = {true, 0.0, descent};
      SwarmState st = InitialState(s);
      int rises = 0;
      double v = SwarmPotential(s, st.poses);
      for (int tick = 0; tick < 3000; ++tick) {
        const Positions x = PositionsOf(st.poses);
        const ConnectivityTerms terms = ComputeConnectivityTerms(x, s.controller);
        const StepScale scale = ComputeStepScale(s, st.poses, terms);
        std::vector<Command> sent;
        for (int k = 0; k < 4; ++k) {
          sent.push_back(
              ScaleCommand(s, k, RobotCommand(s, k, st.poses, x, terms), scale.Factor()));
        }
        StepWorld(s, sent, st);
        const double next = SwarmPotential(s, st.poses);
        rises += next > v ? 1 : 0;
        v = next;
      }
      if (descent) {
        EXPECT_EQ(rises, 0);
      } else {
        EXPECT_GT(rises, 100);
      }
    }
  }
}

}  // namespace
}  // namespace swarm
