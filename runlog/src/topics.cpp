#include "swarm/runlog/topics.hpp"

#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "swarm/runlog/json_out.hpp"

namespace swarm::runlog {

namespace {

// Non-finite numbers are strings in these messages (JsonOut); the schemas say so.
#define SWARM_NUMBER R"j({"type": ["number", "string"], "description": ")j"

const JsonSchema kPoseFrame{"swarm.msg.PoseFrame", R"j({
  "title": "swarm.msg.PoseFrame",
  "description": "Topic swarm/pose: every robot's planar pose for tick k (idl/swarm.idl). Non-finite numbers are the strings inf, -inf, nan.",
  "type": "object",
  "properties": {
    "tick": {"type": "integer", "description": "control tick k"},
    "stamp_ns": {"type": "integer", "description": "measurement time, ns (epoch in real time, since the start in lockstep)"},
    "poses": {"type": "array", "items": {"type": "object", "properties": {
      "id": {"type": "integer", "description": "the scenario's robot id"},
      "x_m": )j" SWARM_NUMBER R"j(world frame, m"},
      "y_m": )j" SWARM_NUMBER R"j(world frame, m"},
      "theta_rad": )j" SWARM_NUMBER R"j(heading, rad, counter-clockwise from +x"},
      "valid": {"type": "boolean", "description": "false: stale or lost body"}}}}
  }
})j"};

const JsonSchema kConnectivity{"swarm.msg.Connectivity", R"j({
  "title": "swarm.msg.Connectivity",
  "description": "Topic swarm/connectivity: the coordinator's terms for tick k (idl/swarm.idl). Non-finite numbers are the strings inf, -inf, nan.",
  "type": "object",
  "properties": {
    "tick": {"type": "integer"},
    "pose_stamp_ns": {"type": "integer"},
    "connected": {"type": "boolean"},
    "log_det_m": )j" SWARM_NUMBER R"j(log det(P^T L P); -inf when disconnected"},
    "lambda2": )j" SWARM_NUMBER R"j(algebraic connectivity"},
    "beta": )j" SWARM_NUMBER R"j(beta(x) of section IV-A"},
    "log_det_scale": )j" SWARM_NUMBER R"j(dV/d(log D)"},
    "step": {"type": "object", "description": "the factor s = saturation * guard the agents scale tick k's commands by", "properties": {
      "saturation": )j" SWARM_NUMBER R"j(common saturation's factor, in [0, 1]; 1 without it"},
      "guard": )j" SWARM_NUMBER R"j(the guard's backtracking factor, in [0, 1]; 1 without it"},
      "shortenings": {"type": "integer", "description": "halvings the guard made"},
      "connectivity_shortenings": {"type": "integer", "description": "of those, forced by a predicted D"},
      "feasible": {"type": "boolean", "description": "false: not even a zero step was safe"}}},
    "edges": {"type": "array", "items": {"type": "object", "properties": {
      "i": {"type": "integer"}, "j": {"type": "integer"},
      "resistance": )j" SWARM_NUMBER R"j(effective resistance R_ij"}}}}
  }
})j"};

const JsonSchema kCommand{"swarm.msg.Command", R"j({
  "title": "swarm.msg.Command",
  "description": "Topic swarm/command: one robot's velocity command for tick k (idl/swarm.idl). Non-finite numbers are the strings inf, -inf, nan.",
  "type": "object",
  "properties": {
    "robot_id": {"type": "integer"},
    "tick": {"type": "integer"},
    "vx_mps": )j" SWARM_NUMBER R"j(world-frame x velocity, m/s (single integrator)"},
    "vy_mps": )j" SWARM_NUMBER R"j(world-frame y velocity, m/s (single integrator)"},
    "v_mps": )j" SWARM_NUMBER R"j(forward speed, m/s (unicycle)"},
    "omega_radps": )j" SWARM_NUMBER R"j(yaw rate, rad/s (unicycle)"}
  }
})j"};

const JsonSchema kScenarioDoc{"swarm.msg.ScenarioDoc", R"j({
  "title": "swarm.msg.ScenarioDoc",
  "description": "Topic swarm/scenario: the scenario file itself.",
  "type": "object",
  "properties": {
    "name": {"type": "string"},
    "yaml": {"type": "string", "description": "complete scenario YAML text"}
  }
})j"};

const JsonSchema kRunControl{"swarm.msg.RunControl", R"j({
  "title": "swarm.msg.RunControl",
  "description": "Topic swarm/run_control: the end of a run.",
  "type": "object",
  "properties": {
    "tick": {"type": "integer", "description": "last tick of the run"},
    "state": {"type": "integer", "description": "0 running, 1 finished, 2 aborted"}
  }
})j"};

