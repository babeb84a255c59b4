#include "swarm/sim/record.hpp"

#include <algorithm>
#include <boost/geometry.hpp>
#include <boost/geometry/geometries/point_xy.hpp>
#include <boost/geometry/geometries/polygon.hpp>
#include <cassert>
#include <cmath>
#include <iomanip>
#include <limits>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "swarm/core/graph.hpp"
#include "swarm/core/neighbour_grid.hpp"

namespace swarm::sim {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

double DetFromLog(double log_det_m) { return std::exp(log_det_m); }  // 0 for -inf

// JSON has no infinity; a run that never had a pair (or lost connectivity) is still written.
nlohmann::json Number(double v) {
  if (std::isfinite(v)) return v;
  return nullptr;
}

template <typename T>
nlohmann::json Optional(const std::optional<T>& v) {
  return v ? Number(*v) : nlohmann::json(nullptr);
}

// Robot velocity in the world frame, m/s.
Eigen::Vector2d WorldVelocity(const Command& c, const Pose2& pose, RobotModel model) {
  if (model == RobotModel::kUnicycle) {
    return c.v_mps * Eigen::Vector2d(std::cos(pose.theta_rad), std::sin(pose.theta_rad));
  }
  return {c.vx_mps, c.vy_mps};
}

// True when an applied command sits at an actuator limit (to rounding).
bool AtLimit(const Command& c, RobotModel model, const ActuatorLimits& limits) {
  constexpr double kTolerance = 1.0 - 1e-9;
  if (model == RobotModel::kUnicycle) {
    return std::abs(c.v_mps) >= kTolerance * limits.v_max_mps ||
           std::abs(c.omega_radps) >= kTolerance * limits.omega_max_radps;
  }
  return std::hypot(c.vx_mps, c.vy_mps) >= kTolerance * limits.v_max_mps;
}

}  // namespace

Diagnostics Diagnose(const Positions& positions, const BumpParams& bump,
                     Lambda2WarmStart& lambda2_state) {
  return {Lambda2Of(positions, bump, lambda2_state), MinPairDistance(positions)};
}

std::pair<double, double> LoggedVelocity(const Command& command, RobotModel model) {
  if (model == RobotModel::kUnicycle) return {command.v_mps, command.omega_radps};
  return {std::hypot(command.vx_mps, command.vy_mps), 0.0};
}

CsvLogWriter::CsvLogWriter(const std::filesystem::path& path, const Scenario& scenario)
    : path_(path), model_(scenario.model), out_(path) {
  if (!out_) throw std::runtime_error("cannot open log file " + path.string() + " for writing");
  out_ << "t,tick";
  for (const RobotSpec& r : scenario.robots) {
    for (const char* field : {"x", "y", "theta", "v", "omega"}) out_ << ',' << field << '_' << r.id;
  }
  out_ << ",det_m,log_det_m,lambda2,beta,min_pair_distance\n";
  out_ << std::setprecision(17);
}

void CsvLogWriter::Write(const TickRecord& record) {
  out_ << record.t_s << ',' << record.tick;
  for (std::size_t k = 0; k < record.poses.size(); ++k) {
    const Pose2& p = record.poses[k];
    const auto [v, w] = LoggedVelocity(record.applied[k], model_);
    out_ << ',' << p.x_m << ',' << p.y_m << ',' << p.theta_rad << ',' << v << ',' << w;
  }
  out_ << ',' << DetFromLog(record.log_det_m) << ',' << record.log_det_m << ',' << record.lambda2
       << ',' << record.beta << ',' << record.min_pair_distance_m << '\n';
}

void CsvLogWriter::Close() {
  out_.flush();
  if (!out_) throw std::runtime_error("failed writing log file " + path_.string());
  out_.close();
}

SummaryBuilder::SummaryBuilder(const Scenario& scenario)
    : scenario_(&scenario),
      tail_length_(std::max<std::size_t>(
          2, static_cast<std::size_t>(
                 std::ceil(0.1 * static_cast<double>(scenario.TickCount() + 1))))) {
  s_.min_lambda2 = kInf;
  s_.min_log_det_m = kInf;
  s_.min_pair_distance_m = kInf;
}

