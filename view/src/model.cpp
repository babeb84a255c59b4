#include "swarm/view/model.hpp"

#include <algorithm>
#include <cmath>

#include "swarm/core/bump.hpp"
#include "swarm/core/graph.hpp"
#include "swarm/core/kinematics.hpp"
#include "swarm/runtime/wire.hpp"
#include "swarm/sim/record.hpp"

namespace swarm::view {

namespace {
constexpr std::int64_t kRateWindowNs = 1'000'000'000;

void Include(Arena& a, double x, double y, double margin) {
  a.min_x_m = std::min(a.min_x_m, x - margin);
  a.min_y_m = std::min(a.min_y_m, y - margin);
  a.max_x_m = std::max(a.max_x_m, x + margin);
  a.max_y_m = std::max(a.max_y_m, y + margin);
}
}  // namespace

ViewModel::ViewModel(const Scenario& scenario, double command_timeout_s)
    : scenario_(&scenario),
      live_(scenario),
      ids_(scenario),
      timeout_ticks_(
          static_cast<std::uint64_t>(std::llround(command_timeout_s * scenario.tick_rate_hz))) {
  // The arena: starts and goals with room for the avoidance radius R around them.
  const double margin = std::max(0.5, scenario.controller.avoidance.R_m);
  const Pose2& first = scenario.robots.front().start;
  arena_ = Arena{first.x_m, first.y_m, first.x_m, first.y_m};
  for (const RobotSpec& r : scenario.robots) {
    RobotState s;
    s.id = r.id;
    s.pose = r.start;
    s.scripted = r.script.has_value();
    s.goal_m = r.goal_m;
    robots_.push_back(s);
    Include(arena_, r.start.x_m, r.start.y_m, margin);
    if (r.goal_m) Include(arena_, r.goal_m->x(), r.goal_m->y(), margin);
  }
  for (const ScheduledUpdate& u : scenario.schedule) {
    for (const auto& [k, g] : u.goals) Include(arena_, g.x(), g.y(), margin);
  }
}

void ViewModel::OnPoseFrame(const msg::PoseFrame& frame, std::int64_t mono_ns) {
  const runtime::FrameReading r = runtime::ReadPoseFrame(*scenario_, ids_, frame);
  if (frames_ > 0 && r.tick < tick_) {
    // Ticks went back: a new run on this domain. Forget what belonged to the last one.
    connectivity_.reset();
    run_state_ = 0;
    end_tick_.reset();
    recent_.clear();
    for (RobotState& robot : robots_) robot.command_tick.reset();
    live_ = LiveScenario(*scenario_);
  }
  // The goals of this tick: a scheduled update shows its new goals from its tick on.
  const Scenario& now = live_.Advance(static_cast<std::int64_t>(r.tick));
  const double margin = std::max(0.5, now.controller.avoidance.R_m);
  for (std::size_t k = 0; k < robots_.size(); ++k) {
    robots_[k].goal_m = now.robots[k].goal_m;
    // A live update's goals (swarm set) were not known when the arena was first sized.
    if (const auto& g = robots_[k].goal_m) Include(arena_, g->x(), g->y(), margin);
  }
  dropped_ += static_cast<std::uint64_t>(r.dropped_nonfinite + r.dropped_unknown_id);
  for (std::size_t k = 0; k < robots_.size(); ++k) {
    robots_[k].invalid = !r.present[k];
    if (r.present[k]) {
      robots_[k].pose = r.poses[k];
      Include(arena_, r.poses[k].x_m, r.poses[k].y_m, 0.2);
    }
  }
  tick_ = r.tick;
  ++frames_;
  last_frame_mono_ns_ = mono_ns;
  recent_.emplace_back(mono_ns, r.tick);
  while (recent_.size() > 2 && mono_ns - recent_.front().first > kRateWindowNs) recent_.pop_front();
  UpdateStale();
  changed_ = true;
}

void ViewModel::OnConnectivity(const msg::Connectivity& sample) {
  if (!runtime::ReadConnectivity(ids_, sample)) {
    ++dropped_;
    return;
  }
  connectivity_ = sample;
  changed_ = true;
}

void ViewModel::OnCommand(const swarm_msg_Command& sample) {
  const auto index = ids_(sample.robot_id);
  const auto command = runtime::ReadCommand(sample);
  if (!index || !command) {
    ++dropped_;
    return;
  }
  RobotState& r = robots_[static_cast<std::size_t>(*index)];
  if (r.command_tick && *r.command_tick > sample.tick) return;  // an older one, late
  const auto [v, omega] = sim::LoggedVelocity(
      ApplyActuatorLimits(*command, scenario_->model, scenario_->limits), scenario_->model);
  r.v_mps = v;
  r.omega_radps = omega;
  r.command_tick = sample.tick;
  UpdateStale();
  changed_ = true;
}

void ViewModel::OnRunControl(const swarm_msg_RunControl& sample) {
  if (sample.state == run_state_) return;
  run_state_ = sample.state;
  end_tick_ = sample.tick;
  changed_ = true;
}

bool ViewModel::TakeChanged() {
  const bool c = changed_;
  changed_ = false;
  return c;
}

void ViewModel::UpdateStale() {
  for (RobotState& r : robots_) {
    // Like the world: no command, or none within the timeout, and the robot is stopped.
    r.stale = !r.scripted && frames_ > 0 &&
              (r.command_tick ? tick_ > *r.command_tick + timeout_ticks_ : tick_ > timeout_ticks_);
  }
}

std::vector<EdgeState> ViewModel::Edges() const {
  const BumpParams& bump = scenario_->controller.bump;
  std::vector<EdgeState> edges;
  for (std::size_t a = 0; a < robots_.size(); ++a) {
    for (std::size_t b = a + 1; b < robots_.size(); ++b) {
      const double d = std::hypot(robots_[a].pose.x_m - robots_[b].pose.x_m,
                                  robots_[a].pose.y_m - robots_[b].pose.y_m);
      if (d >= bump.rho2_m) continue;
      edges.push_back({static_cast<int>(a), static_cast<int>(b), EdgeWeight(d, bump), d,
                       InTransition(d, bump)});
    }
  }
  return edges;
}

Metrics ViewModel::metrics() const {
  Metrics m;
  if (connectivity_) {
    m.have_connectivity = true;
    m.connectivity_tick = connectivity_->tick;
    m.connected = connectivity_->connected;
    m.lambda2 = connectivity_->lambda2;
    m.log_det_m = connectivity_->log_det_m;
    m.beta = connectivity_->beta;
  }
  std::vector<Pose2> poses;
  for (const RobotState& r : robots_) poses.push_back(r.pose);
  m.min_pair_distance_m = MinPairDistance(PositionsOf(poses));
  return m;
}

RunStatus ViewModel::Status(std::int64_t now_mono_ns) const {
  RunStatus s;
  s.tick = tick_;
  s.frames = frames_;
  s.dropped_entries = dropped_;
  s.state = run_state_ == 1   ? "finished"
            : run_state_ == 2 ? "aborted"
            : frames_ > 0     ? "running"
                              : "waiting";
  if (run_state_ != 0 && end_tick_) s.tick = std::max(s.tick, *end_tick_);
  if (frames_ > 0) s.frame_age_s = static_cast<double>(now_mono_ns - last_frame_mono_ns_) * 1e-9;
  if (recent_.size() >= 2 && recent_.back().first > recent_.front().first) {
    s.rate_hz = static_cast<double>(recent_.back().second - recent_.front().second) /
                (static_cast<double>(recent_.back().first - recent_.front().first) * 1e-9);
  }
  return s;
}

}  // namespace swarm::view
