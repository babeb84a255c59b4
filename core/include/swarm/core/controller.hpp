#pragma once
/// @file The controllers of sections III and IV, split the way the runtime distributes them: the
/// coordinator's global part (ComputeConnectivityTerms, once per tick) and each robot's local
/// part (PotentialGradient and the command maps).

#include <Eigen/Core>
#include <optional>
#include <vector>

#include "swarm/core/bump.hpp"
#include "swarm/core/graph.hpp"
#include "swarm/core/neighbour_grid.hpp"
#include "swarm/core/potentials.hpp"
#include "swarm/core/types.hpp"

namespace swarm {

/// Which connectivity term the robots follow.
enum class ConnectivityLaw {
  kBounded,     ///< Vc of section IV-A: acts only while alpha < D < alpha_bar (controller (8)).
  kLambda2Max,  ///< phi = log det M^-1 of section III: always pulls towards the complete graph.
};

/// Gains of (8): kc connectivity, kf formation, ka avoidance (all >= 0).
struct Gains {
  double kc = 1.0;
  double kf = 1.0;
  double ka = 1.0;
};

/// Everything a robot's controller needs besides the poses and the coordinator's terms.
struct ControllerParams {
  ConnectivityLaw law = ConnectivityLaw::kBounded;
  Gains gains;
  BumpParams bump;
  ConnectivityParams connectivity;
  AvoidanceParams avoidance;
};

/// What the coordinator computes once per tick for every agent.
struct ConnectivityTerms {
  bool connected = false;
  double log_det_m = 0.0;  ///< log D.
  double beta = 0.0;       ///< beta(x) of section IV-A (zero when D >= alpha_bar).
  /// dV_conn / d(log D): beta for the bounded law, -1 for lambda2-max (phi = -log D).
  double log_det_scale = 0.0;
  std::vector<EdgeFactor> edges;  ///< Edges with rho1 < d < rho2 and their resistances.
};

/// The coordinator's per-tick work: graph analysis (AnalyzeGraph: dense below
/// kSparseGraphMinRobots robots, sparse from there on), log D and beta. A function of the
/// positions alone, so every process that calls it on the same poses gets the same terms.
ConnectivityTerms ComputeConnectivityTerms(const Positions& positions,
                                           const ControllerParams& params);

/// What the coordinator publishes each tick: the terms and the lambda2 diagnostic.
struct CoordinatorTerms {
  ConnectivityTerms terms;
  double lambda2 = 0.0;  ///< 0 for fewer than two robots.
};

/// ComputeConnectivityTerms plus lambda2, from one factorization on the sparse path (AnalyzeGraph
/// with a Lambda2WarmStart); the terms are exactly ComputeConnectivityTerms', and below
/// kSparseGraphMinRobots lambda2 is exactly Lambda2(Laplacian(...)). `lambda2_state` carries
/// lambda2's eigenvector from one tick to the next (keep one per swarm).
CoordinatorTerms ComputeCoordinatorTerms(const Positions& positions, const ControllerParams& params,
                                         Lambda2WarmStart& lambda2_state);

/// grad_k V for V = kc V_conn + kf Vf + ka Va, the negative of robot k's single-integrator
/// command (8) (of (4) with kf = ka = 0). V_conn is Vc (bounded) or phi = -log D (lambda2-max).
/// Robots without a goal have no formation term. Units: m/s per unit gain. O(N + edges): it
/// scans every robot (avoidance) and every edge in transition (connectivity).
Eigen::Vector2d PotentialGradient(int k, const Positions& positions,
                                  const std::optional<Eigen::Vector2d>& goal_m,
                                  const ControllerParams& params, const ConnectivityTerms& terms);

/// Lookup structures for many robots' gradients at one tick (the same positions and terms):
/// a NeighbourGrid with cell R for avoidance and the EdgeIncidence of terms.edges.
struct LocalIndex {
  NeighbourGrid avoidance;
  EdgeIncidence edges;
};

/// Builds the LocalIndex of one tick, O(N log N + edges).
LocalIndex BuildLocalIndex(const Positions& positions, const ControllerParams& params,
                           const ConnectivityTerms& terms);

/// PotentialGradient from a LocalIndex of the same positions and terms: O(robot k's neighbours
/// and edges) instead of O(N + edges), and the same result bit for bit (the same terms, summed in
/// the same order).
Eigen::Vector2d PotentialGradient(int k, const Positions& positions,
                                  const std::optional<Eigen::Vector2d>& goal_m,
                                  const ControllerParams& params, const ConnectivityTerms& terms,
                                  const LocalIndex& index);

/// Gains of the unicycle map (12): kp on speed, ktheta on heading error.
struct UnicycleGains {
  double kp = 1.0;
  double ktheta = 5.0;
};

/// Wraps an angle to (-pi, pi].
double WrapAngle(double angle_rad);

/// Single-integrator command (3): tau_k = -grad_k V.
Command SingleIntegratorCommand(const Eigen::Vector2d& potential_gradient);

/// Unicycle command (10)-(12): theta_kd = atan2(dV/dy, dV/dx), e = wrap(theta - theta_kd),
/// v = -kp cos(e) |grad V|, omega = -ktheta e. With grad V = 0 the robot holds still.
Command UnicycleCommand(const Eigen::Vector2d& potential_gradient, double theta_rad,
                        const UnicycleGains& gains);

}  // namespace swarm
