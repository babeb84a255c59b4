// Oracle tests of the sparse graph path (swarm/core/graph.hpp): AnalyzeGraphSparse and its
// lambda2 against the dense path, which stays the reference.

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "random_config.hpp"
#include "swarm/core/controller.hpp"
#include "swarm/core/graph.hpp"
#include "swarm/core/potentials.hpp"

namespace swarm {
namespace {

using test::kTableOne;

double Relative(double got, double want) {
  return std::abs(got - want) / std::max(std::abs(want), std::numeric_limits<double>::min());
}

// Worst relative differences of one comparison, for the test's record.
struct Worst {
  double log_d = 0.0;
  double resistance = 0.0;
  double lambda2 = 0.0;               // against the pseudo-inverse route
  double lambda2_dense_solver = 0.0;  // against Lambda2(L)
};

// lambda2 from the dense pseudo-inverse: 1 / (largest eigenvalue of L^+). The dense eigensolver
// on L itself is accurate to about eps * lambda_max in absolute terms, which for a swarm with a
// nearly cut robot (lambda2 / lambda_max ~ 1e-10) is no relative accuracy at all; the largest
// eigenvalue of L^+ is computed to eps relative, and L^+ comes from a Cholesky factor of the
// (diagonally dominant) reduced Laplacian, accurate for its small eigenvalues too.
double Lambda2ViaPseudoInverse(const Eigen::MatrixXd& l) {
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> s(LaplacianPseudoInverse(l),
                                                         Eigen::EigenvaluesOnly);
  return 1.0 / s.eigenvalues()(l.rows() - 1);
}

// The sparse analysis (with lambda2, cold) against the dense one: the same verdict, the same
// edges, log D, every R_ij and lambda2 to 1e-9 relative. lambda2 is checked against both dense
// routes: Lambda2(L) to 1e-9 relative or its own absolute accuracy (64 eps lambda_max), whichever
// is larger, and the pseudo-inverse route to 1e-9 relative.
void ExpectSparseMatchesDense(const Positions& x, const BumpParams& b, const std::string& what,
                              Worst& worst) {
  const GraphAnalysis dense = AnalyzeGraphDense(x, b);
  Lambda2WarmStart cold;
  const GraphAnalysis sparse = AnalyzeGraphSparse(x, b, &cold);
  ASSERT_EQ(sparse.connected, dense.connected) << what;
  ASSERT_TRUE(sparse.lambda2.has_value());
  const Eigen::Index n = x.cols();
  if (!dense.connected) {
    EXPECT_EQ(sparse.log_det_m, -std::numeric_limits<double>::infinity()) << what;
    EXPECT_TRUE(sparse.edges.empty()) << what;
    EXPECT_EQ(*sparse.lambda2, 0.0) << what;
    EXPECT_EQ(Lambda2Sparse(x, b), 0.0) << what;
    return;
  }
  const double log_d_scale = std::max(1.0, std::abs(dense.log_det_m));
  EXPECT_LE(std::abs(sparse.log_det_m - dense.log_det_m), 1e-9 * log_d_scale) << what;
  worst.log_d = std::max(worst.log_d, std::abs(sparse.log_det_m - dense.log_det_m) / log_d_scale);
  ASSERT_EQ(sparse.edges.size(), dense.edges.size()) << what;
  for (std::size_t e = 0; e < dense.edges.size(); ++e) {
    ASSERT_EQ(sparse.edges[e].i, dense.edges[e].i) << what;
    ASSERT_EQ(sparse.edges[e].j, dense.edges[e].j) << what;
    const double rel = Relative(sparse.edges[e].resistance, dense.edges[e].resistance);
    EXPECT_LE(rel, 1e-9) << what << " edge " << dense.edges[e].i << "-" << dense.edges[e].j;
    worst.resistance = std::max(worst.resistance, rel);
  }
  if (n >= 2) {
    const Eigen::MatrixXd l = Laplacian(x, b);
    const double want = Lambda2(l);
    const double lambda_max = l.diagonal().maxCoeff() * 2.0;  // Gershgorin bound
    EXPECT_LE(std::abs(*sparse.lambda2 - want),
              std::max(1e-9 * want, 64.0 * std::numeric_limits<double>::epsilon() * lambda_max))
        << what << " lambda2 " << *sparse.lambda2 << " vs " << want;
    const double rel = Relative(*sparse.lambda2, Lambda2ViaPseudoInverse(l));
    EXPECT_LE(rel, 1e-9) << what << " lambda2 " << *sparse.lambda2;
    EXPECT_EQ(Lambda2Sparse(x, b), *sparse.lambda2) << what;  // the same factor and start
    EXPECT_TRUE(cold.converged) << what;
    EXPECT_EQ(cold.vector.size(), n);
    worst.lambda2 = std::max(worst.lambda2, rel);
    worst.lambda2_dense_solver =
        std::max(worst.lambda2_dense_solver, Relative(*sparse.lambda2, want));
  }
}

void Record(const Worst& worst) {
  ::testing::Test::RecordProperty("worst_log_d", test::Sci(worst.log_d));
  ::testing::Test::RecordProperty("worst_resistance", test::Sci(worst.resistance));
  ::testing::Test::RecordProperty("worst_lambda2", test::Sci(worst.lambda2));
  ::testing::Test::RecordProperty("worst_lambda2_dense_solver",
                                  test::Sci(worst.lambda2_dense_solver));
}

// A chain along x with every link in transition (rho1 + 0.5 (rho2 - rho1) apart), shuffled so
// the index order is not the chain's order.
Positions Chain(int n, const BumpParams& b, std::mt19937& rng) {
  std::vector<int> order(static_cast<std::size_t>(n));
  std::iota(order.begin(), order.end(), 0);
  std::shuffle(order.begin(), order.end(), rng);
  const double step = b.rho1_m + 0.5 * (b.rho2_m - b.rho1_m);
  Positions x(2, n);
  for (int k = 0; k < n; ++k) x.col(order[static_cast<std::size_t>(k)]) << step * k, 0.0;
  return x;
}

TEST(SparseGraph, RandomConnectedGraphsOfSeveralDensities) {
  std::mt19937 rng(51);
  Worst worst;
  // Tree-walk placements: short steps make dense clusters, long ones sparse webs.
  const test::ConfigOptions dense_opts{.step_lo = 0.0, .step_hi = 0.25};
  const test::ConfigOptions medium_opts{};
  const test::ConfigOptions sparse_opts{.step_lo = 0.5, .step_hi = 0.95};
  for (const BumpParams& b : test::BothBumps()) {
    for (const int n : {3, 10, 33, 100, 260}) {
      for (const test::ConfigOptions* opt : {&dense_opts, &medium_opts, &sparse_opts}) {
        const Positions x = test::RandomConnectedConfig(rng, n, b, *opt);
        ASSERT_EQ(x.cols(), n);
        ExpectSparseMatchesDense(x, b, "tree walk n=" + std::to_string(n), worst);
      }
    }
  }
  // The benchmark's kind of swarm at N = 512: uniform on a square, about 11 others within rho2.
  ExpectSparseMatchesDense(test::UniformConfig(rng, 512, 1.2 * std::sqrt(512.0)), kTableOne,
                           "uniform n=512", worst);
  Record(worst);
}

TEST(SparseGraph, UniformScatterConnectedOrNot) {
  std::mt19937 rng(52);
  Worst worst;
  int connected = 0;
  int disconnected = 0;
  for (const double density_side : {0.8, 1.2, 1.8}) {
    for (const int n : {20, 64, 150}) {
      for (int rep = 0; rep < 3; ++rep) {
        const Positions x = test::UniformConfig(rng, n, density_side * std::sqrt(double(n)));
        ExpectSparseMatchesDense(x, kTableOne, "uniform n=" + std::to_string(n), worst);
        (AnalyzeGraphDense(x, kTableOne).connected ? connected : disconnected) += 1;
      }
    }
  }
  EXPECT_GT(connected, 5);
  EXPECT_GT(disconnected, 5);
  Record(worst);
}

TEST(SparseGraph, ChainsCompleteGraphsAndTheSmallestSwarms) {
  std::mt19937 rng(53);
  Worst worst;
  for (const BumpParams& b : test::BothBumps()) {
    for (const int n : {2, 3, 8, 64, 300}) {
      ExpectSparseMatchesDense(Chain(n, b, rng), b, "chain n=" + std::to_string(n), worst);
    }
    for (const int n : {2, 3, 9, 60, 200}) {
      ExpectSparseMatchesDense(test::CompleteGraphConfig(n, b.rho1_m, 500 + n), b,
                               "complete n=" + std::to_string(n), worst);
    }
    // N = 1: connected, log D = 0 (the empty product), no edges, lambda2 0 by convention.
    Positions one(2, 1);
    one << 0.3, -0.2;
    Lambda2WarmStart state;
    const GraphAnalysis a = AnalyzeGraphSparse(one, b, &state);
    EXPECT_TRUE(a.connected);
    EXPECT_EQ(a.log_det_m, AnalyzeGraphDense(one, b).log_det_m);
    EXPECT_TRUE(a.edges.empty());
    EXPECT_EQ(a.lambda2, 0.0);
    // N = 2 in transition, beyond rho2, and exactly at rho2 (weight 0).
    for (const double d : {0.5 * (b.rho1_m + b.rho2_m), 0.5 * b.rho1_m, 1.5 * b.rho2_m, b.rho2_m}) {
      Positions two(2, 2);
      two << 0.0, d, 1.0, 1.0;
      ExpectSparseMatchesDense(two, b, "two at " + std::to_string(d), worst);
    }
  }
  // The longest chain: lambda2 / lambda_max ~ (pi / N)^2, the worst-conditioned graph here.
  ExpectSparseMatchesDense(Chain(512, kTableOne, rng), kTableOne, "chain n=512", worst);
  // A complete graph has lambda2 = N exactly (all non-zero eigenvalues N).
  Lambda2WarmStart state;
  EXPECT_NEAR(
      *AnalyzeGraphSparse(test::CompleteGraphConfig(300, 0.7, 7), kTableOne, &state).lambda2, 300.0,
      1e-9 * 300.0);
  Record(worst);
}

TEST(SparseGraph, DisconnectedGraphs) {
  std::mt19937 rng(54);
  Worst worst;
  for (const BumpParams& b : test::BothBumps()) {
    for (const int n : {2, 3, 6, 50, 300}) {
      // Two connected clusters, the second far beyond rho2, columns interleaved.
      const int n1 = std::max(1, n / 3);
      Positions x(2, n);
      x.leftCols(n1) = test::RandomConnectedConfig(rng, n1, b);
      x.rightCols(n - n1) = test::RandomConnectedConfig(rng, n - n1, b).colwise() +
                            Eigen::Vector2d(1000.0 * b.rho2_m, 0.0);
      std::vector<int> perm(static_cast<std::size_t>(n));
      std::iota(perm.begin(), perm.end(), 0);
      std::shuffle(perm.begin(), perm.end(), rng);
      Positions y(2, n);
      for (int i = 0; i < n; ++i) y.col(i) = x.col(perm[static_cast<std::size_t>(i)]);
      ASSERT_FALSE(AnalyzeGraphDense(y, b).connected);
      ExpectSparseMatchesDense(y, b, "two clusters n=" + std::to_string(n), worst);
    }
    // An isolated robot next to a swarm (the ground's component is the big one, or the lone one).
    for (const int lone : {0, 40}) {
      Positions x = test::RandomConnectedConfig(rng, 41, b);
      x.col(lone) = Eigen::Vector2d(-100.0 * b.rho2_m, 0.0);
      ExpectSparseMatchesDense(x, b, "isolated robot", worst);
    }
  }
}

TEST(SparseGraph, SparseLaplacianHasTheDenseEntriesBitForBit) {
  std::mt19937 rng(55);
  for (const BumpParams& b : test::BothBumps()) {
    for (const int n : {1, 2, 40, 200}) {
      const Positions x = test::UniformConfig(rng, n, b.rho2_m * std::sqrt(double(n)));
      const Eigen::MatrixXd dense = Laplacian(x, b);
      const Eigen::MatrixXd sparse = Eigen::MatrixXd(SparseLaplacian(x, b));
      EXPECT_EQ((sparse - dense).cwiseAbs().maxCoeff(), 0.0) << n;
    }
  }
}

TEST(SparseGraph, ResultsDoNotDependOnTheRobotsOrder) {
  // Another order grounds another robot and eliminates in another order: same results to
  // round-off, and the same edges once mapped back.
  std::mt19937 rng(56);
  const Positions x = test::RandomConnectedConfig(rng, 200, kTableOne);
  std::vector<int> perm(200);
  std::iota(perm.begin(), perm.end(), 0);
  std::shuffle(perm.begin(), perm.end(), rng);
  Positions y(2, 200);
  for (int i = 0; i < 200; ++i) y.col(perm[static_cast<std::size_t>(i)]) = x.col(i);
  Lambda2WarmStart sx;
  Lambda2WarmStart sy;
  const GraphAnalysis ax = AnalyzeGraphSparse(x, kTableOne, &sx);
  const GraphAnalysis ay = AnalyzeGraphSparse(y, kTableOne, &sy);
  EXPECT_NEAR(ax.log_det_m, ay.log_det_m, 1e-12 * std::abs(ax.log_det_m));
  EXPECT_NEAR(*ax.lambda2, *ay.lambda2, 1e-10 * *ax.lambda2);
  ASSERT_EQ(ax.edges.size(), ay.edges.size());
  for (const EdgeFactor& e : ax.edges) {
    const int i =
        std::min(perm[static_cast<std::size_t>(e.i)], perm[static_cast<std::size_t>(e.j)]);
    const int j =
        std::max(perm[static_cast<std::size_t>(e.i)], perm[static_cast<std::size_t>(e.j)]);
    const auto it = std::find_if(ay.edges.begin(), ay.edges.end(),
                                 [&](const EdgeFactor& f) { return f.i == i && f.j == j; });
    ASSERT_NE(it, ay.edges.end());
    EXPECT_NEAR(it->resistance, e.resistance, 1e-12 * e.resistance);
  }
}

TEST(SparseGraph, WarmStartFollowsAMovingSwarm) {
  // A swarm drifting for 30 ticks: the warm-started lambda2 matches the dense one at every tick
  // and needs no more operator applications than a cold start.
  std::mt19937 rng(57);
  std::normal_distribution<double> step(0.0, 0.01);
  Positions x = test::RandomConnectedConfig(rng, 150, kTableOne, {.step_lo = 0.05, .step_hi = 0.4});
  Lambda2WarmStart warm;
  int warm_total = 0;
  int cold_total = 0;
  for (int tick = 0; tick < 30; ++tick) {
    for (int k = 0; k < x.cols(); ++k) x.col(k) += Eigen::Vector2d(step(rng), step(rng));
    const GraphAnalysis a = AnalyzeGraphSparse(x, kTableOne, &warm);
    if (!a.connected) break;
    const double want = Lambda2(Laplacian(x, kTableOne));
    EXPECT_LE(Relative(*a.lambda2, want), 1e-9) << tick;
    EXPECT_TRUE(warm.converged);
    Lambda2WarmStart cold;
    AnalyzeGraphSparse(x, kTableOne, &cold);
    if (tick > 0) {
      warm_total += warm.operator_applications;
      cold_total += cold.operator_applications;
    }
  }
  EXPECT_LE(warm_total, cold_total);
  RecordProperty("applications_warm", warm_total);
  RecordProperty("applications_cold", cold_total);
  // A state of another size is ignored.
  Lambda2WarmStart stale;
  stale.vector = Eigen::VectorXd::Ones(7);
  const GraphAnalysis a = AnalyzeGraphSparse(x, kTableOne, &stale);
  EXPECT_EQ(stale.vector.size(), x.cols());
  EXPECT_NEAR(*a.lambda2, Lambda2(Laplacian(x, kTableOne)), 1e-9 * *a.lambda2);
}

// The all-pairs loops the large-swarm paths replace (the code below kSparseGraphMinRobots).
double MinPairDistanceAllPairs(const Positions& x) {
  double best = std::numeric_limits<double>::infinity();
  for (Eigen::Index i = 0; i < x.cols(); ++i) {
    for (Eigen::Index j = i + 1; j < x.cols(); ++j)
      best = std::min(best, (x.col(i) - x.col(j)).norm());
  }
  return best;
}

double AvoidancePotentialAllPairs(const Positions& x, const AvoidanceParams& p) {
  double total = 0.0;
  for (Eigen::Index i = 0; i < x.cols(); ++i) {
    for (Eigen::Index j = i + 1; j < x.cols(); ++j) {
      total += PairAvoidancePotential((x.col(i) - x.col(j)).norm(), p);
    }
  }
  return total;
}

// Swarms of several shapes at and above the threshold: random trees (dense and sparse
// placements), a uniform scatter, robots on a line, coincident robots, two far clusters.
std::vector<std::pair<std::string, Positions>> LargeSwarms(std::mt19937& rng) {
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  const auto uniform = [&](int n, double half_width_m) {
    Positions x(2, n);
    for (double& v : x.reshaped()) v = half_width_m * unit(rng);
    return x;
  };
  std::vector<std::pair<std::string, Positions>> out;
  for (const int n : {int(kSparseGraphMinRobots), 200, 700}) {
    out.emplace_back("tree " + std::to_string(n), test::RandomConnectedConfig(rng, n, kTableOne));
    test::ConfigOptions spread;
    spread.step_lo = 0.7;
    spread.step_hi = 0.95;
    out.emplace_back("spread tree " + std::to_string(n),
                     test::RandomConnectedConfig(rng, n, kTableOne, spread));
    const Positions scatter = uniform(n, 20.0);
    out.emplace_back("scatter " + std::to_string(n), scatter);
    out.emplace_back("chain " + std::to_string(n), Chain(n, kTableOne, rng));
    Positions twins = scatter;
    twins.col(n - 1) = twins.col(n / 2);
    out.emplace_back("coincident pair " + std::to_string(n), twins);
    Positions clusters = uniform(n, 1.0);
    clusters.rightCols(n / 2).array() += 1e4;
    out.emplace_back("two clusters " + std::to_string(n), clusters);
  }
  return out;
}

// What `swarm sim` and the recorder compute every tick for large swarms (Diagnose, the guard's
// prediction): the same minimum distance and avoidance potential as the all-pairs loops, bit
// for bit; log D as AnalyzeGraphSparse's, bit for bit; lambda2 as the dense solver's to 1e-9.
TEST(SparseGraph, LargeSwarmDiagnosticsMatchTheAllPairsLoops) {
  std::mt19937 rng(61);
  const AvoidanceParams avoid{1.0, 0.25};
  for (const auto& [what, x] : LargeSwarms(rng)) {
    EXPECT_EQ(MinPairDistance(x), MinPairDistanceAllPairs(x)) << what;
    EXPECT_EQ(AvoidancePotential(x, avoid), AvoidancePotentialAllPairs(x, avoid)) << what;
    const GraphAnalysis sparse = AnalyzeGraphSparse(x, kTableOne);
    EXPECT_EQ(LogDetMOf(x, kTableOne), sparse.log_det_m) << what;
    EXPECT_EQ(LogDetMSparse(x, kTableOne), sparse.log_det_m) << what;
    if (x.cols() <= 200) {
      const Eigen::MatrixXd l = Laplacian(x, kTableOne);
      Lambda2WarmStart state;
      const double want = Lambda2(l);
      const double lambda_max = l.diagonal().maxCoeff() * 2.0;  // Gershgorin bound
      EXPECT_LE(std::abs(Lambda2Of(x, kTableOne, state) - want),
                std::max(1e-9 * want, 64.0 * std::numeric_limits<double>::epsilon() * lambda_max))
          << what;
    }
  }
}

// Below the threshold the functions are the dense ones, bit for bit.
TEST(SparseGraph, SmallSwarmDiagnosticsAreTheDenseFunctions) {
  std::mt19937 rng(62);
  const AvoidanceParams avoid{1.0, 0.25};
  for (const int n : {1, 2, 5, int(kSparseGraphMinRobots) - 1}) {
    const Positions x = test::RandomConnectedConfig(rng, n, kTableOne);
    const Eigen::MatrixXd l = Laplacian(x, kTableOne);
    Lambda2WarmStart state;
    EXPECT_EQ(LogDetMOf(x, kTableOne), LogDetM(l)) << n;
    EXPECT_EQ(Lambda2Of(x, kTableOne, state), n < 2 ? 0.0 : Lambda2(l)) << n;
    EXPECT_EQ(MinPairDistance(x), MinPairDistanceAllPairs(x)) << n;
    EXPECT_EQ(AvoidancePotential(x, avoid), AvoidancePotentialAllPairs(x, avoid)) << n;
  }
}

TEST(SparseGraph, DeterministicAndDispatchedBySize) {
  std::mt19937 rng(58);
  for (const int n : {int(kSparseGraphMinRobots) - 1, int(kSparseGraphMinRobots)}) {
    const Positions x = test::RandomConnectedConfig(rng, n, kTableOne);
    const GraphAnalysis want = n < kSparseGraphMinRobots ? AnalyzeGraphDense(x, kTableOne)
                                                         : AnalyzeGraphSparse(x, kTableOne);
    for (int rep = 0; rep < 2; ++rep) {
      const GraphAnalysis got = AnalyzeGraph(x, kTableOne);
      EXPECT_EQ(got.connected, want.connected);
      EXPECT_EQ(got.log_det_m, want.log_det_m);  // bit for bit
      ASSERT_EQ(got.edges.size(), want.edges.size());
      for (std::size_t e = 0; e < got.edges.size(); ++e) {
        EXPECT_EQ(got.edges[e].resistance, want.edges[e].resistance);
      }
    }
    // The coordinator's entry point: the same terms, and below the threshold the dense lambda2.
    ControllerParams params;
    params.bump = kTableOne;
    Lambda2WarmStart state;
    const CoordinatorTerms c = ComputeCoordinatorTerms(x, params, state);
    const ConnectivityTerms t = ComputeConnectivityTerms(x, params);
    EXPECT_EQ(c.terms.log_det_m, t.log_det_m);
    EXPECT_EQ(c.terms.beta, t.beta);
    ASSERT_EQ(c.terms.edges.size(), t.edges.size());
    for (std::size_t e = 0; e < t.edges.size(); ++e) {
      EXPECT_EQ(c.terms.edges[e].resistance, t.edges[e].resistance);
    }
    const double dense_lambda2 = Lambda2(Laplacian(x, kTableOne));
    if (n < kSparseGraphMinRobots) {
      EXPECT_EQ(c.lambda2, dense_lambda2);
    } else {
      EXPECT_NEAR(c.lambda2, dense_lambda2, 1e-9 * dense_lambda2);
    }
  }
}

}  // namespace
}  // namespace swarm
