#include "swarm/core/step_scale.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>

#include "swarm/core/graph.hpp"
#include "swarm/core/scenario.hpp"

namespace swarm {
namespace {

// Lowers s so that s * |value| <= limit (an infinite value gives 0, an infinite limit nothing).
void Fit(double value, double limit, double& s) {
  if (std::abs(value) > limit) s = std::min(s, limit / std::abs(value));
}

double Scaled(double value, double factor) {
  return std::isfinite(value) ? factor * value : value;
}

double LogDetOf(const std::vector<Pose2>& poses, const BumpParams& bump) {
  return LogDetM(Laplacian(PositionsOf(poses), bump));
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
  return {Scaled(raw.vx_mps, factor), Scaled(raw.vy_mps, factor), Scaled(raw.v_mps, factor),
          Scaled(raw.omega_radps, factor)};
}

double PredictedMinLogDet(const Scenario& scenario, const std::vector<Pose2>& poses,
                          const std::vector<Command>& raw, double factor) {
  assert(raw.size() == poses.size());
  std::vector<Command> sent(raw.size());
  for (std::size_t k = 0; k < raw.size(); ++k) {
    sent[k] = ScaleCommand(scenario, static_cast<int>(k), raw[k], factor);
  }
  const std::vector<Command> actuated = ActuatedCommands(scenario, sent);
  std::vector<Pose2> next = poses;
  double lowest = std::numeric_limits<double>::infinity();
  for (int s = 0; s < scenario.SubstepsPerTick(); ++s) {
    AdvanceSubstep(scenario, actuated, next);
    lowest = std::min(lowest, LogDetOf(next, scenario.controller.bump));
  }
  return lowest;
}

StepScale ComputeStepScale(const Scenario& scenario, const std::vector<Pose2>& poses,
                           const ConnectivityTerms& terms) {
  StepScale out;
  if (scenario.saturation == SaturationMode::kPerRobot && !scenario.guard.enabled) return out;
  const Positions x = PositionsOf(poses);
  std::vector<Command> raw(poses.size());
  for (std::size_t k = 0; k < poses.size(); ++k) {
    raw[k] = RobotCommand(scenario, static_cast<int>(k), poses, x, terms);
  }
  if (scenario.saturation == SaturationMode::kCommon) out.saturation = CommonSaturation(scenario, raw);
  if (!scenario.guard.enabled) return out;

  const ConnectivityParams& band = scenario.controller.connectivity;
  assert(scenario.guard.margin >= 0.0 && band.alpha + scenario.guard.margin < band.alpha_bar);
  const double floor = std::log(band.alpha + scenario.guard.margin);  // -inf for 0
  // Computed the way the predictions are, so that a zero step compares equal to it.
  const double now = LogDetOf(poses, scenario.controller.bump);
  const auto safe = [&](double guard) {
    const double lowest = PredictedMinLogDet(scenario, poses, raw, out.saturation * guard);
    return now > floor ? lowest > floor : lowest >= now;
  };
  while (!safe(out.guard)) {
    if (out.guard == 0.0) {
      out.feasible = false;
      break;
    }
    ++out.shortenings;
    out.guard = out.shortenings > kMaxGuardHalvings ? 0.0 : 0.5 * out.guard;
  }
  return out;
}

}  // namespace swarm
