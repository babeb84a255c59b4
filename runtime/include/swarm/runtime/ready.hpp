#pragma once
/// @file The readiness handshake (idl/TOPICS.md, "Readiness"). A writer that counts a reader as
/// matched may publish before that reader's side of the match is finished, and Cyclone DDS
/// 0.10.2 can then drop the first sample at that reader even with reliable transient-local QoS.
/// So every process that must not miss frame 0 says on swarm/ready, once its own readers have
/// matched the writers they read, that it is ready; the world starts only when every expected
/// process said so. The recorder also reports through which tick it has recorded, so a lockstep
/// world can wait for it (back-pressure) instead of outrunning it.

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "swarm.h"
#include "swarm/core/scenario.hpp"
#include "swarm/dds/pubsub.hpp"
#include "swarm/runtime/bus.hpp"

namespace swarm::runtime {

inline constexpr const char* kRoleCoordinator = "coordinator";
inline constexpr const char* kRoleAgent = "agent";
inline constexpr const char* kRoleRecorder = "recorder";

/// Who a Ready sample is from: a role, and for agents the robot id (-1 otherwise).
struct ReadyKey {
  std::string role;
  int robot_id = -1;
  auto operator<=>(const ReadyKey&) const = default;
  /// "coordinator", "agent 3", "recorder".
  std::string Describe() const;
};

/// The processes a world waits for before frame 0: the coordinator, one agent per controlled
/// robot, and the recorder if `recorder`.
std::vector<ReadyKey> ExpectedReady(const Scenario& scenario, bool recorder);

/// A process's side of the handshake, for one key or several (an agent process that controls
/// several robots announces each of them, one instance each on one writer). Move-only (owns
/// its writer).
class ReadyAnnouncer {
 public:
  ReadyAnnouncer(Bus& bus, ReadyKey key);
  /// `keys` must not be empty.
  ReadyAnnouncer(Bus& bus, std::vector<ReadyKey> keys);

  /// Call from the process loop with `matched`: whether every reader the process needs has
  /// matched its writers on the reader's side (Reader::matched_publications). While true,
  /// announces Ready, and again every kReannounceNs until Settle(): the announcement is itself
  /// a first sample after a match, which the world's reader can lose.
  void Poll(std::int64_t now_ns, bool matched);
  /// The run has started (frame 0 arrived): no more announcements.
  void Settle() { settled_ = true; }
  /// Recorder: the last tick whose row is written; published when it grows.
  void Progress(std::int64_t through_tick);
  bool announced() const { return last_ns_ != 0; }

  static constexpr std::int64_t kReannounceNs = 100'000'000;

 private:
  void Publish();

  dds::Writer<swarm_msg_Ready> writer_;
  std::vector<ReadyKey> keys_;
  std::int64_t last_ns_ = 0;
  bool settled_ = false;
  std::int64_t through_tick_ = -1;
};

/// The world's side: who said it is ready, and the recorder's progress. Move-only.
class ReadyBoard {
 public:
  explicit ReadyBoard(Bus& bus);

  /// Takes every Ready sample that arrived.
  void Take();
  /// The keys of `expected` that have not said they are ready, in order.
  std::vector<ReadyKey> Missing(const std::vector<ReadyKey>& expected) const;
  /// The newest through_tick of `key`; -1 when it has reported none (or is not ready).
  std::int64_t ThroughTick(const ReadyKey& key) const;
  /// For WaitSet::attach.
  const dds::Reader<swarm_msg_Ready>& reader() const { return reader_; }

 private:
  dds::Reader<swarm_msg_Ready> reader_;
  std::map<ReadyKey, std::int64_t> ready_;  // key -> through_tick
};

/// "agent 1, agent 4 and the recorder"-style list for messages.
std::string DescribeKeys(const std::vector<ReadyKey>& keys);

}  // namespace swarm::runtime
