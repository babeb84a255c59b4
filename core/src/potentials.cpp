#include "swarm/core/potentials.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>
#include <vector>

#include "swarm/core/graph.hpp"
#include "swarm/core/neighbour_grid.hpp"

namespace swarm {
namespace {

// Both barriers, (D^2 - a^2)/(D^2 - b^2) and (d^2 - R^2)/(d^2 - r^2), share one shape: with
// s = (value / upper)^2 and p = (lower / upper)^2 it is u = (s - 1) / (s - p), active for
// p < s < 1. Working in ratios keeps the connectivity barrier scale-free.
struct Barrier {
  double s, p;
  bool Active() const { return s > p && s < 1.0; }
  double U() const { return (s - 1.0) / (s - p); }
};

Barrier ConnectivityBarrier(double log_det_m, const ConnectivityParams& params) {
  assert(params.alpha >= 0.0 && params.alpha < params.alpha_bar);
  const double log_q = log_det_m - std::log(params.alpha_bar);
  // A connected graph with D / alpha_bar below ~1e-154 makes s underflow to 0, which with
  // alpha = 0 would read as "D <= alpha"; the smallest positive s keeps it on the barrier's
  // side, where beta and Vc overflow to their infinite limits.
  constexpr double kSmallestS = std::numeric_limits<double>::denorm_min();
  const double s = log_q >= 0.0 ? 1.0
                   : log_det_m == -std::numeric_limits<double>::infinity()
                       ? 0.0
                       : std::max(std::exp(2.0 * log_q), kSmallestS);
  const double ratio = params.alpha / params.alpha_bar;
  return {s, ratio * ratio};
}

Barrier AvoidanceBarrier(double distance_m, const AvoidanceParams& params) {
  assert(params.r_m > 0.0 && params.r_m < params.R_m);
  const double q = distance_m / params.R_m;
  const double ratio = params.r_m / params.R_m;
  return {q * q, ratio * ratio};
}

}  // namespace

double ConnectivityPotential(double log_det_m, const ConnectivityParams& params) {
  const Barrier b = ConnectivityBarrier(log_det_m, params);
  return b.Active() ? b.U() * b.U() : 0.0;
}

double Beta(double log_det_m, const ConnectivityParams& params) {
  const Barrier b = ConnectivityBarrier(log_det_m, params);
  if (!b.Active()) return 0.0;
  // dVc/dlogD = 2u du/dlogD, du/dlogD = 2s(1 - p)/(s - p)^2; equals the paper's beta.
  // Dividing step by step keeps (s - p)^3 from underflowing while beta itself is finite
  // (D / alpha_bar down to ~1e-77); below that the true value overflows and -inf is returned.
  const double denom = b.s - b.p;
  return 4.0 * (1.0 - b.p) * (b.s - 1.0) * (b.s / denom) / denom / denom;
}

double FormationPotential(const Eigen::Vector2d& position_m, const Eigen::Vector2d& goal_m) {
  return 0.5 * (position_m - goal_m).squaredNorm();
}

Eigen::Vector2d FormationGradient(const Eigen::Vector2d& position_m,
                                  const Eigen::Vector2d& goal_m) {
  return position_m - goal_m;
}

double PairAvoidancePotential(double distance_m, const AvoidanceParams& params) {
  const Barrier b = AvoidanceBarrier(distance_m, params);
  return b.Active() ? b.U() * b.U() : 0.0;
}

double PairAvoidanceDerivative(double distance_m, const AvoidanceParams& params) {
  const Barrier b = AvoidanceBarrier(distance_m, params);
  if (!b.Active()) return 0.0;
  // d/dd of u^2 with s = d^2/R^2: 2u * du/ds * ds/dd, du/ds = (1 - p)/(s - p)^2, ds/dd = 2d/R^2.
  const double denom = b.s - b.p;
  const double du_ds = (1.0 - b.p) / (denom * denom);
  return 2.0 * b.U() * du_ds * 2.0 * distance_m / (params.R_m * params.R_m);
}

double AvoidancePotential(const Positions& positions, const AvoidanceParams& params) {
  const Eigen::Index n = positions.cols();
  double total = 0.0;
  if (n < kSparseGraphMinRobots || !positions.allFinite() || !(params.R_m > 0.0)) {
    for (Eigen::Index i = 0; i < n; ++i) {
      for (Eigen::Index j = i + 1; j < n; ++j) {
        total += PairAvoidancePotential((positions.col(i) - positions.col(j)).norm(), params);
      }
    }
    return total;
  }
  // A pair at R or farther adds exactly +0 to a sum of non-negative terms, so the pairs closer
  // than R, in the same (i, j) order, give the all-pairs sum bit for bit.
  for (const auto& [i, j] : NeighbourGrid(positions, params.R_m).PairsWithin(params.R_m)) {
    total += PairAvoidancePotential((positions.col(i) - positions.col(j)).norm(), params);
  }
  return total;
}

namespace {

// Robot j's term of grad_k Va, added to `grad` (nothing outside (r, R)).
void AddAvoidanceTerm(int k, Eigen::Index j, const Positions& positions,
                      const AvoidanceParams& params, Eigen::Vector2d& grad) {
  const Eigen::Vector2d diff = positions.col(k) - positions.col(j);
  const double d = diff.norm();
  const double dv = PairAvoidanceDerivative(d, params);
  if (dv != 0.0) grad += dv * diff / d;
}

}  // namespace

Eigen::Vector2d AvoidanceGradient(int k, const Positions& positions,
                                  const AvoidanceParams& params) {
  assert(k >= 0 && k < positions.cols());
  Eigen::Vector2d grad = Eigen::Vector2d::Zero();
  for (Eigen::Index j = 0; j < positions.cols(); ++j) {
    if (j != k) AddAvoidanceTerm(k, j, positions, params, grad);
  }
  return grad;
}

Eigen::Vector2d AvoidanceGradient(int k, const NeighbourGrid& grid, const AvoidanceParams& params) {
  assert(grid.cell_m() >= params.R_m);
  std::vector<int> near;
  grid.Candidates(k, near);
  Eigen::Vector2d grad = Eigen::Vector2d::Zero();
  for (const int j : near) AddAvoidanceTerm(k, j, grid.positions(), params, grad);
  return grad;
}

}  // namespace swarm
