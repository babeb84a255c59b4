#include "swarm/runtime/wire.hpp"

#include <algorithm>
#include <cmath>

namespace swarm::runtime {

bool FrameReading::Complete() const {
  return std::all_of(present.begin(), present.end(), [](bool p) { return p; });
}

msg::PoseFrame MakePoseFrame(const Scenario& scenario, std::uint64_t tick, std::int64_t stamp_ns,
                             const std::vector<Pose2>& poses) {
  msg::PoseFrame frame;
  frame.tick = tick;
  frame.stamp_ns = stamp_ns;
  frame.poses.reserve(poses.size());
  for (std::size_t k = 0; k < poses.size(); ++k) {
    frame.poses.push_back(
        {scenario.robots[k].id, poses[k].x_m, poses[k].y_m, poses[k].theta_rad, true});
  }
  return frame;
}

FrameReading ReadPoseFrame(const Scenario& scenario, const IdIndex& ids,
                           const msg::PoseFrame& frame) {
  FrameReading r;
  r.tick = frame.tick;
  r.stamp_ns = frame.stamp_ns;
  r.poses.resize(scenario.robots.size());
  r.present.assign(scenario.robots.size(), false);
  for (const swarm_msg_RobotPose& p : frame.poses) {
    const auto k = ids(p.id);
    if (!k) {
      ++r.dropped_unknown_id;
      continue;
    }
    if (!std::isfinite(p.x_m) || !std::isfinite(p.y_m) || !std::isfinite(p.theta_rad) ||
        std::abs(p.x_m) > kArenaLimitM || std::abs(p.y_m) > kArenaLimitM) {
      ++r.dropped_nonfinite;
      continue;
    }
    if (!p.valid) {
      ++r.marked_invalid;
      continue;
    }
    r.poses[*k] = {p.x_m, p.y_m, p.theta_rad};
    r.present[*k] = true;
  }
  return r;
}

msg::Connectivity MakeConnectivity(const Scenario& scenario, std::uint64_t tick,
                                   std::int64_t pose_stamp_ns, const ConnectivityTerms& terms,
                                   double lambda2, const StepScale& step) {
  msg::Connectivity c;
  c.tick = tick;
  c.pose_stamp_ns = pose_stamp_ns;
  c.connected = terms.connected;
  c.log_det_m = terms.log_det_m;
  c.lambda2 = lambda2;
  c.beta = terms.beta;
  c.log_det_scale = terms.log_det_scale;
  c.step = {step.saturation, step.guard, step.shortenings, step.connectivity_shortenings,
            step.feasible};
  c.edges.reserve(terms.edges.size());
  for (const EdgeFactor& e : terms.edges) {
    c.edges.push_back({scenario.robots[e.i].id, scenario.robots[e.j].id, e.resistance});
  }
  return c;
}

std::optional<ConnectivityReading> ReadConnectivity(const IdIndex& ids,
                                                    const msg::Connectivity& sample) {
  ConnectivityReading r;
  ConnectivityTerms& t = r.terms;
  t.connected = sample.connected;
  t.log_det_m = sample.log_det_m;  // -inf is meaningful (disconnected)
  t.beta = sample.beta;
  t.log_det_scale = sample.log_det_scale;
  if (std::isnan(t.log_det_m) || !std::isfinite(t.beta) || !std::isfinite(t.log_det_scale)) {
    return std::nullopt;
  }
  const swarm_msg_StepScale& s = sample.step;
  // Written as "in range" so that NaN fails too.
  if (!(s.saturation >= 0.0 && s.saturation <= 1.0 && s.guard >= 0.0 && s.guard <= 1.0) ||
      s.connectivity_shortenings < 0 || s.shortenings < s.connectivity_shortenings) {
    return std::nullopt;
  }
  r.step = {s.saturation, s.guard, s.shortenings, s.connectivity_shortenings, s.feasible};
  t.edges.reserve(sample.edges.size());
  for (const swarm_msg_EdgeFactor& e : sample.edges) {
    const auto i = ids(e.i);
    const auto j = ids(e.j);
    if (!i || !j || *i == *j || !std::isfinite(e.resistance)) return std::nullopt;
    t.edges.push_back({std::min(*i, *j), std::max(*i, *j), e.resistance});
  }
  return r;
}

swarm_msg_Command MakeCommand(int robot_id, std::uint64_t tick, const Command& command) {
  return {robot_id, tick, command.vx_mps, command.vy_mps, command.v_mps, command.omega_radps};
}

std::optional<Command> ReadCommand(const swarm_msg_Command& s) {
  if (!std::isfinite(s.vx_mps) || !std::isfinite(s.vy_mps) || !std::isfinite(s.v_mps) ||
      !std::isfinite(s.omega_radps)) {
    return std::nullopt;
  }
  return Command{s.vx_mps, s.vy_mps, s.v_mps, s.omega_radps};
}

}  // namespace swarm::runtime
