#pragma once
/// @file The runtime's DDS endpoints in one place: a participant on the run's domain and the
/// topics of idl/TOPICS.md with their QoS profiles, so every process opens them alike.

#include <memory>
#include <string>

#include "swarm.h"
#include "swarm/dds/entity.hpp"
#include "swarm/dds/pubsub.hpp"

namespace swarm::runtime {

/// Participant plus the run's topics. Move-only; children (readers, writers, waitsets) made from
/// it must be destroyed before it.
class Bus {
 public:
  /// Joins `domain` with the default (loopback unless CYCLONEDDS_URI is set) configuration;
  /// `identity` goes into the participant's USER_DATA (see PeerIdentity in peer_watch.hpp).
  explicit Bus(dds_domainid_t domain, const std::string& identity = {});
  /// Another participant in a domain this process already has (one Domain per id a process).
  explicit Bus(std::shared_ptr<const dds::Domain> domain, const std::string& identity = {});

  dds::Participant& participant() { return participant_; }
  dds::Topic<swarm_msg_PoseFrame>& pose() { return pose_; }
  dds::Topic<swarm_msg_Connectivity>& connectivity() { return connectivity_; }
  dds::Topic<swarm_msg_Command>& command() { return command_; }
  dds::Topic<swarm_msg_ScenarioDoc>& scenario() { return scenario_; }
  dds::Topic<swarm_msg_RunControl>& run_control() { return run_control_; }
  dds::Topic<swarm_msg_Ready>& ready() { return ready_; }
  dds::Topic<swarm_msg_EmergencyStop>& estop() { return estop_; }
  dds::Topic<swarm_msg_UpdateRequest>& update_request() { return update_request_; }
  dds::Topic<swarm_msg_Update>& update() { return update_; }
  dds::Topic<swarm_msg_UpdateVerdict>& update_status() { return update_status_; }

 private:
  explicit Bus(dds::Participant participant);

  dds::Participant participant_;
  dds::Topic<swarm_msg_PoseFrame> pose_;
  dds::Topic<swarm_msg_Connectivity> connectivity_;
  dds::Topic<swarm_msg_Command> command_;
  dds::Topic<swarm_msg_ScenarioDoc> scenario_;
  dds::Topic<swarm_msg_RunControl> run_control_;
  dds::Topic<swarm_msg_Ready> ready_;
  dds::Topic<swarm_msg_EmergencyStop> estop_;
  dds::Topic<swarm_msg_UpdateRequest> update_request_;
  dds::Topic<swarm_msg_Update> update_;
  dds::Topic<swarm_msg_UpdateVerdict> update_status_;
};

}  // namespace swarm::runtime
