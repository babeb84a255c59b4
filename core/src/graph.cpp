#include "swarm/core/graph.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <cassert>
#include <cmath>
#include <limits>
#include <utility>
#include <vector>

#include "pivots.hpp"
#include "swarm/core/neighbour_grid.hpp"

namespace swarm {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// The reduced Laplacian drops the last robot ("grounds" it); its inverse Z is a generalized
// inverse of L with the same effective resistances as L^+.
Eigen::LLT<Eigen::MatrixXd> FactorReduced(const Eigen::MatrixXd& laplacian) {
  const Eigen::Index n = laplacian.rows() - 1;
  return Eigen::LLT<Eigen::MatrixXd>(laplacian.topLeftCorner(n, n));
}

template <typename Llt>
double LogDetFromFactor(const Llt& llt, Eigen::Index n_robots) {
  const auto diag = llt.matrixLLT().diagonal();
  return std::log(static_cast<double>(n_robots)) + 2.0 * diag.array().log().sum();
}

template <typename Llt>
bool FactorIsRegular(const Llt& llt) {
  return llt.info() == Eigen::Success &&
         detail::PivotsAreRegular(llt.matrixLLT().diagonal().array().square());
}

// The top-left (N-1) x (N-1) block of Laplacian(positions, bump), lower triangle only, written
// into `reduced` (upper triangle untouched), with the same floating-point operations in the same
// order as Laplacian() so the values agree bit for bit. Each distance is computed once; the pairs
// with rho1 < d < rho2 are appended to `transition` (i < j, in row-major order), resistance 0.
void BuildReducedLaplacian(const Positions& positions, const BumpParams& bump,
                           Eigen::MatrixXd& reduced, std::vector<EdgeFactor>& transition) {
  const Eigen::Index n = positions.cols();
  const Eigen::Index m = n - 1;
  Eigen::VectorXd degree = Eigen::VectorXd::Zero(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    for (Eigen::Index j = i + 1; j < n; ++j) {
      const double d = (positions.col(i) - positions.col(j)).norm();
      const double w = EdgeWeight(d, bump);
      if (j < m) reduced(j, i) = -w;
      degree(i) += w;
      degree(j) += w;
      if (InTransition(d, bump)) {
        transition.push_back({static_cast<int>(i), static_cast<int>(j), 0.0});
      }
    }
  }
  reduced.diagonal() = degree.head(m);
}

// Inverts the lower-triangular matrix held in the lower triangle of `c`, in place (the strictly
// upper triangle is neither read nor written). The inverse of a lower-triangular matrix is lower
// triangular, so this costs m^3/3 flops where solving C B = I for a full identity costs m^3.
// Recursive 2 x 2 blocking, [A 0; X D]^-1 = [A^-1 0; -D^-1 X A^-1 D^-1], so the bulk of the work
// runs in Eigen's blocked triangular solves.
void InvertLowerInPlace(Eigen::Ref<Eigen::MatrixXd> c) {
  constexpr Eigen::Index kBaseSize = 32;
  const Eigen::Index size = c.rows();
  if (size <= kBaseSize) {
    // Unblocked (LAPACK dtrti2, lower): column j of the inverse from the already-inverted
    // trailing block, bottom-up so each entry is read before it is overwritten.
    for (Eigen::Index j = size - 1; j >= 0; --j) {
      c(j, j) = 1.0 / c(j, j);
      const double minus_cjj = -c(j, j);
      for (Eigen::Index i = size - 1; i > j; --i) {
        double s = 0.0;
        for (Eigen::Index k = j + 1; k <= i; ++k) s += c(i, k) * c(k, j);
        c(i, j) = s * minus_cjj;
      }
    }
    return;
  }
  const Eigen::Index n1 = size / 2;
  const Eigen::Index n2 = size - n1;
  auto a = c.topLeftCorner(n1, n1);
  auto x = c.bottomLeftCorner(n2, n1);
  auto d = c.bottomRightCorner(n2, n2);
  d.triangularView<Eigen::Lower>().solveInPlace(x);                     // D^-1 X
  a.triangularView<Eigen::Lower>().solveInPlace<Eigen::OnTheRight>(x);  // D^-1 X A^-1
  x = -x;
  InvertLowerInPlace(a);
  InvertLowerInPlace(d);
}

}  // namespace

Eigen::MatrixXd Laplacian(const Positions& positions, const BumpParams& bump) {
  const Eigen::Index n = positions.cols();
  Eigen::MatrixXd l = Eigen::MatrixXd::Zero(n, n);
  for (Eigen::Index i = 0; i < n; ++i) {
    for (Eigen::Index j = i + 1; j < n; ++j) {
      const double w = EdgeWeight((positions.col(i) - positions.col(j)).norm(), bump);
      l(i, j) = l(j, i) = -w;
      l(i, i) += w;
      l(j, j) += w;
    }
  }
  return l;
}

