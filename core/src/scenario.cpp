#include "swarm/core/scenario.hpp"

#include <cassert>
#include <cmath>

namespace swarm {

std::int64_t Scenario::TickCount() const {
  return static_cast<std::int64_t>(std::llround(duration_s * tick_rate_hz));
}

int Scenario::SubstepsPerTick() const {
  return static_cast<int>(std::lround(TickPeriod() / integration_step_s));
}

std::optional<int> Scenario::IndexOf(int id) const {
  for (std::size_t k = 0; k < robots.size(); ++k) {
    if (robots[k].id == id) return static_cast<int>(k);
  }
  return std::nullopt;
}

IdIndex::IdIndex(const Scenario& scenario) {
  // Ids are usually 0..N or 1..N: a table of a few entries per robot covers them.
  const std::size_t table = 4 * scenario.robots.size() + 64;
  dense_.assign(table, -1);
  for (std::size_t k = 0; k < scenario.robots.size(); ++k) {
    const int id = scenario.robots[k].id;
    assert(id >= 0);
    if (static_cast<std::size_t>(id) < table) {
      dense_[static_cast<std::size_t>(id)] = static_cast<int>(k);
    } else {
      sparse_.emplace(id, static_cast<int>(k));
    }
  }
}

Positions PositionsOf(const std::vector<Pose2>& poses) {
  Positions x(2, static_cast<Eigen::Index>(poses.size()));
  for (std::size_t k = 0; k < poses.size(); ++k) {
    x.col(static_cast<Eigen::Index>(k)) << poses[k].x_m, poses[k].y_m;
  }
  return x;
}

SwarmState InitialState(const Scenario& scenario) {
  SwarmState s;
  for (const RobotSpec& r : scenario.robots) s.poses.push_back(r.start);
  return s;
}

namespace {

// Robot k's command: its script, or the controller through the model's map from the gradient
// `gradient()` gives.
template <typename GradientOf>
Command CommandOf(const Scenario& scenario, int k, const std::vector<Pose2>& poses,
                  const GradientOf& gradient) {
  assert(k >= 0 && static_cast<std::size_t>(k) < scenario.robots.size());
  const RobotSpec& robot = scenario.robots[static_cast<std::size_t>(k)];
  if (robot.script) {
    Command c;
    if (scenario.model == RobotModel::kUnicycle) {
      c.v_mps = robot.script->v_mps;
      c.omega_radps = robot.script->omega_radps;
    } else {
      c.vx_mps = robot.script->v_mps * std::cos(robot.start.theta_rad);
      c.vy_mps = robot.script->v_mps * std::sin(robot.start.theta_rad);
    }
    return c;
  }
  const Eigen::Vector2d grad = gradient(robot.goal_m);
  if (scenario.model == RobotModel::kUnicycle) {
    return UnicycleCommand(grad, poses[static_cast<std::size_t>(k)].theta_rad, scenario.unicycle);
  }
  return SingleIntegratorCommand(grad);
}

}  // namespace

Command RobotCommand(const Scenario& scenario, int k, const std::vector<Pose2>& poses,
                     const Positions& positions, const ConnectivityTerms& terms) {
  return CommandOf(scenario, k, poses, [&](const std::optional<Eigen::Vector2d>& goal_m) {
    return PotentialGradient(k, positions, goal_m, scenario.controller, terms);
  });
}

Command RobotCommand(const Scenario& scenario, int k, const std::vector<Pose2>& poses,
                     const Positions& positions, const ConnectivityTerms& terms,
                     const LocalIndex& index) {
  return CommandOf(scenario, k, poses, [&](const std::optional<Eigen::Vector2d>& goal_m) {
    return PotentialGradient(k, positions, goal_m, scenario.controller, terms, index);
  });
}

std::vector<Command> RobotCommands(const Scenario& scenario, const std::vector<Pose2>& poses,
                                   const Positions& positions, const ConnectivityTerms& terms) {
  const int n = static_cast<int>(poses.size());
  std::vector<Command> out(poses.size());
  // The index pays from the sparse path's size on; it needs finite positions (a run whose
  // unlimited actuators diverged has none), where the per-robot scan still gives its values.
  if (positions.cols() < kSparseGraphMinRobots || !positions.allFinite()) {
    for (int k = 0; k < n; ++k) out[k] = RobotCommand(scenario, k, poses, positions, terms);
    return out;
  }
  const LocalIndex index = BuildLocalIndex(positions, scenario.controller, terms);
  for (int k = 0; k < n; ++k) out[k] = RobotCommand(scenario, k, poses, positions, terms, index);
  return out;
}

std::vector<Command> ActuatedCommands(const Scenario& scenario,
                                      const std::vector<Command>& commands) {
  std::vector<Command> applied(commands.size());
  for (std::size_t k = 0; k < commands.size(); ++k) {
    applied[k] = ApplyActuatorLimits(commands[k], scenario.model, scenario.limits);
  }
  return applied;
}

void AdvanceSubstep(const Scenario& scenario, const std::vector<Command>& actuated,
                    std::vector<Pose2>& poses) {
  assert(actuated.size() == poses.size());
  const double dt = scenario.TickPeriod() / scenario.SubstepsPerTick();
  for (std::size_t k = 0; k < poses.size(); ++k) {
    poses[k] = Integrate(poses[k], actuated[k], scenario.model, dt);
  }
}

std::vector<Command> StepWorld(const Scenario& scenario, const std::vector<Command>& commands,
                               SwarmState& state) {
  assert(commands.size() == state.poses.size());
  std::vector<Command> applied = ActuatedCommands(scenario, commands);
  for (int s = 0; s < scenario.SubstepsPerTick(); ++s)
    AdvanceSubstep(scenario, applied, state.poses);
  ++state.tick;
  return applied;
}

}  // namespace swarm
