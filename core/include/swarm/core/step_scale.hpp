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
  /// Also halve until the controller's potential V (SwarmPotential) at the end of the tick is no
  /// larger than if the controlled robots stood still: V never increases through their motion,
  /// the discrete counterpart of dV/dt <= 0 behind Thm IV.1. Removes the limit cycles a stiff
  /// barrier causes at 100 Hz, at the price of more shortenings.
  bool descent = false;
};

/// The guard halves the step until it is safe or no controlled robot would travel this far in
/// the tick (metres); then it stops them (factor 0). Far below any physical step, far above the
/// rounding of positions: without limits a raw command near the barrier can exceed 1e100 m/s
/// while the safe step is still a fraction of a millimetre.
inline constexpr double kMinGuardTravelM = 1e-12;

/// One tick's swarm-wide factor on the controlled robots' raw commands, and why.
struct StepScale {
  /// s of common saturation, min(1, min_i limit / |raw_i|) over the controlled robots (both v
  /// and omega for unicycles); 1 with per-robot saturation.
  double saturation = 1.0;
  /// The guard's backtracking factor: 2^-shortenings, or 0 when no step long enough was safe.
  double guard = 1.0;
  int shortenings = 0;               ///< Halvings the guard made this tick (for D and for descent).
  int connectivity_shortenings = 0;  ///< Of those, halvings a predicted D at the floor forced.
  /// False when not even guard = 0 (the controlled robots standing still) keeps D above the
  /// guard's floor: scripted robots, which the factor cannot slow, take the swarm across it.
  bool feasible = true;

  /// The factor each controlled robot applies: saturation * guard, in [0, 1].
  double Factor() const { return saturation * guard; }
};

/// s of common saturation for these raw commands (index k = robot k; scripted robots are not
/// scaled and do not count). Single integrators: min(1, min_k v_max / |(vx, vy)_k|); unicycles:
/// min(1, min_k v_max / |v_k|, min_k omega_max / |omega_k|), so scaling keeps each robot's turn
/// radius v / omega. 0 when some command is infinite (a barrier at its numerical limit): the
/// swarm then stands still for the tick, where per-robot clipping would send that robot at full
/// speed.
double CommonSaturation(const Scenario& scenario, const std::vector<Command>& raw);

/// Robot k's command as sent to its actuators: a scripted robot's raw command unchanged, a
/// controlled robot's multiplied by factor. Factor 1 returns the raw command bit for bit, factor
/// 0 a zero command (the robot stands still); in between, non-finite components are kept (the
/// actuators take them to full speed in their direction).
Command ScaleCommand(const Scenario& scenario, int k, const Command& raw, double factor);

/// One tick of the world as the guard predicts it.
struct TickPrediction {
  std::vector<Pose2> end;      ///< The poses at the next tick.
  double min_log_det_m = 0.0;  ///< Smallest log D over the sub-steps; -inf if one disconnects.
  /// Farthest a controlled robot travels in the tick: actuated speed |(vx, vy)| or |v| times the
  /// tick period, metres.
  double max_travel_m = 0.0;
};

/// Integrates one tick from `poses` with the raw commands scaled by `factor` exactly as the
/// simulated world does (ScaleCommand, ActuatedCommands, AdvanceSubstep), so in `swarm sim` and
/// lockstep runs the prediction is the next tick bit for bit. D is checked after every
/// sub-step, not in between them.
TickPrediction PredictTick(const Scenario& scenario, const std::vector<Pose2>& poses,
                           const std::vector<Command>& raw, double factor);

/// V = kc V_conn + kf sum_k Vf_k + ka Va at these poses: the potential whose gradient
/// PotentialGradient is (V_conn = Vc for the bounded law, -log D for lambda2-max; robots
/// without a goal have no Vf). Dimensionless V_conn; Vf and Va as in potentials.hpp.
double SwarmPotential(const Scenario& scenario, const std::vector<Pose2>& poses);

/// True when the scenario asks for a swarm-wide factor (common saturation or the guard);
/// otherwise ComputeStepScale returns StepScale{} and ScaleCommand leaves every command alone.
bool NeedsStepScale(const Scenario& scenario);

/// The coordinator's decision for one tick, from every pose and its terms: each robot's raw
/// command (RobotCommand), common saturation if the scenario asks for it, then the guard if
/// enabled. Above the guard's floor alpha + margin a step is safe when D stays above the floor at
/// every sub-step; at or below it (a start inside the margin, connectivity already lost) when D
/// does not fall further; for the bounded law also when it keeps beta finite (it overflows for
/// D / alpha_bar below ~1e-77 with alpha = 0); with `descent` also when it does not raise V.
/// Halves the guard factor until the step is safe, or until no controlled robot would travel
/// kMinGuardTravelM, then tries 0 (feasible = false if that fails too: only scripted robots,
/// which the factor cannot slow, can make a zero step unsafe). Without NeedsStepScale it returns
/// StepScale{} without computing anything.
StepScale ComputeStepScale(const Scenario& scenario, const std::vector<Pose2>& poses,
                           const ConnectivityTerms& terms);

}  // namespace swarm
