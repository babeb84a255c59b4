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

/// One identity: a process (and the robot it acts for, for agents and drivers).
struct ProcessIdentity {
  std::string name;  ///< e.g. "agent-3": the certificate's CN and its keystore directory.
  Role role = Role::kViewer;
  int robot_id = -1;  ///< Agents and drivers only.
};

/// The e-stop topic another part of the runtime publishes (granted to the estop identity).
inline constexpr const char* kEstopTopic = "swarm/estop";

/// The certificate subject of `identity` in `organization` (the scenario or deployment name):
/// "CN=agent-3,O=experiment2".
std::string Subject(const ProcessIdentity& identity, const std::string& organization);

/// Exactly what `identity`'s role may publish and subscribe to.
security::Grants GrantsFor(const ProcessIdentity& identity);

/// Every identity a run of `scenario` can use: simworld, mocap, coordinator, recorder,
/// launcher, estop, view, agent-K for each controlled robot, driver-K for each robot.
std::vector<ProcessIdentity> ScenarioIdentities(const Scenario& scenario);

/// Writes the governance document (`data` protection) and issues every identity of
/// ScenarioIdentities into `store` (initialised by security::InitKeystore), valid `days` days.
/// Returns the identities issued.
std::vector<ProcessIdentity> IssueScenarioKeys(const security::Keystore& store,
                                               const Scenario& scenario,
                                               security::DataProtection data, int days);

}  // namespace swarm::runtime
