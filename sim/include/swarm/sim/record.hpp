#pragma once
/// @file One logged tick and the run summary, shared by the in-process runner and the
/// distributed recorder so that both write identical log.csv and summary.json files.

#include <cstdint>
#include <deque>
#include <filesystem>
#include <fstream>
#include <optional>
#include <string>
#include <vector>

#include "swarm/core/scenario.hpp"
#include "swarm/core/schedule.hpp"

namespace swarm::sim {

/// Everything logged for one tick: the poses of tick k and the commands applied from them.
struct TickRecord {
  std::int64_t tick = 0;
  double t_s = 0.0;
  std::vector<Pose2> poses;      ///< Index k is scenario robot k.
  std::vector<Command> applied;  ///< Commands as the actuators realise them.
  double log_det_m = 0.0;        ///< log D (-inf when disconnected).
  double lambda2 = 0.0;
  double beta = 0.0;
  double min_pair_distance_m = 0.0;
  StepScale step;  ///< The swarm-wide factor the commands of this tick were scaled by.
};

/// Connectivity diagnostics of one configuration, as the coordinator computes them (log D is
/// the connectivity terms' own, so it is not computed again here).
struct Diagnostics {
  double lambda2 = 0.0;
  double min_pair_distance_m = 0.0;
};

/// lambda2 and the closest pair for the given positions: exactly the dense functions' values
/// below kSparseGraphMinRobots robots, the sparse path's from there on (Lambda2Of,
/// MinPairDistance), so a run of 10 000 robots costs O(N log N + fill) a tick.
/// `lambda2_state` carries lambda2's eigenvector from one tick to the next (one per run).
Diagnostics Diagnose(const Positions& positions, const BumpParams& bump,
                     Lambda2WarmStart& lambda2_state);

/// Speed and turn rate to log for a command: (v, omega) for unicycles, (|(vx, vy)|, 0) for
/// single integrators.
std::pair<double, double> LoggedVelocity(const Command& command, RobotModel model);

/// Writes log.csv: one header, then one row per tick:
/// t, tick, then x_ID, y_ID, theta_ID, v_ID, omega_ID for each robot, then det_m, log_det_m,
/// lambda2, beta, min_pair_distance. Units: s, m, rad, m/s, rad/s.
class CsvLogWriter {
 public:
  /// Opens (truncates) the file; throws std::runtime_error naming it if it cannot.
  CsvLogWriter(const std::filesystem::path& path, const Scenario& scenario);
  CsvLogWriter(const CsvLogWriter&) = delete;
  CsvLogWriter& operator=(const CsvLogWriter&) = delete;
  CsvLogWriter(CsvLogWriter&&) = default;
  CsvLogWriter& operator=(CsvLogWriter&&) = default;
  ~CsvLogWriter() = default;

  void Write(const TickRecord& record);
  /// Flushes; throws std::runtime_error if any write failed.
  void Close();

 private:
  std::filesystem::path path_;
  RobotModel model_;
  std::ofstream out_;
};

/// The run's summary, as written to summary.json.
/// One update of goals or gains as the run applied it (core/schedule.hpp).
struct UpdateMark {
  std::uint32_t sequence = 0;  ///< The update's sequence number.
  std::int64_t tick = 0;       ///< First tick computed with it.
  int goals = 0;               ///< Robots whose goal it changed.
  bool gains = false;          ///< Whether it changed the gains.
};

/// The marks of the updates `live` applied, in order.
std::vector<UpdateMark> UpdateMarks(const LiveScenario& live);

struct Summary {
  std::int64_t ticks = 0;   ///< Rows logged.
  double duration_s = 0.0;  ///< Simulated time of the last row.
  double min_lambda2 = 0.0;
  double min_det_m = 0.0;  ///< min D over the run (0 when connectivity was lost).
  double min_log_det_m = 0.0;
  double final_det_m = 0.0;
  double final_log_det_m = 0.0;
  double final_lambda2 = 0.0;
  double min_pair_distance_m = 0.0;
  std::int64_t collisions = 0;          ///< Ticks with some pair closer than r.
  std::int64_t disconnected_ticks = 0;  ///< Ticks with lambda2 <= 0 or D = 0.
  int edges_at_start = 0;               ///< Pairs with w > 0 at tick 0.
  int edges_broken = 0;                 ///< Of those, pairs that reached w = 0 at some tick.
  std::optional<double> max_final_goal_error_m;  ///< Over robots with goals.
  std::optional<double> centroid_error_m;        ///< |mean position - mean goal| (all have goals).
  std::optional<double> goal_hull_distance_m;    ///< Farthest final position outside CH(goals).
  /// Completeness of the record (always 0 in-process; the distributed recorder counts them):
  /// ticks of the run with no row, and rows written without every sample of their tick.
  std::int64_t missing_ticks = 0;
  std::vector<std::pair<std::int64_t, std::int64_t>> missing_tick_ranges;  ///< [first, last].
  std::int64_t incomplete_rows = 0;

