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

Qos LatchedQos() {
  Qos q;
  q.reliable().transient_local().keep_last(1);
  return q;
}

}  // namespace swarm::runtime::topics
