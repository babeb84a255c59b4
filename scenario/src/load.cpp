#include "swarm/scenario/load.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <climits>
#include <cmath>
#include <cstdint>
#include <initializer_list>
#include <limits>
#include <numeric>
#include <optional>
#include <unordered_map>
#include <utility>
#include <vector>

#include "swarm/config/yaml_reader.hpp"
#include "swarm/core/graph.hpp"
#include "swarm/core/schedule.hpp"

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

/// The value as messages show it: as written, or the number when it comes from the scenario
/// (a live update's unchanged parameter has no node).
std::string Shown(const Value& v) {
  return v.node.IsDefined() ? Render(v.node) : FormatNumber(v.x);
}

void RequireAtLeast(const Reader& reader, const Value& v, double bound) {
  if (!(v.x >= bound)) {
    reader.Fail(v.node, v.field, Render(v.node), "must be >= " + FormatNumber(bound));
  }
}
void RequirePositive(const Reader& reader, const Value& v) {
  if (!(v.x > 0.0)) reader.Fail(v.node, v.field, Render(v.node), "must be > 0");
}
/// small < large, reported at `small` when it was written here, else at `large` (an update
/// that changes only one side of the pair).
void RequireSmaller(const Reader& reader, const Value& small, const Value& large,
                    const std::string& large_name, const std::string& small_name = "") {
  if (small.x < large.x) return;
  if (small.node.IsDefined() || small_name.empty()) {
    reader.Fail(small.node, small.field, Render(small.node),
                "must be smaller than " + large_name + " (" + Shown(large) + ")");
  }
  reader.Fail(large.node, large.field, Render(large.node),
              "must be larger than " + small_name + " (" + Shown(small) + ")");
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

/// Table I's parameters as one set: read from `params` (a scenario's `parameters:`, every key
/// required; or an update's `gains:`, every key optional, the rest from `s`), checked together
/// and stored into `s`.
struct ParameterSet {
  Value kc, kf, ka, alpha, alpha_bar, rho1, rho2, big_r, small_r;
  std::optional<Value> ktheta, kp;
};

ParameterSet ReadParameters(const Reader& reader, const Map& params, const Scenario* current) {
  const auto read = [&](const char* key, double now) {
    if (current == nullptr || params.Has(key)) return ReadValue(reader, params, key);
    return Value{now, YAML::Node(YAML::NodeType::Undefined), std::string("parameters.") + key};
  };
  const ControllerParams c = current ? current->controller : ControllerParams{};
  ParameterSet p{read("kc", c.gains.kc),
                 read("kf", c.gains.kf),
                 read("ka", c.gains.ka),
                 read("alpha", c.connectivity.alpha),
                 read("alpha_bar", c.connectivity.alpha_bar),
                 read("rho1", c.bump.rho1_m),
                 read("rho2", c.bump.rho2_m),
                 read("R", c.avoidance.R_m),
                 read("r", c.avoidance.r_m),
                 std::nullopt,
                 std::nullopt};
  const bool unicycle =
      (current ? current->model : RobotModel::kSingleIntegrator) == RobotModel::kUnicycle;
  for (const char* key : {"ktheta", "kp"}) {
    std::optional<Value>& v = std::string(key) == "kp" ? p.kp : p.ktheta;
    if (params.Has(key)) {
      v = ReadValue(reader, params, key);
    } else if (current != nullptr && unicycle) {
      v = Value{std::string(key) == "kp" ? current->unicycle.kp : current->unicycle.ktheta,
                YAML::Node(YAML::NodeType::Undefined), std::string("parameters.") + key};
    }
  }
  return p;
}

void CheckAndStoreParameters(const Reader& reader, const ParameterSet& p, Scenario& s) {
  for (const Value* v : {&p.kc, &p.kf, &p.ka, &p.alpha}) RequireAtLeast(reader, *v, 0.0);
  RequireSmaller(reader, p.alpha, p.alpha_bar, "alpha_bar", "alpha");
  RequirePositive(reader, p.rho1);
  RequireSmaller(reader, p.rho1, p.rho2, "rho2", "rho1");
  RequirePositive(reader, p.small_r);
  RequireSmaller(reader, p.small_r, p.big_r, "R", "r");
  if (p.ktheta) RequirePositive(reader, *p.ktheta);
  if (p.kp) RequirePositive(reader, *p.kp);
  s.controller.gains = {p.kc.x, p.kf.x, p.ka.x};
  s.controller.connectivity = {p.alpha.x, p.alpha_bar.x};
  s.controller.bump = {p.rho1.x, p.rho2.x};
  s.controller.avoidance = {p.big_r.x, p.small_r.x};
  if (p.ktheta) s.unicycle.ktheta = p.ktheta->x;
  if (p.kp) s.unicycle.kp = p.kp->x;
}

/// The keys of `parameters:` (and of an update's `gains:`).
const std::initializer_list<const char*> kParameterKeys{
    "kc", "kf", "ka", "alpha", "alpha_bar", "rho1", "rho2", "R", "r", "ktheta", "kp"};

/// parameters: Table I.
void ParseParameters(const Reader& reader, const Map& top, Scenario& s, Nodes& nodes) {
  const Map params =
      reader.Fields(top.Required("parameters"), "parameters", kParameterKeys, nodes.root);
  if (s.model == RobotModel::kUnicycle) {
    for (const char* key : {"ktheta", "kp"}) params.Required(key, "model is unicycle");
  }
  const ParameterSet p = ReadParameters(reader, params, nullptr);
  CheckAndStoreParameters(reader, p, s);
  nodes.rho2 = p.rho2;
  nodes.alpha = p.alpha;
  nodes.alpha_bar = p.alpha_bar;
  nodes.r = p.small_r;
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

/// Robot goals of a formation kind, for the controlled robots in scenario order.
std::vector<std::pair<int, Eigen::Vector2d>> ParseFormation(const Reader& reader, const Map& entry,
                                                            const Scenario& s) {
  const YAML::Node node = entry.Optional("formation");
  const std::string field = entry.Child("formation");
  const Map f =
      reader.Fields(node, field, {"kind", "center", "side", "spacing", "angle"}, entry.node());
  const std::string kind = reader.OneOf(f.Required("kind"), f.Child("kind"), {"line", "square"});
  Eigen::Vector2d center(0.0, 0.0);
  if (f.Has("center")) {
    const std::vector<double> c =
        reader.Numbers(f.Optional("center"), f.Child("center"), 2, "[x, y]");
    center = {c[0], c[1]};
  }
  std::vector<int> controlled;
  for (std::size_t k = 0; k < s.robots.size(); ++k) {
    if (!s.robots[k].script) controlled.push_back(static_cast<int>(k));
  }
  std::vector<std::pair<int, Eigen::Vector2d>> goals;
  if (kind == "square") {
    // Corners counter-clockwise from (+, +), as experiment 2's goals are listed.
    if (controlled.size() != 4) {
      reader.Fail(node, field, Render(node),
                  "a square needs exactly 4 controlled robots, the scenario has " +
                      std::to_string(controlled.size()));
    }
    const Value side = ReadValue(reader, f, "side");
    RequirePositive(reader, side);
    const double h = side.x / 2.0;
    const Eigen::Vector2d corners[4] = {{h, h}, {-h, h}, {-h, -h}, {h, -h}};
    for (std::size_t k = 0; k < 4; ++k) goals.emplace_back(controlled[k], center + corners[k]);
    return goals;
  }
  // A line through the centre at `angle`, `spacing` apart, in scenario order.
  const Value spacing = ReadValue(reader, f, "spacing");
  RequirePositive(reader, spacing);
  const double angle = f.Has("angle") ? reader.Number(f.Optional("angle"), f.Child("angle")) : 0.0;
  const Eigen::Vector2d along(std::cos(angle), std::sin(angle));
  const double mid = (static_cast<double>(controlled.size()) - 1.0) / 2.0;
  for (std::size_t k = 0; k < controlled.size(); ++k) {
    goals.emplace_back(controlled[k], center + (static_cast<double>(k) - mid) * spacing.x * along);
  }
  return goals;
}

/// New goals by robot id: known, controlled, each once.
std::vector<std::pair<int, Eigen::Vector2d>> ParseGoals(const Reader& reader, const Map& entry,
                                                        const Scenario& s) {
  const std::string field = entry.Child("goals");
  const YAML::Node list = reader.Sequence(entry.Optional("goals"), field);
  const IdIndex ids(s);
  std::vector<std::pair<int, Eigen::Vector2d>> goals;
  std::unordered_map<int, std::size_t> seen;
  for (std::size_t k = 0; k < list.size(); ++k) {
    const std::string path = field + "[" + std::to_string(k) + "]";
    const Map g = reader.Fields(list[k], path, {"id", "goal"}, list);
    const YAML::Node id_node = g.Required("id");
    const int id = reader.Int(id_node, g.Child("id"));
    const auto index = ids(id);
    if (!index) reader.Fail(id_node, g.Child("id"), Render(id_node), "no robot has this id");
    if (s.robots[static_cast<std::size_t>(*index)].script) {
      reader.Fail(id_node, g.Child("id"), Render(id_node),
                  "robot is scripted (motion:) and has no goal to change");
    }
    if (const auto [at, fresh] = seen.emplace(id, k); !fresh) {
      reader.Fail(id_node, g.Child("id"), Render(id_node),
                  "duplicate robot id (also " + field + "[" + std::to_string(at->second) + "])");
    }
    const std::vector<double> xy = reader.Numbers(g.Required("goal"), g.Child("goal"), 2, "[x, y]");
    goals.emplace_back(*index, Eigen::Vector2d(xy[0], xy[1]));
  }
  return goals;
}

/// The body of one update (goals | formation, gains), checked against `s` as it stands at the
/// update's tick; `s` is left unchanged.
ScheduledUpdate ParseUpdateBody(const Reader& reader, const Map& entry, const Scenario& s) {
  if (!entry.Has("goals") && !entry.Has("formation") && !entry.Has("gains")) {
    reader.Fail(entry.node(), entry.Child("goals"), "",
                "an update needs goals, formation or gains");
  }
  if (entry.Has("goals") && entry.Has("formation")) {
    reader.Fail(entry.Optional("formation"), entry.Child("formation"),
                Render(entry.Optional("formation")),
                "an update may not have both goals and formation");
  }
  ScheduledUpdate u;
  if (entry.Has("goals")) u.goals = ParseGoals(reader, entry, s);
  if (entry.Has("formation")) u.goals = ParseFormation(reader, entry, s);
  if (entry.Has("gains")) {
    const Map gains =
        reader.Fields(entry.Optional("gains"), entry.Child("gains"), kParameterKeys, entry.node());
    if (s.model != RobotModel::kUnicycle) {
      for (const char* key : {"ktheta", "kp"}) {
        if (gains.Has(key)) {
          reader.Fail(gains.Optional(key), gains.Child(key), Render(gains.Optional(key)),
                      "is a unicycle gain; the model is single_integrator");
        }
      }
    }
    Scenario next = s;
    const ParameterSet p = ReadParameters(reader, gains, &s);
    CheckAndStoreParameters(reader, p, next);
    const ConnectivityParams& band = next.controller.connectivity;
    if (next.guard.enabled && !(band.alpha + next.guard.margin < band.alpha_bar)) {
      const Value& at = p.alpha_bar.node.IsDefined() ? p.alpha_bar : p.alpha;
      reader.Fail(at.node, at.field, Shown(at),
                  "alpha (" + Shown(p.alpha) + ") + the guard's margin (" +
                      FormatNumber(next.guard.margin) + ") must be smaller than alpha_bar (" +
                      Shown(p.alpha_bar) + ")");
    }
    u.controller = next.controller;
    if (s.model == RobotModel::kUnicycle) u.unicycle = next.unicycle;
  }
  return u;
}

/// schedule: optional; entries by strictly increasing tick, each checked against the scenario
/// as the entries before it left it.
void ParseSchedule(const Reader& reader, const Map& top, Scenario& s, const Nodes& nodes) {
  if (!top.Has("schedule")) return;
  const YAML::Node list = reader.Sequence(top.Optional("schedule"), "schedule");
  Scenario state = s;
  for (std::size_t k = 0; k < list.size(); ++k) {
    const std::string path = "schedule[" + std::to_string(k) + "]";
    const Map entry =
        reader.Fields(list[k], path, {"time", "tick", "goals", "formation", "gains"}, nodes.root);
    if (entry.Has("time") == entry.Has("tick")) {
      reader.Fail(list[k], path + ".time", "", "give exactly one of time (s) and tick");
    }
    std::int64_t tick = 0;
    YAML::Node at_node;
    if (entry.Has("time")) {
      at_node = entry.Optional("time");
      const double t = reader.Number(at_node, entry.Child("time"));
      if (!(t >= 0.0 && t <= s.duration_s)) {
        reader.Fail(
            at_node, entry.Child("time"), Render(at_node),
            "must lie within the run, 0 .. duration (" + FormatNumber(s.duration_s) + " s)");
      }
      tick = std::llround(t * s.tick_rate_hz);
    } else {
      at_node = entry.Optional("tick");
      tick = reader.Int(at_node, entry.Child("tick"));
      if (tick > s.TickCount()) {
        reader.Fail(at_node, entry.Child("tick"), Render(at_node),
                    "must lie within the run, 0 .. " + std::to_string(s.TickCount()));
      }
    }
    if (!s.schedule.empty() && tick <= s.schedule.back().tick) {
      reader.Fail(at_node, path, Render(at_node),
                  "updates must come at strictly increasing ticks (tick " + std::to_string(tick) +
                      " is not after the previous entry's " +
                      std::to_string(s.schedule.back().tick) + ")");
    }
    ScheduledUpdate u = ParseUpdateBody(reader, entry, state);
    u.tick = tick;
    u.sequence = static_cast<std::uint32_t>(k + 1);
    ApplyUpdate(u, state);
    s.schedule.push_back(std::move(u));
  }
}

Scenario ParseChecked(const Reader& reader, const YAML::Node& root) {
  Scenario s;
  Nodes nodes;
  nodes.root = root;
  const Map top = reader.Fields(root, "",
                                {"name", "model", "controller", "parameters", "limits", "guard",
                                 "rate", "integration_step", "duration", "robots", "schedule"});
  s.name = reader.String(top.Required("name"), "name");
  ParseKinds(reader, top, s);
  ParseParameters(reader, top, s, nodes);
  ParseLimits(reader, top, s, nodes);
  ParseGuard(reader, top, s, nodes);
  ParseTiming(reader, top, s, nodes);
  ParseRobots(reader, top, s, nodes);
  CheckStartSpacing(reader, s, nodes);
  CheckStartConnectivity(reader, s, nodes);
  ParseSchedule(reader, top, s, nodes);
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

ScheduledUpdate LoadUpdateText(const std::string& yaml_text, const std::string& source_name,
                               const Scenario& scenario) {
  const Reader reader(source_name);
  const YAML::Node root = Reader::LoadText(yaml_text, source_name);
  try {
    return ParseUpdateBody(reader, reader.Fields(root, "", {"goals", "formation", "gains"}),
                           scenario);
  } catch (const YAML::Exception& e) {
    throw ScenarioError(reader.file(), "", "", "invalid YAML: " + e.msg);
  }
}

std::string ScheduleEntryText(std::int64_t tick, const std::string& update_yaml) {
  const YAML::Node update = YAML::Load(update_yaml);
  YAML::Emitter out;
  out << YAML::BeginSeq << YAML::BeginMap << YAML::Key << "tick" << YAML::Value << tick;
  for (const auto& kv : update) {
    out << YAML::Key << kv.first << YAML::Value << YAML::Flow << kv.second;
  }
  out << YAML::EndMap << YAML::EndSeq;
  return std::string(out.c_str()) + "\n";
}

Scenario LoadScenarioFile(const std::string& path) {
  return Parse(Reader(path), Reader::LoadFile(path));
}

}  // namespace swarm