void SummaryBuilder::Add(const TickRecord& record) {
  const Positions x = PositionsOf(record.poses);
  const BumpParams& bump = scenario_->controller.bump;
  if (first_) {
    // Only pairs closer than rho2 have a weight; the grid gives them sorted by (i, j).
    assert(x.allFinite() && "the first tick's poses are the validated starts");
    for (const auto& [i, j] : NeighbourGrid(x, bump.rho2_m).PairsWithin(bump.rho2_m)) {
      if (EdgeWeight((x.col(i) - x.col(j)).norm(), bump) > 0.0) start_edges_.emplace_back(i, j);
    }
    broken_.assign(start_edges_.size(), false);
    s_.edges_at_start = static_cast<int>(start_edges_.size());
    first_ = false;
  }
  for (std::size_t e = 0; e < start_edges_.size(); ++e) {
    const auto [i, j] = start_edges_[e];
    if (EdgeWeight((x.col(i) - x.col(j)).norm(), bump) == 0.0) broken_[e] = true;
  }
  ++s_.ticks;
  s_.duration_s = record.t_s;
  s_.min_lambda2 = std::min(s_.min_lambda2, record.lambda2);
  s_.min_log_det_m = std::min(s_.min_log_det_m, record.log_det_m);
  s_.final_log_det_m = record.log_det_m;
  s_.final_lambda2 = record.lambda2;
  s_.min_pair_distance_m = std::min(s_.min_pair_distance_m, record.min_pair_distance_m);
  if (record.min_pair_distance_m < scenario_->controller.avoidance.r_m) ++s_.collisions;
  if (!(record.lambda2 > 0.0) || !std::isfinite(record.log_det_m)) ++s_.disconnected_ticks;
  last_poses_ = record.poses;
  AddStepAndTail(record);
}

void SummaryBuilder::AddStepAndTail(const TickRecord& record) {
  const StepScale& step = record.step;
  if (step.saturation < 1.0) ++s_.saturated_ticks;
  s_.guard_shortenings += step.shortenings;
  if (step.shortenings > 0) ++s_.guard_shortened_ticks;
  if (step.connectivity_shortenings > 0) ++s_.guard_connectivity_ticks;
  if (!step.feasible) ++s_.guard_infeasible_ticks;
  s_.min_step_factor = std::min(s_.min_step_factor, step.Factor());

  const std::size_t n = record.poses.size();
  const bool have_last = last_velocity_.size() == n;
  last_velocity_.resize(n);
  TailRow row{0.0, 0.0};
  bool limited = false;
  int controlled = 0;
  for (std::size_t k = 0; k < n; ++k) {
    if (scenario_->robots[k].script) continue;
    const Eigen::Vector2d u = WorldVelocity(record.applied[k], record.poses[k], scenario_->model);
    // A robot without a finite velocity (a run that diverged) has not settled.
    const double speed = u.norm();
    row.max_speed_mps = std::isnan(speed) ? kInf : std::max(row.max_speed_mps, speed);
    if (have_last) row.mean_change_mps += (u - last_velocity_[k]).norm();
    limited |= AtLimit(record.applied[k], scenario_->model, scenario_->limits);
    last_velocity_[k] = u;
    ++controlled;
  }
  if (controlled > 0) row.mean_change_mps /= controlled;
  if (limited) ++s_.limited_ticks;
  tail_.push_back(row);
  if (tail_.size() > tail_length_) tail_.pop_front();
}

Summary SummaryBuilder::Finish() const {
  if (s_.ticks == 0) throw std::logic_error("SummaryBuilder::Finish without records");
  Summary s = s_;
  s.min_det_m = DetFromLog(s.min_log_det_m);
  s.final_det_m = DetFromLog(s.final_log_det_m);
  s.edges_broken = static_cast<int>(std::count(broken_.begin(), broken_.end(), true));
  // The tail's first row compares with a tick before the tail: only the later ones count.
  for (std::size_t t = 0; t < tail_.size(); ++t) {
    s.tail_max_speed_mps = std::max(s.tail_max_speed_mps, tail_[t].max_speed_mps);
    if (t > 0) s.chatter_mps += tail_[t].mean_change_mps;
  }
  if (tail_.size() > 1) s.chatter_mps /= static_cast<double>(tail_.size() - 1);
  s.settled = s.tail_max_speed_mps < kSettledSpeedMps;

  std::vector<Eigen::Vector2d> goals;
  Eigen::Vector2d mean_pos = Eigen::Vector2d::Zero();
  Eigen::Vector2d mean_goal = Eigen::Vector2d::Zero();
  double max_err = 0.0;
  for (std::size_t k = 0; k < last_poses_.size(); ++k) {
    const Eigen::Vector2d p(last_poses_[k].x_m, last_poses_[k].y_m);
    mean_pos += p;
    if (const auto& g = scenario_->robots[k].goal_m) {
      goals.push_back(*g);
      mean_goal += *g;
      max_err = std::max(max_err, (p - *g).norm());
    }
  }
  if (goals.empty()) return s;
  s.max_final_goal_error_m = max_err;
  if (goals.size() == last_poses_.size()) {
    const double n = static_cast<double>(goals.size());
    s.centroid_error_m = (mean_pos / n - mean_goal / n).norm();
    std::vector<Eigen::Vector2d> final_positions;
    final_positions.reserve(last_poses_.size());
    for (const Pose2& p : last_poses_) final_positions.emplace_back(p.x_m, p.y_m);
    s.goal_hull_distance_m = MaxDistanceToConvexHull(final_positions, goals);
  }
  return s;
}

