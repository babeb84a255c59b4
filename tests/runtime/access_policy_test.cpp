// Who may publish what in a secured domain: the policy as data (every identity of a scenario,
// every topic), then enforced by Cyclone's DDS Security plugins on loopback: a process may
// create only the writers its signed permissions grant, and agent K only in robot K's command
// partition (an agent of several robots: only in theirs). DDS domains 60-62.
#include "swarm/runtime/access_policy.hpp"

#include <gtest/gtest.h>

#include <map>
#include <set>
#include <string>

#include "support/files.hpp"
#include "swarm.h"
#include "swarm/dds/dds.hpp"
#include "swarm/runtime/security_config.hpp"
#include "swarm/runtime/topics.hpp"
#include "swarm/scenario/load.hpp"

namespace swarm::runtime {
namespace {

namespace t = topics;

Scenario Experiment2() { return LoadScenarioFile(SWARM_SOURCE_DIR "/scenarios/experiment2.yaml"); }

/// topic -> partition -> names allowed to publish it.
std::map<std::string, std::map<std::string, std::set<std::string>>> Publishers(
    const std::vector<ProcessIdentity>& ids) {
  std::map<std::string, std::map<std::string, std::set<std::string>>> out;
  for (const ProcessIdentity& id : ids) {
    for (const security::TopicGrant& g : GrantsFor(id).publish) {
      for (const std::string& topic : g.topics) {
        for (const std::string& p : g.partitions) out[topic][p].insert(id.name);
      }
    }
  }
  return out;
}

TEST(AccessPolicy, EachTopicHasExactlyItsRolesPublishers) {
  const Scenario s = Experiment2();
  const auto ids = ScenarioIdentities(s);
  auto pubs = Publishers(ids);
  using Set = std::set<std::string>;
  EXPECT_EQ(pubs[t::kPose], (std::map<std::string, Set>{{"*", {"simworld", "mocap"}}}));
  EXPECT_EQ(pubs[t::kConnectivity], (std::map<std::string, Set>{{"*", {"coordinator"}}}));
  EXPECT_EQ(pubs[t::kScenario], (std::map<std::string, Set>{{"*", {"simworld", "mocap"}}}));
  EXPECT_EQ(pubs[t::kRunControl],
            (std::map<std::string, Set>{{"*", {"simworld", "mocap", "launcher", "estop"}}}));
  // The stop's holders re-publish it (the latch); swarm estop issues it.
  Set holders = {"estop", "simworld", "mocap", "recorder"};
  for (const RobotSpec& r : s.robots) {
    holders.insert("driver-" + std::to_string(r.id));
    if (!r.script) holders.insert("agent-" + std::to_string(r.id));
  }
  EXPECT_EQ(pubs[kEstopTopic], (std::map<std::string, Set>{{"*", holders}}));
  // Live updates: the operator asks, the coordinator decides.
  EXPECT_EQ(pubs[t::kUpdateRequest], (std::map<std::string, Set>{{"*", {"estop"}}}));
  EXPECT_EQ(pubs[t::kUpdate], (std::map<std::string, Set>{{"*", {"coordinator"}}}));
  EXPECT_EQ(pubs[t::kUpdateStatus], (std::map<std::string, Set>{{"*", {"coordinator"}}}));
  // swarm/command: one partition per controlled robot, one publisher each, never "*".
  std::map<std::string, Set> commands;
  for (const RobotSpec& r : s.robots) {
    if (!r.script) commands[t::CommandPartition(r.id)] = {"agent-" + std::to_string(r.id)};
  }
  EXPECT_EQ(pubs[t::kCommand], commands);
  EXPECT_EQ(pubs.size(), 10u) << "a topic nobody expected is granted";
}

// Agents of several robots each (swarm run --robots-per-agent 3: robots 1-3, then 4): each agent
// identity commands exactly its robots' partitions, every controlled robot is some agent's, and
// nothing else changes.
TEST(AccessPolicy, AnAgentOfSeveralRobotsCommandsExactlyTheirPartitions) {
  const Scenario s = Experiment2();
  EXPECT_EQ(AgentGroups(s, 3), (std::vector<std::vector<int>>{{1, 2, 3}, {4}}));
  EXPECT_EQ(AgentGroups(s, 1).size(), 4u);
  EXPECT_EQ(AgentGroups(s, 9), (std::vector<std::vector<int>>{{1, 2, 3, 4}}));
  using Set = std::set<std::string>;
  auto pubs = Publishers(ScenarioIdentities(s, 3));
  EXPECT_EQ(pubs[t::kCommand], (std::map<std::string, Set>{{t::CommandPartition(1), {"agent-1-3"}},
                                                           {t::CommandPartition(2), {"agent-1-3"}},
                                                           {t::CommandPartition(3), {"agent-1-3"}},
                                                           {t::CommandPartition(4), {"agent-4"}}}));
  // Every other grant is the agents' role's, whatever their names.
  auto single = Publishers(ScenarioIdentities(s));
  pubs.erase(t::kCommand);
  single.erase(t::kCommand);
  for (auto* p : {&pubs, &single}) {
    for (auto& [topic, partitions] : *p) {
      for (auto& [partition, names] : partitions) {
        Set roles;
        for (const std::string& n : names) roles.insert(n.starts_with("agent-") ? "agent" : n);
        names = roles;
      }
    }
  }
  EXPECT_EQ(pubs, single) << "grouping changes only who commands which robot";
}

TEST(AccessPolicy, DriversRecorderAndViewPublishNoControlTopic) {
  for (const ProcessIdentity& id : ScenarioIdentities(Experiment2())) {
    if (id.role != Role::kDriver && id.role != Role::kRecorder && id.role != Role::kViewer)
      continue;
    for (const security::TopicGrant& g : GrantsFor(id).publish) {
      for (const std::string& topic : g.topics) {
        EXPECT_TRUE(topic == t::kReady || topic == kEstopTopic) << id.name << ": " << topic;
      }
    }
  }
}

TEST(AccessPolicy, SubjectsNameProcessAndScenario) {
  const Scenario s = Experiment2();
  std::set<std::string> names;
  for (const ProcessIdentity& id : ScenarioIdentities(s)) {
    EXPECT_EQ(Subject(id, s.name), "CN=" + id.name + ",O=" + s.name);
    EXPECT_TRUE(names.insert(id.name).second) << "duplicate " << id.name;
  }
  EXPECT_TRUE(names.count("agent-1") && names.count("driver-4") && names.count("coordinator"));
}

/// A keystore with every identity of experiment 2, one agent per robot and (agent-1-3) three
/// robots per agent, made once for the DDS tests.
const security::Keystore& Keys() {
  static const security::Keystore store = [] {
    security::Keystore s(testing::TestDir("access_policy_keys"));
    security::InitKeystore(s, "test", 10);
    IssueScenarioKeys(s, Experiment2(), security::DataProtection::kEncrypt, 5);
    IssueScenarioKeys(s, Experiment2(), security::DataProtection::kEncrypt, 5, 3);
    return s;
  }();
  return store;
}

dds::Qos InPartition(const std::string& partition) {
  return t::CommandQos(t::kTickWriterDepth).partition({partition});
}

// One secured identity per process: Cyclone 0.10 checks every participant of a domain in a
// process against the first one's permissions (measured: agent 2's participant created after
// simworld's could not create its own writer). ctest runs each TEST in its own process; the
// exchange between identities is tested with real processes (tests/integration).
TEST(AccessPolicySecured, AgentMayPublishOnlyInItsOwnRobotsPartition) {
  dds::Participant agent(60, std::nullopt, WithSecurity({}, Keys().files("agent-2")));
  dds::Topic<swarm_msg_Command> topic(agent, t::kCommand, &swarm_msg_Command_desc,
                                      t::CommandQos(1));
  EXPECT_THROW(dds::Writer<swarm_msg_Command>(topic, InPartition(t::CommandPartition(1))),
               dds::Error);
  EXPECT_THROW(dds::Writer<swarm_msg_Command>(topic, t::CommandQos(16)), dds::Error)
      << "the default partition is not agent 2's either";
  EXPECT_THROW(dds::Writer<swarm_msg_Command>(
                   topic, t::CommandQos(16).partition({t::CommandPartition(2), "robot-1"})),
               dds::Error);
  EXPECT_NO_THROW(dds::Writer<swarm_msg_Command>(topic, InPartition(t::CommandPartition(2))));
  EXPECT_THROW(dds::Reader<swarm_msg_Command>(topic, InPartition(t::CommandPartition(2))),
               dds::Error)
      << "an agent does not read commands";
}

TEST(AccessPolicySecured, AnAgentOfSeveralRobotsMayPublishInEachOfTheirPartitionsOnly) {
  dds::Participant agent(62, std::nullopt, WithSecurity({}, Keys().files("agent-1-3")));
  dds::Topic<swarm_msg_Command> topic(agent, t::kCommand, &swarm_msg_Command_desc,
                                      t::CommandQos(1));
  for (int id : {1, 2, 3}) {
    EXPECT_NO_THROW(dds::Writer<swarm_msg_Command>(topic, InPartition(t::CommandPartition(id))))
        << "robot " << id;
  }
  EXPECT_THROW(dds::Writer<swarm_msg_Command>(topic, InPartition(t::CommandPartition(4))),
               dds::Error);
  EXPECT_THROW(dds::Writer<swarm_msg_Command>(topic, t::CommandQos(16)), dds::Error)
      << "nor the default partition";
}

TEST(AccessPolicySecured, ReadOnlyRolesCannotCreateControlWriters) {
  dds::Participant recorder(61, std::nullopt, WithSecurity({}, Keys().files("recorder")));
  dds::Topic<swarm_msg_PoseFrame> pose(recorder, t::kPose, &swarm_msg_PoseFrame_desc,
                                       t::PoseQos(1));
  EXPECT_THROW(dds::Writer<swarm_msg_PoseFrame>(pose, t::PoseQos(16)), dds::Error);
  dds::Topic<swarm_msg_RunControl> rc(recorder, t::kRunControl, &swarm_msg_RunControl_desc,
                                      t::LatchedQos());
  EXPECT_THROW(dds::Writer<swarm_msg_RunControl>(rc, t::LatchedQos()), dds::Error);
  EXPECT_NO_THROW(dds::Reader<swarm_msg_PoseFrame>(pose, t::PoseQos(256)));
}

}  // namespace
}  // namespace swarm::runtime
