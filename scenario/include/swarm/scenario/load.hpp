#pragma once
/// @file Scenario files: YAML text -> a validated swarm::Scenario.
///
/// Format (all lengths metres, angles radians, times seconds; the parameter names are the
/// paper's, Table I). The file follows the rules of every swarm YAML file (config/yaml_reader.hpp:
/// UTF-8, at most 16 MiB, one document). Every key is checked: an unknown or duplicated key at any
/// level is an error, as is a missing required key, a value of the wrong type, a quoted number, NaN
/// or infinity (".nan", ".inf") anywhere, and every constraint listed below.
///
/// @code{.yaml}
/// name: experiment2                 # required, non-empty string
/// model: unicycle                   # required: single_integrator | unicycle
/// controller: bounded               # required: bounded | lambda2_max
/// parameters:                       # required map
///   kc: 1.0                         # required, >= 0          -> controller.gains.kc
///   kf: 1.0                         # required, >= 0          -> controller.gains.kf
///   ka: 1.0                         # required, >= 0          -> controller.gains.ka
///   alpha: 0.0                      # required, >= 0, < alpha_bar -> controller.connectivity
///   alpha_bar: 1.0                  # required                -> controller.connectivity
///   rho1: 0.7                       # required, > 0, < rho2   -> controller.bump.rho1_m
///   rho2: 2.3                       # required                -> controller.bump.rho2_m
///   R: 1.0                          # required, > r           -> controller.avoidance.R_m
///   r: 0.45                         # required, > 0           -> controller.avoidance.r_m
///   ktheta: 5.0                     # > 0; required when model is unicycle -> unicycle.ktheta
///   kp: 1.0                         # > 0; required when model is unicycle -> unicycle.kp
/// limits:                           # optional map, each key optional    -> limits
///   v_max: 0.5                      # > 0, default infinity (no limit)
///   omega_max: 4.0                  # > 0, default infinity (no limit)
///   dead_zone_v: 0.0                # >= 0, < v_max, default 0 (no dead zone)
///   dead_zone_omega: 0.0            # >= 0, < omega_max, default 0 (no dead zone)
///   saturation: per_robot           # per_robot (default): each robot clipped on its own |
///                                   #   common: every controlled robot scaled by one factor
///                                   #   so the fastest is at its limit -> saturation
/// guard:                            # optional map; present turns the discrete connectivity
///                                   #   guard on (core/include/swarm/core/step_scale.hpp)
///   margin: 0.0                     # >= 0, default 0: D is kept above alpha + margin, which
///                                   #   must be smaller than alpha_bar     -> guard.margin
///   descent: false                  # true | false, default false: also keep the controller's
///                                   #   potential from rising           -> guard.descent
/// rate: 100                         # optional, Hz, > 0, default 100     -> tick_rate_hz
/// integration_step: 0.001           # optional, s, > 0, default 1/rate   -> integration_step_s
///                                   #   1/rate must be a whole multiple of it (1e-9 relative)
/// duration: 60                      # required, s, > 0, at least one tick -> duration_s
///                                   #   at most kMaxDurationS (a day) and kMaxTicks ticks
/// robots:                           # required sequence of 2 to kMaxRobots robots
///   - id: 1                         # required integer >= 0, unique
///     start: [0.0, 0.0, 0.0]        # required [x, y, theta]
///     goal: [1.0, 1.0]              # optional [x, y] formation goal
///   - id: 4
///     start: [1.2, 0.0, 1.5708]
///     motion: {v: 0.3, omega: 0.25} # optional scripted motion, both keys required;
///                                   #   {v: 0, omega: 0} holds the robot still
/// schedule:                         # optional sequence of updates (core/schedule.hpp), by
///                                   #   strictly increasing tick; each applies from its tick on
///   - time: 20.0                    # s, 0 .. duration: tick = round(time x rate); or
///                                   #   tick: 2000 (0 .. ticks of the run); exactly one of them
///     formation: {kind: line, spacing: 1.0, center: [0, 0], angle: 0}
///                                   # new goals for the controlled robots, in file order:
///                                   #   line: spacing > 0 apart through center (default
///                                   #   [0, 0]) along angle (rad, default 0);
///                                   #   square: {kind: square, side: S, center: C} corners
///                                   #   counter-clockwise from (+S/2, +S/2), 4 robots exactly
///     goals:                        # or new goals by id (not with formation): known ids,
///       - {id: 1, goal: [1.5, 0.0]} #   not scripted, each once
///     gains: {kf: 2.0, alpha_bar: 1.5}
///                                   # any keys of parameters; the resulting set is checked as
///                                   #   parameters are (and alpha + guard margin < alpha_bar)
/// @endcode
///
/// Each entry needs goals, formation or gains, and is checked against the scenario as the
/// entries before it left it; one bad entry refuses the whole file.
///
/// Further rules: a robot may not have both goal and motion; a single integrator's scripted
/// motion must have omega = 0 (it moves along its start heading); start positions must be more
/// than r apart; the start configuration must satisfy D = det M > alpha (in particular it must
/// be connected). It may start at or below alpha + margin: the guard then only keeps D from
/// falling further.

#include <cstddef>
#include <string>

#include "swarm/config/error.hpp"
#include "swarm/core/scenario.hpp"

namespace swarm {

/// Bad user input in a scenario file: the error of every swarm YAML file (config::ConfigError),
/// "file:line:col: field = value: problem" with the field a dotted path, e.g. "robots[2].start".
using ScenarioError = config::ConfigError;

/// Most robots a scenario may have. Each tick's PoseFrame carries every robot (36 bytes each:
/// 360 kB, 36 MB/s at 100 Hz for 10 000), and the start checks stay under a second.
inline constexpr std::size_t kMaxRobots = 10000;
/// Longest run, seconds: a day. Longer runs are a typo (units) more often than an experiment,
/// and the log grows without bound (split long sessions into runs).
inline constexpr double kMaxDurationS = 86400.0;
/// Most ticks a run may have (duration x rate): bounds per-tick bookkeeping and the log.
inline constexpr double kMaxTicks = 1e7;

/// Loads and validates a scenario file. Throws ScenarioError on any bad input (never a crash,
/// never a silent default for an invalid value). Messages name the file as given in `path`.
Scenario LoadScenarioFile(const std::string& path);

/// Same, from YAML text; `source_name` is used as the file name in messages.
Scenario LoadScenarioText(const std::string& yaml_text, const std::string& source_name);

/// A live update (`swarm set`; README): a mapping with the keys of a schedule entry
/// but the time (goals | formation, gains), checked as a schedule entry against `scenario` as it
/// stands when the update applies. Throws ScenarioError naming `source_name`; the returned
/// update has tick and sequence 0 (the caller sets them).
ScheduledUpdate LoadUpdateText(const std::string& yaml_text, const std::string& source_name,
                               const Scenario& scenario);

/// `update_yaml` (a text LoadUpdateText accepted) as one entry of a scenario's `schedule:` at
/// `tick`: a YAML block sequence item ("- tick: ..." and the update's keys), one line per key,
/// so a run's live updates can be appended to its scenario and replayed by `swarm sim`.
std::string ScheduleEntryText(std::int64_t tick, const std::string& update_yaml);

}  // namespace swarm
