#include "swarm/core/step_scale.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>

#include "swarm/core/graph.hpp"
#include "swarm/core/potentials.hpp"
#include "swarm/core/scenario.hpp"

namespace swarm {
namespace {

// Lowers s so that s * |value| <= limit (an infinite value gives 0, an infinite limit nothing).
void Fit(double value, double limit, double& s) {
  if (std::abs(value) > limit) s = std::min(s, limit / std::abs(value));
}

// factor * value, except that a non-finite request stays one (0 < factor < 1): the actuators
// take it to full speed in its direction.
double Scaled(double value, double factor) { return std::isfinite(value) ? factor * value : value; }

double LogDetOf(const std::vector<Pose2>& poses, const BumpParams& bump) {
  return LogDetMOf(PositionsOf(poses), bump);
}

}  // namespace

double CommonSaturation(const Scenario& scenario, const std::vector<Command>& raw) {
  assert(raw.size() == scenario.robots.size());
  double s = 1.0;
  for (std::size_t k = 0; k < raw.size(); ++k) {
    if (scenario.robots[k].script) continue;
    const Command& c = raw[k];
    if (scenario.model == RobotModel::kSingleIntegrator) {
      Fit(std::hypot(c.vx_mps, c.vy_mps), scenario.limits.v_max_mps, s);
    } else {
      Fit(c.v_mps, scenario.limits.v_max_mps, s);
      Fit(c.omega_radps, scenario.limits.omega_max_radps, s);
    }
  }
  return s;
}

Command ScaleCommand(const Scenario& scenario, int k, const Command& raw, double factor) {
  assert(k >= 0 && static_cast<std::size_t>(k) < scenario.robots.size());
  assert(factor >= 0.0 && factor <= 1.0);
  if (factor == 1.0 || scenario.robots[static_cast<std::size_t>(k)].script) return raw;
  if (factor == 0.0) return {};
  return {Scaled(raw.vx_mps, factor), Scaled(raw.vy_mps, factor), Scaled(raw.v_mps, factor),
          Scaled(raw.omega_radps, factor)};
}

TickPrediction PredictTick(const Scenario& scenario, const std::vector<Pose2>& poses,
                           const std::vector<Command>& raw, double factor) {
  assert(raw.size() == poses.size());
  std::vector<Command> sent(raw.size());
  for (std::size_t k = 0; k < raw.size(); ++k) {
    sent[k] = ScaleCommand(scenario, static_cast<int>(k), raw[k], factor);
  }
  const std::vector<Command> actuated = ActuatedCommands(scenario, sent);
  TickPrediction out{poses, std::numeric_limits<double>::infinity(), 0.0};
  for (std::size_t k = 0; k < actuated.size(); ++k) {
    if (scenario.robots[k].script) continue;
    const Command& c = actuated[k];
    const double speed = scenario.model == RobotModel::kUnicycle ? std::abs(c.v_mps)
                                                                 : std::hypot(c.vx_mps, c.vy_mps);
    out.max_travel_m = std::max(out.max_travel_m, speed * scenario.TickPeriod());
  }
  for (int s = 0; s < scenario.SubstepsPerTick(); ++s) {
    AdvanceSubstep(scenario, actuated, out.end);
    out.min_log_det_m = std::min(out.min_log_det_m, LogDetOf(out.end, scenario.controller.bump));
  }
  return out;
}

double SwarmPotential(const Scenario& scenario, const std::vector<Pose2>& poses) {
  const ControllerParams& p = scenario.controller;
  const Positions x = PositionsOf(poses);
  double v = 0.0;
  if (p.gains.kc != 0.0) {
    const double log_det = LogDetMOf(x, p.bump);
    v += p.gains.kc * (p.law == ConnectivityLaw::kBounded
                           ? ConnectivityPotential(log_det, p.connectivity)
                           : -log_det);
  }
  if (p.gains.kf != 0.0) {
    for (std::size_t k = 0; k < poses.size(); ++k) {
      if (const auto& goal = scenario.robots[k].goal_m) {
        v += p.gains.kf * FormationPotential(x.col(static_cast<Eigen::Index>(k)), *goal);
      }
    }
  }
  if (p.gains.ka != 0.0) v += p.gains.ka * AvoidancePotential(x, p.avoidance);
  return v;
}

bool NeedsStepScale(const Scenario& scenario) {
  return scenario.saturation == SaturationMode::kCommon || scenario.guard.enabled;
}

StepScale ComputeStepScale(const Scenario& scenario, const std::vector<Pose2>& poses,
                           const ConnectivityTerms& terms) {
  StepScale out;
  if (!NeedsStepScale(scenario)) return out;
  const Positions x = PositionsOf(poses);
  const std::vector<Command> raw = RobotCommands(scenario, poses, x, terms);
  if (scenario.saturation == SaturationMode::kCommon) {
    out.saturation = CommonSaturation(scenario, raw);
  }
  if (!scenario.guard.enabled) return out;

  const ConnectivityParams& band = scenario.controller.connectivity;
  assert(scenario.guard.margin >= 0.0 && band.alpha + scenario.guard.margin < band.alpha_bar);
  const double floor = std::log(band.alpha + scenario.guard.margin);  // -inf for 0
  // Computed the way the predictions are, so that a zero step compares equal to it.
  const double now = LogDetOf(poses, scenario.controller.bump);
  // The bounded law's beta overflows to -inf for D / alpha_bar below ~1e-77 (alpha = 0), where
  // every command would be infinite: a step into that range crosses the floor too.
  const bool bounded = scenario.controller.law == ConnectivityLaw::kBounded;
  const bool beta_finite_now = std::isfinite(Beta(now, band));
  const auto crosses = [&](double lowest) {
    if (!(now > floor ? lowest > floor : lowest >= now)) return true;
    return bounded && beta_finite_now && !std::isfinite(Beta(lowest, band));
  };
  // V if the controlled robots stood still (scripted ones still move).
  const double v_still = scenario.guard.descent
                             ? SwarmPotential(scenario, PredictTick(scenario, poses, raw, 0.0).end)
                             : 0.0;
  enum class Verdict { kSafe, kCrossesFloor, kRaisesPotential };
  for (;;) {
    const TickPrediction next = PredictTick(scenario, poses, raw, out.saturation * out.guard);
    Verdict verdict = Verdict::kSafe;
    if (crosses(next.min_log_det_m)) {
      verdict = Verdict::kCrossesFloor;
    } else if (scenario.guard.descent && SwarmPotential(scenario, next.end) > v_still) {
      verdict = Verdict::kRaisesPotential;
    }
    if (verdict == Verdict::kSafe) break;
    if (out.guard == 0.0) {
      out.feasible = false;
      break;
    }
    ++out.shortenings;
    if (verdict == Verdict::kCrossesFloor) ++out.connectivity_shortenings;
    // Halving a step shorter than twice the floor leaves one below it: stop instead.
    out.guard = next.max_travel_m < 2.0 * kMinGuardTravelM ? 0.0 : 0.5 * out.guard;
  }
  return out;
}

}  // namespace swarm
