#pragma once
/// @file What swarm view shows, independent of DDS and of any client: the newest pose frame,
/// connectivity sample, command per robot and run state, checked on the way in as every other
/// process checks them (runtime/wire.hpp), and what is derived for display (edges and their
/// weights, robots that are invalid or whose commands went stale, the achieved rate).

#include <Eigen/Core>
#include <cstdint>
#include <deque>
#include <optional>
#include <string>
#include <vector>

#include "swarm/core/scenario.hpp"
#include "swarm/core/schedule.hpp"
#include "swarm/msg/messages.hpp"

namespace swarm::view {

/// One robot as displayed.
struct RobotState {
  int id = 0;
  Pose2 pose;           ///< Newest valid pose (the start pose until one arrives).
  bool invalid = true;  ///< Not valid in the newest frame (valid = false, missing, NaN/inf).
  bool stale = false;   ///< Not scripted, and no command within the command timeout.
  bool scripted = false;
  std::optional<Eigen::Vector2d> goal_m;
  double v_mps = 0.0;  ///< Newest command, after actuator limits, as log.csv logs it.
  double omega_radps = 0.0;
  std::optional<std::uint64_t> command_tick;
};

/// A pair of robots with w_ij > 0 (closer than rho2). Indices are scenario order.
struct EdgeState {
  int a = 0;
  int b = 0;
  double weight = 0.0;  ///< w_ij in (0, 1].
  double distance_m = 0.0;
  bool transition = false;  ///< rho1 < d < rho2: the weight is changing.
};

/// The connectivity figures of the newest frame and connectivity sample.
struct Metrics {
  bool have_connectivity = false;
  std::uint64_t connectivity_tick = 0;
  bool connected = false;
  double lambda2 = 0.0;
  double log_det_m = 0.0;  ///< log D; -inf when disconnected.
  double beta = 0.0;
  double min_pair_distance_m = 0.0;  ///< From the newest poses.
};

/// Where the run is.
struct RunStatus {
  std::uint64_t tick = 0;
  std::string state = "waiting";      ///< waiting (no frame yet), running, finished, aborted.
  double rate_hz = 0.0;               ///< Ticks per second over the last second of frames.
  double frame_age_s = 0.0;           ///< Since the newest frame arrived (0 before the first).
  std::uint64_t frames = 0;           ///< Frames received.
  std::uint64_t dropped_entries = 0;  ///< Pose entries or samples rejected by the wire checks.
};

/// Axis-aligned box, metres, that holds the starts, the goals and every pose seen, plus margin.
struct Arena {
  double min_x_m = 0.0, min_y_m = 0.0, max_x_m = 0.0, max_y_m = 0.0;
};

/// The view's state. Not thread-safe (the view's DDS loop owns it).
class ViewModel {
 public:
  /// `scenario` must outlive the model. `command_timeout_s`: as the world's (simworld's
  /// --command-timeout), for marking stale robots.
  explicit ViewModel(const Scenario& scenario, double command_timeout_s = 0.5);
  /// A temporary scenario would dangle.
  ViewModel(Scenario&& scenario, double command_timeout_s = 0.5) = delete;

  /// A frame received at `mono_ns` (runtime::MonotonicNs). Entries with NaN/inf or unknown ids
  /// are dropped and counted; a robot without a valid entry is marked invalid. A tick lower
  /// than the newest one starts a new run (connectivity, commands and run state are cleared).
  void OnPoseFrame(const msg::PoseFrame& frame, std::int64_t mono_ns);
  /// A connectivity sample; one that fails runtime::ReadConnectivity is dropped and counted.
  void OnConnectivity(const msg::Connectivity& sample);
  /// A command; unknown ids and non-finite values are dropped and counted.
  void OnCommand(const swarm_msg_Command& sample);
  void OnRunControl(const swarm_msg_RunControl& sample);

  /// True once since the last call when a frame, sample or command changed what is shown.
  bool TakeChanged();

  const Scenario& scenario() const { return *scenario_; }
  /// The goals and gains as of the newest frame; live updates (swarm set) are added here and
  /// shown from their tick on. A new run starts over from the scenario.
  LiveScenario& live() { return live_; }
  const std::vector<RobotState>& robots() const { return robots_; }
  std::uint64_t tick() const { return tick_; }
  bool has_frame() const { return frames_ > 0; }
  /// Pairs with w > 0, from the newest poses (O(N^2)).
  std::vector<EdgeState> Edges() const;
  Metrics metrics() const;
  RunStatus Status(std::int64_t now_mono_ns) const;
  const Arena& arena() const { return arena_; }
  bool ended() const { return run_state_ != 0; }

 private:
  void UpdateStale();

  const Scenario* scenario_;
  LiveScenario live_;  ///< The goals as of the newest frame (the scenario's schedule applied).
  IdIndex ids_;
  std::uint64_t timeout_ticks_;
  std::vector<RobotState> robots_;
  Arena arena_;
  std::uint64_t tick_ = 0;
  std::uint64_t frames_ = 0;
  std::int64_t last_frame_mono_ns_ = 0;
  std::deque<std::pair<std::int64_t, std::uint64_t>> recent_;  ///< (mono ns, tick), last second
  std::optional<msg::Connectivity> connectivity_;
  std::int32_t run_state_ = 0;
  std::optional<std::uint64_t> end_tick_;
  std::uint64_t dropped_ = 0;
  bool changed_ = false;
};

}  // namespace swarm::view