const JsonSchema kLogRow{"swarm.runlog.LogRow", R"j({
  "title": "swarm.runlog.LogRow",
  "description": "One row of log.csv: the poses of tick k and the commands applied from them. Non-finite numbers are the strings inf, -inf, nan.",
  "type": "object",
  "properties": {
    "tick": {"type": "integer"},
    "t_s": )j" SWARM_NUMBER R"j(simulated time k T, s"},
    "robots": {"type": "array", "items": {"type": "object", "properties": {
      "id": {"type": "integer"},
      "x_m": )j" SWARM_NUMBER R"j(m"},
      "y_m": )j" SWARM_NUMBER R"j(m"},
      "theta_rad": )j" SWARM_NUMBER R"j(rad"},
      "vx_mps": )j" SWARM_NUMBER R"j(applied, m/s"},
      "vy_mps": )j" SWARM_NUMBER R"j(applied, m/s"},
      "v_mps": )j" SWARM_NUMBER R"j(applied, m/s"},
      "omega_radps": )j" SWARM_NUMBER R"j(applied, rad/s"}}}},
    "det_m": )j" SWARM_NUMBER R"j(D = det(P^T L P)"},
    "log_det_m": )j" SWARM_NUMBER R"j(log D; -inf when disconnected"},
    "lambda2": )j" SWARM_NUMBER R"j(algebraic connectivity"},
    "beta": )j" SWARM_NUMBER R"j(beta(x)"},
    "min_pair_distance_m": )j" SWARM_NUMBER R"j(closest pair, m"}
  }
})j"};

#undef SWARM_NUMBER

/// A number field of a parsed message: a JSON number, or one of JsonOut's non-finite strings.
double NumberAt(const nlohmann::json& object, const char* key) {
  const auto it = object.find(key);
  if (it == object.end()) throw std::runtime_error(std::string("no field '") + key + "'");
  if (it->is_number()) return it->get<double>();
  if (it->is_string()) {
    const std::string& s = it->get_ref<const std::string&>();
    if (s == "inf") return std::numeric_limits<double>::infinity();
    if (s == "-inf") return -std::numeric_limits<double>::infinity();
    if (s == "nan") return std::numeric_limits<double>::quiet_NaN();
  }
  throw std::runtime_error(std::string("field '") + key + "' = " + it->dump() + ": not a number");
}

std::int64_t IntegerAt(const nlohmann::json& object, const char* key) {
  const auto it = object.find(key);
  if (it == object.end() || !it->is_number_integer()) {
    throw std::runtime_error(std::string("field '") + key + "' missing or not an integer");
  }
  return it->get<std::int64_t>();
}

}  // namespace

const JsonSchema& PoseFrameSchema() { return kPoseFrame; }
const JsonSchema& ConnectivitySchema() { return kConnectivity; }
const JsonSchema& CommandSchema() { return kCommand; }
const JsonSchema& ScenarioDocSchema() { return kScenarioDoc; }
const JsonSchema& RunControlSchema() { return kRunControl; }
const JsonSchema& LogRowSchema() { return kLogRow; }

std::string PoseFrameJson(const swarm_msg_PoseFrame& frame) {
  JsonOut j;
  j.Reserve(64 + 96 * frame.poses._length);
  j.BeginObject().Key("tick").UInt(frame.tick).Key("stamp_ns").Int(frame.stamp_ns);
  j.Key("poses").BeginArray();
  for (std::uint32_t i = 0; i < frame.poses._length; ++i) {
    const swarm_msg_RobotPose& p = frame.poses._buffer[i];
    j.BeginObject().Key("id").Int(p.id).Key("x_m").Number(p.x_m).Key("y_m").Number(p.y_m);
    j.Key("theta_rad").Number(p.theta_rad).Key("valid").Bool(p.valid).EndObject();
  }
  j.EndArray().EndObject();
  return j.Take();
}

std::string ConnectivityJson(const swarm_msg_Connectivity& c) {
  JsonOut j;
  j.BeginObject().Key("tick").UInt(c.tick).Key("pose_stamp_ns").Int(c.pose_stamp_ns);
  j.Key("connected").Bool(c.connected).Key("log_det_m").Number(c.log_det_m);
  j.Key("lambda2").Number(c.lambda2).Key("beta").Number(c.beta);
  j.Key("log_det_scale").Number(c.log_det_scale).Key("step").BeginObject();
  j.Key("saturation").Number(c.step.saturation).Key("guard").Number(c.step.guard);
  j.Key("shortenings").Int(c.step.shortenings);
  j.Key("connectivity_shortenings").Int(c.step.connectivity_shortenings);
  j.Key("feasible").Bool(c.step.feasible).EndObject().Key("edges").BeginArray();
  for (std::uint32_t i = 0; i < c.edges._length; ++i) {
    const swarm_msg_EdgeFactor& e = c.edges._buffer[i];
    j.BeginObject().Key("i").Int(e.i).Key("j").Int(e.j);
    j.Key("resistance").Number(e.resistance).EndObject();
  }
  j.EndArray().EndObject();
  return j.Take();
}

std::string CommandJson(const swarm_msg_Command& c) {
  JsonOut j;
  j.BeginObject().Key("robot_id").Int(c.robot_id).Key("tick").UInt(c.tick);
  j.Key("vx_mps").Number(c.vx_mps).Key("vy_mps").Number(c.vy_mps);
  j.Key("v_mps").Number(c.v_mps).Key("omega_radps").Number(c.omega_radps).EndObject();
  return j.Take();
}

std::string ScenarioDocJson(const swarm_msg_ScenarioDoc& d) {
  JsonOut j;
  j.BeginObject().Key("name").String(d.name ? d.name : "");
  j.Key("yaml").String(d.yaml ? d.yaml : "").EndObject();
  return j.Take();
}

std::string RunControlJson(const swarm_msg_RunControl& r) {
  JsonOut j;
  j.BeginObject().Key("tick").UInt(r.tick).Key("state").Int(r.state).EndObject();
  return j.Take();
}

std::string LogRowJson(const sim::TickRecord& row, const Scenario& scenario) {
  JsonOut j;
  j.Reserve(160 + 192 * row.poses.size());
  j.BeginObject().Key("tick").Int(row.tick).Key("t_s").Number(row.t_s).Key("robots").BeginArray();
  for (std::size_t k = 0; k < row.poses.size(); ++k) {
    const Pose2& p = row.poses[k];
    const Command& c = row.applied[k];
    j.BeginObject().Key("id").Int(scenario.robots[k].id);
    j.Key("x_m").Number(p.x_m).Key("y_m").Number(p.y_m).Key("theta_rad").Number(p.theta_rad);
    j.Key("vx_mps").Number(c.vx_mps).Key("vy_mps").Number(c.vy_mps);
    j.Key("v_mps").Number(c.v_mps).Key("omega_radps").Number(c.omega_radps).EndObject();
  }
  j.EndArray().Key("det_m").Number(std::exp(row.log_det_m)).Key("log_det_m").Number(row.log_det_m);
  j.Key("lambda2").Number(row.lambda2).Key("beta").Number(row.beta);
  j.Key("min_pair_distance_m").Number(row.min_pair_distance_m).EndObject();
  return j.Take();
}

LogRow ParseLogRow(std::string_view text) {
  const nlohmann::json j = nlohmann::json::parse(text.begin(), text.end(), nullptr, false);
  if (j.is_discarded() || !j.is_object()) throw std::runtime_error("not a JSON object");
  LogRow out;
  sim::TickRecord& r = out.record;
  r.tick = IntegerAt(j, "tick");
  r.t_s = NumberAt(j, "t_s");
  const auto robots = j.find("robots");
  if (robots == j.end() || !robots->is_array()) throw std::runtime_error("no 'robots' array");
  for (const nlohmann::json& robot : *robots) {
    if (!robot.is_object()) throw std::runtime_error("a 'robots' entry is not an object");
    out.ids.push_back(static_cast<int>(IntegerAt(robot, "id")));
    r.poses.push_back(
        Pose2{NumberAt(robot, "x_m"), NumberAt(robot, "y_m"), NumberAt(robot, "theta_rad")});
    r.applied.push_back(Command{NumberAt(robot, "vx_mps"), NumberAt(robot, "vy_mps"),
                                NumberAt(robot, "v_mps"), NumberAt(robot, "omega_radps")});
  }
  r.log_det_m = NumberAt(j, "log_det_m");
  r.lambda2 = NumberAt(j, "lambda2");
  r.beta = NumberAt(j, "beta");
  r.min_pair_distance_m = NumberAt(j, "min_pair_distance_m");
  return out;
}

}  // namespace swarm::runlog
