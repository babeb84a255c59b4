#include "swarm/core/controller.hpp"

#include <cassert>
#include <cmath>
#include <numbers>
#include <utility>

namespace swarm {

namespace {

ConnectivityTerms TermsOf(GraphAnalysis graph, const ControllerParams& params) {
  ConnectivityTerms terms;
  terms.connected = graph.connected;
  terms.log_det_m = graph.log_det_m;
  terms.beta = Beta(graph.log_det_m, params.connectivity);
  terms.log_det_scale = params.law == ConnectivityLaw::kBounded ? terms.beta : -1.0;
  terms.edges = std::move(graph.edges);
  return terms;
}

// The gradient of V from the two terms that depend on other robots, given as functions of k
// (the connectivity term as d(log D)/dx_k).
template <typename LogDetGradientOf, typename AvoidanceGradientOf>
Eigen::Vector2d Gradient(int k, const Positions& positions,
                         const std::optional<Eigen::Vector2d>& goal_m,
                         const ControllerParams& params, const ConnectivityTerms& terms,
                         const LogDetGradientOf& log_det_gradient,
                         const AvoidanceGradientOf& avoidance_gradient) {
  assert(k >= 0 && k < positions.cols());
  const Gains& g = params.gains;
  Eigen::Vector2d grad = Eigen::Vector2d::Zero();
  if (g.kc != 0.0 && terms.log_det_scale != 0.0) {
    // An infinite beta (D / alpha_bar below ~1e-77) must give an infinite push, not 0 * inf.
    const double scale = g.kc * terms.log_det_scale;
    grad += log_det_gradient().unaryExpr([scale](double c) { return c == 0.0 ? 0.0 : scale * c; });
  }
  if (g.kf != 0.0 && goal_m) grad += g.kf * FormationGradient(positions.col(k), *goal_m);
  if (g.ka != 0.0) grad += g.ka * avoidance_gradient();
  return grad;
}

}  // namespace

ConnectivityTerms ComputeConnectivityTerms(const Positions& positions,
                                           const ControllerParams& params) {
  return TermsOf(AnalyzeGraph(positions, params.bump), params);
}

CoordinatorTerms ComputeCoordinatorTerms(const Positions& positions, const ControllerParams& params,
                                         Lambda2WarmStart& lambda2_state) {
  GraphAnalysis graph = AnalyzeGraph(positions, params.bump, lambda2_state);
  const double lambda2 = graph.lambda2.value_or(0.0);
  return {TermsOf(std::move(graph), params), lambda2};
}

Eigen::Vector2d PotentialGradient(int k, const Positions& positions,
                                  const std::optional<Eigen::Vector2d>& goal_m,
                                  const ControllerParams& params, const ConnectivityTerms& terms) {
  return Gradient(
      k, positions, goal_m, params, terms,
      [&] { return LogDetGradient(k, positions, params.bump, terms.edges); },
      [&] { return AvoidanceGradient(k, positions, params.avoidance); });
}

LocalIndex BuildLocalIndex(const Positions& positions, const ControllerParams& params,
                           const ConnectivityTerms& terms) {
  return {NeighbourGrid(positions, params.avoidance.R_m),
          EdgeIncidence(positions.cols(), terms.edges)};
}

Eigen::Vector2d PotentialGradient(int k, const Positions& positions,
                                  const std::optional<Eigen::Vector2d>& goal_m,
                                  const ControllerParams& params, const ConnectivityTerms& terms,
                                  const LocalIndex& index) {
  assert(index.avoidance.positions().cols() == positions.cols());
  return Gradient(
      k, positions, goal_m, params, terms,
      [&] { return LogDetGradient(k, positions, params.bump, terms.edges, index.edges); },
      [&] { return AvoidanceGradient(k, index.avoidance, params.avoidance); });
}

double WrapAngle(double angle_rad) {
  constexpr double kPi = std::numbers::pi;
  double a = std::remainder(angle_rad, 2.0 * kPi);  // in [-pi, pi]
  if (a <= -kPi) a += 2.0 * kPi;
  return a;
}

Command SingleIntegratorCommand(const Eigen::Vector2d& potential_gradient) {
  Command c;
  c.vx_mps = -potential_gradient.x();
  c.vy_mps = -potential_gradient.y();
  return c;
}

Command UnicycleCommand(const Eigen::Vector2d& potential_gradient, double theta_rad,
                        const UnicycleGains& gains) {
  Command c;
  const double magnitude = potential_gradient.norm();
  if (magnitude == 0.0) return c;
  const double theta_d = std::atan2(potential_gradient.y(), potential_gradient.x());
  const double e = WrapAngle(theta_rad - theta_d);
  c.v_mps = -gains.kp * std::cos(e) * magnitude;
  c.omega_radps = -gains.ktheta * e;
  return c;
}

}  // namespace swarm
