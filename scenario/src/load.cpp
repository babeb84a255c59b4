#include "swarm/scenario/load.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <climits>
#include <cmath>
#include <limits>
#include <numeric>
#include <optional>
#include <unordered_map>
#include <utility>
#include <vector>

#include "swarm/config/yaml_reader.hpp"
#include "swarm/core/graph.hpp"

namespace swarm {
namespace {

using config::FormatNumber;
using config::Map;
using config::Reader;
using config::Render;

/// A number with the node it came from, for errors raised by later cross-checks.
struct Value {
  double x = 0.0;
  YAML::Node node;
  std::string field;
};

Value ReadValue(const Reader& reader, const Map& map, const std::string& key) {
  const YAML::Node node = map.Required(key);
  return {reader.Number(node, map.Child(key)), node, map.Child(key)};
}

std::optional<Value> ReadOptionalValue(const Reader& reader, const Map& map,
                                       const std::string& key) {
  if (!map.Has(key)) return std::nullopt;
  return ReadValue(reader, map, key);
}

void RequireAtLeast(const Reader& reader, const Value& v, double bound) {
  if (!(v.x >= bound)) {
    reader.Fail(v.node, v.field, Render(v.node), "must be >= " + FormatNumber(bound));
  }
}
void RequirePositive(const Reader& reader, const Value& v) {
  if (!(v.x > 0.0)) reader.Fail(v.node, v.field, Render(v.node), "must be > 0");
}
void RequireSmaller(const Reader& reader, const Value& small, const Value& large,
                    const std::string& large_name) {
  if (!(small.x < large.x)) {
    reader.Fail(small.node, small.field, Render(small.node),
                "must be smaller than " + large_name + " (" + Render(large.node) + ")");
  }
}

/// The nodes later checks point at.
struct Nodes {
  YAML::Node root;
  Value rho2;
  Value alpha;
  Value alpha_bar;
  Value r;
  YAML::Node robots;
  std::vector<YAML::Node> starts;
};

void ParseKinds(const Reader& reader, const Map& top, Scenario& s) {
  const std::string model =
      reader.OneOf(top.Required("model"), "model", {"single_integrator", "unicycle"});
  s.model = model == "unicycle" ? RobotModel::kUnicycle : RobotModel::kSingleIntegrator;
  const std::string law =
      reader.OneOf(top.Required("controller"), "controller", {"bounded", "lambda2_max"});
  s.controller.law = law == "bounded" ? ConnectivityLaw::kBounded : ConnectivityLaw::kLambda2Max;
}

/// parameters: Table I.
void ParseParameters(const Reader& reader, const Map& top, Scenario& s, Nodes& nodes) {
  const Map params = reader.Fields(
      top.Required("parameters"), "parameters",
      {"kc", "kf", "ka", "alpha", "alpha_bar", "rho1", "rho2", "R", "r", "ktheta", "kp"},
      nodes.root);
  const Value kc = ReadValue(reader, params, "kc");
  RequireAtLeast(reader, kc, 0.0);
  const Value kf = ReadValue(reader, params, "kf");
  RequireAtLeast(reader, kf, 0.0);
  const Value ka = ReadValue(reader, params, "ka");
  RequireAtLeast(reader, ka, 0.0);
  const Value alpha = ReadValue(reader, params, "alpha");
  RequireAtLeast(reader, alpha, 0.0);
  const Value alpha_bar = ReadValue(reader, params, "alpha_bar");
  RequireSmaller(reader, alpha, alpha_bar, "alpha_bar");
  const Value rho1 = ReadValue(reader, params, "rho1");
  RequirePositive(reader, rho1);
  const Value rho2 = ReadValue(reader, params, "rho2");
  RequireSmaller(reader, rho1, rho2, "rho2");
  const Value big_r = ReadValue(reader, params, "R");
  const Value small_r = ReadValue(reader, params, "r");
  RequirePositive(reader, small_r);
  RequireSmaller(reader, small_r, big_r, "R");
  const bool unicycle = s.model == RobotModel::kUnicycle;
  for (const char* key : {"ktheta", "kp"}) {
    if (unicycle) params.Required(key, "model is unicycle");
    if (const auto v = ReadOptionalValue(reader, params, key)) {
      RequirePositive(reader, *v);
      (std::string(key) == "kp" ? s.unicycle.kp : s.unicycle.ktheta) = v->x;
    }
  }
  s.controller.gains = {kc.x, kf.x, ka.x};
  s.controller.connectivity = {alpha.x, alpha_bar.x};
  s.controller.bump = {rho1.x, rho2.x};
  s.controller.avoidance = {big_r.x, small_r.x};
  nodes.rho2 = rho2;
  nodes.alpha = alpha;
  nodes.alpha_bar = alpha_bar;
  nodes.r = small_r;
}

/// limits: optional; a limit and its dead zone checked together; how the swarm meets them.
void ParseLimits(const Reader& reader, const Map& top, Scenario& s, const Nodes& nodes) {
  if (!top.Has("limits")) return;
  const Map limits = reader.Fields(
      top.Optional("limits"), "limits",
      {"v_max", "omega_max", "dead_zone_v", "dead_zone_omega", "saturation"}, nodes.root);
  if (limits.Has("saturation")) {
    const std::string mode = reader.OneOf(limits.Optional("saturation"), limits.Child("saturation"),
                                          {"per_robot", "common"});
    s.saturation = mode == "common" ? SaturationMode::kCommon : SaturationMode::kPerRobot;
  }
  const auto limit_pair = [&](const char* max_key, const char* dead_key, double& max_out,
                              double& dead_out) {
    const auto max = ReadOptionalValue(reader, limits, max_key);
    const auto dead = ReadOptionalValue(reader, limits, dead_key);
    if (max) {
      RequirePositive(reader, *max);
      max_out = max->x;
    }
    if (dead) {
      RequireAtLeast(reader, *dead, 0.0);
      if (max) RequireSmaller(reader, *dead, *max, max_key);
      dead_out = dead->x;
    }
  };
  limit_pair("v_max", "dead_zone_v", s.limits.v_max_mps, s.limits.dead_zone_v_mps);
  limit_pair("omega_max", "dead_zone_omega", s.limits.omega_max_radps,
             s.limits.dead_zone_omega_radps);
}

/// guard: optional; present means on. The floor alpha + margin must lie below alpha_bar, where
/// the connectivity term still pushes D up.
void ParseGuard(const Reader& reader, const Map& top, Scenario& s, const Nodes& nodes) {
  if (!top.Has("guard")) return;
  const Map guard =
      reader.Fields(top.Optional("guard"), "guard", {"margin", "descent"}, nodes.root);
  s.guard.enabled = true;
  if (const auto margin = ReadOptionalValue(reader, guard, "margin")) {
    RequireAtLeast(reader, *margin, 0.0);
    const ConnectivityParams& band = s.controller.connectivity;
    if (!(band.alpha + margin->x < band.alpha_bar)) {
      const std::string alpha = Render(nodes.alpha.node);
      const std::string alpha_bar = Render(nodes.alpha_bar.node);
      reader.Fail(
          margin->node, margin->field, Render(margin->node),
          "alpha (" + alpha + ") + margin must be smaller than alpha_bar (" + alpha_bar + ")");
    }
    s.guard.margin = margin->x;
  }
  if (guard.Has("descent")) {
    s.guard.descent = reader.Bool(guard.Optional("descent"), guard.Child("descent"));
  }
}

/// rate, integration_step and duration.
void ParseTiming(const Reader& reader, const Map& top, Scenario& s, const Nodes& nodes) {
  if (const auto rate = ReadOptionalValue(reader, top, "rate")) {
    RequirePositive(reader, *rate);
    s.tick_rate_hz = rate->x;
  }
  const double period = s.TickPeriod();
  if (!std::isfinite(period) || !(period > 0.0)) {
    reader.Fail(top.Optional("rate"), "rate", Render(top.Optional("rate")),
                "gives no finite tick period", nodes.root);
  }
  s.integration_step_s = period;
  if (const auto step = ReadOptionalValue(reader, top, "integration_step")) {
    RequirePositive(reader, *step);
    const double n = std::round(period / step->x);
    if (!(n >= 1.0) || std::abs(n * step->x - period) > 1e-9 * period) {
      reader.Fail(step->node, step->field, Render(step->node),
                  "must divide the tick period 1/rate (" + FormatNumber(period) +
                      " s) into a whole number of sub-steps");
    }
    if (n > static_cast<double>(INT_MAX)) {
      reader.Fail(step->node, step->field, Render(step->node),
                  "gives too many sub-steps per tick (" + FormatNumber(n) + ")");
    }
    s.integration_step_s = step->x;
  }
  const Value duration = ReadValue(reader, top, "duration");
  RequirePositive(reader, duration);
  const double ticks = duration.x * s.tick_rate_hz;
  if (!(ticks >= 0.5)) {
    reader.Fail(duration.node, duration.field, Render(duration.node),
                "is shorter than one tick period (" + FormatNumber(period) + " s)");
  }
  if (!(duration.x <= kMaxDurationS)) {
    reader.Fail(duration.node, duration.field, Render(duration.node),
                "is longer than a day (" + FormatNumber(kMaxDurationS) +
                    " s); split long sessions into runs");
  }
  if (!(ticks <= kMaxTicks)) {
    reader.Fail(duration.node, duration.field, Render(duration.node),
                "gives " + FormatNumber(ticks) + " ticks at " + FormatNumber(s.tick_rate_hz) +
                    " Hz, more than the " + FormatNumber(kMaxTicks) + " a run may have");
  }
  s.duration_s = duration.x;
}

RobotSpec ParseRobot(const Reader& reader, const YAML::Node& node, std::size_t k, const Scenario& s,
                     Nodes& nodes) {
  const std::string path = "robots[" + std::to_string(k) + "]";
  const Map robot = reader.Fields(node, path, {"id", "start", "goal", "motion"}, nodes.robots);
  RobotSpec spec;
  spec.id = reader.Int(robot.Required("id"), robot.Child("id"));
  const YAML::Node start = robot.Required("start");
  const std::vector<double> pose = reader.Numbers(start, robot.Child("start"), 3, "[x, y, theta]");
  spec.start = {pose[0], pose[1], pose[2]};
  nodes.starts.push_back(start);
  if (robot.Has("goal")) {
    const std::vector<double> goal =
        reader.Numbers(robot.Optional("goal"), robot.Child("goal"), 2, "[x, y]");
    spec.goal_m = Eigen::Vector2d(goal[0], goal[1]);
  }
  if (robot.Has("motion")) {
    const YAML::Node motion_node = robot.Optional("motion");
    if (robot.Has("goal")) {
      reader.Fail(motion_node, robot.Child("motion"), Render(motion_node),
                  "a robot may not have both goal and motion", node);
    }
    const Map motion = reader.Fields(motion_node, robot.Child("motion"), {"v", "omega"}, node);
    const Value v = ReadValue(reader, motion, "v");
    const Value omega = ReadValue(reader, motion, "omega");
    if (s.model == RobotModel::kSingleIntegrator && omega.x != 0.0) {
      reader.Fail(omega.node, omega.field, Render(omega.node),
                  "must be 0 for model single_integrator (a scripted single integrator moves "
                  "straight along its start heading)");
    }
    spec.script = ScriptedMotion{v.x, omega.x};
  }
  return spec;
}

void ParseRobots(const Reader& reader, const Map& top, Scenario& s, Nodes& nodes) {
  nodes.robots = top.Required("robots");
  const YAML::Node& robots = nodes.robots;
  if (!robots.IsSequence()) {
    reader.Fail(robots, "robots", Render(robots), "must be a sequence of robots", nodes.root);
  }
  if (robots.size() < 2) {
    reader.Fail(robots, "robots", std::to_string(robots.size()) + " robot(s)",
                "a scenario needs at least 2 robots", nodes.root);
  }
  if (robots.size() > kMaxRobots) {
    reader.Fail(robots, "robots", std::to_string(robots.size()) + " robots",
                "a scenario may have at most " + std::to_string(kMaxRobots) + " robots",
                nodes.root);
  }
  std::unordered_map<int, std::size_t> index_of_id;
  index_of_id.reserve(robots.size());
  for (std::size_t k = 0; k < robots.size(); ++k) {
    RobotSpec spec = ParseRobot(reader, robots[k], k, s, nodes);
    const auto [pos, inserted] = index_of_id.emplace(spec.id, k);
    if (!inserted) {
      const YAML::Node id_node = robots[k]["id"];
      reader.Fail(id_node, "robots[" + std::to_string(k) + "].id", Render(id_node),
                  "duplicate robot id (also robots[" + std::to_string(pos->second) + "].id)");
    }
    s.robots.push_back(std::move(spec));
  }
}

/// No robot starts inside another's avoidance radius r. A sweep over the robots sorted by x
/// compares only pairs less than r apart in x: O(N log N) for any sensible start layout.
void CheckStartSpacing(const Reader& reader, const Scenario& s, const Nodes& nodes) {
  const double r = s.controller.avoidance.r_m;
  std::vector<std::size_t> by_x(s.robots.size());
  std::iota(by_x.begin(), by_x.end(), 0);
  std::sort(by_x.begin(), by_x.end(), [&](std::size_t a, std::size_t b) {
    return s.robots[a].start.x_m < s.robots[b].start.x_m;
  });
  // The reported pair is the one with the smallest (i, j) in file order, as a nested loop
  // over the file would find first.
  std::optional<std::pair<std::size_t, std::size_t>> first;
  for (std::size_t a = 0; a < by_x.size(); ++a) {
    const Pose2& p = s.robots[by_x[a]].start;
    for (std::size_t b = a + 1; b < by_x.size(); ++b) {
      const Pose2& q = s.robots[by_x[b]].start;
      if (q.x_m - p.x_m > r) break;
      if (!(std::hypot(p.x_m - q.x_m, p.y_m - q.y_m) > r)) {
        const std::pair<std::size_t, std::size_t> pair{std::min(by_x[a], by_x[b]),
                                                       std::max(by_x[a], by_x[b])};
        if (!first || pair < *first) first = pair;
      }
    }
  }
  if (!first) return;
  const auto [i, j] = *first;
  const Pose2& a = s.robots[i].start;
  const Pose2& b = s.robots[j].start;
  const std::string field = "robots[" + std::to_string(i) + "].start (id " +
                            std::to_string(s.robots[i].id) + ") and robots[" + std::to_string(j) +
                            "].start (id " + std::to_string(s.robots[j].id) + ")";
  reader.Fail(nodes.starts[j], field, Render(nodes.starts[i]) + " and " + Render(nodes.starts[j]),
              "robots start " + FormatNumber(std::hypot(a.x_m - b.x_m, a.y_m - b.y_m)) +
                  " m apart, must be more than r (" + Render(nodes.r.node) + ")");
}

/// The start configuration has D = det M above alpha (connected, for alpha = 0).
void CheckStartConnectivity(const Reader& reader, const Scenario& s, const Nodes& nodes) {
  std::vector<Pose2> starts;
  starts.reserve(s.robots.size());
  for (const RobotSpec& robot : s.robots) starts.push_back(robot.start);
  // AnalyzeGraph: the sparse factor from kSparseGraphMinRobots robots on (kMaxRobots in well
  // under a second; the dense N x N Laplacian took 35 s and 1.6 GB at 10 000).
  const double log_d = AnalyzeGraph(PositionsOf(starts), s.controller.bump).log_det_m;
  const double log_alpha = std::log(s.controller.connectivity.alpha);  // -inf for alpha = 0
  if (log_d > log_alpha) return;
  const bool disconnected = !(log_d > -std::numeric_limits<double>::infinity());
  const std::string value = disconnected ? "D = 0" : "D = " + FormatNumber(std::exp(log_d));
  const std::string problem =
      disconnected ? "the start configuration is disconnected (no path of edges within rho2 = " +
                         Render(nodes.rho2.node) + " joins all robots)"
                   : "the start configuration's D = det M must be greater than alpha (" +
                         Render(nodes.alpha.node) + ")";
  reader.Fail(nodes.robots, "robots[*].start", value, problem, nodes.root);
}

Scenario ParseChecked(const Reader& reader, const YAML::Node& root) {
  Scenario s;
  Nodes nodes;
  nodes.root = root;
  const Map top = reader.Fields(root, "",
                                {"name", "model", "controller", "parameters", "limits", "guard",
                                 "rate", "integration_step", "duration", "robots"});
  s.name = reader.String(top.Required("name"), "name");
  ParseKinds(reader, top, s);
  ParseParameters(reader, top, s, nodes);
  ParseLimits(reader, top, s, nodes);
  ParseGuard(reader, top, s, nodes);
  ParseTiming(reader, top, s, nodes);
  ParseRobots(reader, top, s, nodes);
  CheckStartSpacing(reader, s, nodes);
  CheckStartConnectivity(reader, s, nodes);
  return s;
}

Scenario Parse(const Reader& reader, const YAML::Node& root) {
  try {
    return ParseChecked(reader, root);
  } catch (const YAML::Exception& e) {
    // Defensive: the checks above should leave yaml-cpp nothing to complain about.
    const int line = e.mark.is_null() ? 0 : e.mark.line + 1;
    const int column = e.mark.is_null() ? 0 : e.mark.column + 1;
    throw ScenarioError(reader.file(), "", "", "invalid YAML: " + e.msg, line, column);
  }
}

}  // namespace

Scenario LoadScenarioText(const std::string& yaml_text, const std::string& source_name) {
  return Parse(Reader(source_name), Reader::LoadText(yaml_text, source_name));
}

Scenario LoadScenarioFile(const std::string& path) {
  return Parse(Reader(path), Reader::LoadFile(path));
}

}  // namespace swarm
