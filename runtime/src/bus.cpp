#include "swarm/runtime/bus.hpp"

#include "swarm/runtime/topics.hpp"

namespace swarm::runtime {

namespace t = topics;

namespace {

dds::Qos Identity(const std::string& identity, dds::Qos qos = {}) {
  if (!identity.empty()) qos.userdata(identity);
  return qos;
}

/// The topic in `slot`, created on first use with the QoS its profile gives it.
template <class T>
dds::Topic<T>& Lazy(std::optional<dds::Topic<T>>& slot, dds::Participant& participant,
                    const char* name, const dds_topic_descriptor_t* descriptor,
                    const dds::Qos& qos) {
  if (!slot) slot.emplace(participant, name, descriptor, qos);
  return *slot;
}

}  // namespace

Bus::Bus(dds_domainid_t domain, const std::string& identity, dds::Qos qos)
    : Bus(dds::Participant(domain, std::nullopt, Identity(identity, std::move(qos)))) {}

Bus::Bus(std::shared_ptr<const dds::Domain> domain, const std::string& identity, dds::Qos qos)
    : Bus(dds::Participant(std::move(domain), Identity(identity, std::move(qos)))) {}

Bus::Bus(dds::Participant participant) : participant_(std::move(participant)) {}

dds::Topic<swarm_msg_PoseFrame>& Bus::pose() {
  return Lazy(pose_, participant_, t::kPose, &swarm_msg_PoseFrame_desc, t::PoseQos(1));
}
dds::Topic<swarm_msg_Connectivity>& Bus::connectivity() {
  return Lazy(connectivity_, participant_, t::kConnectivity, &swarm_msg_Connectivity_desc,
              t::ConnectivityQos(1));
}
dds::Topic<swarm_msg_Command>& Bus::command() {
  return Lazy(command_, participant_, t::kCommand, &swarm_msg_Command_desc, t::CommandQos(1));
}
dds::Topic<swarm_msg_ScenarioDoc>& Bus::scenario() {
  return Lazy(scenario_, participant_, t::kScenario, &swarm_msg_ScenarioDoc_desc, t::LatchedQos());
}
dds::Topic<swarm_msg_RunControl>& Bus::run_control() {
  return Lazy(run_control_, participant_, t::kRunControl, &swarm_msg_RunControl_desc,
              t::LatchedQos());
}
dds::Topic<swarm_msg_Ready>& Bus::ready() {
  return Lazy(ready_, participant_, t::kReady, &swarm_msg_Ready_desc, t::LatchedQos());
}
dds::Topic<swarm_msg_EmergencyStop>& Bus::estop() {
  return Lazy(estop_, participant_, t::kEStop, &swarm_msg_EmergencyStop_desc, t::EStopWriterQos());
}
dds::Topic<swarm_msg_UpdateRequest>& Bus::update_request() {
  return Lazy(update_request_, participant_, t::kUpdateRequest, &swarm_msg_UpdateRequest_desc,
              t::LatchedQos());
}
dds::Topic<swarm_msg_Update>& Bus::update() {
  return Lazy(update_, participant_, t::kUpdate, &swarm_msg_Update_desc, t::LatchedQos());
}
dds::Topic<swarm_msg_UpdateVerdict>& Bus::update_status() {
  return Lazy(update_status_, participant_, t::kUpdateStatus, &swarm_msg_UpdateVerdict_desc,
              t::LatchedQos());
}

}  // namespace swarm::runtime