double LogDetM(const Eigen::MatrixXd& laplacian) {
  assert(laplacian.rows() == laplacian.cols() && laplacian.rows() >= 1);
  if (laplacian.rows() == 1) return 0.0;  // det of the empty matrix
  const auto llt = FactorReduced(laplacian);
  return FactorIsRegular(llt) ? LogDetFromFactor(llt, laplacian.rows()) : -kInf;
}

double Lambda2(const Eigen::MatrixXd& laplacian) {
  assert(laplacian.rows() == laplacian.cols() && laplacian.rows() >= 2);
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> solver(laplacian, Eigen::EigenvaluesOnly);
  return solver.eigenvalues()(1);
}

Eigen::MatrixXd LaplacianPseudoInverse(const Eigen::MatrixXd& laplacian) {
  const Eigen::Index n = laplacian.rows();
  const auto llt = FactorReduced(laplacian);
  assert(FactorIsRegular(llt) && "LaplacianPseudoInverse needs a connected graph");
  Eigen::MatrixXd z = Eigen::MatrixXd::Zero(n, n);
  z.topLeftCorner(n - 1, n - 1) = llt.solve(Eigen::MatrixXd::Identity(n - 1, n - 1));
  // Projecting the grounded inverse onto 1-perp gives L^+ (both are generalized inverses with the
  // same action on 1-perp).
  const Eigen::MatrixXd projector =
      Eigen::MatrixXd::Identity(n, n) - Eigen::MatrixXd::Constant(n, n, 1.0 / n);
  return projector * z * projector;
}

namespace {

// The sparse path bins robots in a grid, which needs finite positions; a run whose unlimited
// actuators diverged has none, and the dense path still gives its (disconnected) verdict.
bool TakesSparsePath(const Positions& positions) {
  return positions.cols() >= kSparseGraphMinRobots && positions.allFinite();
}

}  // namespace

GraphAnalysis AnalyzeGraph(const Positions& positions, const BumpParams& bump) {
  return TakesSparsePath(positions) ? AnalyzeGraphSparse(positions, bump)
                                    : AnalyzeGraphDense(positions, bump);
}

GraphAnalysis AnalyzeGraph(const Positions& positions, const BumpParams& bump,
                           Lambda2WarmStart& lambda2) {
  if (TakesSparsePath(positions)) return AnalyzeGraphSparse(positions, bump, &lambda2);
  GraphAnalysis out = AnalyzeGraphDense(positions, bump);
  out.lambda2 = positions.cols() < 2 ? 0.0 : Lambda2(Laplacian(positions, bump));
  return out;
}

GraphAnalysis AnalyzeGraphDense(const Positions& positions, const BumpParams& bump) {
  const Eigen::Index n = positions.cols();
  GraphAnalysis out;
  if (n < 2) {
    out.connected = true;
    return out;
  }
  // One m x m buffer serves as the reduced Laplacian (lower triangle), then its Cholesky factor
  // C, then B = C^-1: one allocation a tick instead of L, a copy of its block and B.
  const Eigen::Index m = n - 1;
  Eigen::MatrixXd work = Eigen::MatrixXd::Zero(m, m);
  BuildReducedLaplacian(positions, bump, work, out.edges);
  Eigen::LLT<Eigen::Ref<Eigen::MatrixXd>> llt(work);  // factors work in place
  if (!FactorIsRegular(llt)) {
    out.log_det_m = -kInf;
    out.edges.clear();
    return out;
  }
  out.connected = true;
  out.log_det_m = LogDetFromFactor(llt, n);

  // With Z = (C C^T)^-1 and B = C^-1, Z_ab = b_a . b_b for columns b of B, so
  // R_ij = |b_i - b_j|^2 (the grounded robot's column is zero). B is lower triangular: for i < j,
  // b_i is zero above row i and b_j above row j, so only the lower triangle of `work` is read.
  InvertLowerInPlace(work);
  const auto& b = work;
  for (EdgeFactor& e : out.edges) {
    const Eigen::Index i = e.i;
    const Eigen::Index j = e.j;
    if (j == m) {
      e.resistance = b.col(i).tail(m - i).squaredNorm();
    } else {
      e.resistance = b.col(i).segment(i, j - i).squaredNorm() +
                     (b.col(i).tail(m - j) - b.col(j).tail(m - j)).squaredNorm();
    }
  }
  return out;
}

