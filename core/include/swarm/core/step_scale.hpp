#pragma once
/// @file One swarm-wide factor on every controlled robot's command, per tick: common saturation
/// (the fastest robot at its limit, every velocity a positive multiple of the unsaturated one) and
/// the discrete connectivity guard (the step shortened until the predicted D stays above the
/// barrier). Split the way the runtime distributes it: ComputeStepScale needs every pose, the
/// scenario and the coordinator's terms (the coordinator's part); ScaleCommand needs one robot's
/// raw command and the factor (each agent's part). The in-process runner calls exactly these two.

#include <vector>

#include "swarm/core/controller.hpp"
#include "swarm/core/types.hpp"

namespace swarm {

struct Scenario;

/// How the controller fits the swarm's commands into the actuator limits.
enum class SaturationMode {
  /// Each robot's command clipped on its own by its actuators (ApplyActuatorLimits). The
  /// default and the paper's robots; clipped ticks break the zero-sum behind Prop. IV.3.
  kPerRobot,
  /// Every controlled robot's command scaled by one factor s <= 1 so that the fastest robot is
  /// exactly at its limit: the commanded field stays a positive multiple of the unsaturated one.
  kCommon,
};

/// The discrete connectivity guard: before a tick's commands go out, the motion they command is
/// integrated exactly as the world integrates it (every sub-step) and, if D would fall to
/// alpha + margin or below, the whole swarm's step is halved until it does not.
struct GuardParams {
  bool enabled = false;
  /// D is kept above alpha + margin (dimensionless, >= 0, alpha + margin < alpha_bar).
  double margin = 0.0;
};

/// Halvings the guard tries before it stops the controlled robots outright (factor 0):
/// 2^-30 of a tick is below a nanometre at any speed the limits allow.
inline constexpr int kMaxGuardHalvings = 30;

/// One tick's swarm-wide factor on the controlled robots' raw commands, and why.
struct StepScale {
  /// s of common saturation, min(1, min_i limit / |raw_i|) over the controlled robots (both v
  /// and omega for unicycles); 1 with per-robot saturation.
  double saturation = 1.0;
  /// The guard's backtracking factor: 2^-shortenings, or 0 when the halvings ran out.
  double guard = 1.0;
  int shortenings = 0;  ///< Halvings the guard made this tick.
  /// False when not even guard = 0 keeps D above the guard's floor: scripted robots (which the
  /// guard cannot slow) or non-finite commands move the swarm across it regardless.
  bool feasible = true;

  /// The factor each controlled robot applies: saturation * guard, in [0, 1].
  double Factor() const { return saturation * guard; }
};

/// s of common saturation for these raw commands (index k = robot k; scripted robots are not
/// scaled and do not count). Single integrators: min(1, min_k v_max / |(vx, vy)_k|); unicycles:
/// min(1, min_k v_max / |v_k|, min_k omega_max / |omega_k|), so scaling keeps each robot's turn
/// radius v / omega. 0 when some command is infinite (its robot then moves at its limit alone).
double CommonSaturation(const Scenario& scenario, const std::vector<Command>& raw);

/// Robot k's command as sent to its actuators: a scripted robot's raw command unchanged, a
/// controlled robot's multiplied by factor (non-finite components are kept: factor * inf would be
/// NaN at factor 0). Factor 1 returns the raw command bit for bit.
Command ScaleCommand(const Scenario& scenario, int k, const Command& raw, double factor);

/// The smallest log D over the integration sub-steps of one tick that starts at `poses` with
/// the raw commands scaled by `factor` (ScaleCommand, ActuatedCommands, AdvanceSubstep: the
/// world's own arithmetic). -infinity if some sub-step disconnects the graph.
double PredictedMinLogDet(const Scenario& scenario, const std::vector<Pose2>& poses,
                          const std::vector<Command>& raw, double factor);

/// The coordinator's decision for one tick, from every pose and its terms: each robot's raw
/// command (RobotCommand), common saturation if the scenario asks for it, then the guard if
/// enabled. Above the guard's floor alpha + margin a step is safe when D stays above the floor at
/// every sub-step; at or below it (a start inside the margin, connectivity already lost) when D
/// does not fall further. Halves the guard factor until the step is safe, at most
/// kMaxGuardHalvings times, then tries 0 (feasible = false if that fails too). Per-robot
/// saturation without the guard returns StepScale{} without computing anything.
StepScale ComputeStepScale(const Scenario& scenario, const std::vector<Pose2>& poses,
                           const ConnectivityTerms& terms);

}  // namespace swarm
