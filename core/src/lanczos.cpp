#include "lanczos.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cassert>
#include <cmath>

namespace swarm::detail {
namespace {

// Makes w orthogonal to the columns of q (orthonormal): classical Gram-Schmidt twice, which is
// orthogonal to working precision. Returns the coefficients removed.
Eigen::VectorXd Orthogonalize(const Eigen::Ref<const Eigen::MatrixXd>& q, Eigen::VectorXd& w) {
  Eigen::VectorXd c = q.transpose() * w;
  w.noalias() -= q * c;
  const Eigen::VectorXd again = q.transpose() * w;
  w.noalias() -= q * again;
  return c + again;
}

}  // namespace

Eigen::VectorXd PseudoRandomVector(Eigen::Index n, std::uint64_t seed) {
  Eigen::VectorXd v(n);
  std::uint64_t state = seed;
  for (Eigen::Index i = 0; i < n; ++i) {
    state += 0x9E3779B97F4A7C15ULL;
    std::uint64_t z = state;
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
    z ^= z >> 31;
    v(i) = static_cast<double>(z >> 11) * 0x1.0p-53 - 0.5;
  }
  return v;
}

// With A V = V T + beta v e_m^T (V orthonormal, T = V^T A V, m columns), a Ritz pair
// (theta, V s) has residual |beta s_m|, and an eigenvalue of A lies within it of theta. A restart
// keeps the `keep` largest Ritz vectors Y and the residual direction v: A Y = Y Theta +
// v (beta s_m^T), T becomes an arrowhead, and the recurrence goes on from v, so the larger Ritz
// vectors' convergence is kept.
//
// Convergence needs `min_steps` applications first: a warm start may be the eigenvector of an
// eigenvalue just below the largest (two that swapped order since the last call), with a small
// residual at once; a few steps bring the larger one in. The residual of the computed operator
// cannot fall much below eps * cond * theta (each application rounds differently), so a Ritz
// value that no longer moves (three steps within 1e-14) also counts as converged. A breakdown
// (an invariant subspace, e.g. a warm start that is an exact eigenvector) continues from the
// image of a pseudo-random vector, so that a larger eigenvalue outside that subspace is found.
Eigenpair LargestEigenpair(
    const std::function<void(const Eigen::VectorXd&, Eigen::VectorXd&)>& apply,
    const Eigen::VectorXd& start, Eigen::Index dimension, const LanczosOptions& options) {
  assert(dimension >= 1 && start.norm() > 0.0);
  const Eigen::Index n = start.size();
  const Eigen::Index basis = std::min<Eigen::Index>(options.basis, dimension);
  Eigen::MatrixXd v(n, basis);
  Eigen::MatrixXd t = Eigen::MatrixXd::Zero(basis, basis);  // upper triangle of V^T A V
  v.col(0) = start.normalized();
  Eigen::VectorXd w(n);
  Eigenpair out;
  Eigen::Index m = 0;  // columns of v in use
  int still = 0;       // consecutive steps in which the Ritz value did not move
  std::uint64_t fresh_seed = 1;
  for (;;) {
    apply(v.col(m), w);
    ++out.applications;
    t.col(m).head(m + 1) = Orthogonalize(v.leftCols(m + 1), w);
    ++m;
    double beta = w.norm();
    const bool invariant = beta <= 1e-13 * t.col(m - 1).head(m).cwiseAbs().maxCoeff();

    const Eigen::MatrixXd projected = t.topLeftCorner(m, m).selfadjointView<Eigen::Upper>();
    const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> ritz(projected);
    const double previous = out.value;
    out.value = ritz.eigenvalues()(m - 1);  // ascending
    const double residual = invariant ? 0.0 : std::abs(beta * ritz.eigenvectors()(m - 1, m - 1));
    still = std::abs(out.value - previous) <= 1e-14 * out.value ? still + 1 : 0;
    const bool settled = out.applications >= options.min_steps &&
                         (residual <= options.tolerance * out.value || still >= 3);
    // m == dimension: the basis spans the whole space, the Ritz values are eigenvalues.
    out.converged = settled || m == dimension;
    if (out.converged || out.applications >= options.max_applications) {
      out.vector = (v.leftCols(m) * ritz.eigenvectors().col(m - 1)).normalized();
      return out;
    }
    if (invariant) {
      apply(PseudoRandomVector(n, fresh_seed++), w);
      ++out.applications;
      Orthogonalize(v.leftCols(m), w);
      beta = w.norm();
      if (!(beta > 0.0)) {  // nothing of the range left outside the basis
        out.converged = true;
        out.vector = (v.leftCols(m) * ritz.eigenvectors().col(m - 1)).normalized();
        return out;
      }
    }
    if (m == basis) {  // thick restart
      const Eigen::Index p = std::min<Eigen::Index>(std::max(options.keep, 1), m - 1);
      const Eigen::MatrixXd y = v * ritz.eigenvectors().rightCols(p);
      v.leftCols(p) = y;
      t.setZero();
      t.diagonal().head(p) = ritz.eigenvalues().tail(p);
      m = p;
    }
    v.col(m) = w / beta;
  }
}

}  // namespace swarm::detail
