#pragma once
/// @file The runtime's DDS endpoints in one place: a participant on the run's domain and the
/// topics of idl/TOPICS.md with their QoS profiles, so every process opens them alike.

#include <memory>
#include <optional>
#include <string>

#include "swarm.h"
#include "swarm/dds/entity.hpp"
#include "swarm/dds/pubsub.hpp"
#include "swarm/dds/qos.hpp"

namespace swarm::runtime {

/// Participant plus the run's topics. A topic is created the first time it is asked for, so a
/// participant holds only the topics its process uses: on a secured domain the permissions of a
/// process grant exactly those, and creating another one would be refused. Move-only; children
/// (readers, writers, waitsets) made from it must be destroyed before it. Not thread-safe.
class Bus {
 public:
  /// Joins `domain` with the default (loopback unless CYCLONEDDS_URI is set) configuration;
  /// `identity` goes into the participant's USER_DATA (see PeerIdentity in peer_watch.hpp);
  /// `qos` adds participant settings (e.g. DDS Security properties: security_config.hpp).
  explicit Bus(dds_domainid_t domain, const std::string& identity = {}, dds::Qos qos = {});
  /// Another participant in a domain this process already has (one Domain per id a process).
  explicit Bus(std::shared_ptr<const dds::Domain> domain, const std::string& identity = {},
               dds::Qos qos = {});

  dds::Participant& participant() { return participant_; }
  dds::Topic<swarm_msg_PoseFrame>& pose();
  dds::Topic<swarm_msg_Connectivity>& connectivity();
  dds::Topic<swarm_msg_Command>& command();
  dds::Topic<swarm_msg_ScenarioDoc>& scenario();
  dds::Topic<swarm_msg_RunControl>& run_control();
  dds::Topic<swarm_msg_Ready>& ready();
  dds::Topic<swarm_msg_EmergencyStop>& estop();
  dds::Topic<swarm_msg_UpdateRequest>& update_request();
  dds::Topic<swarm_msg_Update>& update();
  dds::Topic<swarm_msg_UpdateVerdict>& update_status();

 private:
  explicit Bus(dds::Participant participant);

  dds::Participant participant_;
  std::optional<dds::Topic<swarm_msg_PoseFrame>> pose_;
  std::optional<dds::Topic<swarm_msg_Connectivity>> connectivity_;
  std::optional<dds::Topic<swarm_msg_Command>> command_;
  std::optional<dds::Topic<swarm_msg_ScenarioDoc>> scenario_;
  std::optional<dds::Topic<swarm_msg_RunControl>> run_control_;
  std::optional<dds::Topic<swarm_msg_Ready>> ready_;
  std::optional<dds::Topic<swarm_msg_EmergencyStop>> estop_;
  std::optional<dds::Topic<swarm_msg_UpdateRequest>> update_request_;
  std::optional<dds::Topic<swarm_msg_Update>> update_;
  std::optional<dds::Topic<swarm_msg_UpdateVerdict>> update_status_;
};

}  // namespace swarm::runtime