std::vector<UpdateMark> UpdateMarks(const LiveScenario& live) {
  std::vector<UpdateMark> marks;
  for (const LiveScenario::Applied& a : live.applied()) {
    marks.push_back({a.update.sequence, a.at_tick, static_cast<int>(a.update.goals.size()),
                     a.update.controller.has_value() || a.update.unicycle.has_value()});
  }
  return marks;
}

double MaxDistanceToConvexHull(const std::vector<Eigen::Vector2d>& points,
                               const std::vector<Eigen::Vector2d>& hull_points) {
  namespace bg = boost::geometry;
  using BgPoint = bg::model::d2::point_xy<double>;
  bg::model::multi_point<BgPoint> cloud;
  for (const Eigen::Vector2d& q : hull_points) cloud.emplace_back(q.x(), q.y());
  bg::model::polygon<BgPoint> hull;
  bg::convex_hull(cloud, hull);  // once: O(H log H), then O(hull vertices) per point
  double worst = 0.0;
  for (const Eigen::Vector2d& point : points) {
    const BgPoint p(point.x(), point.y());
    if (bg::covered_by(p, hull)) continue;
    // Degenerate hulls (a point, a segment) have no area; measure to the points' outline instead.
    worst = std::max(worst, bg::distance(p, hull.outer()));
  }
  return worst;
}

std::string SummaryJson(const Summary& s, const Scenario& scenario) {
  nlohmann::json j;
  j["scenario"] = scenario.name;
  j["robots"] = scenario.robots.size();
  j["ticks"] = s.ticks;
  j["duration_s"] = s.duration_s;
  j["min_lambda2"] = Number(s.min_lambda2);
  j["min_det_m"] = Number(s.min_det_m);
  j["min_log_det_m"] = Number(s.min_log_det_m);
  j["final_det_m"] = Number(s.final_det_m);
  j["final_log_det_m"] = Number(s.final_log_det_m);
  j["final_lambda2"] = Number(s.final_lambda2);
  j["min_pair_distance"] = Number(s.min_pair_distance_m);
  j["collisions"] = s.collisions;
  j["disconnected_ticks"] = s.disconnected_ticks;
  j["edges_at_start"] = s.edges_at_start;
  j["edges_broken"] = s.edges_broken;
  j["max_final_goal_error"] = Optional(s.max_final_goal_error_m);
  j["centroid_error"] = Optional(s.centroid_error_m);
  j["goal_hull_distance"] = Optional(s.goal_hull_distance_m);
  j["missing_ticks"] = s.missing_ticks;
  j["missing_tick_ranges"] = s.missing_tick_ranges;
  j["incomplete_rows"] = s.incomplete_rows;
  j["saturation"] = scenario.saturation == SaturationMode::kCommon ? "common" : "per_robot";
  j["guard"] = scenario.guard.enabled ? nlohmann::json{{"margin", scenario.guard.margin},
                                                       {"descent", scenario.guard.descent}}
                                      : nullptr;
  j["saturated_ticks"] = s.saturated_ticks;
  j["limited_ticks"] = s.limited_ticks;
  j["guard_shortenings"] = s.guard_shortenings;
  j["guard_shortened_ticks"] = s.guard_shortened_ticks;
  j["guard_connectivity_ticks"] = s.guard_connectivity_ticks;
  j["guard_infeasible_ticks"] = s.guard_infeasible_ticks;
  j["min_step_factor"] = s.min_step_factor;
  j["chatter"] = Number(s.chatter_mps);
  j["tail_max_speed"] = Number(s.tail_max_speed_mps);
  j["settled"] = s.settled;
  j["updates"] = nlohmann::json::array();
  for (const UpdateMark& u : s.updates) {
    j["updates"].push_back({{"sequence", u.sequence},
                            {"tick", u.tick},
                            {"t_s", static_cast<double>(u.tick) * scenario.TickPeriod()},
                            {"goals", u.goals},
                            {"gains", u.gains}});
  }
  return j.dump(2);
}

void WriteSummary(const std::filesystem::path& path, const Summary& summary,
                  const Scenario& scenario) {
  std::ofstream out(path);
  out << SummaryJson(summary, scenario) << '\n';
  if (!out) throw std::runtime_error("failed writing summary file " + path.string());
}

}  // namespace swarm::sim
