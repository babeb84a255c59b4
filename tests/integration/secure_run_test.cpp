// `swarm run --secure` (issue 11): a fresh keystore in the run's out directory, each process
// joined with its own identity from it, and a lockstep experiment 2 (shortened) writes swarm
// sim's log.csv byte for byte, with one agent per robot or agents of several robots; --secure
// with --keys is refused, and so is a keystore without the identities of the run's agents. DDS
// domains 20-22.
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <string>
#include <vector>

#include "support/child.hpp"
#include "support/process.hpp"

namespace swarm {
namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;
using testing::Program;
using testing::ReadText;

constexpr int kDomain = 20;

mode_t Mode(const fs::path& p) {
  struct stat st {};
  EXPECT_EQ(::stat(p.c_str(), &st), 0) << p;
  return st.st_mode & 0777;
}

/// `swarm run --secure` of experiment 2 (5 s, lockstep) with `robots_per_agent`: every process
/// joined as itself (`processes`: some of their names), and log.csv is swarm sim's byte for byte.
void ExpectSecuredLockstepEqualsSwarmSim(const std::string& name, int domain, int robots_per_agent,
                                         const std::vector<std::string>& processes) {
  const fs::path dir = testing::TestDir(name);
  const fs::path scenario = testing::ShortScenario(dir, "experiment2", 5.0);
  const fs::path out = dir / "out";
  testing::Child run(
      "swarm run --secure",
      {Program("swarm"), "run", scenario.string(), "--out", out.string(), "--lockstep", "--domain",
       std::to_string(domain), "--secure", "--robots-per-agent", std::to_string(robots_per_agent)},
      dir / "run.log");
  ASSERT_EQ(testing::WaitExit(run, 240s), 0) << ReadText(dir / "run.log");
  const std::string said = ReadText(dir / "run.log");
  EXPECT_NE(said.find("swarm run: secured (topic data encrypted) with a fresh keystore in " +
                      (out / "keys").string()),
            std::string::npos)
      << said;
  EXPECT_EQ(Mode(out / "keys" / "identity_ca.key"), 0600u);
  EXPECT_EQ(Mode(out / "keys" / "identities" / processes.back() / "key.pem"), 0600u);
  for (const std::string& process : processes) {
    const std::string log = ReadText(out / "processes" / (process + ".log"));
    EXPECT_NE(log.find("domain " + std::to_string(domain) + ": secured as CN=" + process +
                       ",O=experiment2 (topic data ENCRYPT), keystore " + (out / "keys").string()),
              std::string::npos)
        << process << ":\n"
        << log.substr(0, 400);
  }
  const auto sim = testing::RunCommand(Program("swarm") + " sim " + scenario.string() + " --out " +
                                       (dir / "sim").string());
  ASSERT_EQ(sim.exit_code, 0) << sim.output;
  const std::string reference = ReadText(dir / "sim" / "log.csv");
  EXPECT_GT(std::count(reference.begin(), reference.end(), '\n'), 500);  // 501 ticks + header
  EXPECT_TRUE(reference == ReadText(out / "log.csv"))
      << "the secured lockstep run's log.csv differs from swarm sim's";
  fs::remove_all(dir);
}

TEST(SecureRunFlag, FreshKeystoreInTheOutDirAndLockstepEqualsSwarmSim) {
  ExpectSecuredLockstepEqualsSwarmSim(
      "secure_run_flag", kDomain, 1, {"simworld", "coordinator", "agent-1", "recorder", "agent-4"});
}

// Agents of several robots each (agent-1-3 commands robots 1 to 3 only, agent-4 robot 4).
TEST(SecureRunFlag, AgentsOfSeveralRobotsJoinWithTheirOwnIdentities) {
  ExpectSecuredLockstepEqualsSwarmSim(
      "secure_run_grouped", kDomain + 1, 3,
      {"simworld", "coordinator", "recorder", "agent-4", "agent-1-3"});
}

// A keystore issued for one agent per robot has no identity for an agent of several: refused
// before anything starts, saying how to issue one.
TEST(SecureRunFlag, KeysWithoutTheGroupedAgentsIdentitiesAreRefused) {
  const fs::path dir = testing::TestDir("secure_run_keys_grouping");
  const std::string exp2 = std::string(SWARM_SOURCE_DIR) + "/scenarios/experiment2.yaml";
  ASSERT_EQ(
      testing::RunCommand(Program("swarm") + " keys init " + (dir / "keys").string()).exit_code, 0);
  ASSERT_EQ(testing::RunCommand(Program("swarm") + " keys issue " + (dir / "keys").string() +
                                " --scenario " + exp2)
                .exit_code,
            0);
  const auto r = testing::RunCommand(
      Program("swarm") + " run " + exp2 + " --out " + (dir / "out").string() + " --keys " +
      (dir / "keys").string() + " --robots-per-agent 2 --domain " + std::to_string(kDomain + 2));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("has no identity 'agent-1-2' (issue one for this run: swarm keys issue"),
            std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("--robots-per-agent 2)"), std::string::npos) << r.output;
  EXPECT_EQ(r.output.find("started"), std::string::npos) << "nothing may start";
  fs::remove_all(dir);
}

TEST(SecureRunFlag, SecureWithKeysIsRefused) {
  const fs::path dir = testing::TestDir("secure_run_flag_bad");
  const auto r = testing::RunCommand(Program("swarm") + " run " + std::string(SWARM_SOURCE_DIR) +
                                     "/scenarios/experiment2.yaml --out " + (dir / "out").string() +
                                     " --secure --keys " + dir.string());
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find(" excludes --"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir / "out"));
  fs::remove_all(dir);
}

}  // namespace
}  // namespace swarm
