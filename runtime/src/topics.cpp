#include "swarm/runtime/topics.hpp"

namespace swarm::runtime::topics {

Qos PoseQos(int32_t depth, std::optional<Duration> deadline) {
  Qos q;
  // Transient-local: a reader that matches a moment after the writer (discovery is not
  // symmetric) still receives the frames already written, so lockstep never loses frame 0.
  q.reliable().transient_local(depth).keep_last(depth);
  if (deadline) q.deadline(*deadline);
  return q;
}

Qos ConnectivityQos(int32_t depth, Duration lease, std::optional<Duration> deadline) {
  Qos q = PoseQos(depth, deadline);
  q.ownership_exclusive().liveliness_automatic(lease);
  return q;
}

Qos CommandQos(int32_t depth, std::optional<Duration> deadline) { return PoseQos(depth, deadline); }

std::string CommandPartition(int robot_id) { return "robot-" + std::to_string(robot_id); }

Qos CommandWriterQos(int robot_id, std::optional<Duration> deadline) {
  return CommandWriterQos(std::vector<int>{robot_id}, deadline);
}

Qos CommandWriterQos(const std::vector<int>& robot_ids, std::optional<Duration> deadline) {
  std::vector<std::string> partitions;
  for (int id : robot_ids) partitions.push_back(CommandPartition(id));
  Qos q = CommandQos(kTickWriterDepth, deadline);
  q.partition(partitions);
  return q;
}

Qos CommandReaderQos(int32_t depth, std::optional<int> robot_id, std::optional<Duration> deadline) {
  Qos q = CommandQos(depth, deadline);
  q.partition({robot_id ? CommandPartition(*robot_id) : std::string(kAllCommandPartitions)});
  return q;
}

Qos EveryRobotCommandReaderQos() {
  Qos q = CommandReaderQos(1);
  q.keep_all();
  return q;
}

Qos LatchedQos() {
  Qos q;
  q.reliable().transient_local().keep_last(1);
  return q;
}

Qos EStopWriterQos() { return LatchedQos(); }

Qos EStopReaderQos() {
  Qos q = EStopWriterQos();
  q.keep_all();
  return q;
}

}  // namespace swarm::runtime::topics
