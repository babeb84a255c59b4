#pragma once
/// @file The distance-weighted graph of section II: Laplacian L, D = det(P^T L P), lambda2 and
/// the effective resistances that the connectivity gradient needs.

#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <optional>
#include <span>
#include <vector>

#include "swarm/core/bump.hpp"
#include "swarm/core/types.hpp"

namespace swarm {

/// Weighted Laplacian L (N x N) of section II with w_ij = psi(d_ij). Dimensionless.
Eigen::MatrixXd Laplacian(const Positions& positions, const BumpParams& bump);

/// The same L as a sparse matrix, O(N log N + pairs): the pairs closer than rho2 come from a
/// NeighbourGrid with cell rho2 instead of all N^2 pairs. Every entry equals Laplacian()'s bit for
/// bit; a pair closer than rho2 whose weight underflowed to 0 is stored as an explicit zero.
Eigen::SparseMatrix<double> SparseLaplacian(const Positions& positions, const BumpParams& bump);

/// log D with D = det(M) = det(P^T L P), the product of the N-1 largest eigenvalues of L.
/// By the matrix-tree theorem D = N * det(L with its last row and column removed), so P is never
/// formed; a Cholesky factor gives the log without overflow (D's maximum is N^(N-1)).
/// Returns -infinity when L has a second zero eigenvalue (the graph is disconnected).
double LogDetM(const Eigen::MatrixXd& laplacian);

/// lambda2(L), the second-smallest eigenvalue (dense symmetric solver, O(N^3)).
double Lambda2(const Eigen::MatrixXd& laplacian);

/// What the sparse lambda2 keeps from one call to the next (one per swarm, e.g. the
/// coordinator's): its last eigenvector, from which the next call starts its iteration. A state
/// whose size is not N is ignored (the call then starts from a fixed pseudo-random vector).
struct Lambda2WarmStart {
  Eigen::VectorXd vector;         ///< Unit eigenvector of lambda2 (N entries, mean 0), or empty.
  int operator_applications = 0;  ///< Solves the last call needed (a diagnostic).
  bool converged = false;         ///< Whether the last call met its tolerance.
};

/// P M^-1 P^T, the N x N matrix that stands for M^-1 independently of the choice of P: the
/// Moore-Penrose pseudo-inverse L^+ of a connected graph's Laplacian. Requires connectivity.
Eigen::MatrixXd LaplacianPseudoInverse(const Eigen::MatrixXd& laplacian);

/// One edge whose weight changes with distance (rho1 < d_ij < rho2), with its effective
/// resistance R_ij = (e_i - e_j)^T L^+ (e_i - e_j). The paper's gamma_ij (Prop. IV.2) is R_ij / 2.
struct EdgeFactor {
  int i = 0;  ///< Smaller robot index.
  int j = 0;  ///< Larger robot index.
  double resistance = 0.0;
};

/// Everything global about the graph that one tick needs: connectivity, log D and the factors
/// of every edge in transition, and lambda2 where asked for.
struct GraphAnalysis {
  bool connected = false;
  double log_det_m = 0.0;         ///< log D; -infinity when disconnected.
  std::vector<EdgeFactor> edges;  ///< Sorted by (i, j); empty when disconnected.
  std::optional<double> lambda2;  ///< Only from the overloads that take a Lambda2WarmStart.
};

/// Robot count from which AnalyzeGraph (and the other functions that choose) take the sparse
/// path, for finite positions (a diverged run's go the dense way). Below it the dense path runs,
/// which is faster there and is bit for bit what the runtime computed before the sparse path
/// existed (the shipped scenarios' runs and results depend on that); docs/benchmarks.md.
inline constexpr Eigen::Index kSparseGraphMinRobots = 64;

/// Analyses the graph of the given positions (see GraphAnalysis): AnalyzeGraphDense below
/// kSparseGraphMinRobots robots, AnalyzeGraphSparse from there on.
GraphAnalysis AnalyzeGraph(const Positions& positions, const BumpParams& bump);

/// The same, plus lambda2: Lambda2(Laplacian(...)) on the dense path, the sparse lambda2 from
/// the same factorization (warm-started from `lambda2`, which it updates) on the sparse path.
GraphAnalysis AnalyzeGraph(const Positions& positions, const BumpParams& bump,
                           Lambda2WarmStart& lambda2);

/// Dense path: O(N^2) for the weights plus a dense Cholesky and triangular inverse of the
/// reduced Laplacian (the last robot grounded), O(N^3).
GraphAnalysis AnalyzeGraphDense(const Positions& positions, const BumpParams& bump);

/// Sparse path, O(N log N + pairs + fill): pairs from a NeighbourGrid, the reduced Laplacian
/// (grounded at the robot nearest the centroid) as a sparse matrix, its LDL^T factor in an
/// approximate-minimum-degree ordering, and the resistances of the edges in transition from the
/// entries of the inverse on the factor's pattern (selected inversion, Takahashi's recurrences).
/// The verdict "disconnected" uses the dense path's test on the LDL^T pivots (see graph.cpp).
/// With `lambda2` non-null it also computes lambda2: Lanczos on L^+ (applied through the same
/// factor, so the constant vector is deflated), warm-started from and updating `*lambda2`;
/// 0 when disconnected. Agrees with the dense path to about 1e-12 relative (tests/core).
GraphAnalysis AnalyzeGraphSparse(const Positions& positions, const BumpParams& bump,
                                 Lambda2WarmStart* lambda2 = nullptr);

/// lambda2 alone on the sparse path: the pairs, the factor and Lanczos of AnalyzeGraphSparse,
/// without the selected inversion. Warm-started from and updating `*lambda2` when non-null;
/// 0 for fewer than two robots or a disconnected graph.
double Lambda2Sparse(const Positions& positions, const BumpParams& bump,
                     Lambda2WarmStart* lambda2 = nullptr);

/// log D alone on the sparse path: the pairs and the factor of AnalyzeGraphSparse, without the
/// selected inversion; -infinity when disconnected, 0 for fewer than two robots.
double LogDetMSparse(const Positions& positions, const BumpParams& bump);

/// d(log D)/d x_k = tr(M^-1 dM/dx_k) (Jacobi's formula, section IV-A), in 1/m, from the edge
/// factors of AnalyzeGraph: sum over edges (k, j) of psi'(d_kj) R_kj (x_k - x_j) / d_kj.
/// Scans the whole list, O(edges).
Eigen::Vector2d LogDetGradient(int k, const Positions& positions, const BumpParams& bump,
                               std::span<const EdgeFactor> edges);

/// For each robot, the positions in one edge list of the edges that touch it, ascending. Built
/// once per tick in O(N + edges), so that a robot's connectivity gradient costs O(its edges).
class EdgeIncidence {
 public:
  EdgeIncidence() = default;
  /// Indexes `edges` (robot indices in [0, robot_count)).
  EdgeIncidence(Eigen::Index robot_count, std::span<const EdgeFactor> edges);
  /// Positions in the edge list of robot k's edges, ascending.
  std::span<const int> EdgesOf(int k) const;
  /// Robots indexed.
  Eigen::Index robot_count() const { return static_cast<Eigen::Index>(first_.size()) - 1; }

