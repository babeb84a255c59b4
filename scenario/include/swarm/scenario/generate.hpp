#pragma once
/// @file Generated scenarios: N robots on a square grid or at random, connected at the start and
/// farther apart than the avoidance radius r, as the YAML text LoadScenarioText accepts
/// (`swarm scenario`, bench/runtime_bench.sh).
///
/// Every generated scenario has experiment 4's parameters (Table I: kc = kf = 1, ka = 0.1,
/// alpha = 0, alpha_bar = 1, rho1 = 0.7 m, rho2 = 2.3 m, R = 0.7 m, r = 0.4 m), the bounded law
/// and v_max = 0.5 m/s; unicycles also get experiment 1's ktheta = 5, kp = 1 and
/// omega_max = 3.9 rad/s. Coordinates are written (and checked) rounded to 0.1 mm.

#include <cstdint>
#include <optional>
#include <string>

#include "swarm/core/kinematics.hpp"

namespace swarm {

/// Where the robots start.
enum class ScenarioLayout {
  kGrid,    ///< Rows of ceil(sqrt N) robots, `spacing_m` apart, centred on the origin.
  kRandom,  ///< Uniform over a square centred on the origin, `density_per_m2` robots per m^2.
};

/// Formation goals of the generated robots.
enum class ScenarioGoals {
  kNone,    ///< No goals: only connectivity and avoidance act.
  kScaled,  ///< The start layout 1.2x larger and turned by 0.3 rad about its centroid.
};

/// What to generate. The ranges are checked by GenerateScenarioYaml (asserted) and by
/// `swarm scenario` (flags).
struct ScenarioRecipe {
  ScenarioLayout layout = ScenarioLayout::kGrid;
  int robots = 4;                                    ///< 2 .. kMaxRobots.
  RobotModel model = RobotModel::kSingleIntegrator;  ///< Same for every robot.
  double spacing_m = 0.9;  ///< Grid pitch, in [kGeneratedMinSeparation_m, kGeneratedMaxSpacing_m].
  double density_per_m2 = 0.69;  ///< Random layout, in (0, kGeneratedMaxDensity_per_m2]:
                                 ///< 0.69 gives ~11 neighbours within rho2 (bench/core_bench).
  std::uint64_t seed = 1;        ///< Random layout (and unicycle headings): same seed, same file.
  double rate_hz = 100.0;        ///< Control rate, > 0.
  double duration_s = 60.0;      ///< Run length, > 0.
  ScenarioGoals goals = ScenarioGoals::kScaled;
};

/// Closest two random robots may start, metres: 1.25 r, so rounding never brings a pair near r.
inline constexpr double kGeneratedMinSeparation_m = 0.5;
/// Widest grid pitch, metres: below rho2 = 2.3 m with room for the rounding, so grid
/// neighbours are always linked.
inline constexpr double kGeneratedMaxSpacing_m = 2.2;
/// Densest random layout, robots per m^2: well below where random disks of radius 0.25 m jam
/// (~2.8 per m^2), so placement by rejection stays fast.
inline constexpr double kGeneratedMaxDensity_per_m2 = 2.0;
/// Random layouts drawn (seed, seed + 1, ...) before giving up on a connected one.
inline constexpr int kGeneratedMaxAttempts = 100;

/// The scenario's YAML text, named "grid_N" or "random_N_sSEED". Deterministic: the same recipe
/// gives the same bytes. nullopt when no connected random layout turned up in
/// kGeneratedMaxAttempts draws (a density too low for N); a grid is always connected.
std::optional<std::string> GenerateScenarioYaml(const ScenarioRecipe& recipe);

}  // namespace swarm
