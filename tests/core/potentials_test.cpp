// Tests for swarm/core/potentials.hpp: Vc and beta (IV-A), Vf (IV-B), Va (IV-C, (7)).

#include "swarm/core/potentials.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "random_config.hpp"
#include "swarm/core/graph.hpp"

namespace swarm {
namespace {

using test::BothBumps;

// The paper's beta, computed directly from D.
double PaperBeta(double d, double a, double ab) {
  return 4.0 * (ab * ab - a * a) * (d * d - ab * ab) * d * d / std::pow(d * d - a * a, 3);
}

double PaperVc(double d, double a, double ab) {
  const double u = std::min(0.0, (d * d - ab * ab) / (d * d - a * a));
  return u * u;
}

TEST(Connectivity, BetaNegativeInsideZeroAtAndAboveAlphaBar) {
  for (const ConnectivityParams p : {ConnectivityParams{0.0, 1.0}, ConnectivityParams{0.0, 20.0},
                                     ConnectivityParams{2.0, 64.0}, ConnectivityParams{0.5, 2.0}}) {
    for (int i = 1; i < 200; ++i) {
      const double d = p.alpha + (p.alpha_bar - p.alpha) * i / 200.0;
      EXPECT_LT(Beta(std::log(d), p), 0.0) << d;
      EXPECT_GT(ConnectivityPotential(std::log(d), p), 0.0) << d;
    }
    EXPECT_EQ(Beta(std::log(p.alpha_bar), p), 0.0);
    EXPECT_EQ(ConnectivityPotential(std::log(p.alpha_bar), p), 0.0);
    for (double f : {1.0000001, 1.5, 10.0, 1e10}) {
      EXPECT_EQ(Beta(std::log(f * p.alpha_bar), p), 0.0);
      EXPECT_EQ(ConnectivityPotential(std::log(f * p.alpha_bar), p), 0.0);
    }
    EXPECT_EQ(Beta(std::numeric_limits<double>::infinity(), p), 0.0);
  }
}

TEST(Connectivity, BetaAndVcAtOrBelowAlphaAreZeroAsTheFormulaGives) {
  const ConnectivityParams p{2.0, 10.0};
  for (double d : {2.0, 1.9, 1.0, 1e-3}) {
    EXPECT_EQ(Beta(std::log(d), p), 0.0) << d;
    EXPECT_EQ(ConnectivityPotential(std::log(d), p), 0.0) << d;
  }
  // Disconnected graphs have log D = -inf.
  EXPECT_EQ(Beta(-std::numeric_limits<double>::infinity(), p), 0.0);
  EXPECT_EQ(Beta(-std::numeric_limits<double>::infinity(), ConnectivityParams{0.0, 1.0}), 0.0);
  EXPECT_EQ(ConnectivityPotential(-std::numeric_limits<double>::infinity(), p), 0.0);
}

TEST(Connectivity, BetaBlowsUpAsDApproachesAlpha) {
  for (const ConnectivityParams p :
       {ConnectivityParams{2.0, 10.0}, ConnectivityParams{0.5, 64.0}}) {
    double prev = 0.0;
    for (double eps : {1e-1, 1e-2, 1e-3, 1e-4, 1e-6, 1e-8}) {
      const double b = Beta(std::log(p.alpha * (1.0 + eps)), p);
      EXPECT_LT(b, prev) << eps;  // ever more negative
      EXPECT_TRUE(std::isfinite(b));
      prev = b;
    }
    EXPECT_LT(prev, -1e15);
    EXPECT_GT(ConnectivityPotential(std::log(p.alpha * (1.0 + 1e-8)), p), 1e14);
  }
  // alpha = 0: D -> 0 is the barrier.
  const ConnectivityParams p0{0.0, 1.0};
  EXPECT_LT(Beta(std::log(1e-6), p0), -1e11);
  EXPECT_LT(Beta(std::log(1e-100), p0), -1e199);
  // Below ~1e-77 beta overflows; below ~1e-154 (D / alpha_bar)^2 underflows too: still the
  // barrier at its limit, never "D <= alpha" while the graph is connected.
  for (double log_d : {std::log(1e-80), std::log(1e-200), -5000.0}) {
    EXPECT_EQ(Beta(log_d, p0), -std::numeric_limits<double>::infinity()) << log_d;
    EXPECT_EQ(ConnectivityPotential(log_d, p0), std::numeric_limits<double>::infinity()) << log_d;
  }
}

TEST(Connectivity, BetaAndVcMatchThePaperFormulaDirectly) {
  for (const ConnectivityParams p : {ConnectivityParams{0.0, 1.0}, ConnectivityParams{0.0, 20.0},
                                     ConnectivityParams{1.0, 2.0}, ConnectivityParams{3.0, 64.0}}) {
    for (int i = 1; i < 100; ++i) {
      const double d = p.alpha + (p.alpha_bar - p.alpha) * i / 100.0;
      const double expected = PaperBeta(d, p.alpha, p.alpha_bar);
      EXPECT_NEAR(Beta(std::log(d), p), expected, 1e-10 * std::abs(expected)) << d;
      const double vc = PaperVc(d, p.alpha, p.alpha_bar);
      EXPECT_NEAR(ConnectivityPotential(std::log(d), p), vc, 1e-12 * (1.0 + vc)) << d;
    }
  }
}

TEST(Connectivity, BetaIsTheDerivativeOfVcWithRespectToLogD) {
  for (const ConnectivityParams p : {ConnectivityParams{0.0, 1.0}, ConnectivityParams{1.0, 20.0}}) {
    for (int i = 1; i < 50; ++i) {
      const double d = p.alpha + (p.alpha_bar - p.alpha) * i / 50.0;
      const double fd = test::CentralDifference(
          [&](double s) { return ConnectivityPotential(s, p); }, std::log(d), 1e-5);
      EXPECT_LE(std::abs(Beta(std::log(d), p) - fd), 1e-6 * std::max(std::abs(fd), 1e-6)) << d;
    }
  }
}

TEST(Connectivity, FiniteWhereDOverflows) {
  // log D = 5000: D = e^5000 overflows a double; alpha_bar = 1e300 is still below it.
  const ConnectivityParams p{0.0, 1e300};
  EXPECT_EQ(Beta(5000.0, p), 0.0);
  EXPECT_EQ(ConnectivityPotential(5000.0, p), 0.0);
  // No NaN for any log D, however far out.
  for (double log_d : {-5000.0, -700.0, 0.0, 690.0, 5000.0}) {
    EXPECT_FALSE(std::isnan(Beta(log_d, p))) << log_d;
    EXPECT_FALSE(std::isnan(ConnectivityPotential(log_d, p))) << log_d;
  }
}

// beta = 4 (1 - p)(s - 1) s / (s - p)^3 with s = (D / alpha_bar)^2. For alpha = 0 the true
// value is 4 (s - 1) / s^2 ~ -4 (alpha_bar / D)^4, a finite double while D / alpha_bar > ~1.2e-77;
// forming (s - p)^3 first would underflow to 0 below ~1.3e-54 and give -inf.
TEST(Connectivity, BetaFiniteForTinyDOverAlphaBar) {
  const ConnectivityParams unit{0.0, 1.0};
  for (double d : {1e-52, 1e-55, 1e-60, 1e-70, 1e-76}) {
    const double expected = -4.0 / std::pow(d, 4);  // (1 - d^2) = 1 to 1e-104
    EXPECT_TRUE(std::isfinite(Beta(std::log(d), unit))) << d;
    EXPECT_NEAR(Beta(std::log(d), unit), expected, 1e-10 * std::abs(expected)) << d;
  }
  const ConnectivityParams big{0.0, 1e300};
  EXPECT_TRUE(std::isfinite(Beta(std::log(1e240), big)));  // D / alpha_bar = 1e-60
}

TEST(Connectivity, BetaForSmallDOverAlphaBar) {
  const ConnectivityParams unit{0.0, 1.0};
  for (double d : {1e-3, 1e-10, 1e-30, 1e-50}) {
    const double expected = -4.0 * (1.0 - d * d) / std::pow(d, 4);
    EXPECT_NEAR(Beta(std::log(d), unit), expected, 1e-9 * std::abs(expected)) << d;
  }
  // Where the true beta overflows (D / alpha_bar < 1e-77), -inf is the honest answer.
  EXPECT_EQ(Beta(std::log(1e-100), unit), -std::numeric_limits<double>::infinity());
  EXPECT_EQ(Beta(std::log(1e200), ConnectivityParams{0.0, 1e300}),
            -std::numeric_limits<double>::infinity());
}

TEST(Connectivity, GradientOfVcMatchesFiniteDifferences) {
  std::mt19937 rng(21);
  for (const BumpParams& b : BothBumps()) {
    for (int n : {2, 3, 6, 12, 25, 50}) {
      for (int variant = 0; variant < 2; ++variant) {
        const Positions x =
            test::RandomConnectedConfig(rng, n, b, {.min_separation_m = 0.05 * b.rho1_m});
        const GraphAnalysis a = AnalyzeGraph(x, b);
        ASSERT_TRUE(a.connected);
        const double d = std::exp(a.log_det_m);
        ASSERT_TRUE(std::isfinite(d) && d > 0.0);
        const ConnectivityParams p{variant == 0 ? 0.0 : 0.5 * d, 2.0 * d};
        const double beta = Beta(a.log_det_m, p);
        ASSERT_LT(beta, 0.0);
        const auto vc = [&](const Positions& y) {
          return ConnectivityPotential(LogDetM(Laplacian(y, b)), p);
        };
        for (int k = 0; k < n; ++k) {
          const Eigen::Vector2d an = beta * LogDetGradient(k, x, b, a.edges);
          const Eigen::Vector2d fd = test::FiniteDifferenceGradient(vc, x, k, 1e-4 * b.rho2_m);
          EXPECT_TRUE(test::GradientMatches(an, fd, 1e-6, 1e-3 * std::abs(beta)))
              << "n=" << n << " k=" << k << " an=" << an.transpose() << " fd=" << fd.transpose();
        }
      }
    }
  }
}

TEST(Formation, PotentialAndGradient) {
  const Eigen::Vector2d x(1.0, -2.0);
  const Eigen::Vector2d goal(0.5, 0.5);
  EXPECT_DOUBLE_EQ(FormationPotential(x, goal), 0.5 * (0.25 + 6.25));
  EXPECT_EQ(FormationGradient(x, goal), Eigen::Vector2d(0.5, -2.5));
  EXPECT_EQ(FormationPotential(goal, goal), 0.0);
  EXPECT_EQ(FormationGradient(goal, goal), Eigen::Vector2d::Zero());
  std::mt19937 rng(22);
  std::uniform_real_distribution<double> u(-5.0, 5.0);
  for (int t = 0; t < 100; ++t) {
    const Eigen::Vector2d p(u(rng), u(rng));
    const Eigen::Vector2d g(u(rng), u(rng));
    Eigen::Vector2d fd;
    for (int c = 0; c < 2; ++c) {
      fd(c) = test::CentralDifference(
          [&](double s) {
            Eigen::Vector2d q = p;
            q(c) = s;
            return FormationPotential(q, g);
          },
          p(c), 1e-3);
    }
    EXPECT_TRUE(test::GradientMatches(FormationGradient(p, g), fd, 1e-6, 1e-6));
  }
}

const AvoidanceParams kAvoidTableOne{1.0, 0.45};  // Table I, experiment 2
const AvoidanceParams kAvoidSmall{0.3, 0.1};      // scaled to the motivating example

TEST(Avoidance, PairPotentialShape) {
  for (const AvoidanceParams& p : {kAvoidTableOne, kAvoidSmall, AvoidanceParams{0.7, 0.4}}) {
    EXPECT_EQ(PairAvoidancePotential(p.R_m, p), 0.0);
    EXPECT_EQ(PairAvoidancePotential(2.0 * p.R_m, p), 0.0);
    EXPECT_EQ(PairAvoidanceDerivative(p.R_m, p), 0.0);
    EXPECT_EQ(PairAvoidanceDerivative(3.0 * p.R_m, p), 0.0);
    EXPECT_EQ(PairAvoidancePotential(p.r_m, p), 0.0);  // barrier "failed": zero, as the formula
    EXPECT_EQ(PairAvoidancePotential(0.5 * p.r_m, p), 0.0);
    EXPECT_EQ(PairAvoidanceDerivative(0.5 * p.r_m, p), 0.0);
    double prev = 0.0;
    for (int i = 199; i >= 1; --i) {  // from R down to r: growing, derivative negative
      const double d = p.r_m + (p.R_m - p.r_m) * i / 200.0;
      const double v = PairAvoidancePotential(d, p);
      EXPECT_GT(v, prev) << d;
      EXPECT_LT(PairAvoidanceDerivative(d, p), 0.0) << d;
      const double u = (d * d - p.R_m * p.R_m) / (d * d - p.r_m * p.r_m);
      EXPECT_NEAR(v, u * u, 1e-12 * (1.0 + u * u));
      const double paper = 4.0 * d * (p.R_m * p.R_m - p.r_m * p.r_m) * (d * d - p.R_m * p.R_m) /
                           std::pow(d * d - p.r_m * p.r_m, 3);
      EXPECT_NEAR(PairAvoidanceDerivative(d, p), paper, 1e-10 * std::abs(paper)) << d;
      prev = v;
    }
    EXPECT_GT(PairAvoidancePotential(p.r_m * (1.0 + 1e-9), p), 1e15);
  }
}

TEST(Avoidance, PairDerivativeMatchesFiniteDifferences) {
  for (const AvoidanceParams& p : {kAvoidTableOne, kAvoidSmall}) {
    const double scale = std::abs(PairAvoidanceDerivative(0.5 * (p.r_m + p.R_m), p));
    for (int i = 1; i < 200; ++i) {
      const double d = p.r_m + (p.R_m - p.r_m) * i / 200.0;
      const double h = 1e-4 * (d - p.r_m);  // the barrier's scale shrinks towards r
      const double fd =
          test::CentralDifference([&](double s) { return PairAvoidancePotential(s, p); }, d, h);
      EXPECT_LE(std::abs(PairAvoidanceDerivative(d, p) - fd),
                1e-6 * std::max(std::abs(fd), 1e-6 * scale))
          << d;
    }
  }
}

TEST(Avoidance, TotalIsTheSumOverPairs) {
  std::mt19937 rng(23);
  std::uniform_real_distribution<double> u(0.0, 3.0);
  for (int t = 0; t < 20; ++t) {
    const int n = 2 + t;
    Positions x(2, n);
    for (int k = 0; k < n; ++k) x.col(k) = Eigen::Vector2d(u(rng), u(rng));
    double sum = 0.0;
    for (int i = 0; i < n; ++i) {
      for (int j = 0; j < n; ++j) {
        if (i != j)
          sum += 0.5 * PairAvoidancePotential((x.col(i) - x.col(j)).norm(), kAvoidTableOne);
      }
    }
    EXPECT_NEAR(AvoidancePotential(x, kAvoidTableOne), sum, 1e-12 * (1.0 + sum));
  }
}

TEST(Avoidance, GradientMatchesFiniteDifferences) {
  std::mt19937 rng(24);
  int active_pairs = 0;
  for (int which = 0; which < 2; ++which) {
    const BumpParams b = which == 0 ? test::kTableOne : test::kMotivating;
    const AvoidanceParams p = which == 0 ? kAvoidTableOne : kAvoidSmall;
    for (int n : {2, 3, 5, 10, 20, 35, 50}) {
      // Placement steps from rho1 (inside R): many pairs in (r, R), none closer than 1.2 r.
      test::ConfigOptions opt;
      opt.step_lo = -0.05;
      opt.step_hi = 0.3;
      opt.min_separation_m = 1.2 * p.r_m;
      const Positions x = test::RandomConnectedConfig(rng, n, b, opt);
      ASSERT_EQ(x.cols(), n);
      for (int i = 0; i < n; ++i) {
        for (int j = i + 1; j < n; ++j) {
          const double d = (x.col(i) - x.col(j)).norm();
          if (d > p.r_m && d < p.R_m) ++active_pairs;
        }
      }
      const auto va = [&](const Positions& y) { return AvoidancePotential(y, p); };
      for (int k = 0; k < n; ++k) {
        const Eigen::Vector2d an = AvoidanceGradient(k, x, p);
        const Eigen::Vector2d fd = test::FiniteDifferenceGradient(va, x, k, 1e-5 * p.r_m);
        EXPECT_TRUE(test::GradientMatches(an, fd, 1e-6, 1e-4))
            << "n=" << n << " k=" << k << " an=" << an.transpose() << " fd=" << fd.transpose();
      }
    }
  }
  EXPECT_GT(active_pairs, 100);
}

TEST(Avoidance, GradientIsRepulsiveAndSumsToZero) {
  Positions x(2, 2);
  x << 0.0, 0.6, 0.0, 0.0;
  const Eigen::Vector2d g0 = AvoidanceGradient(0, x, kAvoidTableOne);
  EXPECT_GT(g0.x(), 0.0);  // -grad points away from the other robot
  EXPECT_EQ(g0.y(), 0.0);
  EXPECT_EQ(g0 + AvoidanceGradient(1, x, kAvoidTableOne), Eigen::Vector2d::Zero());
  x(0, 1) = 1.5;  // beyond R
  EXPECT_EQ(AvoidanceGradient(0, x, kAvoidTableOne), Eigen::Vector2d::Zero());
}

TEST(Avoidance, GridGradientEqualsTheAllRobotsSumBitForBit) {
  std::mt19937 rng(61);
  int active = 0;
  for (const int n : {1, 2, 30, 300}) {
    for (const double side : {0.5, 3.0, 20.0}) {  // crowded (robots inside r) to sparse
      const Positions x = test::UniformConfig(rng, n, side);
      for (const double cell : {kAvoidTableOne.R_m, 2.5 * kAvoidTableOne.R_m}) {
        const NeighbourGrid grid(x, cell);
        for (int k = 0; k < n; ++k) {
          const Eigen::Vector2d want = AvoidanceGradient(k, x, kAvoidTableOne);
          EXPECT_EQ(AvoidanceGradient(k, grid, kAvoidTableOne), want) << n << " " << side;
          active += want.norm() > 0.0 ? 1 : 0;
        }
      }
    }
  }
  EXPECT_GT(active, 500);
}

}  // namespace
}  // namespace swarm
