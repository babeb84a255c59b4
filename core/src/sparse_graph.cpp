// The sparse path of the graph analysis (graph.hpp): AnalyzeGraphSparse and SparseLaplacian.

#include <Eigen/OrderingMethods>
#include <Eigen/SparseCholesky>
#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstdint>
#include <limits>
#include <utility>
#include <vector>

#include "lanczos.hpp"
#include "pivots.hpp"
#include "swarm/core/graph.hpp"
#include "swarm/core/neighbour_grid.hpp"

namespace swarm {
namespace {

using SparseMatrix = Eigen::SparseMatrix<double, Eigen::ColMajor, int>;
using Permutation = Eigen::PermutationMatrix<Eigen::Dynamic, Eigen::Dynamic, int>;
using Ldlt = Eigen::SimplicialLDLT<SparseMatrix, Eigen::Upper, Eigen::NaturalOrdering<int>>;

// The pairs closer than rho2 (every non-zero of L off the diagonal, plus the pairs whose weight
// underflowed), sorted by (i, j), with their weights; each robot's degree summed in the order
// Laplacian() sums it (over the other robot's index, ascending), so L's entries agree bit for
// bit; and the pairs in transition (rho1 < d < rho2) in the same order.
struct WeightedPairs {
  std::vector<std::pair<int, int>> pairs;
  std::vector<double> weights;
  Eigen::VectorXd degree;
  std::vector<EdgeFactor> transition;
};

WeightedPairs FindPairs(const Positions& positions, const BumpParams& bump) {
  WeightedPairs out;
  out.pairs = NeighbourGrid(positions, bump.rho2_m).PairsWithin(bump.rho2_m);
  out.weights.reserve(out.pairs.size());
  out.degree = Eigen::VectorXd::Zero(positions.cols());
  for (const auto& [i, j] : out.pairs) {
    const double d = (positions.col(i) - positions.col(j)).norm();
    const double w = EdgeWeight(d, bump);
    out.weights.push_back(w);
    out.degree(i) += w;
    out.degree(j) += w;
    if (InTransition(d, bump)) out.transition.push_back({i, j, 0.0});
  }
  return out;
}

// The robot nearest the centroid (lowest index on ties). Z_ii is the resistance from i to the
// grounded robot, which grows with their distance (like its log in the plane); a central ground
// keeps the Z entries, and the cancellation in R_ij = Z_ii + Z_jj - 2 Z_ij, smallest.
int ChooseGround(const Positions& positions) {
  const Eigen::Vector2d centroid = positions.rowwise().mean();
  Eigen::Index best = 0;
  (positions.colwise() - centroid).colwise().squaredNorm().minCoeff(&best);
  return static_cast<int>(best);
}

// The factor of the reduced Laplacian (robot `ground` removed) in an approximate-minimum-degree
// ordering, and the maps between robots and the factor's rows.
struct ReducedFactor {
  int ground = 0;
  std::vector<int> row_of;    // robot -> row of the factor (-1 for the ground)
  std::vector<int> robot_of;  // row -> robot
  Ldlt ldlt;
  bool regular = false;
};

// The reduced Laplacian (robot `ground` removed, the others renumbered in order) by rows:
// each row's off-diagonal columns ascending with their values -w_ij, and the diagonal.
struct ReducedRows {
  std::vector<int> start;  // row r's entries are [start[r], start[r + 1])
  std::vector<int> column;
  std::vector<double> value;
  std::vector<double> diagonal;
};

// A robot's index in the reduced Laplacian.
int Reduced(int robot, int ground) { return robot - (robot > ground ? 1 : 0); }

ReducedRows ReducedRowsOf(const WeightedPairs& graph, int ground) {
  const int n = static_cast<int>(graph.degree.size());
  const auto reduced = [ground](int robot) { return Reduced(robot, ground); };
  ReducedRows rows;
  rows.start.assign(static_cast<std::size_t>(n), 0);  // n - 1 rows + 1
  for (const auto& [i, j] : graph.pairs) {
    if (i == ground || j == ground) continue;
    ++rows.start[static_cast<std::size_t>(reduced(i)) + 1];
    ++rows.start[static_cast<std::size_t>(reduced(j)) + 1];
  }
  for (std::size_t r = 1; r < rows.start.size(); ++r) rows.start[r] += rows.start[r - 1];
  rows.column.resize(static_cast<std::size_t>(rows.start.back()));
  rows.value.resize(rows.column.size());
  // Pairs sorted by (i, j): row r receives its smaller neighbours (from earlier rows) first,
  // then its larger ones, each ascending.
  std::vector<int> next(rows.start.begin(), rows.start.end() - 1);
  for (std::size_t p = 0; p < graph.pairs.size(); ++p) {
    const auto [i, j] = graph.pairs[p];
    if (i == ground || j == ground) continue;
    for (const auto& [row, col] :
         {std::pair(reduced(i), reduced(j)), std::pair(reduced(j), reduced(i))}) {
      const auto slot = static_cast<std::size_t>(next[static_cast<std::size_t>(row)]++);
      rows.column[slot] = col;
      rows.value[slot] = -graph.weights[p];
    }
  }
  for (int robot = 0; robot < n; ++robot) {
    if (robot != ground) rows.diagonal.push_back(graph.degree(robot));
  }
  return rows;
}

// The upper triangle of P A P^T, column-compressed with rows ascending, for A given by rows and
// P by new_of_old (old index -> new index; empty: the identity).
SparseMatrix PermutedUpper(const ReducedRows& rows, const std::vector<int>& new_of_old) {
  const int m = static_cast<int>(rows.diagonal.size());
  const auto to_new = [&new_of_old](int old) {
    return new_of_old.empty() ? old : new_of_old[static_cast<std::size_t>(old)];
  };
  SparseMatrix upper(m, m);
  int* const start = upper.outerIndexPtr();
  for (int old = 0; old < m; ++old) {
    int count = 1;  // the diagonal
    for (int p = rows.start[static_cast<std::size_t>(old)];
         p < rows.start[static_cast<std::size_t>(old) + 1]; ++p) {
      count += to_new(rows.column[static_cast<std::size_t>(p)]) < to_new(old) ? 1 : 0;
    }
    start[to_new(old) + 1] = count;
  }
  for (int c = 0; c < m; ++c) start[c + 1] += start[c];
  upper.resizeNonZeros(start[m]);
  std::vector<std::pair<int, double>> entries;
  for (int old = 0; old < m; ++old) {
    const int col = to_new(old);
    entries.clear();
    for (int p = rows.start[static_cast<std::size_t>(old)];
         p < rows.start[static_cast<std::size_t>(old) + 1]; ++p) {
      const int row = to_new(rows.column[static_cast<std::size_t>(p)]);
      if (row < col) entries.emplace_back(row, rows.value[static_cast<std::size_t>(p)]);
    }
    std::sort(entries.begin(), entries.end());
    entries.emplace_back(col, rows.diagonal[static_cast<std::size_t>(old)]);
    int q = start[col];
    for (const auto& [row, value] : entries) {
      upper.innerIndexPtr()[q] = row;
      upper.valuePtr()[q++] = value;
    }
  }
  return upper;
}

void Factor(const WeightedPairs& graph, int ground, ReducedFactor& out) {
  const int n = static_cast<int>(graph.degree.size());
  const int m = n - 1;
  const ReducedRows rows = ReducedRowsOf(graph, ground);
  Permutation new_to_old;
  Eigen::AMDOrdering<int>()(PermutedUpper(rows, {}).selfadjointView<Eigen::Upper>(), new_to_old);
  const Permutation old_to_new = new_to_old.inverse();
  const std::vector<int> new_of_old(old_to_new.indices().data(), old_to_new.indices().data() + m);
  const SparseMatrix upper = PermutedUpper(rows, new_of_old);

  out.ground = ground;
  out.row_of.assign(static_cast<std::size_t>(n), -1);
  out.robot_of.assign(static_cast<std::size_t>(m), 0);
  for (int robot = 0; robot < n; ++robot) {
    if (robot == ground) continue;
    const int row = new_of_old[static_cast<std::size_t>(Reduced(robot, ground))];
    out.row_of[static_cast<std::size_t>(robot)] = row;
    out.robot_of[static_cast<std::size_t>(row)] = robot;
  }
  out.ldlt.compute(upper);
  // Eigen's LDL^T stops only at an exactly zero pivot; the pivot test decides as the dense
  // path's does (pivots.hpp). The pivots depend on the elimination order, so a graph whose
  // weakest cut is within a small factor of the threshold can get a different verdict.
  out.regular =
      out.ldlt.info() == Eigen::Success && detail::PivotsAreRegular(out.ldlt.vectorD().array());
}

// Z = B^-1 on the pattern of B's factor L D L^T (L unit lower triangular), by Takahashi's
// recurrences, right to left over the columns j with S_j the rows of L's column j:
//   Z_ij = -sum_{k in S_j} Z_ik l_kj  (i in S_j),   Z_jj = 1/d_j - sum_{k in S_j} l_kj Z_kj.
// S_j is a clique of the filled graph, so every Z_ik on the right lies in the pattern of column
// min(i, k) and is already known. Costs about one numeric factorization.
struct SelectedInverse {
  Eigen::VectorXd diagonal;
  std::vector<double> lower;  // parallel to L's stored entries
};

SelectedInverse SelectedInversion(const SparseMatrix& l, const Eigen::VectorXd& d) {
  const int m = static_cast<int>(l.cols());
  const int* start = l.outerIndexPtr();
  const int* row = l.innerIndexPtr();
  const double* value = l.valuePtr();
  SelectedInverse z;
  z.diagonal.resize(m);
  z.lower.assign(static_cast<std::size_t>(l.nonZeros()), 0.0);
  std::vector<int> slot(static_cast<std::size_t>(m), -1);  // position of a row in S_j, or -1
  std::vector<double> y;
  for (int j = m - 1; j >= 0; --j) {
    const int begin = start[j];
    const int count = start[j + 1] - begin;
    double zjj = 1.0 / d(j);
    if (count > 0) {
      for (int a = 0; a < count; ++a) slot[static_cast<std::size_t>(row[begin + a])] = a;
      y.assign(static_cast<std::size_t>(count), 0.0);
      const int last = row[begin + count - 1];
      // y = Z(S_j, S_j) l(S_j): each pair of S_j once, from the column of its smaller row.
      for (int a = 0; a < count; ++a) {
        const int k = row[begin + a];
        const double lk = value[begin + a];
        double ya = z.diagonal(k) * lk;
        for (int q = start[k]; q < start[k + 1] && row[q] <= last; ++q) {
          const int b = slot[static_cast<std::size_t>(row[q])];
          if (b < 0) continue;
          const double zq = z.lower[static_cast<std::size_t>(q)];
          y[static_cast<std::size_t>(b)] += zq * lk;
          ya += zq * value[begin + b];
        }
        y[static_cast<std::size_t>(a)] += ya;
      }
      for (int a = 0; a < count; ++a) {
        const double ya = y[static_cast<std::size_t>(a)];
        z.lower[static_cast<std::size_t>(begin + a)] = -ya;
        zjj += value[begin + a] * ya;
        slot[static_cast<std::size_t>(row[begin + a])] = -1;
      }
    }
    z.diagonal(j) = zjj;
  }
  return z;
}

// Z entry (r, s) of the selected inverse; (r, s) must lie in the factor's pattern.
double Entry(const SparseMatrix& l, const SelectedInverse& z, int r, int s) {
  if (r == s) return z.diagonal(r);
  const int col = std::min(r, s);
  const int target = std::max(r, s);
  const int* begin = l.innerIndexPtr() + l.outerIndexPtr()[col];
  const int* end = l.innerIndexPtr() + l.outerIndexPtr()[col + 1];
  const int* it = std::lower_bound(begin, end, target);
  assert(it != end && *it == target);
  return z.lower[static_cast<std::size_t>(it - l.innerIndexPtr())];
}

// R_ij = (e_i - e_j)^T Z (e_i - e_j) with the grounded robot's row and column of Z zero.
double Resistance(const ReducedFactor& f, const SparseMatrix& l, const SelectedInverse& z, int i,
                  int j) {
  const int ri = f.row_of[static_cast<std::size_t>(i)];
  const int rj = f.row_of[static_cast<std::size_t>(j)];
  if (ri < 0) return z.diagonal(rj);
  if (rj < 0) return z.diagonal(ri);
  return z.diagonal(ri) + z.diagonal(rj) - 2.0 * Entry(l, z, ri, rj);
}

// lambda2 = 1 / (largest eigenvalue of L^+). For x with mean 0, L^+ x is the solution of
// L y = x with mean 0: solve with the reduced factor (the ground's entry 0), then subtract the
// mean. The input's mean is removed first too (P Z P, P the projector on 1-perp): round-off
// leaves a mean of order eps in the Lanczos vectors, which a vector normalized after a small
// residual amplifies, and Z maps a constant to something far from constant. So the operator is
// symmetric, never leaves 1-perp, and the constant vector is deflated.
double Lambda2FromFactor(const ReducedFactor& f, Lambda2WarmStart& state) {
  const Eigen::Index n = static_cast<Eigen::Index>(f.row_of.size());
  const Eigen::Index m = n - 1;
  Eigen::VectorXd rows(m);
  Eigen::VectorXd solved(m);
  const auto apply = [&](const Eigen::VectorXd& x, Eigen::VectorXd& y) {
    const double mean = x.mean();
    for (Eigen::Index r = 0; r < m; ++r) {
      rows(r) = x(f.robot_of[static_cast<std::size_t>(r)]) - mean;
    }
    solved = f.ldlt.solve(rows);
    y.resize(n);
    y(f.ground) = 0.0;
    for (Eigen::Index r = 0; r < m; ++r) y(f.robot_of[static_cast<std::size_t>(r)]) = solved(r);
    y.array() -= y.mean();
  };
  const auto centred = [](Eigen::VectorXd v) {
    v.array() -= v.mean();
    return v;
  };
  // Without a warm start: a fixed pseudo-random vector, so that lambda2 is a function of the
  // positions alone.
  const auto fixed = [n] { return detail::PseudoRandomVector(n, 0x5EED); };
  Eigen::VectorXd start = centred(state.vector.size() == n ? state.vector : fixed());
  if (!(start.norm() > 0.0)) start = centred(fixed());
  const detail::Eigenpair top = detail::LargestEigenpair(apply, start, m);
  state.vector = top.vector;
  state.operator_applications = top.applications;
  state.converged = top.converged;
  return 1.0 / top.value;
}

// log D from the reduced factor of a connected graph of n robots: log N + sum of log d_r.
double LogDetFromFactor(const ReducedFactor& f, Eigen::Index n) {
  return std::log(static_cast<double>(n)) + f.ldlt.vectorD().array().log().sum();
}

}  // namespace

Eigen::SparseMatrix<double> SparseLaplacian(const Positions& positions, const BumpParams& bump) {
  const WeightedPairs graph = FindPairs(positions, bump);
  const Eigen::Index n = positions.cols();
  std::vector<Eigen::Triplet<double>> entries;
  entries.reserve(2 * graph.pairs.size() + static_cast<std::size_t>(n));
  for (Eigen::Index k = 0; k < n; ++k) entries.emplace_back(k, k, graph.degree(k));
  for (std::size_t p = 0; p < graph.pairs.size(); ++p) {
    const auto [i, j] = graph.pairs[p];
    entries.emplace_back(i, j, -graph.weights[p]);
    entries.emplace_back(j, i, -graph.weights[p]);
  }
  Eigen::SparseMatrix<double> l(n, n);
  l.setFromTriplets(entries.begin(), entries.end());
  return l;
}

double Lambda2Sparse(const Positions& positions, const BumpParams& bump,
                     Lambda2WarmStart* lambda2) {
  if (positions.cols() < 2) return 0.0;
  ReducedFactor factor;
  Factor(FindPairs(positions, bump), ChooseGround(positions), factor);
  if (!factor.regular) return 0.0;
  Lambda2WarmStart cold;
  return Lambda2FromFactor(factor, lambda2 != nullptr ? *lambda2 : cold);
}

double LogDetMSparse(const Positions& positions, const BumpParams& bump) {
  if (positions.cols() < 2) return 0.0;
  ReducedFactor factor;
  Factor(FindPairs(positions, bump), ChooseGround(positions), factor);
  return factor.regular ? LogDetFromFactor(factor, positions.cols())
                        : -std::numeric_limits<double>::infinity();
}

GraphAnalysis AnalyzeGraphSparse(const Positions& positions, const BumpParams& bump,
                                 Lambda2WarmStart* lambda2) {
  const Eigen::Index n = positions.cols();
  GraphAnalysis out;
  if (n < 2) {
    out.connected = true;
    if (lambda2 != nullptr) out.lambda2 = 0.0;
    return out;
  }
  WeightedPairs graph = FindPairs(positions, bump);
  ReducedFactor factor;
  Factor(graph, ChooseGround(positions), factor);
  if (!factor.regular) {
    out.log_det_m = -std::numeric_limits<double>::infinity();
    if (lambda2 != nullptr) out.lambda2 = 0.0;
    return out;
  }
  out.connected = true;
  out.log_det_m = LogDetFromFactor(factor, n);

  const SparseMatrix& l = factor.ldlt.matrixL().nestedExpression();
  const SelectedInverse z = SelectedInversion(l, factor.ldlt.vectorD());
  out.edges = std::move(graph.transition);
  for (EdgeFactor& e : out.edges) e.resistance = Resistance(factor, l, z, e.i, e.j);
  if (lambda2 != nullptr) out.lambda2 = Lambda2FromFactor(factor, *lambda2);
  return out;
}

}  // namespace swarm
