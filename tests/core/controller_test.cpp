// Tests for swarm/core/controller.hpp: coordinator terms, grad V for both laws, the command
// maps (3) and (10)-(12), and Propositions IV.2-IV.4's key properties.

#include "swarm/core/controller.hpp"

#include <gtest/gtest.h>

#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <optional>
#include <random>
#include <span>
#include <vector>

#include "random_config.hpp"

namespace swarm {
namespace {

using test::BothBumps;
constexpr double kPi = std::numbers::pi;

ControllerParams MakeParams(ConnectivityLaw law, const BumpParams& bump,
                            const ConnectivityParams& conn, const AvoidanceParams& avoid,
                            Gains gains = {1.0, 1.0, 1.0}) {
  ControllerParams p;
  p.law = law;
  p.gains = gains;
  p.bump = bump;
  p.connectivity = conn;
  p.avoidance = avoid;
  return p;
}

AvoidanceParams AvoidanceFor(const BumpParams& b) {
  return b.rho2_m > 1.0 ? AvoidanceParams{1.0, 0.45} : AvoidanceParams{0.3, 0.1};
}

// The summed potential V of PotentialGradient, recomputed from the potentials alone.
double TotalPotential(const Positions& x, const std::vector<std::optional<Eigen::Vector2d>>& goals,
                      const ControllerParams& p) {
  const double log_d = LogDetM(Laplacian(x, p.bump));
  double v = p.law == ConnectivityLaw::kBounded
                 ? p.gains.kc * ConnectivityPotential(log_d, p.connectivity)
                 : -p.gains.kc * log_d;
  for (int k = 0; k < x.cols(); ++k) {
    if (goals[k]) v += p.gains.kf * FormationPotential(x.col(k), *goals[k]);
  }
  return v + p.gains.ka * AvoidancePotential(x, p.avoidance);
}

TEST(Controller, ConnectivityTermsForBothLaws) {
  std::mt19937 rng(31);
  for (const BumpParams& b : BothBumps()) {
    const Positions x = test::RandomConnectedConfig(rng, 12, b);
    const GraphAnalysis g = AnalyzeGraph(x, b);
    const double d = std::exp(g.log_det_m);
    const ConnectivityParams conn{0.0, 2.0 * d};
    const auto bounded = ComputeConnectivityTerms(
        x, MakeParams(ConnectivityLaw::kBounded, b, conn, AvoidanceFor(b)));
    EXPECT_TRUE(bounded.connected);
    EXPECT_EQ(bounded.log_det_m, g.log_det_m);
    EXPECT_EQ(bounded.beta, Beta(g.log_det_m, conn));
    EXPECT_LT(bounded.beta, 0.0);
    EXPECT_EQ(bounded.log_det_scale, bounded.beta);
    ASSERT_EQ(bounded.edges.size(), g.edges.size());
    for (std::size_t e = 0; e < g.edges.size(); ++e) {
      EXPECT_EQ(bounded.edges[e].i, g.edges[e].i);
      EXPECT_EQ(bounded.edges[e].j, g.edges[e].j);
      EXPECT_EQ(bounded.edges[e].resistance, g.edges[e].resistance);
    }
    const auto lmax = ComputeConnectivityTerms(
        x, MakeParams(ConnectivityLaw::kLambda2Max, b, conn, AvoidanceFor(b)));
    EXPECT_EQ(lmax.log_det_scale, -1.0);
    EXPECT_EQ(lmax.beta, bounded.beta);
    // Above alpha_bar the bounded law is idle.
    const auto idle = ComputeConnectivityTerms(
        x, MakeParams(ConnectivityLaw::kBounded, b, {0.0, 0.5 * d}, AvoidanceFor(b)));
    EXPECT_EQ(idle.beta, 0.0);
    EXPECT_EQ(idle.log_det_scale, 0.0);
  }
}

TEST(Controller, PotentialGradientMatchesFiniteDifferencesForBothLaws) {
  std::mt19937 rng(32);
  double worst = 0.0;
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (const BumpParams& b : BothBumps()) {
    const AvoidanceParams avoid = AvoidanceFor(b);
    for (int n : {2, 3, 5, 10, 20, 35, 50}) {
      test::ConfigOptions opt;
      opt.min_separation_m = 1.2 * avoid.r_m;
      const Positions x = test::RandomConnectedConfig(rng, n, b, opt);
      ASSERT_EQ(x.cols(), n);
      std::vector<std::optional<Eigen::Vector2d>> goals(n);
      for (int k = 0; k < n; ++k) {
        if (k % 4 != 3) goals[k] = x.col(k) + b.rho2_m * Eigen::Vector2d(u(rng), u(rng));
      }
      const double d = std::exp(AnalyzeGraph(x, b).log_det_m);
      for (ConnectivityLaw law : {ConnectivityLaw::kBounded, ConnectivityLaw::kLambda2Max}) {
        for (const Gains gains :
             {Gains{1.0, 1.0, 1.0}, Gains{2.0, 0.5, 0.1}, Gains{1.0, 0.0, 0.0}}) {
          const ControllerParams p = MakeParams(law, b, {0.5 * d, 2.0 * d}, avoid, gains);
          const ConnectivityTerms terms = ComputeConnectivityTerms(x, p);
          const auto v = [&](const Positions& y) { return TotalPotential(y, goals, p); };
          for (int k = 0; k < n; ++k) {
            const Eigen::Vector2d an = PotentialGradient(k, x, goals[k], p, terms);
            const Eigen::Vector2d fd = test::FiniteDifferenceGradient(v, x, k, 1e-5 * avoid.r_m);
            EXPECT_TRUE(test::GradientMatches(an, fd, 1e-6, 1e-3))
                << "law=" << static_cast<int>(law) << " n=" << n << " k=" << k
                << " an=" << an.transpose() << " fd=" << fd.transpose();
            worst = std::max(worst, (an - fd).norm() / std::max(fd.norm(), 1e-3));
          }
        }
      }
    }
  }
  RecordProperty("worst_relative_error", test::Sci(worst));
}

TEST(Controller, GradientTermsSwitchOffWithTheirGainsAndGoal) {
  std::mt19937 rng(33);
  const BumpParams b = test::kTableOne;
  const Positions x = test::RandomConnectedConfig(rng, 6, b);
  const double d = std::exp(AnalyzeGraph(x, b).log_det_m);
  const Eigen::Vector2d goal(10.0, -3.0);
  ControllerParams p = MakeParams(ConnectivityLaw::kBounded, b, {0.0, 2.0 * d}, {1.0, 0.45});
  const ConnectivityTerms terms = ComputeConnectivityTerms(x, p);
  p.gains = {0.0, 1.0, 0.0};
  EXPECT_EQ(PotentialGradient(2, x, goal, p, terms), FormationGradient(x.col(2), goal));
  EXPECT_EQ(PotentialGradient(2, x, std::nullopt, p, terms), Eigen::Vector2d::Zero());
  p.gains = {1.0, 0.0, 0.0};
  EXPECT_TRUE(PotentialGradient(2, x, goal, p, terms)
                  .isApprox(terms.beta * LogDetGradient(2, x, b, terms.edges)));
  p.gains = {0.0, 0.0, 1.0};
  EXPECT_EQ(PotentialGradient(2, x, goal, p, terms), AvoidanceGradient(2, x, p.avoidance));
}

// Is v in the convex cone spanned by the vectors u (2D: Caratheodory, at most two generators)?
bool InCone(const Eigen::Vector2d& v, const std::vector<Eigen::Vector2d>& u, double tol) {
  if (v.norm() <= tol) return true;
  const Eigen::Vector2d vn = v.normalized();
  for (const Eigen::Vector2d& a : u) {
    const Eigen::Vector2d an = a.normalized();
    if (an.dot(vn) > 0.0 && std::abs(an.x() * vn.y() - an.y() * vn.x()) <= tol) return true;
  }
  for (std::size_t i = 0; i < u.size(); ++i) {
    for (std::size_t j = i + 1; j < u.size(); ++j) {
      Eigen::Matrix2d m;
      m.col(0) = u[i].normalized();
      m.col(1) = u[j].normalized();
      if (std::abs(m.determinant()) < 1e-12) continue;
      const Eigen::Vector2d c = m.partialPivLu().solve(vn);
      if (c.minCoeff() >= -tol) return true;
    }
  }
  return false;
}

TEST(Controller, PropositionIV2ConnectivityVelocityIsAPositiveCombination) {
  std::mt19937 rng(34);
  int checked = 0;
  for (const BumpParams& b : BothBumps()) {
    for (int n : {2, 3, 4, 7, 12, 20, 35, 50}) {
      for (int rep = 0; rep < 3; ++rep) {
        const Positions x =
            test::RandomConnectedConfig(rng, n, b, {.min_separation_m = 0.05 * b.rho1_m});
        const Eigen::MatrixXd l = Laplacian(x, b);
        const Eigen::MatrixXd g = LaplacianPseudoInverse(l);
        const GraphAnalysis a = AnalyzeGraph(x, b);
        const double d = std::exp(a.log_det_m);
        const ConnectivityParams conn{rep == 0 ? 0.0 : 0.5 * d, 2.0 * d};
        const double beta = Beta(a.log_det_m, conn);
        ASSERT_LT(beta, 0.0);
        Eigen::Vector2d total = Eigen::Vector2d::Zero();
        double scale = 0.0;
        for (int k = 0; k < n; ++k) {
          const Eigen::Vector2d vel = -beta * LogDetGradient(k, x, b, a.edges);
          total += vel;
          scale = std::max(scale, vel.norm());
          // Independent recomputation over the neighbours N_k = {j : d_kj < rho2}:
          // vel = sum_j c_j (x_j - x_k), c_j = beta psi'(d) R_kj / d >= 0 (beta < 0, psi' <= 0).
          Eigen::Vector2d combo = Eigen::Vector2d::Zero();
          std::vector<Eigen::Vector2d> generators;
          for (int j = 0; j < n; ++j) {
            if (j == k) continue;
            const Eigen::Vector2d disp = x.col(j) - x.col(k);
            const double dist = disp.norm();
            if (dist >= b.rho2_m) continue;
            const double r = g(k, k) + g(j, j) - 2.0 * g(k, j);
            const double c = beta * EdgeWeightDerivative(dist, b) * r / dist;
            EXPECT_GE(c, 0.0);
            combo += c * disp;
            generators.push_back(disp);
          }
          EXPECT_LE((vel - combo).norm(), 1e-8 * std::max(vel.norm(), 1e-6 * std::abs(beta)))
              << "n=" << n << " k=" << k;
          EXPECT_TRUE(InCone(vel, generators, 1e-9 * std::max(1.0, vel.norm())))
              << "n=" << n << " k=" << k << " vel=" << vel.transpose();
          ++checked;
        }
        // Anti-symmetry (Prop. IV.3): the connectivity velocities sum to zero.
        EXPECT_LE(total.norm(), 1e-12 * n * std::max(scale, 1e-300));
      }
    }
  }
  EXPECT_GT(checked, 700);
}

TEST(Controller, PropositionIV2VelocityPointsIntoTheConvexHull) {
  // An extreme robot (largest x) can only be pulled towards smaller x.
  std::mt19937 rng(35);
  for (const BumpParams& b : BothBumps()) {
    for (int rep = 0; rep < 20; ++rep) {
      const Positions x = test::RandomConnectedConfig(rng, 15, b);
      const GraphAnalysis a = AnalyzeGraph(x, b);
      const double beta = Beta(a.log_det_m, {0.0, 2.0 * std::exp(a.log_det_m)});
      Eigen::Index k;
      x.row(0).maxCoeff(&k);
      const Eigen::Vector2d vel = -beta * LogDetGradient(static_cast<int>(k), x, b, a.edges);
      EXPECT_LE(vel.x(), 0.0);
    }
  }
}

// A straight line of 50 robots whose neighbours are linked with w = 0.07 (no other pair within
// rho2): D = 50 * 0.07^49 ~ 1.3e-55, a connected graph with well-conditioned pivots. With
// alpha = 0, alpha_bar = 1 the true beta ~ -4 / D^4 ~ -1e219 is finite, and every command must
// be too (a -inf beta once made the y components -inf * 0 = NaN).
TEST(Controller, FiniteCommandsForALongWeakChain) {
  const BumpParams b = test::kTableOne;
  double lo = b.rho1_m;
  double hi = b.rho2_m;
  for (int it = 0; it < 200; ++it) {
    const double mid = 0.5 * (lo + hi);
    (EdgeWeight(mid, b) > 0.07 ? lo : hi) = mid;
  }
  const double spacing = lo;
  ASSERT_GT(2.0 * spacing, b.rho2_m);
  const int n = 50;
  Positions x(2, n);
  for (int k = 0; k < n; ++k) x.col(k) = Eigen::Vector2d(k * spacing, 0.0);
  const ControllerParams p =
      MakeParams(ConnectivityLaw::kBounded, b, {0.0, 1.0}, {0.7, 0.4}, {1.0, 0.0, 0.0});
  const ConnectivityTerms terms = ComputeConnectivityTerms(x, p);
  ASSERT_TRUE(terms.connected);
  ASSERT_NEAR(terms.log_det_m, std::log(50.0) + 49.0 * std::log(0.07), 1e-6);
  EXPECT_TRUE(std::isfinite(terms.beta)) << terms.beta;
  for (int k = 0; k < n; ++k) {
    const Eigen::Vector2d grad = PotentialGradient(k, x, std::nullopt, p, terms);
    EXPECT_TRUE(grad.allFinite()) << "k=" << k << " grad=" << grad.transpose();
    EXPECT_EQ(grad.y(), 0.0) << "k=" << k;
  }
}

TEST(Controller, EdgeIncidenceListsEachRobotsEdgesInOrder) {
  std::mt19937 rng(62);
  const Positions x = test::RandomConnectedConfig(rng, 60, test::kTableOne);
  const ConnectivityTerms terms = ComputeConnectivityTerms(
      x, MakeParams(ConnectivityLaw::kLambda2Max, test::kTableOne, {0.0, 1.0}, {0.7, 0.4}));
  const EdgeIncidence incidence(x.cols(), terms.edges);
  std::size_t listed = 0;
  for (int k = 0; k < x.cols(); ++k) {
    std::vector<int> want;
    for (std::size_t p = 0; p < terms.edges.size(); ++p) {
      if (terms.edges[p].i == k || terms.edges[p].j == k) want.push_back(static_cast<int>(p));
    }
    const std::span<const int> got = incidence.EdgesOf(k);
    EXPECT_EQ(std::vector<int>(got.begin(), got.end()), want) << k;
    listed += got.size();
  }
  EXPECT_EQ(listed, 2 * terms.edges.size());
}

// The per-robot gradient from a LocalIndex is the simple path's, bit for bit, on the dense and
// the sparse graph path, for both laws (lambda2-max always takes the connectivity gradient).
TEST(Controller, LocalIndexGivesTheSameGradientBitForBit) {
  std::mt19937 rng(63);
  std::uniform_real_distribution<double> u(-3.0, 3.0);
  for (const BumpParams& b : BothBumps()) {
    for (const int n : {2, 40, 300}) {
      const Positions x = test::RandomConnectedConfig(rng, n, b, {.step_lo = 0.0, .step_hi = 0.5});
      // alpha_bar just above D, so that the bounded law takes the connectivity gradient too
      // (unless D is beyond double range: then only lambda2-max does).
      const double log_d = AnalyzeGraph(x, b).log_det_m;
      const ConnectivityParams conn{0.0, std::exp(std::min(log_d + 0.5, 700.0))};
      for (const ConnectivityLaw law : {ConnectivityLaw::kBounded, ConnectivityLaw::kLambda2Max}) {
        const ControllerParams p = MakeParams(law, b, conn, AvoidanceFor(b));
        const ConnectivityTerms terms = ComputeConnectivityTerms(x, p);
        if (law == ConnectivityLaw::kLambda2Max || log_d < 700.0) {
          ASSERT_NE(terms.log_det_scale, 0.0) << "n=" << n << " log D=" << log_d;
        }
        const LocalIndex index = BuildLocalIndex(x, p, terms);
        for (int k = 0; k < n; ++k) {
          const std::optional<Eigen::Vector2d> goal =
              k % 3 == 0 ? std::nullopt
                         : std::optional<Eigen::Vector2d>(Eigen::Vector2d(u(rng), u(rng)));
          EXPECT_EQ(LogDetGradient(k, x, b, terms.edges, index.edges),
                    LogDetGradient(k, x, b, terms.edges));
          EXPECT_EQ(PotentialGradient(k, x, goal, p, terms, index),
                    PotentialGradient(k, x, goal, p, terms))
              << "n=" << n << " k=" << k;
        }
      }
    }
  }
}

TEST(Controller, WrapAngle) {
  EXPECT_EQ(WrapAngle(0.0), 0.0);
  EXPECT_EQ(WrapAngle(kPi), kPi);
  EXPECT_EQ(WrapAngle(-kPi), kPi);
  EXPECT_NEAR(WrapAngle(3.0 * kPi), kPi, 1e-12);
  EXPECT_GT(WrapAngle(3.0 * kPi), 0.0);
  EXPECT_NEAR(WrapAngle(-3.0 * kPi), kPi, 1e-12);
  EXPECT_NEAR(WrapAngle(2.0 * kPi), 0.0, 1e-15);
  EXPECT_NEAR(WrapAngle(0.5 * kPi + 2.0 * kPi), 0.5 * kPi, 1e-14);
  EXPECT_NEAR(WrapAngle(-0.5 * kPi - 4.0 * kPi), -0.5 * kPi, 1e-14);
  EXPECT_NEAR(WrapAngle(std::nextafter(-kPi, 0.0)), std::nextafter(-kPi, 0.0), 0.0);
  std::mt19937 rng(36);
  std::uniform_real_distribution<double> u(-1e6, 1e6);
  for (int t = 0; t < 10000; ++t) {
    const double a = t < 5000 ? u(rng) : u(rng) * 1e-5;
    const double w = WrapAngle(a);
    ASSERT_GT(w, -kPi) << a;
    ASSERT_LE(w, kPi) << a;
    // Same direction: sin and cos agree up to the round-off of the argument.
    const double tol = 1e-15 * std::max(1.0, std::abs(a)) * 10;
    ASSERT_NEAR(std::sin(w), std::sin(a), tol) << a;
    ASSERT_NEAR(std::cos(w), std::cos(a), tol) << a;
  }
  for (double big : {1e10, -1e10, 1e15, 12345.678}) {
    const double w = WrapAngle(big);
    EXPECT_GT(w, -kPi);
    EXPECT_LE(w, kPi);
  }
}

TEST(Controller, SingleIntegratorCommandIsMinusTheGradient) {
  const Command c = SingleIntegratorCommand(Eigen::Vector2d(0.3, -1.2));
  EXPECT_EQ(c.vx_mps, -0.3);
  EXPECT_EQ(c.vy_mps, 1.2);
  EXPECT_EQ(c.v_mps, 0.0);
  EXPECT_EQ(c.omega_radps, 0.0);
  const Command z = SingleIntegratorCommand(Eigen::Vector2d::Zero());
  EXPECT_EQ(z.vx_mps, 0.0);
  EXPECT_EQ(z.vy_mps, 0.0);
}

TEST(Controller, UnicycleCommandFormula) {
  std::mt19937 rng(37);
  std::uniform_real_distribution<double> u(-3.0, 3.0);
  std::uniform_real_distribution<double> th(-10.0, 10.0);
  for (int t = 0; t < 2000; ++t) {
    const Eigen::Vector2d g(u(rng), u(rng));
    const double theta = th(rng);
    const UnicycleGains gains{0.5 + std::abs(u(rng)), 1.0 + std::abs(u(rng))};
    const Command c = UnicycleCommand(g, theta, gains);
    const double e = WrapAngle(theta - std::atan2(g.y(), g.x()));
    EXPECT_NEAR(c.v_mps, -gains.kp * std::cos(e) * g.norm(), 1e-12);
    EXPECT_NEAR(c.omega_radps, -gains.ktheta * e, 1e-12);
    EXPECT_EQ(c.vx_mps, 0.0);
    EXPECT_EQ(c.vy_mps, 0.0);
    EXPECT_LE(std::abs(c.omega_radps), gains.ktheta * kPi + 1e-12);
    // Prop. IV.4's key step: (v cos theta, v sin theta) . grad V = -kp cos(e)^2 |g|^2 <= 0.
    const Eigen::Vector2d vel(c.v_mps * std::cos(theta), c.v_mps * std::sin(theta));
    const double rate = vel.dot(g);
    EXPECT_LE(rate, 1e-12);
    EXPECT_NEAR(rate, -gains.kp * std::pow(std::cos(e) * g.norm(), 2), 1e-10);
  }
  // Heading along -grad V: full speed forward, but (10) measures e from +grad V, so e = pi
  // (WrapAngle(-pi) = pi) and the robot is told to turn at the full -ktheta pi as well.
  const Command ahead = UnicycleCommand(Eigen::Vector2d(-2.0, 0.0), 0.0, {1.0, 5.0});
  EXPECT_NEAR(ahead.v_mps, 2.0, 1e-15);
  EXPECT_NEAR(ahead.omega_radps, -5.0 * kPi, 1e-12);
  // Heading along +grad V: e = 0, so v = -kp |g| (reverse down the gradient), omega = 0.
  const Command back = UnicycleCommand(Eigen::Vector2d(2.0, 0.0), 0.0, {1.0, 5.0});
  EXPECT_NEAR(back.v_mps, -2.0, 1e-15);
  EXPECT_EQ(back.omega_radps, 0.0);
  // Perpendicular: e = pi/2, no speed, turn.
  const Command side = UnicycleCommand(Eigen::Vector2d(0.0, 1.0), 0.0, {1.0, 5.0});
  EXPECT_NEAR(side.v_mps, 0.0, 1e-15);
  EXPECT_NEAR(side.omega_radps, 5.0 * kPi / 2.0, 1e-12);
}

TEST(Controller, UnicycleZeroGradientHoldsStill) {
  for (double theta : {0.0, 1.0, -3.0, kPi}) {
    const Command c = UnicycleCommand(Eigen::Vector2d::Zero(), theta, {1.0, 5.0});
    EXPECT_EQ(c.v_mps, 0.0);
    EXPECT_EQ(c.omega_radps, 0.0);
  }
}

}  // namespace
}  // namespace swarm
