#include "swarm/runtime/ready.hpp"

#include <algorithm>
#include <cassert>

#include "swarm/runtime/topics.hpp"

namespace swarm::runtime {

std::string ReadyKey::Describe() const {
  return robot_id >= 0 ? role + " " + std::to_string(robot_id) : role;
}

std::vector<ReadyKey> ExpectedReady(const Scenario& scenario, bool recorder) {
  std::vector<ReadyKey> keys{{kRoleCoordinator, -1}};
  for (const RobotSpec& r : scenario.robots) {
    if (!r.script) keys.push_back({kRoleAgent, r.id});
  }
  if (recorder) keys.push_back({kRoleRecorder, -1});
  return keys;
}

std::string DescribeKeys(const std::vector<ReadyKey>& keys) {
  std::string out;
  for (std::size_t k = 0; k < keys.size(); ++k) {
    if (k > 0) out += k + 1 == keys.size() ? " and " : ", ";
    out += keys[k].Describe();
  }
  return out;
}

ReadyAnnouncer::ReadyAnnouncer(Bus& bus, ReadyKey key)
    : ReadyAnnouncer(bus, std::vector<ReadyKey>{std::move(key)}) {}

ReadyAnnouncer::ReadyAnnouncer(Bus& bus, std::vector<ReadyKey> keys)
    : writer_(bus.ready(), topics::LatchedQos()), keys_(std::move(keys)) {
  assert(!keys_.empty());
}

void ReadyAnnouncer::Publish() {
  for (const ReadyKey& key : keys_) {
    const swarm_msg_Ready sample{const_cast<char*>(key.role.c_str()), key.robot_id, through_tick_};
    writer_.write(sample);
  }
}

void ReadyAnnouncer::Poll(std::int64_t now_ns, bool matched) {
  if (settled_ || !matched) return;
  if (last_ns_ != 0 && now_ns - last_ns_ < kReannounceNs) return;
  last_ns_ = now_ns;
  Publish();
}

void ReadyAnnouncer::Progress(std::int64_t through_tick) {
  if (through_tick <= through_tick_) return;
  through_tick_ = through_tick;
  Publish();
}

ReadyBoard::ReadyBoard(Bus& bus) : reader_(bus.ready(), topics::LatchedQos()) {}

void ReadyBoard::Take() {
  reader_.take([&](const swarm_msg_Ready& r, const dds_sample_info_t&) {
    const auto [it, inserted] =
        ready_.try_emplace(ReadyKey{r.role != nullptr ? r.role : "", r.robot_id}, r.through_tick);
    if (!inserted) it->second = std::max(it->second, r.through_tick);
  });
}

std::vector<ReadyKey> ReadyBoard::Missing(const std::vector<ReadyKey>& expected) const {
  std::vector<ReadyKey> out;
  for (const ReadyKey& k : expected) {
    if (!ready_.contains(k)) out.push_back(k);
  }
  return out;
}

std::int64_t ReadyBoard::ThroughTick(const ReadyKey& key) const {
  const auto it = ready_.find(key);
  return it == ready_.end() ? -1 : it->second;
}

}  // namespace swarm::runtime
