#include "swarm/view/messages.hpp"

#include <cmath>
#include <nlohmann/json.hpp>

#include "swarm/runlog/json_out.hpp"

namespace swarm::view {

namespace {

using nlohmann::json;
using runlog::JsonOut;

// ---- JSON Schemas ---------------------------------------------------------------------------
// Written for the fields these messages carry; Foxglove's published schemas
// (@foxglove/schemas) define the same fields and types, which the view's tests check.

json Object(json properties, const std::string& title = "") {
  json o{{"type", "object"}, {"properties", std::move(properties)}};
  if (!title.empty()) o["title"] = title;
  return o;
}
json Num() { return {{"type", "number"}}; }
/// A number that may be non-finite, written as "inf", "-inf" or "nan" (runlog::JsonOut).
json NumOrText() { return {{"type", {"number", "string"}}}; }
json Int() { return {{"type", "integer"}}; }
json Str() { return {{"type", "string"}}; }
json Bool() { return {{"type", "boolean"}}; }
json Array(json items) { return {{"type", "array"}, {"items", std::move(items)}}; }
json Time(const std::string& title) { return Object({{"sec", Int()}, {"nsec", Int()}}, title); }
json Vector3() { return Object({{"x", Num()}, {"y", Num()}, {"z", Num()}}, "foxglove.Vector3"); }
json Quaternion() {
  return Object({{"x", Num()}, {"y", Num()}, {"z", Num()}, {"w", Num()}}, "foxglove.Quaternion");
}
json Pose() {
  return Object({{"position", Vector3()}, {"orientation", Quaternion()}}, "foxglove.Pose");
}
json Color() {
  return Object({{"r", Num()}, {"g", Num()}, {"b", Num()}, {"a", Num()}}, "foxglove.Color");
}

std::string SceneUpdateSchema() {
  const json arrow = Object({{"pose", Pose()},
                             {"shaft_length", Num()},
                             {"shaft_diameter", Num()},
                             {"head_length", Num()},
                             {"head_diameter", Num()},
                             {"color", Color()}},
                            "foxglove.ArrowPrimitive");
  const json sphere = Object({{"pose", Pose()}, {"size", Vector3()}, {"color", Color()}},
                             "foxglove.SpherePrimitive");
  const json cylinder = Object({{"pose", Pose()},
                                {"size", Vector3()},
                                {"bottom_scale", Num()},
                                {"top_scale", Num()},
                                {"color", Color()}},
                               "foxglove.CylinderPrimitive");
  const json line = Object({{"type", Int()},
                            {"pose", Pose()},
                            {"thickness", Num()},
                            {"scale_invariant", Bool()},
                            {"points", Array(Vector3())},
                            {"color", Color()},
                            {"colors", Array(Color())},
                            {"indices", Array(Int())}},
                           "foxglove.LinePrimitive");
  const json text = Object({{"pose", Pose()},
                            {"billboard", Bool()},
                            {"font_size", Num()},
                            {"scale_invariant", Bool()},
                            {"color", Color()},
                            {"text", Str()}},
                           "foxglove.TextPrimitive");
  const json unused = Array({{"type", "object"}});  // kinds this view does not draw: always empty
  const json entity = Object(
      {{"timestamp", Time("time")},
       {"frame_id", Str()},
       {"id", Str()},
       {"lifetime", Time("duration")},
       {"frame_locked", Bool()},
       {"metadata", Array(Object({{"key", Str()}, {"value", Str()}}, "foxglove.KeyValuePair"))},
       {"arrows", Array(arrow)},
       {"cubes", unused},
       {"spheres", Array(sphere)},
       {"cylinders", Array(cylinder)},
       {"lines", Array(line)},
       {"triangles", unused},
       {"texts", Array(text)},
       {"models", unused}},
      "foxglove.SceneEntity");
  const json deletion = Object({{"timestamp", Time("time")}, {"type", Int()}, {"id", Str()}},
                               "foxglove.SceneEntityDeletion");
  return Object({{"deletions", Array(deletion)}, {"entities", Array(entity)}},
                "foxglove.SceneUpdate")
      .dump();
}

std::string PosesInFrameSchema() {
  return Object({{"timestamp", Time("time")}, {"frame_id", Str()}, {"poses", Array(Pose())}},
                "foxglove.PosesInFrame")
      .dump();
}

std::string SwarmSchema(const std::string& title, const std::string& description, json properties) {
  json o = Object(std::move(properties), title);
  o["description"] = description;
  return o.dump();
}

// ---- messages -------------------------------------------------------------------------------

const char* ModelName(RobotModel m) {
  return m == RobotModel::kUnicycle ? "unicycle" : "single_integrator";
}

void Stamp(JsonOut& j, const char* key, std::int64_t ns) {
  const std::int64_t t = std::max<std::int64_t>(ns, 0);
  j.Key(key).BeginObject().Key("sec").Int(t / 1'000'000'000).Key("nsec").Int(t % 1'000'000'000);
  j.EndObject();
}

void Vec(JsonOut& j, const char* key, double x, double y, double z) {
  j.Key(key).BeginObject().Key("x").Number(x).Key("y").Number(y).Key("z").Number(z).EndObject();
}

void PoseOf(JsonOut& j, double x, double y, double yaw_rad) {
  j.Key("pose").BeginObject();
  Vec(j, "position", x, y, 0.0);
  j.Key("orientation").BeginObject().Key("x").Number(0.0).Key("y").Number(0.0);
  j.Key("z").Number(std::sin(yaw_rad / 2)).Key("w").Number(std::cos(yaw_rad / 2)).EndObject();
  j.EndObject();
}

struct Rgba {
  double r, g, b, a;
};
void ColorOf(JsonOut& j, const char* key, Rgba c) {
  j.Key(key).BeginObject().Key("r").Number(c.r).Key("g").Number(c.g).Key("b").Number(c.b);
  j.Key("a").Number(c.a).EndObject();
}

constexpr Rgba kRobotColor{0.12, 0.47, 0.71, 1.0};
constexpr Rgba kStaleColor{1.0, 0.6, 0.0, 1.0};
constexpr Rgba kInvalidColor{0.55, 0.55, 0.55, 0.6};
constexpr Rgba kGoalColor{0.2, 0.7, 0.2, 0.5};

/// Edge colour from weight: red (w -> 0, about to break) to green (w = 1).
Rgba WeightColor(double w) {
  return {0.85 * (1 - w) + 0.1 * w, 0.15 * (1 - w) + 0.65 * w, 0.15, 1.0};
}

Rgba RobotColor(const RobotState& r) {
  return r.invalid ? kInvalidColor : r.stale ? kStaleColor : kRobotColor;
}

/// An entity with every primitive array present (empty unless filled by `body`).
template <class Body>
void Entity(JsonOut& j, const std::string& id, std::int64_t stamp_ns, Body&& body) {
  j.BeginObject();
  Stamp(j, "timestamp", stamp_ns);
  j.Key("frame_id").String("world").Key("id").String(id);
  Stamp(j, "lifetime", 0);
  j.Key("frame_locked").Bool(false).Key("metadata").BeginArray().EndArray();
  for (const char* kind :
       {"arrows", "cubes", "spheres", "cylinders", "lines", "triangles", "texts", "models"}) {
    j.Key(kind).BeginArray();
    body(std::string_view(kind));
    j.EndArray();
  }
  j.EndObject();
}

void Lines(JsonOut& j, const ViewModel& m, const std::vector<EdgeState>& edges, bool transition) {
  j.BeginObject().Key("type").Int(2);  // LINE_LIST: consecutive point pairs
  PoseOf(j, 0, 0, 0);
  j.Key("thickness").Number(transition ? 0.04 : 0.015).Key("scale_invariant").Bool(false);
  j.Key("points").BeginArray();
  for (const EdgeState& e : edges) {
    if (e.transition != transition) continue;
    for (const int k : {e.a, e.b}) {
      const Pose2& p = m.robots()[static_cast<std::size_t>(k)].pose;
      j.BeginObject()
          .Key("x")
          .Number(p.x_m)
          .Key("y")
          .Number(p.y_m)
          .Key("z")
          .Number(0.0)
          .EndObject();
    }
  }
  j.EndArray();
  ColorOf(j, "color", WeightColor(1.0));
  j.Key("colors").BeginArray();
  for (const EdgeState& e : edges) {
    if (e.transition != transition) continue;
    for (int end = 0; end < 2; ++end) {
      j.BeginObject()
          .Key("r")
          .Number(WeightColor(e.weight).r)
          .Key("g")
          .Number(WeightColor(e.weight).g);
      j.Key("b").Number(0.15).Key("a").Number(1.0).EndObject();
    }
  }
  j.EndArray().Key("indices").BeginArray().EndArray().EndObject();
}

std::string SceneUpdate(const ViewModel& m, std::int64_t stamp_ns) {
  const Scenario& s = m.scenario();
  const double body_m = s.controller.avoidance.r_m / 2;  // two discs touch at distance r
  JsonOut j;
  j.Reserve(2048 + 1200 * m.robots().size());
  j.BeginObject().Key("deletions").BeginArray().EndArray().Key("entities").BeginArray();
  Entity(j, "robots", stamp_ns, [&](std::string_view kind) {
    for (const RobotState& r : m.robots()) {
      const Pose2& p = r.pose;
      if (kind == "arrows") {
        j.BeginObject();
        PoseOf(j, p.x_m, p.y_m, p.theta_rad);
        j.Key("shaft_length").Number(body_m).Key("shaft_diameter").Number(body_m / 5);
        j.Key("head_length").Number(body_m / 2).Key("head_diameter").Number(body_m / 2.5);
        ColorOf(j, "color", RobotColor(r));
        j.EndObject();
      } else if (kind == "cylinders") {
        j.BeginObject();
        PoseOf(j, p.x_m, p.y_m, 0);
        Vec(j, "size", 2 * body_m, 2 * body_m, 0.02);
        j.Key("bottom_scale").Number(1.0).Key("top_scale").Number(1.0);
        ColorOf(j, "color", Rgba{RobotColor(r).r, RobotColor(r).g, RobotColor(r).b, 0.35});
        j.EndObject();
      } else if (kind == "texts") {
        j.BeginObject();
        PoseOf(j, p.x_m, p.y_m + body_m * 1.4, 0);
        j.Key("billboard")
            .Bool(true)
            .Key("font_size")
            .Number(14.0)
            .Key("scale_invariant")
            .Bool(true);
        ColorOf(j, "color", Rgba{0.1, 0.1, 0.1, 1.0});
        j.Key("text").String(std::to_string(r.id) + (r.invalid ? " (invalid)"
                                                     : r.stale ? " (stale)"
                                                               : ""));
        j.EndObject();
      }
    }
  });
  Entity(j, "goals", stamp_ns, [&](std::string_view kind) {
    if (kind != "spheres") return;
    for (const RobotState& r : m.robots()) {
      if (!r.goal_m) continue;
      j.BeginObject();
      PoseOf(j, r.goal_m->x(), r.goal_m->y(), 0);
      Vec(j, "size", 0.08, 0.08, 0.08);
      ColorOf(j, "color", kGoalColor);
      j.EndObject();
    }
  });
  const std::vector<EdgeState> edges = m.Edges();
  Entity(j, "edges", stamp_ns, [&](std::string_view kind) {
    if (kind != "lines") return;
    Lines(j, m, edges, false);
    Lines(j, m, edges, true);
  });
  j.EndArray().EndObject();
  return j.Take();
}

std::string PosesInFrame(const ViewModel& m, std::int64_t stamp_ns) {
  JsonOut j;
  j.BeginObject();
  Stamp(j, "timestamp", stamp_ns);
  j.Key("frame_id").String("world").Key("poses").BeginArray();
  for (const RobotState& r : m.robots()) {
    j.BeginObject();
    Vec(j, "position", r.pose.x_m, r.pose.y_m, 0.0);
    j.Key("orientation").BeginObject().Key("x").Number(0.0).Key("y").Number(0.0);
    j.Key("z")
        .Number(std::sin(r.pose.theta_rad / 2))
        .Key("w")
        .Number(std::cos(r.pose.theta_rad / 2));
    j.EndObject().EndObject();
  }
  j.EndArray().EndObject();
  return j.Take();
}

std::string MetricsMessage(const ViewModel& m) {
  const Metrics x = m.metrics();
  const ControllerParams& c = m.scenario().controller;
  std::size_t transition = 0;
  const std::vector<EdgeState> edges = m.Edges();
  for (const EdgeState& e : edges) transition += e.transition ? 1 : 0;
  JsonOut j;
  j.BeginObject().Key("tick").UInt(m.tick()).Key("connectivity_tick").UInt(x.connectivity_tick);
  j.Key("connected").Bool(x.connected).Key("lambda2").Number(x.lambda2);
  j.Key("det_m").Number(std::exp(x.log_det_m)).Key("log_det_m").Number(x.log_det_m);
  j.Key("beta").Number(x.beta).Key("min_pair_distance_m").Number(x.min_pair_distance_m);
  j.Key("alpha").Number(c.connectivity.alpha).Key("alpha_bar").Number(c.connectivity.alpha_bar);
  j.Key("r_m").Number(c.avoidance.r_m).Key("edges").UInt(edges.size());
  j.Key("transition_edges").UInt(transition).EndObject();
  return j.Take();
}

std::string RobotsMessage(const ViewModel& m) {
  JsonOut j;
  j.BeginObject().Key("tick").UInt(m.tick()).Key("robots").BeginArray();
  for (const RobotState& r : m.robots()) {
    j.BeginObject().Key("id").Int(r.id).Key("x_m").Number(r.pose.x_m).Key("y_m").Number(r.pose.y_m);
    j.Key("theta_rad").Number(r.pose.theta_rad).Key("v_mps").Number(r.v_mps);
    j.Key("omega_radps").Number(r.omega_radps).Key("invalid").Bool(r.invalid);
    j.Key("stale").Bool(r.stale).Key("scripted").Bool(r.scripted).EndObject();
  }
  j.EndArray().EndObject();
  return j.Take();
}

std::string RunMessage(const ViewModel& m, std::int64_t now_mono_ns) {
  const RunStatus s = m.Status(now_mono_ns);
  JsonOut j;
  j.BeginObject().Key("tick").UInt(s.tick).Key("state").String(s.state);
  j.Key("rate_hz").Number(s.rate_hz).Key("target_rate_hz").Number(m.scenario().tick_rate_hz);
  j.Key("frame_age_s").Number(s.frame_age_s).Key("frames").UInt(s.frames);
  j.Key("dropped_entries").UInt(s.dropped_entries).EndObject();
  return j.Take();
}

void ArenaArray(JsonOut& j, const Arena& a) {
  j.BeginArray().Number(a.min_x_m).Number(a.min_y_m).Number(a.max_x_m).Number(a.max_y_m).EndArray();
}

std::string ScenarioMessage(const ViewModel& m) {
  const Scenario& s = m.scenario();
  const ControllerParams& c = s.controller;
  JsonOut j;
  j.BeginObject().Key("name").String(s.name).Key("model").String(ModelName(s.model));
  j.Key("controller").String(c.law == ConnectivityLaw::kBounded ? "bounded" : "lambda2_max");
  j.Key("rate_hz").Number(s.tick_rate_hz).Key("duration_s").Number(s.duration_s);
  j.Key("parameters").BeginObject().Key("rho1_m").Number(c.bump.rho1_m);
  j.Key("rho2_m").Number(c.bump.rho2_m).Key("R_m").Number(c.avoidance.R_m);
  j.Key("r_m").Number(c.avoidance.r_m).Key("alpha").Number(c.connectivity.alpha);
  j.Key("alpha_bar").Number(c.connectivity.alpha_bar).EndObject();
  j.Key("robots").BeginArray();
  for (const RobotSpec& r : s.robots) {
    j.BeginObject().Key("id").Int(r.id).Key("scripted").Bool(r.script.has_value()).Key("goal_m");
    if (r.goal_m) {
      j.BeginArray().Number(r.goal_m->x()).Number(r.goal_m->y()).EndArray();
    } else {
      j.Raw("null");
    }
    j.EndObject();
  }
  j.EndArray().Key("arena");
  ArenaArray(j, m.arena());
  j.EndObject();
  return j.Take();
}

std::string FrameMessage(const ViewModel& m) {
  JsonOut j;
  j.Reserve(256 + 96 * m.robots().size());
  j.BeginObject().Key("tick").UInt(m.tick()).Key("robots").BeginArray();
  for (const RobotState& r : m.robots()) {
    const int flags = (r.invalid ? 1 : 0) | (r.stale ? 2 : 0) | (r.scripted ? 4 : 0);
    j.BeginArray().Number(r.pose.x_m).Number(r.pose.y_m).Number(r.pose.theta_rad).Int(flags);
    j.Number(r.v_mps).Number(r.omega_radps).EndArray();
  }
  j.EndArray().Key("edges").BeginArray();
  for (const EdgeState& e : m.Edges()) {
    j.BeginArray().Int(e.a).Int(e.b).Number(e.weight).Int(e.transition ? 1 : 0).EndArray();
  }
  j.EndArray().Key("arena");
  ArenaArray(j, m.arena());
  j.EndObject();
  return j.Take();
}

}  // namespace

std::vector<ChannelSpec> ViewChannels() {
  const json metrics{{"tick", Int()},
                     {"connectivity_tick", Int()},
                     {"connected", Bool()},
                     {"lambda2", Num()},
                     {"det_m", Num()},
                     {"log_det_m", NumOrText()},
                     {"beta", Num()},
                     {"min_pair_distance_m", NumOrText()},
                     {"alpha", Num()},
                     {"alpha_bar", Num()},
                     {"r_m", Num()},
                     {"edges", Int()},
                     {"transition_edges", Int()}};
  const json robot{{"id", Int()},        {"x_m", Num()},    {"y_m", Num()},
                   {"theta_rad", Num()}, {"v_mps", Num()},  {"omega_radps", Num()},
                   {"invalid", Bool()},  {"stale", Bool()}, {"scripted", Bool()}};
  const json run{{"tick", Int()},           {"state", Str()},       {"rate_hz", Num()},
                 {"target_rate_hz", Num()}, {"frame_age_s", Num()}, {"frames", Int()},
                 {"dropped_entries", Int()}};
  const json arena = Array(Num());
  const json scenario{
      {"name", Str()},
      {"model", Str()},
      {"controller", Str()},
      {"rate_hz", Num()},
      {"duration_s", Num()},
      {"parameters", Object({{"rho1_m", Num()},
                             {"rho2_m", Num()},
                             {"R_m", Num()},
                             {"r_m", Num()},
                             {"alpha", Num()},
                             {"alpha_bar", Num()}})},
      {"robots", Array(Object({{"id", Int()},
                               {"scripted", Bool()},
                               {"goal_m", {{"type", {"array", "null"}}, {"items", Num()}}}}))},
      {"arena", arena}};
  const json frame{{"tick", Int()},
                   {"robots", Array(Array(Num()))},
                   {"edges", Array(Array(Num()))},
                   {"arena", arena}};
  return {
      {"/swarm/scene", "foxglove.SceneUpdate", SceneUpdateSchema()},
      {"/swarm/poses", "foxglove.PosesInFrame", PosesInFrameSchema()},
      {"/swarm/metrics", "swarm.view.Metrics",
       SwarmSchema("swarm.view.Metrics",
                   "Connectivity of the newest frame: lambda2, D = det M (compare with alpha and "
                   "alpha_bar), beta, the closest pair (compare with r).",
                   metrics)},
      {"/swarm/robots", "swarm.view.Robots",
       SwarmSchema("swarm.view.Robots",
                   "Every robot's pose (m, rad) and newest command after actuator limits (v m/s, "
                   "omega rad/s; single integrators: speed and 0).",
                   {{"tick", Int()}, {"robots", Array(Object(robot))}})},
      {"/swarm/run", "swarm.view.Run",
       SwarmSchema("swarm.view.Run", "The run: tick, state, achieved rate.", run), "json",
       "jsonschema", true},
      {"/swarm/scenario", "swarm.view.Scenario",
       SwarmSchema("swarm.view.Scenario", "The scenario: parameters, robots, goals, arena (m).",
                   scenario),
       "json", "jsonschema", true},
      {"/swarm/frame", "swarm.view.Frame",
       SwarmSchema("swarm.view.Frame",
                   "Compact state for the web page: robots [x, y, theta, flags (1 invalid, 2 "
                   "stale, 4 scripted), v, omega] in scenario order, edges [a, b, w, transition] "
                   "by robot index, arena [min x, min y, max x, max y].",
                   frame)},
  };
}

bool ChannelReady(Channel c, const ViewModel& model) {
  return c == kRunChannel || c == kScenarioChannel || model.has_frame();
}

std::string ChannelMessage(Channel c, const ViewModel& model, std::int64_t stamp_ns,
                           std::int64_t now_mono_ns) {
  switch (c) {
    case kSceneChannel:
      return SceneUpdate(model, stamp_ns);
    case kPosesChannel:
      return PosesInFrame(model, stamp_ns);
    case kMetricsChannel:
      return MetricsMessage(model);
    case kRobotsChannel:
      return RobotsMessage(model);
    case kRunChannel:
      return RunMessage(model, now_mono_ns);
    case kScenarioChannel:
      return ScenarioMessage(model);
    case kFrameChannel:
      return FrameMessage(model);
    case kChannelCount:
      break;
  }
  throw std::logic_error("no such view channel");
}

}  // namespace swarm::view
