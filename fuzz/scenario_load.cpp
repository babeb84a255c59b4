// Scenario files (scenario/src/load.cpp, through config::Reader), as simworld reads them from
// disk and every other process from the swarm/scenario topic. Properties: a refusal is a
// ConfigError naming the file; an accepted scenario keeps every documented rule (load.hpp:
// robot count and ids, timing and its bounds, gain and radius orderings, limits, goals and
// scripts, starts more than r apart), and its first tick gives every robot a finite command.
#include <cmath>
#include <set>
#include <string>

#include "check.hpp"
#include "swarm/core/controller.hpp"
#include "swarm/scenario/load.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string yaml(reinterpret_cast<const char*>(data), size);
  swarm::Scenario s;
  try {
    s = swarm::LoadScenarioText(yaml, "s.yaml");
  } catch (const swarm::ScenarioError& e) {
    FUZZ_CHECK(std::string(e.what()).rfind("s.yaml", 0) == 0, "the message names the file");
    return 0;
  }
  const std::size_t n = s.robots.size();
  FUZZ_CHECK(n >= 2 && n <= swarm::kMaxRobots, "2 to kMaxRobots robots");
  std::set<int> ids;
  for (std::size_t k = 0; k < n; ++k) {
    const swarm::RobotSpec& r = s.robots[k];
    FUZZ_CHECK(r.id >= 0 && ids.insert(r.id).second, "ids unique and >= 0");
    FUZZ_CHECK(s.IndexOf(r.id) == static_cast<int>(k), "IndexOf finds the robot");
    FUZZ_CHECK(std::isfinite(r.start.x_m) && std::isfinite(r.start.y_m) &&
                   std::isfinite(r.start.theta_rad),
               "a finite start");
    FUZZ_CHECK(!(r.goal_m && r.script), "goal or motion, not both");
    if (r.goal_m) FUZZ_CHECK(r.goal_m->allFinite(), "a finite goal");
    if (r.script) {
      FUZZ_CHECK(std::isfinite(r.script->v_mps) && std::isfinite(r.script->omega_radps),
                 "a finite script");
      FUZZ_CHECK(s.model == swarm::RobotModel::kUnicycle || r.script->omega_radps == 0,
                 "a single integrator's script goes straight");
    }
  }
  FUZZ_CHECK(s.tick_rate_hz > 0 && std::isfinite(s.tick_rate_hz) && s.integration_step_s > 0,
             "positive rates");
  FUZZ_CHECK(s.duration_s > 0 && s.duration_s <= swarm::kMaxDurationS, "a bounded duration");
  const std::int64_t ticks = s.TickCount();
  FUZZ_CHECK(ticks >= 1 && static_cast<double>(ticks) <= swarm::kMaxTicks, "bounded ticks");
  const int substeps = s.SubstepsPerTick();
  FUZZ_CHECK(substeps >= 1 && std::abs(substeps * s.integration_step_s - s.TickPeriod()) <=
                                  1e-9 * s.TickPeriod(),
             "the step divides the period");
  const swarm::ControllerParams& p = s.controller;
  FUZZ_CHECK(p.gains.kc >= 0 && p.gains.kf >= 0 && p.gains.ka >= 0, "gains >= 0");
  FUZZ_CHECK(p.connectivity.alpha >= 0 && p.connectivity.alpha < p.connectivity.alpha_bar,
             "0 <= alpha < alpha_bar");
  FUZZ_CHECK(p.bump.rho1_m > 0 && p.bump.rho1_m < p.bump.rho2_m, "0 < rho1 < rho2");
  FUZZ_CHECK(p.avoidance.r_m > 0 && p.avoidance.r_m < p.avoidance.R_m, "0 < r < R");
  if (s.model == swarm::RobotModel::kUnicycle) {
    FUZZ_CHECK(s.unicycle.kp > 0 && s.unicycle.ktheta > 0, "unicycle gains > 0");
  }
  const swarm::ActuatorLimits& l = s.limits;
  FUZZ_CHECK(l.v_max_mps > 0 && l.omega_max_radps > 0 && l.dead_zone_v_mps >= 0 &&
                 l.dead_zone_v_mps < l.v_max_mps && l.dead_zone_omega_radps >= 0 &&
                 l.dead_zone_omega_radps < l.omega_max_radps,
             "limits and dead zones");
  // The checks that cost O(N^2) or a factorisation: on the small swarms a fuzzer makes.
  if (n > 64) return 0;
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = i + 1; j < n; ++j) {
      const double d = std::hypot(s.robots[i].start.x_m - s.robots[j].start.x_m,
                                  s.robots[i].start.y_m - s.robots[j].start.y_m);
      FUZZ_CHECK(d > p.avoidance.r_m, "starts more than r apart");
    }
  }
  const swarm::SwarmState state = swarm::InitialState(s);
  const swarm::Positions positions = swarm::PositionsOf(state.poses);
  const swarm::ConnectivityTerms terms = swarm::ComputeConnectivityTerms(positions, p);
  FUZZ_CHECK(terms.connected, "the start is connected");
  for (std::size_t k = 0; k < n; ++k) {
    const swarm::Command c =
        swarm::RobotCommand(s, static_cast<int>(k), state.poses, positions, terms);
    FUZZ_CHECK(std::isfinite(c.vx_mps) && std::isfinite(c.vy_mps) && std::isfinite(c.v_mps) &&
                   std::isfinite(c.omega_radps),
               "a finite first command");
  }
  return 0;
}