 private:
  std::vector<int> first_{0};  // robot k's entries are slots_[first_[k] .. first_[k + 1])
  std::vector<int> slots_;
};

/// LogDetGradient from an EdgeIncidence of the same `edges`, O(robot k's edges): the same terms
/// in the same order, so the same result bit for bit.
Eigen::Vector2d LogDetGradient(int k, const Positions& positions, const BumpParams& bump,
                               std::span<const EdgeFactor> edges, const EdgeIncidence& incidence);

/// Smallest distance between any two robots, metres (+infinity for fewer than two robots).
/// All pairs below kSparseGraphMinRobots robots; from there on the pairs of a NeighbourGrid whose
/// cell grows from about the mean spacing until it holds a pair, O(N log N) for a spread swarm.
/// Each distance is computed as the all-pairs loop does, so both give the same value bit for bit.
double MinPairDistance(const Positions& positions);

/// log D alone, without the resistances: LogDetM(Laplacian(...)) below kSparseGraphMinRobots
/// robots (bit for bit), the sparse factor's log D from there on (as AnalyzeGraphSparse's);
/// -infinity when disconnected, 0 for fewer than two robots.
double LogDetMOf(const Positions& positions, const BumpParams& bump);

/// lambda2 alone: Lambda2(Laplacian(...)) below kSparseGraphMinRobots robots (bit for bit),
/// Lambda2Sparse warm-started from and updating `state` from there on; 0 for fewer than two.
double Lambda2Of(const Positions& positions, const BumpParams& bump, Lambda2WarmStart& state);

}  // namespace swarm
