// Common saturation and the discrete connectivity guard in the reference runner, on seeded random
// problems that are hard for a zero-order hold: goals far apart, gains up to 10x Table I's, tick
// rates from 10 Hz to 1 kHz, both kinematic models, both saturation modes (docs/controllers.md).

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "support/scenario_runs.hpp"
#include "swarm/core/graph.hpp"

namespace swarm::sim {
namespace {

struct Options {
  RobotModel model = RobotModel::kSingleIntegrator;
  SaturationMode saturation = SaturationMode::kPerRobot;
  bool guard = false;
  double max_goal_offset_m = 70.0;  ///< How far the goals' box may be from the start.
  friend void PrintTo(const Options& o, std::ostream* os);
};

std::string Name(const Options& o) {
  return std::string(o.model == RobotModel::kUnicycle ? "unicycle" : "single_integrator") +
         (o.saturation == SaturationMode::kCommon ? "_common" : "_per_robot");
}

void PrintTo(const Options& o, std::ostream* os) { *os << Name(o) << (o.guard ? " guarded" : ""); }

double LogUniform(std::mt19937& rng, double lo, double hi) {
  return std::exp(std::uniform_real_distribution<double>(std::log(lo), std::log(hi))(rng));
}

// A connected random start of 3-6 robots (each within 0.8-1.6 m of an earlier one); goals in a
// box of side 3, 10 or 30 m whose centre is up to max_goal_offset_m away; gains kc, kf, ka each
// 1-10x Table I's (1, 1, 0.1); alpha_bar from {0.5, 2, 10}; v_max 0.5 m/s, 2 m/s or none.
// Everything is drawn before the options apply, so one seed gives the same problem in every mode.
Scenario RandomHardProblem(std::mt19937& rng, const Options& o, double rate_hz, double duration_s) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  Scenario s;
  s.name = "random_hard";
  s.model = o.model;
  s.saturation = o.saturation;
  s.guard.enabled = o.guard;
  s.controller.gains = {LogUniform(rng, 1.0, 10.0), LogUniform(rng, 1.0, 10.0),
                        0.1 * LogUniform(rng, 1.0, 10.0)};
  s.controller.bump = {0.7, 2.3};
  const double alpha_bars[] = {0.5, 2.0, 10.0};
  s.controller.connectivity = {0.0, alpha_bars[rng() % 3]};
  s.controller.avoidance = {0.7, 0.4};
  const double v_maxes[] = {0.5, 2.0, std::numeric_limits<double>::infinity()};
  s.limits.v_max_mps = v_maxes[rng() % 3];
  s.limits.omega_max_radps = 4.0;
  s.tick_rate_hz = rate_hz;
  s.integration_step_s = 1.0 / (rate_hz * (rng() % 2 == 0 ? 1 : 4));
  s.duration_s = duration_s;
  const int n = std::uniform_int_distribution<int>(3, 6)(rng);
  const double side = std::vector<double>{3.0, 10.0, 30.0}[rng() % 3];
  const double offset = o.max_goal_offset_m * unit(rng);
  const double bearing = 2.0 * M_PI * unit(rng);
  const Eigen::Vector2d centre = offset * Eigen::Vector2d(std::cos(bearing), std::sin(bearing));
  std::vector<Eigen::Vector2d> starts{Eigen::Vector2d::Zero()};
  while (static_cast<int>(starts.size()) < n) {
    const Eigen::Vector2d& anchor = starts[rng() % starts.size()];
    const double angle = 2.0 * M_PI * unit(rng);
    const double dist = 0.8 + 0.8 * unit(rng);
    const Eigen::Vector2d cand = anchor + dist * Eigen::Vector2d(std::cos(angle), std::sin(angle));
    bool apart = true;
    for (const Eigen::Vector2d& p : starts) apart &= (cand - p).norm() > 0.75;
    if (apart) starts.push_back(cand);
  }
  for (int k = 0; k < n; ++k) {
    RobotSpec r;
    r.id = k;
    r.start = {starts[k].x(), starts[k].y(), 2.0 * M_PI * unit(rng)};
    r.goal_m = centre + side * Eigen::Vector2d(unit(rng) - 0.5, unit(rng) - 0.5);
    s.robots.push_back(r);
  }
  return s;
}

// The rate, log-uniform in [10, 1000] Hz, and a duration of about 2000 ticks within 3-20 s.
std::pair<double, double> RandomTiming(std::mt19937& rng) {
  const double rate = std::round(LogUniform(rng, 10.0, 1000.0));
  return {rate, std::clamp(2000.0 / rate, 3.0, 20.0)};
}

double CentroidLawError(const Scenario& s, const testing::Run& run) {
  const Eigen::Vector2d goal_centroid = testing::Goals(s).rowwise().mean();
  const double kf_t = s.controller.gains.kf * s.TickPeriod();
  double worst = 0.0;
  for (std::size_t t = 0; t + 1 < run.records.size(); ++t) {
    const TickRecord& r = run.records[t];
    const Eigen::Vector2d c = PositionsOf(r.poses).rowwise().mean();
    const Eigen::Vector2d next = PositionsOf(run.records[t + 1].poses).rowwise().mean();
    const Eigen::Vector2d expected = c - r.step.Factor() * kf_t * (c - goal_centroid);
    worst = std::max(worst, (next - expected).norm());
  }
  return worst;
}

// Unicycles under one factor f: each robot's tick is the arc of its raw command, for f T.
double ArcLawError(const Scenario& s, const testing::Run& run) {
  double worst = 0.0;
  for (std::size_t t = 0; t + 1 < run.records.size(); ++t) {
    const TickRecord& r = run.records[t];
    const Positions x = PositionsOf(r.poses);
    const ConnectivityTerms terms = ComputeConnectivityTerms(x, s.controller);
    for (int k = 0; k < x.cols(); ++k) {
      const Command raw = RobotCommand(s, k, r.poses, x, terms);
      const Pose2 p = Integrate(r.poses[k], raw, s.model, r.step.Factor() * s.TickPeriod());
      const Pose2& q = run.records[t + 1].poses[k];
      worst = std::max({worst, std::hypot(p.x_m - q.x_m, p.y_m - q.y_m),
                        std::abs(WrapAngle(p.theta_rad - q.theta_rad))});
    }
  }
  return worst;
}

// Half the problems get alpha > 0 and half a guard margin, both below the start's D and
// alpha_bar; odd trials add the descent condition. Returns the guard's floor alpha + margin.
double RandomBand(std::mt19937& rng, int trial, Scenario& s) {
  ConnectivityParams& band = s.controller.connectivity;
  const double start =
      std::exp(LogDetM(Laplacian(PositionsOf(InitialState(s).poses), s.controller.bump)));
  const double top = std::min(start, band.alpha_bar);
  if (rng() % 2 == 0) band.alpha = 0.5 * top;
  if (rng() % 2 == 0) s.guard.margin = 0.5 * (top - band.alpha);
  s.guard.descent = trial % 2 == 1;
  return band.alpha + s.guard.margin;
}

class Guarded : public ::testing::TestWithParam<Options> {};

// With the guard, D > alpha + margin (and lambda2 > 0) at every tick, whatever the rate and
// gains; without it some of the same problems cross, so the check can fail.
TEST_P(Guarded, AboveTheFloorAtEveryTickForAnyRateAndGains) {
  std::mt19937 rng(20261216);
  int crossed_unguarded = 0;
  std::int64_t connectivity_ticks = 0;
  for (int trial = 0; trial < 12; ++trial) {
    const auto [rate, duration] = RandomTiming(rng);
    Scenario s = RandomHardProblem(rng, GetParam(), rate, duration);
    const double floor = RandomBand(rng, trial, s);
    SCOPED_TRACE("trial " + std::to_string(trial) + ": " + std::to_string(s.robots.size()) +
                 " robots at " + std::to_string(rate) + " Hz, v_max " +
                 std::to_string(s.limits.v_max_mps) + ", floor " + std::to_string(floor));
    const testing::Run run = testing::RunAll(s);
    for (const TickRecord& r : run.records) {
      ASSERT_GT(r.log_det_m, std::log(floor)) << "tick " << r.tick;
      ASSERT_GT(r.lambda2, 0.0) << "tick " << r.tick;
    }
    EXPECT_EQ(run.summary.guard_infeasible_ticks, 0);
    connectivity_ticks += run.summary.guard_connectivity_ticks;

    s.guard.enabled = false;
    const testing::Run unguarded = testing::RunAll(s);
    crossed_unguarded +=
        std::any_of(unguarded.records.begin(), unguarded.records.end(),
                    [&](const TickRecord& r) { return !(r.log_det_m > std::log(floor)); })
            ? 1
            : 0;
  }
  RecordProperty("crossed_without_guard", crossed_unguarded);
  RecordProperty("guard_connectivity_ticks", static_cast<int>(connectivity_ticks));
  EXPECT_GT(crossed_unguarded, 0);
  EXPECT_GT(connectivity_ticks, 0);
}

INSTANTIATE_TEST_SUITE_P(
    ModelsAndModes, Guarded,
    ::testing::Values(Options{RobotModel::kSingleIntegrator, SaturationMode::kPerRobot, true},
                      Options{RobotModel::kSingleIntegrator, SaturationMode::kCommon, true},
                      Options{RobotModel::kUnicycle, SaturationMode::kPerRobot, true},
                      Options{RobotModel::kUnicycle, SaturationMode::kCommon, true}),
    [](const auto& info) { return Name(info.param); });

// Common saturation keeps Prop. IV.3's mechanism at every tick: single integrators' centroid
// moves by exactly -s kf T (c - c_d); unicycles, whose centroid law fails even in continuous time
// (each velocity is -grad V projected on a different heading), each follow their unsaturated arc
// for s T. With and without the guard (whose factor multiplies s).
TEST(CommonSaturation, CentroidAndArcLawsHoldAtEveryTick) {
  std::mt19937 rng(20261217);
  for (int trial = 0; trial < 16; ++trial) {
    const auto [rate, duration] = RandomTiming(rng);
    const Options o{trial % 2 == 0 ? RobotModel::kSingleIntegrator : RobotModel::kUnicycle,
                    SaturationMode::kCommon, trial % 4 < 2};
    Scenario s = RandomHardProblem(rng, o, rate, duration);
    if (!std::isfinite(s.limits.v_max_mps)) s.limits.v_max_mps = 0.5;
    SCOPED_TRACE("trial " + std::to_string(trial) + " " + Name(o) + (o.guard ? " guarded" : ""));
    const testing::Run run = testing::RunAll(s);
    ASSERT_GT(run.summary.saturated_ticks + run.summary.guard_shortened_ticks, 0)
        << "the factor must act for the law to say anything";
    if (o.model == RobotModel::kSingleIntegrator) {
      EXPECT_LT(CentroidLawError(s, run), 1e-12);
    } else {
      EXPECT_LT(ArcLawError(s, run), 1e-12);
    }
  }
}

// Per-robot clipping breaks the same law on clipped ticks (so the test above can fail).
TEST(PerRobotSaturation, BreaksTheCentroidLaw) {
  std::mt19937 rng(20261217);
  const auto [rate, duration] = RandomTiming(rng);
  Scenario s = RandomHardProblem(rng, {}, rate, duration);
  s.limits.v_max_mps = 0.5;
  const testing::Run run = testing::RunAll(s);
  ASSERT_GT(run.summary.limited_ticks, 0);
  EXPECT_GT(CentroidLawError(s, run), 1e-6);
}

// At 100 Hz far goals (within 3 m of the start, up to 30 m apart) leave most problems in a
// saturated limit cycle on the stiff barrier. Common saturation alone does not remove it: the
// fastest robot is still at v_max every tick, only the centroid now converges. The guard's
// descent condition does. All three counts are recorded (docs/controllers.md).
TEST(CommonSaturation, DescentSettlesTheRunsPerRobotClippingLeavesUnsettled) {
  struct Mode {
    std::string name;
    SaturationMode saturation;
    bool descent;
  };
  const std::vector<Mode> modes{{"per_robot", SaturationMode::kPerRobot, false},
                                {"common", SaturationMode::kCommon, false},
                                {"common_descent", SaturationMode::kCommon, true}};
  for (RobotModel model : {RobotModel::kSingleIntegrator, RobotModel::kUnicycle}) {
    std::mt19937 rng(20261218);
    std::vector<int> unsettled(modes.size(), 0);
    for (int trial = 0; trial < 10; ++trial) {
      const std::uint32_t seed = rng();
      for (std::size_t m = 0; m < modes.size(); ++m) {
        std::mt19937 problem_rng(seed);
        Scenario s = RandomHardProblem(
            problem_rng, {model, modes[m].saturation, modes[m].descent, 3.0}, 100.0, 60.0);
        s.limits.v_max_mps = 0.5;
        s.guard.descent = modes[m].descent;
        const testing::Run run = testing::RunAll(s);
        EXPECT_EQ(run.summary.disconnected_ticks, 0);
        unsettled[m] += run.summary.settled ? 0 : 1;
      }
    }
    const std::string model_name =
        model == RobotModel::kUnicycle ? "unicycle" : "single_integrator";
    for (std::size_t m = 0; m < modes.size(); ++m) {
      RecordProperty("unsettled_" + modes[m].name + "_" + model_name, unsettled[m]);
      std::printf("%s, %s: %d of 10 unsettled at 100 Hz\n", model_name.c_str(),
                  modes[m].name.c_str(), unsettled[m]);
    }
    EXPECT_LT(unsettled[2], unsettled[0]) << model_name;
  }
}

}  // namespace
}  // namespace swarm::sim
