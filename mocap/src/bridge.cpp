#include "swarm/mocap/bridge.hpp"

#include <poll.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <map>
#include <stdexcept>

#include "swarm/mocap/ros2_source.hpp"
#include "swarm/mocap/vrpn_connection.hpp"
#include "swarm/runtime/clock.hpp"

namespace swarm::mocap {

using runtime::MonotonicNs;
using runtime::WallClockNs;

namespace {

constexpr std::int64_t kMs = 1'000'000;
constexpr std::int64_t kStatsPeriod = 10'000 * kMs;

}  // namespace

FramePublisher::FramePublisher(Publish publish, double rate_hz, double stale_after_s)
    : publish_(std::move(publish)),
      period_ns_(static_cast<std::int64_t>(1e9 / rate_hz)),
      stale_after_s_(stale_after_s) {}

void FramePublisher::Step(BodyTable& bodies, std::int64_t now) {
  if (now < next_due_ns_) return;
  const msg::PoseFrame frame = bodies.Frame(tick_, now, WallClockNs());
  for (int id : bodies.went_stale()) {
    spdlog::warn("robot {}: stale (no report within {} s, or its source is lost): valid = false",
                 id, stale_after_s_);
  }
  for (int id : bodies.came_back()) spdlog::info("robot {}: tracked (valid)", id);
  publish_(frame);
  ++tick_;
  next_due_ns_ += period_ns_;
  if (next_due_ns_ < now) next_due_ns_ = now + period_ns_;  // fell behind: skip, no burst
}

Bridge::Bridge(BridgeConfig config, Publish publish, const dds::Participant* ros2_participant)
    : config_(std::move(config)),
      bodies_(config_.RobotIds(), static_cast<std::int64_t>(config_.stale_after_s * 1e9)),
      publisher_(std::move(publish), config_.rate_hz, config_.stale_after_s) {
  // One connection per server; every tracker name on it shares the connection.
  std::map<std::pair<std::string, int>, std::vector<TrackerConfig>> servers;
  for (const auto& t : config_.trackers) servers[{t.host, t.port}].push_back(t);
  for (const auto& [endpoint, trackers] : servers) {
    connections_.push_back(
        std::make_unique<VrpnConnection>(trackers, config_.frame, config_.quaternion_tolerance,
                                         config_.reconnect_max_s, config_.handshake_timeout_s));
  }
  if (!config_.ros2.bodies.empty()) {
    if (ros2_participant == nullptr) {
      throw std::invalid_argument("Bridge: the config has ROS 2 bodies but no participant");
    }
    ros2_ = std::make_unique<Ros2PoseSource>(*ros2_participant, config_.ros2, config_.frame,
                                             config_.quaternion_tolerance);
  }
}

Bridge::~Bridge() = default;

vrpn::Counters Bridge::Totals() const {
  vrpn::Counters t;
  for (const auto& c : connections_) {
    const auto& k = c->counters();
    t.reports += k.reports;
    t.dropped_malformed += k.dropped_malformed;
    t.dropped_nonfinite += k.dropped_nonfinite;
    t.dropped_bad_quaternion += k.dropped_bad_quaternion;
    t.dropped_unknown_sensor += k.dropped_unknown_sensor;
    t.framing_errors += k.framing_errors;
    t.ignored += k.ignored;
  }
  return t;
}

std::uint64_t Bridge::Dropped() const {
  return Totals().Dropped() + (ros2_ ? ros2_->counters().Dropped() : 0);
}

void Bridge::LogCounters(const char* when) const {
  spdlog::info("{}: {} frames published", when, publisher_.frames());
  if (!connections_.empty()) {
    const auto t = Totals();
    spdlog::info(
        "{}: VRPN: {} reports accepted; dropped: {} malformed, {} non-finite, {} bad "
        "quaternion, {} unknown sensor; {} framing errors; {} other messages ignored",
        when, t.reports, t.dropped_malformed, t.dropped_nonfinite, t.dropped_bad_quaternion,
        t.dropped_unknown_sensor, t.framing_errors, t.ignored);
  }
  if (ros2_) {
    const auto& r = ros2_->counters();
    spdlog::info(
        "{}: ROS 2: {} poses accepted; dropped: {} non-finite, {} bad quaternion, {} unknown name",
        when, r.reports, r.dropped_nonfinite, r.dropped_bad_quaternion, r.dropped_unknown_name);
  }
}

void Bridge::Run(const std::function<bool()>& stop) {
  for (const auto& c : connections_) {
    std::string names;
    for (const auto& n : c->trackers()) names += (names.empty() ? "" : ", ") + n;
    spdlog::info("tracker server {}: {} ({} bodies)", c->label(), names, c->robots().size());
  }
  const std::int64_t start = MonotonicNs();
  publisher_.Start(start);
  next_stats_ = start + kStatsPeriod;
  std::vector<pollfd> fds;
  std::vector<VrpnConnection*> owners;
  while (!stop()) {
    std::int64_t now = MonotonicNs();
    Step(now);
    std::int64_t wake = std::min(publisher_.next_due_ns(), now + 50 * kMs);
    fds.clear();
    owners.clear();
    for (auto& c : connections_) {
      wake = std::min(wake, c->next_step_ns());
      if (c->idle()) continue;
      fds.push_back(c->PollEntry());
      owners.push_back(c.get());
    }
    const std::int64_t wait_ns = std::max<std::int64_t>(0, wake - now);
    // Millisecond poll with rounding up; frames are published at the next wake-up.
    const int timeout_ms = static_cast<int>((wait_ns + kMs - 1) / kMs);
    const int n = ::poll(fds.data(), fds.size(), timeout_ms);
    if (n < 0 && errno != EINTR)
      throw std::runtime_error(std::string("poll: ") + std::strerror(errno));
    now = MonotonicNs();
    for (std::size_t i = 0; n > 0 && i < fds.size(); ++i) {
      owners[i]->OnEvents(fds[i].revents, bodies_, now);
    }
  }
  LogCounters("stopped");
}

void Bridge::Step(std::int64_t now) {
  for (auto& c : connections_) c->Step(now);
  if (ros2_) ros2_->Poll(bodies_, now, WallClockNs());
  publisher_.Step(bodies_, now);
  if (now >= next_stats_) {
    const auto dropped = Dropped();
    if (dropped != dropped_at_last_stats_) LogCounters("so far");
    dropped_at_last_stats_ = dropped;
    next_stats_ = now + kStatsPeriod;
  }
}

}  // namespace swarm::mocap