namespace {

// Edge e's term of robot k's gradient of log D (e touches k).
Eigen::Vector2d LogDetTerm(int k, const Positions& positions, const BumpParams& bump,
                           const EdgeFactor& e) {
  const int other = (e.i == k) ? e.j : e.i;
  const Eigen::Vector2d diff = positions.col(k) - positions.col(other);
  const double d = diff.norm();
  return EdgeWeightDerivative(d, bump) * e.resistance * diff / d;
}

}  // namespace

Eigen::Vector2d LogDetGradient(int k, const Positions& positions, const BumpParams& bump,
                               std::span<const EdgeFactor> edges) {
  assert(k >= 0 && k < positions.cols());
  Eigen::Vector2d grad = Eigen::Vector2d::Zero();
  for (const EdgeFactor& e : edges) {
    if (e.i == k || e.j == k) grad += LogDetTerm(k, positions, bump, e);
  }
  return grad;
}

EdgeIncidence::EdgeIncidence(Eigen::Index robot_count, std::span<const EdgeFactor> edges)
    : first_(static_cast<std::size_t>(robot_count) + 1, 0), slots_(2 * edges.size()) {
  for (const EdgeFactor& e : edges) {
    assert(e.i >= 0 && e.i < robot_count && e.j >= 0 && e.j < robot_count);
    ++first_[static_cast<std::size_t>(e.i) + 1];
    ++first_[static_cast<std::size_t>(e.j) + 1];
  }
  for (std::size_t k = 1; k < first_.size(); ++k) first_[k] += first_[k - 1];
  std::vector<int> next(first_.begin(), first_.end() - 1);
  for (std::size_t p = 0; p < edges.size(); ++p) {
    for (const int robot : {edges[p].i, edges[p].j}) {
      slots_[static_cast<std::size_t>(next[static_cast<std::size_t>(robot)]++)] =
          static_cast<int>(p);
    }
  }
}

std::span<const int> EdgeIncidence::EdgesOf(int k) const {
  assert(k >= 0 && k < robot_count());
  const auto k_index = static_cast<std::size_t>(k);
  return std::span<const int>(slots_).subspan(
      static_cast<std::size_t>(first_[k_index]),
      static_cast<std::size_t>(first_[k_index + 1] - first_[k_index]));
}

Eigen::Vector2d LogDetGradient(int k, const Positions& positions, const BumpParams& bump,
                               std::span<const EdgeFactor> edges, const EdgeIncidence& incidence) {
  assert(k >= 0 && k < positions.cols() && incidence.robot_count() == positions.cols());
  Eigen::Vector2d grad = Eigen::Vector2d::Zero();
  for (const int p : incidence.EdgesOf(k)) {
    grad += LogDetTerm(k, positions, bump, edges[static_cast<std::size_t>(p)]);
  }
  return grad;
}

double MinPairDistance(const Positions& positions) {
  const Eigen::Index n = positions.cols();
  double best = kInf;
  if (!TakesSparsePath(positions)) {
    for (Eigen::Index i = 0; i < n; ++i) {
      for (Eigen::Index j = i + 1; j < n; ++j) {
        best = std::min(best, (positions.col(i) - positions.col(j)).norm());
      }
    }
    return best;
  }
  // The closest pair is closer than any cell that holds a pair, and every pair closer than the
  // cell is among the grid's. N robots in a w x h box have a pair closer than about
  // sqrt(w h / N) (or max(w, h) / N on a line), so the first or second cell usually holds one.
  const Eigen::Vector2d span = positions.rowwise().maxCoeff() - positions.rowwise().minCoeff();
  const double count = static_cast<double>(n);
  double cell = std::max({std::sqrt(span.x() * span.y() / count), span.maxCoeff() / count,
                          std::numeric_limits<double>::min()});
  for (;; cell *= 4.0) {
    const std::vector<std::pair<int, int>> pairs = NeighbourGrid(positions, cell).PairsWithin(cell);
    for (const auto& [i, j] : pairs)
      best = std::min(best, (positions.col(i) - positions.col(j)).norm());
    if (!pairs.empty()) return best;
  }
}

double LogDetMOf(const Positions& positions, const BumpParams& bump) {
  return TakesSparsePath(positions) ? LogDetMSparse(positions, bump)
                                    : LogDetM(Laplacian(positions, bump));
}

double Lambda2Of(const Positions& positions, const BumpParams& bump, Lambda2WarmStart& state) {
  if (positions.cols() < 2) return 0.0;
  return TakesSparsePath(positions) ? Lambda2Sparse(positions, bump, &state)
                                    : Lambda2(Laplacian(positions, bump));
}

}  // namespace swarm
