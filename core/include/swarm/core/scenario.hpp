#pragma once
/// @file The immutable description of one run (the model) and the mutable swarm state, with the
/// free functions that advance one tick. The in-process runner and the distributed processes
/// call exactly these, so their trajectories agree.

#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

#include "swarm/core/controller.hpp"
#include "swarm/core/kinematics.hpp"
#include "swarm/core/step_scale.hpp"
#include "swarm/core/types.hpp"

namespace swarm {

/// A robot that ignores the controller and follows a fixed command (v = omega = 0 holds it).
/// For a single integrator v is along the start heading.
struct ScriptedMotion {
  double v_mps = 0.0;
  double omega_radps = 0.0;
};

/// One robot of a scenario.
struct RobotSpec {
  int id = 0;                             ///< User-facing id (unique, any integer >= 0).
  Pose2 start;                            ///< Start pose, world frame.
  std::optional<Eigen::Vector2d> goal_m;  ///< Formation goal x_kd, if any.
  std::optional<ScriptedMotion> script;   ///< Scripted robots run no controller.
};

/// One validated change of goals and gains at a tick (a scenario's `schedule:` entry or a live
/// update, for which no sender exists yet; core/include/swarm/core/schedule.hpp applies them),
/// resolved against the scenario as it stands at its tick: whole new parameter sets rather than
/// deltas, so applying one needs no further check and cannot fail half way.
struct ScheduledUpdate {
  std::int64_t tick = 0;       ///< First tick computed with the change (0 .. TickCount()).
  std::uint32_t sequence = 0;  ///< 1, 2, ... in schedule order (a live update: the sender's).
  /// (scenario index, new goal x_kd in the world frame, metres) for each robot whose goal
  /// changes; every index names a controlled (not scripted) robot.
  std::vector<std::pair<int, Eigen::Vector2d>> goals;
  std::optional<ControllerParams> controller;  ///< New gains and radii (the law stays).
  std::optional<UnicycleGains> unicycle;       ///< New kp, ktheta.
};

/// A whole run: robots, model, controller and timing. Immutable once validated (the goals and
/// gains a process computes with change only through LiveScenario).
struct Scenario {
  std::string name;
  std::vector<RobotSpec> robots;
  RobotModel model = RobotModel::kSingleIntegrator;
  ControllerParams controller;
  UnicycleGains unicycle;
  ActuatorLimits limits;
  SaturationMode saturation = SaturationMode::kPerRobot;  ///< How commands meet the limits.
  GuardParams guard;                                      ///< Off unless enabled.
  double tick_rate_hz = 100.0;                            ///< Control (and pose) rate.
  double integration_step_s = 0.01;  ///< World integration step; divides the tick period.
  double duration_s = 10.0;
  /// Changes of goals and gains during the run, by strictly increasing tick.
  std::vector<ScheduledUpdate> schedule;

  /// Seconds between ticks.
  double TickPeriod() const { return 1.0 / tick_rate_hz; }
  /// Number of control ticks in the run.
  std::int64_t TickCount() const;
  /// Integration sub-steps per tick.
  int SubstepsPerTick() const;
  /// Index of the robot with this id, or nullopt. A linear scan: for one-off lookups (IdIndex
  /// for every entry of a frame).
  std::optional<int> IndexOf(int id) const;
};

/// Robot id -> scenario index in O(1), for reading frames, commands and edges that name robots
/// by id. Built once per process from its scenario (ids are unique, as the loader checks).
/// Copyable.
class IdIndex {
 public:
  explicit IdIndex(const Scenario& scenario);
  /// Index of the robot with this id, or nullopt.
  std::optional<int> operator()(int id) const {
    if (id < 0) return std::nullopt;
    const auto u = static_cast<std::size_t>(id);
    if (u < dense_.size()) {
      return dense_[u] < 0 ? std::nullopt : std::optional<int>(dense_[u]);
    }
    const auto it = sparse_.find(id);
    return it == sparse_.end() ? std::nullopt : std::optional<int>(it->second);
  }

 private:
  std::vector<int> dense_;               // ids below 4N + 64: index or -1
  std::unordered_map<int, int> sparse_;  // larger ids
};

/// Positions (2 x N) of a set of poses.
Positions PositionsOf(const std::vector<Pose2>& poses);

/// The mutable state of the swarm at one tick.
struct SwarmState {
  std::int64_t tick = 0;
  std::vector<Pose2> poses;
};

/// Initial state: every robot at its start pose, tick 0.
SwarmState InitialState(const Scenario& scenario);

/// Robot k's raw command at this tick: its script, or controller (8) mapped through (10)-(12)
/// for unicycles. Uses the coordinator's terms for the same poses.
Command RobotCommand(const Scenario& scenario, int k, const std::vector<Pose2>& poses,
                     const Positions& positions, const ConnectivityTerms& terms);

/// The same from a LocalIndex of these positions and terms (BuildLocalIndex): O(robot k's
/// neighbours and edges), the same command bit for bit. For callers that compute many robots'
/// commands from one tick's poses.
Command RobotCommand(const Scenario& scenario, int k, const std::vector<Pose2>& poses,
                     const Positions& positions, const ConnectivityTerms& terms,
                     const LocalIndex& index);

/// Every robot's raw command at this tick (RobotCommand for each, in order): from a LocalIndex
/// from kSparseGraphMinRobots robots on (O(N log N + edges) instead of O(N^2)), the same
/// commands bit for bit.
std::vector<Command> RobotCommands(const Scenario& scenario, const std::vector<Pose2>& poses,
                                   const Positions& positions, const ConnectivityTerms& terms);

/// The commands the actuators realise: ApplyActuatorLimits on each robot's command.
std::vector<Command> ActuatedCommands(const Scenario& scenario,
                                      const std::vector<Command>& commands);

/// Advances every pose by one integration sub-step (TickPeriod() / SubstepsPerTick() seconds)
/// under the actuated commands. StepWorld and the connectivity guard's prediction both integrate
/// with this, so the guard predicts the simulated world bit for bit.
void AdvanceSubstep(const Scenario& scenario, const std::vector<Command>& actuated,
                    std::vector<Pose2>& poses);

/// Advances the world one tick: applies the actuator model to each command and integrates the
/// sub-steps. commands[k] is robot k's command as sent (raw, or scaled by ScaleCommand).
/// Returns the commands as applied.
std::vector<Command> StepWorld(const Scenario& scenario, const std::vector<Command>& commands,
                               SwarmState& state);

}  // namespace swarm