  // How the discrete loop met its limits and whether it came to rest. "Controlled" robots are
  // those without a script; a robot's velocity u is its world-frame (vx, vy), or v (cos theta,
  // sin theta) for a unicycle. The tail is the last 10 % of the run's ticks (at least 2).
  std::int64_t saturated_ticks = 0;           ///< Ticks with common saturation s < 1.
  std::int64_t limited_ticks = 0;             ///< Ticks with a controlled robot at a limit.
  std::int64_t guard_shortenings = 0;         ///< The guard's halvings, summed over ticks.
  std::int64_t guard_shortened_ticks = 0;     ///< Ticks the guard shortened.
  std::int64_t guard_connectivity_ticks = 0;  ///< Of those, ticks a predicted D forced it.
  std::int64_t guard_infeasible_ticks = 0;    ///< Ticks not even a zero step kept D up.
  double min_step_factor = 1.0;               ///< Smallest s * guard factor of the run.
  double chatter_mps = 0.0;         ///< Mean |u(k) - u(k-1)| over tail ticks and robots, m/s.
  double tail_max_speed_mps = 0.0;  ///< Largest controlled |u| in the tail, m/s.
  bool settled = false;             ///< tail_max_speed_mps < kSettledSpeedMps.
  /// Goal and gain updates applied during the run (the schedule: entries).
  std::vector<UpdateMark> updates;
};

/// A run has settled when no controlled robot moves faster than this (m/s) at any tick of the
/// last 10 % of the run: 1 mm/s, far below the 0.1 m/s-scale speeds of a saturated limit cycle
/// and far above the ~1e-12 m/s of a converged run. Turning on the spot does not count.
inline constexpr double kSettledSpeedMps = 1e-3;

/// Folds tick records into a Summary.
class SummaryBuilder {
 public:
  explicit SummaryBuilder(const Scenario& scenario);
  void Add(const TickRecord& record);
  /// The summary of everything added; requires at least one record.
  Summary Finish() const;

 private:
  void AddStepAndTail(const TickRecord& record);

  const Scenario* scenario_;
  Summary s_;
  std::vector<std::pair<int, int>> start_edges_;
  std::vector<bool> broken_;
  std::vector<Pose2> last_poses_;
  bool first_ = true;
  // The tail: per tick, the largest controlled speed and the mean |u(k) - u(k-1)|.
  struct TailRow {
    double max_speed_mps;
    double mean_change_mps;
  };
  std::size_t tail_length_;
  std::deque<TailRow> tail_;
  std::vector<Eigen::Vector2d> last_velocity_;
};

/// The largest distance from any of `points` to the convex hull of `hull_points` (0 for a point
/// inside), metres; 0 when `points` is empty. The hull is built once: O((P + H) log H).
double MaxDistanceToConvexHull(const std::vector<Eigen::Vector2d>& points,
                               const std::vector<Eigen::Vector2d>& hull_points);

/// summary.json text (pretty-printed; absent optional fields are null).
std::string SummaryJson(const Summary& summary, const Scenario& scenario);

/// Writes summary.json; throws std::runtime_error naming the file on failure.
void WriteSummary(const std::filesystem::path& path, const Summary& summary,
                  const Scenario& scenario);

}  // namespace swarm::sim
