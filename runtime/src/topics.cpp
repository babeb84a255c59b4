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

Qos LatchedQos() {
  Qos q;
  q.reliable().transient_local().keep_last(1);
  return q;
}

Qos EStopWriterQos() {
  Qos q = LatchedQos();
  q.liveliness_automatic(std::chrono::seconds(1));
  return q;
}

Qos EStopReaderQos() {
  Qos q = EStopWriterQos();
  q.keep_all();
  return q;
}

}  // namespace swarm::runtime::topics
