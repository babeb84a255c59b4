#include "swarm/runtime/estop.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <limits>

#include "swarm/runtime/topics.hpp"

namespace swarm::runtime {

bool StopState::Stops(std::int32_t robot_id) const {
  return engaged &&
         (robot_ids.empty() || std::binary_search(robot_ids.begin(), robot_ids.end(), robot_id));
}

bool StopState::NewerThan(const StopState& other) const {
  if (sequence == 0) return false;  // "no stop known" never replaces anything
  if (sequence != other.sequence) return sequence > other.sequence;
  return issuer > other.issuer;
}

std::string StopState::Describe() const {
  std::string scope;
  if (!engaged) {
    scope = "released";
  } else if (robot_ids.empty()) {
    scope = "engaged for every robot";
  } else {
    scope = "engaged for robot(s) ";
    for (std::size_t i = 0; i < robot_ids.size(); ++i) {
      scope += (i ? ", " : "") + std::to_string(robot_ids[i]);
    }
  }
  return scope + " (sequence " + std::to_string(sequence) + ", by " +
         (issuer.empty() ? "?" : issuer) + (reason.empty() ? "" : ": " + reason) + ")";
}

StopState FromWire(const swarm_msg_EmergencyStop& w) {
  StopState s;
  s.sequence = w.sequence_number;
  s.engaged = w.engaged;
  s.robot_ids.assign(w.robot_ids._buffer, w.robot_ids._buffer + w.robot_ids._length);
  // Senders other than ours may not sort: Stops() relies on it.
  std::sort(s.robot_ids.begin(), s.robot_ids.end());
  s.robot_ids.erase(std::unique(s.robot_ids.begin(), s.robot_ids.end()), s.robot_ids.end());
  s.reason = w.reason ? w.reason : "";
  s.issuer = w.issuer ? w.issuer : "";
  s.stamp_ns = w.stamp_ns;
  return s;
}

swarm_msg_EmergencyStop WireView(const StopState& s) {
  swarm_msg_EmergencyStop w{};
  w.sequence_number = s.sequence;
  w.engaged = s.engaged;
  w.robot_ids._maximum = w.robot_ids._length = static_cast<std::uint32_t>(s.robot_ids.size());
  w.robot_ids._buffer = const_cast<std::int32_t*>(s.robot_ids.data());  // write only reads it
  w.robot_ids._release = false;
  w.reason = const_cast<char*>(s.reason.c_str());
  w.issuer = const_cast<char*>(s.issuer.c_str());
  w.stamp_ns = s.stamp_ns;
  return w;
}

std::variant<StopState, std::string> NextStop(const StopState& current,
                                              const StopRequest& request) {
  StopState next;
  next.sequence = std::max(current.sequence + 1, static_cast<std::uint64_t>(request.now_ns));
  next.reason = request.reason;
  next.issuer = request.issuer;
  next.stamp_ns = request.now_ns;
  const std::vector<std::int32_t>& ids = request.robot_ids;
  if (!request.release) {
    next.engaged = true;
    // Every robot stays every robot; otherwise the union of both scopes.
    if (!ids.empty() && !(current.engaged && current.robot_ids.empty())) {
      next.robot_ids = current.engaged ? current.robot_ids : std::vector<std::int32_t>{};
      next.robot_ids.insert(next.robot_ids.end(), ids.begin(), ids.end());
      std::sort(next.robot_ids.begin(), next.robot_ids.end());
      next.robot_ids.erase(std::unique(next.robot_ids.begin(), next.robot_ids.end()),
                           next.robot_ids.end());
    }
    return next;
  }
  if (ids.empty() || !current.engaged) return next;  // released, every robot
  if (current.robot_ids.empty()) {
    return std::string(
        "every robot is stopped: release them all (no --robots), then stop the ones that must "
        "stay stopped");
  }
  for (const std::int32_t id : current.robot_ids) {
    if (!std::binary_search(ids.begin(), ids.end(), id)) next.robot_ids.push_back(id);
  }
  next.engaged = !next.robot_ids.empty();
  return next;
}

StopLatch::StopLatch(Bus& bus, std::string holder)
    : holder_(std::move(holder)),
      reader_(bus.estop(), topics::EStopReaderQos()),
      writer_(bus.estop(), topics::EStopWriterQos()) {
  dds::Check(dds_get_instance_handle(writer_.handle(), &own_), "dds_get_instance_handle");
  // Sequence 0 ("no stop known"): tells a starting driver that a holder exists and has no stop.
  writer_.write(WireView(state_));
}

std::optional<StopState> StopLatch::Poll(const std::function<void(const Heard&)>& each) {
  std::optional<StopState> adopted;
  reader_.take([&](const swarm_msg_EmergencyStop& w, const dds_sample_info_t& info) {
    const StopState s = FromWire(w);
    const bool own = info.publication_handle == own_;
    heard_other_ = heard_other_ || !own;
    if (each) each(Heard{s, info.publication_handle, own});
    if (!s.NewerThan(state_)) return;
    state_ = s;
    adopted = s;
  });
  if (!adopted) return adopted;
  if (adopted->engaged && !holder_.empty()) {
    spdlog::warn("{}: EMERGENCY STOP {}", holder_, adopted->Describe());
  } else if (!holder_.empty()) {
    spdlog::info("{}: emergency stop {}", holder_, adopted->Describe());
  }
  writer_.write(WireView(state_));  // keeps it latched for late joiners if the issuer is gone
  return adopted;
}

void StopLatch::Publish(const StopState& state) {
  state_ = state;
  writer_.write(WireView(state_));
}

}  // namespace swarm::runtime
