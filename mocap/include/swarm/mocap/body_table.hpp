#pragma once
/// @file The bridge's body bookkeeping: the last pose and time of every configured robot, what
/// is stale, and the time stamps of reports. Every source (VRPN connections, the ROS 2 source)
/// writes into one BodyTable; the bridge publishes its frames.

#include <cstdint>
#include <vector>

#include "swarm/core/types.hpp"
#include "swarm/msg/messages.hpp"

namespace swarm::mocap {

/// Last pose and time of every configured robot.
class BodyTable {
 public:
  BodyTable(std::vector<int> robot_ids, std::int64_t stale_after_ns);
  /// An accepted report for `robot` (ignored for ids not in the table).
  void Update(int robot, const Pose2& pose, std::int64_t stamp_ns, std::int64_t now_mono_ns);
  /// Marks `robot` stale now (its server went away).
  void MarkStale(int robot);
  /// The frame at `now_mono_ns`; records which bodies changed state (went_stale/came_back).
  msg::PoseFrame Frame(std::uint64_t tick, std::int64_t now_mono_ns, std::int64_t now_wall_ns);
  const std::vector<int>& went_stale() const { return went_stale_; }
  const std::vector<int>& came_back() const { return came_back_; }

 private:
  struct Body {
    int id = 0;
    Pose2 pose;
    std::int64_t stamp_ns = 0;
    std::int64_t seen_mono_ns = 0;
    bool seen = false;
    bool valid = false;  ///< As published in the last frame.
  };
  std::vector<Body> bodies_;
  std::int64_t stale_after_ns_;
  std::vector<int> went_stale_, came_back_;
};

/// Nanoseconds of a time stamp (seconds, nanoseconds), or `fallback_ns` when there is none
/// (0, 0) or an impossible one (negative, or nanosec >= 1e9).
std::int64_t StampNs(std::int64_t sec, std::int64_t nanosec, std::int64_t fallback_ns);
/// StampNs of a VRPN header time (seconds, microseconds).
std::int64_t TrackerStampNs(std::int32_t sec, std::int32_t usec, std::int64_t fallback_ns);

}  // namespace swarm::mocap
