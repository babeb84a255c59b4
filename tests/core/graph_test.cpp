// Tests for swarm/core/graph.hpp: Laplacian, log D, lambda2, L^+, resistances, grad log D.

#include "swarm/core/graph.hpp"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "random_config.hpp"

namespace swarm {
namespace {

using test::BothBumps;
using test::CompleteGraphConfig;

Eigen::VectorXd SortedEigenvalues(const Eigen::MatrixXd& l) {
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> solver(l, Eigen::EigenvaluesOnly);
  return solver.eigenvalues();  // ascending
}

TEST(Graph, LaplacianStructure) {
  std::mt19937 rng(11);
  for (const BumpParams& b : BothBumps()) {
    for (int n : {2, 5, 17, 50}) {
      const Positions x = test::RandomConnectedConfig(rng, n, b);
      ASSERT_EQ(x.cols(), n);
      const Eigen::MatrixXd l = Laplacian(x, b);
      ASSERT_EQ(l.rows(), n);
      EXPECT_LE((l - l.transpose()).cwiseAbs().maxCoeff(), 0.0);
      EXPECT_LE((l * Eigen::VectorXd::Ones(n)).cwiseAbs().maxCoeff(), 1e-12);
      for (int i = 0; i < n; ++i) {
        for (int j = 0; j < n; ++j) {
          if (i == j) continue;
          EXPECT_EQ(l(i, j), -EdgeWeight((x.col(i) - x.col(j)).norm(), b));
        }
      }
    }
  }
}

TEST(Graph, LogDetEqualsSumOfLogsOfTheLargestEigenvalues) {
  std::mt19937 rng(12);
  for (const BumpParams& b : BothBumps()) {
    for (int n = 2; n <= 50; n += (n < 10 ? 1 : 8)) {
      for (int rep = 0; rep < 3; ++rep) {
        const Positions x = test::RandomConnectedConfig(rng, n, b);
        ASSERT_EQ(x.cols(), n);
        const Eigen::MatrixXd l = Laplacian(x, b);
        const Eigen::VectorXd ev = SortedEigenvalues(l);
        ASSERT_GT(ev(1), 0.0);
        const double expected = ev.tail(n - 1).array().log().sum();
        const double got = LogDetM(l);
        // Small eigenvalues carry absolute error ~ eps * lambda_max, i.e. relative error
        // eps * lambda_max / lambda_2 in their log.
        const double tol = 1e-10 * (1.0 + std::abs(expected)) + n * 1e-14 * ev(n - 1) / ev(1);
        EXPECT_NEAR(got, expected, tol) << "n=" << n;
      }
    }
  }
}

TEST(Graph, CompleteUnitGraphGivesNToTheNMinusOne) {
  for (const BumpParams& b : BothBumps()) {
    for (int n = 1; n <= 50; ++n) {
      const Positions x = CompleteGraphConfig(n, b.rho1_m, 100 + n);
      const Eigen::MatrixXd l = Laplacian(x, b);
      EXPECT_NEAR(LogDetM(l), (n - 1) * std::log(static_cast<double>(n)),
                  1e-12 * (1.0 + n * std::log(n)))
          << n;
      if (n >= 2) {
        EXPECT_NEAR(Lambda2(l), n, 1e-10 * n);
        const GraphAnalysis g = AnalyzeGraph(x, b);
        EXPECT_TRUE(g.connected);
        EXPECT_TRUE(g.edges.empty());  // nothing in transition
        EXPECT_NEAR(g.log_det_m, (n - 1) * std::log(static_cast<double>(n)), 1e-9);
      }
    }
  }
  // D = 64 for four robots (architecture notes).
  const Positions x4 = CompleteGraphConfig(4, 0.7, 4);
  EXPECT_NEAR(std::exp(LogDetM(Laplacian(x4, test::kTableOne))), 64.0, 1e-12);
}

TEST(Graph, LogDetFiniteForAThousandRobots) {
  const int n = 1000;
  const Positions x = CompleteGraphConfig(n, test::kTableOne.rho1_m, 1000);
  const Eigen::MatrixXd l = Laplacian(x, test::kTableOne);
  const double log_d = LogDetM(l);
  EXPECT_TRUE(std::isfinite(log_d));
  EXPECT_NEAR(log_d, 999.0 * std::log(1000.0), 1e-9 * 999.0 * std::log(1000.0));
  const GraphAnalysis g = AnalyzeGraph(x, test::kTableOne);
  EXPECT_TRUE(g.connected);
  EXPECT_NEAR(g.log_det_m, log_d, 1e-9);
}

TEST(Graph, SingleRobot) {
  Positions x(2, 1);
  x << 0.3, -0.2;
  EXPECT_EQ(LogDetM(Laplacian(x, test::kTableOne)), 0.0);
  const GraphAnalysis g = AnalyzeGraph(x, test::kTableOne);
  EXPECT_TRUE(g.connected);
  EXPECT_TRUE(g.edges.empty());
  EXPECT_TRUE(std::isinf(MinPairDistance(x)));
}

TEST(Graph, DisconnectedGivesMinusInfinity) {
  std::mt19937 rng(13);
  for (const BumpParams& b : BothBumps()) {
    for (int n : {2, 3, 6, 20, 50}) {
      // Two connected clusters, the second shifted far beyond rho2.
      const int n1 = std::max(1, n / 3);
      const Positions a = test::RandomConnectedConfig(rng, n1, b);
      const Positions c = test::RandomConnectedConfig(rng, n - n1, b);
      Positions x(2, n);
      x.leftCols(n1) = a;
      x.rightCols(n - n1) = c.colwise() + Eigen::Vector2d(1000.0 * b.rho2_m, 0.0);
      // Interleave the columns so the grounded (last) robot is not special.
      std::vector<int> perm(n);
      for (int i = 0; i < n; ++i) perm[i] = i;
      std::shuffle(perm.begin(), perm.end(), rng);
      Positions y(2, n);
      for (int i = 0; i < n; ++i) y.col(i) = x.col(perm[i]);
      const Eigen::MatrixXd l = Laplacian(y, b);
      const double log_d = LogDetM(l);
      EXPECT_TRUE(std::isinf(log_d) && log_d < 0.0) << n << " " << log_d;
      const GraphAnalysis g = AnalyzeGraph(y, b);
      EXPECT_FALSE(g.connected);
      EXPECT_TRUE(std::isinf(g.log_det_m) && g.log_det_m < 0.0);
      EXPECT_TRUE(g.edges.empty());
      EXPECT_NEAR(Lambda2(l), 0.0, 1e-12 * std::max(1.0, l.diagonal().maxCoeff()));
    }
  }
  // Two robots beyond rho2, and a robot just at rho2 (weight exactly zero).
  Positions x(2, 2);
  x << 0.0, 2.3, 0.0, 0.0;
  EXPECT_FALSE(AnalyzeGraph(x, test::kTableOne).connected);
  EXPECT_EQ(LogDetM(Laplacian(x, test::kTableOne)), -std::numeric_limits<double>::infinity());
}

TEST(Graph, Lambda2PositiveIffConnected) {
  std::mt19937 rng(14);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  int connected = 0;
  int disconnected = 0;
  for (const BumpParams& b : BothBumps()) {
    for (int rep = 0; rep < 200; ++rep) {
      // Uniform scatter on a square: a mix of connected and disconnected graphs.
      const int n = 2 + rep % 12;
      const double side = b.rho2_m * (0.5 + 2.0 * u(rng));
      Positions x(2, n);
      for (int k = 0; k < n; ++k) x.col(k) = side * Eigen::Vector2d(u(rng), u(rng));
      const Eigen::MatrixXd l = Laplacian(x, b);
      const double lambda2 = Lambda2(l);
      const GraphAnalysis g = AnalyzeGraph(x, b);
      if (g.connected) {
        ++connected;
        EXPECT_GT(lambda2, 0.0);
        EXPECT_TRUE(std::isfinite(g.log_det_m));
      } else {
        ++disconnected;
        // A disconnected graph has a second zero eigenvalue (up to round-off), or its only
        // links are so weak (w < 1e-13 relative) that the analysis deems it disconnected.
        EXPECT_LE(lambda2, 1e-12 * std::max(1.0, l.diagonal().maxCoeff())) << lambda2;
      }
      // The same verdict from the dense spectrum with a relative threshold.
      const bool dense_connected = lambda2 > 1e-10 * std::max(1.0, l.diagonal().maxCoeff());
      if (dense_connected) {
        EXPECT_TRUE(g.connected);
      }
    }
  }
  EXPECT_GT(connected, 50);
  EXPECT_GT(disconnected, 50);
}

// Pseudo-inverse computed independently from the dense spectrum.
Eigen::MatrixXd DensePseudoInverse(const Eigen::MatrixXd& l) {
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> s(l);
  Eigen::VectorXd inv = Eigen::VectorXd::Zero(l.rows());
  for (Eigen::Index i = 1; i < l.rows(); ++i) inv(i) = 1.0 / s.eigenvalues()(i);
  return s.eigenvectors() * inv.asDiagonal() * s.eigenvectors().transpose();
}

TEST(Graph, PseudoInverseIdentities) {
  std::mt19937 rng(15);
  for (const BumpParams& b : BothBumps()) {
    for (int n : {2, 3, 8, 25, 50}) {
      const Positions x = test::RandomConnectedConfig(rng, n, b);
      const Eigen::MatrixXd l = Laplacian(x, b);
      const Eigen::MatrixXd g = LaplacianPseudoInverse(l);
      const double gs = g.cwiseAbs().maxCoeff();
      const double ls = l.cwiseAbs().maxCoeff();
      EXPECT_LE((l * g * l - l).cwiseAbs().maxCoeff(), 1e-9 * ls) << n;
      EXPECT_LE((g * l * g - g).cwiseAbs().maxCoeff(), 1e-9 * gs) << n;
      EXPECT_LE((g * Eigen::VectorXd::Ones(n)).cwiseAbs().maxCoeff(), 1e-10 * gs * n) << n;
      EXPECT_LE((g - g.transpose()).cwiseAbs().maxCoeff(), 1e-12 * gs) << n;
      EXPECT_LE((g - DensePseudoInverse(l)).cwiseAbs().maxCoeff(), 1e-8 * gs) << n;
    }
  }
}

TEST(Graph, EdgesAreExactlyTheTransitionPairsWithTheirResistances) {
  std::mt19937 rng(16);
  for (const BumpParams& b : BothBumps()) {
    for (int n : {2, 4, 10, 30, 50}) {
      for (int rep = 0; rep < 3; ++rep) {
        const Positions x = test::RandomConnectedConfig(rng, n, b);
        const GraphAnalysis a = AnalyzeGraph(x, b);
        ASSERT_TRUE(a.connected);
        const Eigen::MatrixXd l = Laplacian(x, b);
        EXPECT_NEAR(a.log_det_m, LogDetM(l), 1e-12 * (1.0 + std::abs(a.log_det_m)));
        const Eigen::MatrixXd g = LaplacianPseudoInverse(l);
        std::set<std::pair<int, int>> expected;
        for (int i = 0; i < n; ++i) {
          for (int j = i + 1; j < n; ++j) {
            const double d = (x.col(i) - x.col(j)).norm();
            if (d > b.rho1_m && d < b.rho2_m) expected.insert({i, j});
          }
        }
        std::set<std::pair<int, int>> got;
        for (const EdgeFactor& e : a.edges) {
          EXPECT_LT(e.i, e.j);
          EXPECT_TRUE(got.insert({e.i, e.j}).second) << "duplicate edge";
          const double r = g(e.i, e.i) + g(e.j, e.j) - 2.0 * g(e.i, e.j);
          EXPECT_NEAR(e.resistance, r, 1e-9 * r) << e.i << "-" << e.j;
          EXPECT_GT(e.resistance, 0.0);
          // Rayleigh: a resistance never exceeds that of the direct edge alone.
          const double w = EdgeWeight((x.col(e.i) - x.col(e.j)).norm(), b);
          if (w > 0.0) {
            EXPECT_LE(e.resistance, (1.0 + 1e-9) / w);
          }
        }
        EXPECT_EQ(got, expected);
        // Foster's theorem: sum over all pairs of w_ij R_ij = N - 1.
        double foster = 0.0;
        for (int i = 0; i < n; ++i) {
          for (int j = i + 1; j < n; ++j) {
            foster +=
                EdgeWeight((x.col(i) - x.col(j)).norm(), b) * (g(i, i) + g(j, j) - 2.0 * g(i, j));
          }
        }
        EXPECT_NEAR(foster, n - 1.0, 1e-8 * n);
        if (n >= 4) {
          EXPECT_GE(a.edges.size(), static_cast<std::size_t>(n - 1));
        }
      }
    }
  }
}

TEST(Graph, LogDetGradientMatchesFiniteDifferences) {
  std::mt19937 rng(17);
  double worst = 0.0;
  for (const BumpParams& b : BothBumps()) {
    for (int n : {2, 3, 5, 10, 20, 35, 50}) {
      for (int rep = 0; rep < 2; ++rep) {
        const Positions x =
            test::RandomConnectedConfig(rng, n, b, {.min_separation_m = 0.05 * b.rho1_m});
        const GraphAnalysis a = AnalyzeGraph(x, b);
        const auto log_d = [&](const Positions& y) { return LogDetM(Laplacian(y, b)); };
        const double h = 1e-4 * b.rho2_m;
        for (int k = 0; k < n; ++k) {
          const Eigen::Vector2d an = LogDetGradient(k, x, b, a.edges);
          const Eigen::Vector2d fd = test::FiniteDifferenceGradient(log_d, x, k, h);
          // Absolute floor 1e-3 / m: the round-off of the difference quotient is about
          // eps * |log D| * cond / h, i.e. ~1e-9 here.
          EXPECT_TRUE(test::GradientMatches(an, fd, 1e-6, 1e-3))
              << "n=" << n << " k=" << k << " an=" << an.transpose() << " fd=" << fd.transpose();
          worst = std::max(worst, (an - fd).norm() / std::max(fd.norm(), 1e-3));
        }
      }
    }
  }
  RecordProperty("worst_relative_error", test::Sci(worst));
}

TEST(Graph, LogDetGradientIgnoresEdgesOfOtherRobotsAndSumsToZero) {
  std::mt19937 rng(18);
  for (const BumpParams& b : BothBumps()) {
    const Positions x = test::RandomConnectedConfig(rng, 30, b);
    const GraphAnalysis a = AnalyzeGraph(x, b);
    Eigen::Vector2d sum = Eigen::Vector2d::Zero();
    double scale = 0.0;
    for (int k = 0; k < 30; ++k) {
      const Eigen::Vector2d gk = LogDetGradient(k, x, b, a.edges);
      sum += gk;
      scale = std::max(scale, gk.norm());
    }
    EXPECT_LE(sum.norm(), 1e-12 * scale * 30);
    // Translation and rotation invariance of log D: sum_k x_k^perp . grad_k = 0.
    double torque = 0.0;
    for (int k = 0; k < 30; ++k) {
      const Eigen::Vector2d gk = LogDetGradient(k, x, b, a.edges);
      torque += x(0, k) * gk(1) - x(1, k) * gk(0);
    }
    EXPECT_NEAR(torque, 0.0, 1e-10 * scale * 30 * x.cwiseAbs().maxCoeff());
  }
  Positions x(2, 3);
  x << 0.0, 1.0, 2.0, 0.0, 0.0, 0.0;
  EXPECT_EQ(LogDetGradient(1, x, test::kTableOne, {}), Eigen::Vector2d::Zero());
}

TEST(Graph, MinPairDistance) {
  Positions x(2, 4);
  x << 0.0, 3.0, 0.0, 1.0, 0.0, 4.0, 2.0, 1.0;
  EXPECT_DOUBLE_EQ(MinPairDistance(x), std::sqrt(2.0));
  Positions two(2, 2);
  two << 0.0, 0.0, 0.0, 0.0;
  EXPECT_EQ(MinPairDistance(two), 0.0);
}

}  // namespace
}  // namespace swarm
