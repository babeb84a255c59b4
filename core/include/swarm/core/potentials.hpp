#pragma once
/// @file The potentials of section IV: connectivity Vc (IV-A), formation Vf (IV-B) and
/// collision avoidance Va (IV-C, equation (7)), with their gradients.

#include <Eigen/Core>

#include "swarm/core/neighbour_grid.hpp"
#include "swarm/core/types.hpp"

namespace swarm {

/// The band of D = det(M) where the connectivity controller acts: 0 <= alpha < alpha_bar.
/// Both are dimensionless (D is a product of Laplacian eigenvalues of unit-less weights).
struct ConnectivityParams {
  double alpha = 0.0;
  double alpha_bar = 1.0;
};

/// Vc(D) = (min{0, (D^2 - alpha_bar^2) / (D^2 - alpha^2)})^2 of section IV-A, from log D.
/// Zero where D >= alpha_bar, growing without bound as D -> alpha from above, and (as the
/// paper's formula gives) zero again for D <= alpha, where the barrier has already failed.
double ConnectivityPotential(double log_det_m, const ConnectivityParams& params);

/// beta(x) = 4 (alpha_bar^2 - alpha^2)(D^2 - alpha_bar^2) D^2 / (D^2 - alpha^2)^3 of section
/// IV-A, i.e. dVc/d(log D), so that grad_k Vc = beta * d(log D)/dx_k. Negative inside
/// (alpha, alpha_bar), zero outside it, -> -infinity as D -> alpha. Evaluated through
/// q = D / alpha_bar, so it stays finite for any N even where D itself would overflow.
double Beta(double log_det_m, const ConnectivityParams& params);

/// Vf_k = 1/2 |x_k - x_kd|^2 (section IV-B), m^2.
double FormationPotential(const Eigen::Vector2d& position_m, const Eigen::Vector2d& goal_m);

/// grad_k Vf = x_k - x_kd, metres.
Eigen::Vector2d FormationGradient(const Eigen::Vector2d& position_m, const Eigen::Vector2d& goal_m);

/// Avoidance radii of (7): r_m the avoidance region, R_m the sensing region, 0 < r_m < R_m.
struct AvoidanceParams {
  double R_m = 1.0;  // NOLINT(readability-identifier-naming): the paper's symbol
  double r_m = 0.5;
};

/// Va_ij(d) = (min{0, (d^2 - R^2) / (d^2 - r^2)})^2 of (7), for one pair at distance d.
/// Zero for d >= R, unbounded as d -> r from above; zero for d <= r as the formula gives.
double PairAvoidancePotential(double distance_m, const AvoidanceParams& params);

/// dVa_ij/dd = 4 d (R^2 - r^2)(d^2 - R^2) / (d^2 - r^2)^3 inside (r, R), zero outside; 1/m.
double PairAvoidanceDerivative(double distance_m, const AvoidanceParams& params);

/// Va = sum_i sum_{j != i} Va_ij / 2, the swarm's total avoidance potential. All pairs below
/// kSparseGraphMinRobots robots, the pairs closer than R of a NeighbourGrid from there on (the
/// same sum bit for bit, O(N log N + pairs)).
double AvoidancePotential(const Positions& positions, const AvoidanceParams& params);

/// grad_k Va = sum_{j != k} dVa_kj/dd (x_k - x_j) / d_kj, in 1/m. Looks at all N robots.
Eigen::Vector2d AvoidanceGradient(int k, const Positions& positions, const AvoidanceParams& params);

/// The same from a NeighbourGrid of the positions with cell_m() >= R, O(robots in the 3 x 3
/// cells around k): only robots closer than R contribute, and they are summed in the same order
/// (j ascending), so the result is the same bit for bit.
Eigen::Vector2d AvoidanceGradient(int k, const NeighbourGrid& grid, const AvoidanceParams& params);

}  // namespace swarm
