#include "swarm/runtime/bus.hpp"

#include "swarm/runtime/topics.hpp"

namespace swarm::runtime {

namespace t = topics;

namespace {

dds::Qos Identity(const std::string& identity) {
  return identity.empty() ? dds::Qos() : dds::Qos().userdata(identity);
}

}  // namespace

Bus::Bus(dds_domainid_t domain, const std::string& identity)
    : Bus(dds::Participant(domain, std::nullopt, Identity(identity))) {}

Bus::Bus(std::shared_ptr<const dds::Domain> domain, const std::string& identity)
    : Bus(dds::Participant(std::move(domain), Identity(identity))) {}

Bus::Bus(dds::Participant participant)
    : participant_(std::move(participant)),
      pose_(participant_, t::kPose, &swarm_msg_PoseFrame_desc, t::PoseQos(1)),
      connectivity_(participant_, t::kConnectivity, &swarm_msg_Connectivity_desc,
                    t::ConnectivityQos(1)),
      command_(participant_, t::kCommand, &swarm_msg_Command_desc, t::CommandQos(1)),
      scenario_(participant_, t::kScenario, &swarm_msg_ScenarioDoc_desc, t::LatchedQos()),
      run_control_(participant_, t::kRunControl, &swarm_msg_RunControl_desc, t::LatchedQos()),
      ready_(participant_, t::kReady, &swarm_msg_Ready_desc, t::LatchedQos()),
      estop_(participant_, t::kEStop, &swarm_msg_EmergencyStop_desc, t::EStopWriterQos()),
      update_request_(participant_, t::kUpdateRequest, &swarm_msg_UpdateRequest_desc,
                      t::LatchedQos()),
      update_(participant_, t::kUpdate, &swarm_msg_Update_desc, t::LatchedQos()),
      update_status_(participant_, t::kUpdateStatus, &swarm_msg_UpdateVerdict_desc,
                     t::LatchedQos()) {}

}  // namespace swarm::runtime
