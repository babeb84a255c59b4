#pragma once
/// @file The check every command reader makes: a command counts only where its robot's
/// commands travel. Robot K's commands are published in partition robot-K, which in a secured
/// domain only agent K's permissions allow (access_policy.hpp); a permitted writer could
/// still put another robot's id in the payload, so a command whose robot_id is not the robot
/// of one of its writer's partitions is dropped, counted and logged.

#include <dds/dds.h>

#include <cstdint>
#include <string>
#include <unordered_map>
#include <vector>

#include "swarm.h"
#include "swarm/runtime/rate_limited.hpp"

namespace swarm::runtime {

/// Per reader: which robot each matched writer may command (from the writer's PARTITION as
/// discovery reported it, looked up once per writer).
class CommandOrigin {
 public:
  /// `reader` is a swarm/command reader made with topics::CommandReaderQos.
  explicit CommandOrigin(dds_entity_t reader) : reader_(reader) {}

  /// True when `command` came from a writer publishing in robot-<robot_id> (a writer may be
  /// in several robots' partitions, as far as its permissions allow); otherwise false, counted, and
  /// a warning (at most one a second, at monotonic `now_ns`) names the robot, the writer's
  /// partitions and the total.
  bool Accept(const swarm_msg_Command& command, const dds_sample_info_t& info, std::int64_t now_ns);

  /// Commands dropped so far.
  std::uint64_t misrouted() const { return log_.total(); }

 private:
  /// What a writer may command.
  struct WriterScope {
    std::vector<int> robot_ids;  ///< The robots of its robot-K partitions.
    std::string partitions;      ///< As published, for the log: "robot-2", "" (default).
  };
  const WriterScope& ScopeOf(dds_instance_handle_t writer);

  dds_entity_t reader_;
  std::unordered_map<dds_instance_handle_t, WriterScope> writers_;
  RateLimited log_;
};

}  // namespace swarm::runtime
