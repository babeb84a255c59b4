#include "swarm/mocap/body_table.hpp"

#include <algorithm>

namespace swarm::mocap {

BodyTable::BodyTable(std::vector<int> robot_ids, std::int64_t stale_after_ns)
    : stale_after_ns_(stale_after_ns) {
  std::sort(robot_ids.begin(), robot_ids.end());
  for (int id : robot_ids) bodies_.push_back(Body{id, {}, 0, 0, false, false});
}

void BodyTable::Update(int robot, const Pose2& pose, std::int64_t stamp_ns, std::int64_t now) {
  for (auto& b : bodies_) {
    if (b.id != robot) continue;
    b.pose = pose;
    b.stamp_ns = stamp_ns;
    b.seen_mono_ns = now;
    b.seen = true;
  }
}

void BodyTable::MarkStale(int robot) {
  for (auto& b : bodies_) {
    if (b.id == robot) b.seen = false;
  }
}

msg::PoseFrame BodyTable::Frame(std::uint64_t tick, std::int64_t now, std::int64_t wall) {
  went_stale_.clear();
  came_back_.clear();
  msg::PoseFrame f;
  f.tick = tick;
  std::int64_t newest = -1;
  for (auto& b : bodies_) {
    const bool valid = b.seen && now - b.seen_mono_ns <= stale_after_ns_;
    if (valid != b.valid) (valid ? came_back_ : went_stale_).push_back(b.id);
    b.valid = valid;
    if (valid) newest = std::max(newest, b.stamp_ns);
    swarm_msg_RobotPose p{};
    p.id = b.id;
    p.x_m = b.pose.x_m;
    p.y_m = b.pose.y_m;
    p.theta_rad = b.pose.theta_rad;
    p.valid = valid;
    f.poses.push_back(p);
  }
  f.stamp_ns = newest >= 0 ? newest : wall;
  return f;
}

std::int64_t StampNs(std::int64_t sec, std::int64_t nanosec, std::int64_t fallback_ns) {
  if ((sec == 0 && nanosec == 0) || sec < 0 || nanosec < 0 || nanosec >= 1'000'000'000) {
    return fallback_ns;
  }
  return sec * 1'000'000'000 + nanosec;
}

std::int64_t TrackerStampNs(std::int32_t sec, std::int32_t usec, std::int64_t fallback_ns) {
  return StampNs(sec, std::int64_t{usec} * 1'000, fallback_ns);
}

}  // namespace swarm::mocap
