#pragma once
/// @file Robot commands as the world receives them: each sample checked (unknown id, a scripted
/// robot, NaN/inf, a robot_id not of its writer's partition: dropped and counted, one warning a
/// second), the newest per robot with its
/// tick and reception time, and every accepted one reported to the loop latency.

#include <cstdint>
#include <vector>

#include "stats.hpp"
#include "swarm.h"
#include "swarm/core/scenario.hpp"
#include "swarm/dds/pubsub.hpp"
#include "swarm/runtime/bus.hpp"
#include "swarm/runtime/command_origin.hpp"
#include "swarm/runtime/rate_limited.hpp"

namespace swarm::simworld {

class LoopLatency;

class CommandInbox {
 public:
  /// A robot's newest command.
  struct Latest {
    bool have = false;
    Command command;
    std::uint64_t tick = 0;
    std::int64_t received_ns = 0;  ///< Monotonic.
  };

  /// Counts into `stats` (commands_accepted and the dropped counters).
  CommandInbox(runtime::Bus& bus, const Scenario& scenario, LoopLatency& latency,
               WorldStats& stats);

  /// Takes every available command.
  void Drain();
  const Latest& latest(std::size_t index) const { return latest_[index]; }
  /// True when every controlled robot's newest command is for `tick`.
  bool AllFor(std::uint64_t tick) const;
  /// The ids of the controlled robots whose newest command is not for `tick`, for messages.
  std::vector<int> MissingFor(std::uint64_t tick) const;

  const dds::Reader<swarm_msg_Command>& reader() const { return reader_; }

 private:
  const Scenario& scenario_;
  IdIndex ids_;
  LoopLatency& latency_;
  dds::Reader<swarm_msg_Command> reader_;
  runtime::CommandOrigin origin_;
  std::vector<Latest> latest_;
  WorldStats& stats_;
  runtime::RateLimited dropped_log_;
};

}  // namespace swarm::simworld
