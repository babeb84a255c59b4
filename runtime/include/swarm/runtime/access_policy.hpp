#pragma once
/// @file Who may publish and read what in a secured domain: the swarm's roles, one identity
/// per process of a scenario, and the keystore `swarm keys issue` fills for it.
///
/// Roles (idl/TOPICS.md has the table):
///   world (simworld, mocap bridge)  publishes pose, scenario, run control
///   coordinator                     publishes connectivity, ready
///   agent K                         publishes commands in partition robot-K only, ready
///   recorder                        publishes ready (its back-pressure) only; reads everything
///   driver K                        reads robot K's commands, run control, scenario
///   launcher, estop                 publish run control (estop also swarm/estop)
///   view                            reads only

#include <string>
#include <vector>

#include "swarm/core/scenario.hpp"
#include "swarm/security/documents.hpp"
#include "swarm/security/keystore.hpp"

namespace swarm::runtime {

/// What a process is allowed to do.
enum class Role { kWorld, kCoordinator, kAgent, kDriver, kRecorder, kLauncher, kEstop, kViewer };

/// One identity: a process (and the robots it acts for, for agents and drivers).
struct ProcessIdentity {
  std::string name;  ///< e.g. "agent-3", "agent-1-16": the certificate's CN and its keystore
                     ///< directory.
  Role role = Role::kViewer;
  std::vector<int> robot_ids{};  ///< Agents: the robots it commands; a driver: its robot.
  std::string host{};  ///< The host it runs on in a deployment (OU= of its subject), else "".
};

/// The e-stop topic another part of the runtime publishes (granted to the estop identity).
inline constexpr const char* kEstopTopic = "swarm/estop";

/// The certificate subject of `identity` in `organization` (the scenario or deployment name):
/// "CN=agent-3,O=experiment2", or with a host "CN=agent-3,OU=robot3,O=lab".
std::string Subject(const ProcessIdentity& identity, const std::string& organization);

/// Exactly what `identity`'s role may publish and subscribe to.
security::Grants GrantsFor(const ProcessIdentity& identity);

/// The controlled robots' ids in scenario order, `robots_per_agent` (>= 1) to an agent process
/// (the last one may have fewer): how `swarm run --robots-per-agent` groups them.
std::vector<std::vector<int>> AgentGroups(const Scenario& scenario, int robots_per_agent);

/// The name of the agent process (and identity) for robots `ids`: "agent-3", "agent-1-16".
std::string AgentName(const std::vector<int>& ids);

/// Every identity a run of `scenario` can use: simworld, mocap, coordinator, recorder,
/// launcher, estop, view, an agent for each of AgentGroups(scenario, robots_per_agent) (agent-K
/// for each controlled robot by default), driver-K for each robot.
std::vector<ProcessIdentity> ScenarioIdentities(const Scenario& scenario, int robots_per_agent = 1);

/// Writes the governance document (`data` protection) and issues each of `ids` (subjects in
/// `organization`, grants of its role) into `store` (initialised by security::InitKeystore),
/// valid `days` days, replacing older ones of the same names. Returns their validity.
security::Validity IssueKeys(const security::Keystore& store,
                             const std::vector<ProcessIdentity>& ids,
                             const std::string& organization, security::DataProtection data,
                             int days);

/// IssueKeys of every identity of ScenarioIdentities, in the scenario's name. Returns them.
std::vector<ProcessIdentity> IssueScenarioKeys(const security::Keystore& store,
                                               const Scenario& scenario,
                                               security::DataProtection data, int days,
                                               int robots_per_agent = 1);

}  // namespace swarm::runtime
