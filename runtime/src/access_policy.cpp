#include "swarm/runtime/access_policy.hpp"

#include <cassert>

#include "swarm/config/robot_ids.hpp"
#include "swarm/runtime/topics.hpp"

namespace swarm::runtime {
namespace t = topics;
using security::TopicGrant;

namespace {

/// The default partition "" (every topic but swarm/command); "*" is how a grant matches it.
TopicGrant Default(std::vector<std::string> topics) { return {std::move(topics), {"*"}}; }

TopicGrant Commands(const std::string& partition) { return {{t::kCommand}, {partition}}; }

/// swarm/command in the partitions of `robot_ids` (robot-K each).
TopicGrant Commands(const std::vector<int>& robot_ids) {
  TopicGrant grant{{t::kCommand}, {}};
  for (int id : robot_ids) grant.partitions.push_back(t::CommandPartition(id));
  return grant;
}

}  // namespace

std::string Subject(const ProcessIdentity& identity, const std::string& organization) {
  return "CN=" + identity.name + (identity.host.empty() ? "" : ",OU=" + identity.host) +
         ",O=" + organization;
}

security::Grants GrantsFor(const ProcessIdentity& id) {
  const TopicGrant latched = Default({t::kScenario, t::kRunControl});
  // The emergency stop is latched by its holders re-publishing it (estop.hpp): each of them
  // publishes and reads it, so any holder could also release it: the price of a stop that
  // outlives its issuer.
  const TopicGrant stop = Default({kEstopTopic});
  switch (id.role) {
    case Role::kWorld:
      return {{Default({t::kPose, t::kScenario, t::kRunControl}), stop},
              {Commands(t::kAllCommandPartitions),
               Default({t::kReady, t::kScenario, t::kRunControl}), stop}};
    case Role::kCoordinator:  // and the live updates' arbiter (a standby follows them)
      return {{Default({t::kConnectivity, t::kReady, t::kUpdate, t::kUpdateStatus})},
              {Default({t::kPose, t::kUpdateRequest, t::kUpdate}), latched}};
    case Role::kAgent:
      return {{Commands(id.robot_ids), Default({t::kReady}), stop},
              {Default({t::kPose, t::kConnectivity, t::kUpdate}), latched, stop}};
    case Role::kRecorder:
      return {{Default({t::kReady}), stop},
              {Commands(t::kAllCommandPartitions),
               Default({t::kPose, t::kConnectivity, t::kScenario, t::kRunControl, t::kReady,
                        t::kUpdate}),
               stop}};
    case Role::kDriver:
      return {{stop}, {Commands(id.robot_ids), Default({t::kPose}), latched, stop}};
    case Role::kLauncher:
      return {{Default({t::kRunControl})}, {Default({t::kPose}), latched}};
    case Role::kEstop:  // the operator's tools: swarm estop and swarm set
      return {{Default({t::kRunControl, t::kUpdateRequest}), stop},
              {latched, Default({t::kUpdateStatus}), stop}};
    case Role::kViewer:
      return {{},
              {Commands(t::kAllCommandPartitions),
               Default({t::kPose, t::kConnectivity, t::kScenario, t::kRunControl, t::kUpdate})}};
  }
  return {};
}

std::vector<std::vector<int>> AgentGroups(const Scenario& scenario, int robots_per_agent) {
  assert(robots_per_agent >= 1);
  std::vector<std::vector<int>> groups;
  for (const RobotSpec& r : scenario.robots) {
    if (r.script) continue;
    if (groups.empty() || groups.back().size() == static_cast<std::size_t>(robots_per_agent)) {
      groups.emplace_back();
    }
    groups.back().push_back(r.id);
  }
  return groups;
}

std::string AgentName(const std::vector<int>& ids) {
  return "agent-" + config::DescribeRobotIds(ids);
}

std::vector<ProcessIdentity> ScenarioIdentities(const Scenario& scenario, int robots_per_agent) {
  std::vector<ProcessIdentity> ids = {{"simworld", Role::kWorld},
                                      {"mocap", Role::kWorld},
                                      {"coordinator", Role::kCoordinator},
                                      {"recorder", Role::kRecorder},
                                      {"launcher", Role::kLauncher},
                                      {"estop", Role::kEstop},
                                      {"view", Role::kViewer}};
  for (const std::vector<int>& group : AgentGroups(scenario, robots_per_agent)) {
    ids.push_back({AgentName(group), Role::kAgent, group});
  }
  for (const RobotSpec& r : scenario.robots) {
    ids.push_back({"driver-" + std::to_string(r.id), Role::kDriver, {r.id}});
  }
  return ids;
}

security::Validity IssueKeys(const security::Keystore& store,
                             const std::vector<ProcessIdentity>& ids,
                             const std::string& organization, security::DataProtection data,
                             int days) {
  security::WriteGovernance(store, data);
  const security::Validity validity = security::ValidFor(days);
  for (const ProcessIdentity& id : ids) {
    security::IssueIdentity(store, id.name, Subject(id, organization), GrantsFor(id), validity);
  }
  return validity;
}

std::vector<ProcessIdentity> IssueScenarioKeys(const security::Keystore& store,
                                               const Scenario& scenario,
                                               security::DataProtection data, int days,
                                               int robots_per_agent) {
  const std::vector<ProcessIdentity> ids = ScenarioIdentities(scenario, robots_per_agent);
  IssueKeys(store, ids, scenario.name, data, days);
  return ids;
}

}  // namespace swarm::runtime
