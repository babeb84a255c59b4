// A secured domain (DDS Security, issue 11): `swarm run --keys` of experiment 2 in lockstep, every
// process with its own identity from `swarm keys`, writes swarm sim's log.csv byte for byte, while
// an unsecured participant on the same domain receives no pose frame and nothing it writes
// (commands for robot 1, a connectivity sample of strength 1000 with beta = 0, run control
// "finished") reaches the run; an agent for robot 1 started with agent 2's identity cannot
// publish in robot 1's partition (a lie in the payload: secure_attack_test.cpp); the
// operator's `swarm set --keys` is accepted and an unsecured one is answered by nobody. A process
// whose keystore lacks its identity, or holds another identity's permissions, refuses to start
// naming the file. DDS domain 86.
#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>
#include <vector>

#include "support/child.hpp"
#include "support/files.hpp"
#include "support/process.hpp"
#include "support/secure_keys.hpp"
#include "swarm/runtime/bus.hpp"
#include "swarm/runtime/topics.hpp"

namespace swarm {
namespace {

namespace fs = std::filesystem;
namespace t = runtime::topics;
using namespace std::chrono_literals;
using testing::Program;

constexpr int kDomain = 86;

/// A keystore for experiment 2 in `dir`/keys.
fs::path Keys(const fs::path& dir) {
  return testing::ScenarioKeys(dir, std::string(SWARM_SOURCE_DIR) + "/scenarios/experiment2.yaml");
}

fs::path TestDir(const std::string& name) {
  const fs::path dir =
      fs::temp_directory_path() / ("swarm_secure_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

TEST(SecureRun, LockstepEqualsSwarmSimAndAnUnsecuredParticipantGetsNothingInOrOut) {
  const fs::path dir = TestDir("run");
  const fs::path keys = Keys(dir);
  const std::string scenario = std::string(SWARM_SOURCE_DIR) + "/scenarios/experiment2.yaml";
  const fs::path out = dir / "out";

  // The outsider: a plain participant on the run's domain.
  runtime::Bus outsider(kDomain, "outsider");
  dds::Reader<swarm_msg_PoseFrame> poses(outsider.pose(), t::PoseQos(t::kTickWriterDepth));
  dds::Writer<swarm_msg_Command> commands(outsider.command(), t::CommandWriterQos(1));
  dds::Qos strong = t::ConnectivityQos(t::kTickWriterDepth);
  strong.ownership_strength(1000);
  dds::Writer<swarm_msg_Connectivity> connectivity(outsider.connectivity(), strong);
  dds::Writer<swarm_msg_RunControl> run_control(outsider.run_control(), t::LatchedQos());

  testing::Child run("swarm run",
                     {Program("swarm"), "run", scenario, "--out", out.string(), "--lockstep",
                      "--domain", std::to_string(kDomain), "--keys", keys.string()},
                     dir / "run.log");
  // The operator's update, secured: accepted (kf as it is, so the log stays swarm sim's); the
  // same request unsecured: nobody answers it.
  const std::vector<std::string> set = {Program("swarm"),        "set",       "--domain",
                                        std::to_string(kDomain), "--at-tick", "3000"};
  std::vector<std::string> secured = set, plain = set;
  secured.insert(secured.end(), {"--keys", keys.string(), "--timeout", "60", "gains", "kf=1.0"});
  plain.insert(plain.end(), {"--timeout", "3", "gains", "kf=3.0"});
  testing::Child set_secured("swarm set --keys", secured, dir / "set-secured.log");
  // An insider: an agent for robot 1 with agent 2's identity. Its permissions do not let it
  // publish where robot 1's commands travel, so it cannot even create its writer.
  testing::Child insider("insider",
                         {Program("swarm-agent"), "--id", "1", "--domain", std::to_string(kDomain),
                          "--lockstep", "--keys", keys.string(), "--identity", "agent-2"},
                         dir / "insider.log");
  testing::Child set_plain("swarm set", plain, dir / "set-plain.log");
  std::size_t frames_seen = 0;
  std::uint64_t tick = 0;
  while (testing::Running(run)) {
    frames_seen += poses.take([](const swarm_msg_PoseFrame&, const dds_sample_info_t&) {});
    swarm_msg_Command c{1, tick, 5.0, 5.0, 5.0, 5.0};
    commands.write(c);
    swarm_msg_Connectivity k{};
    k.tick = tick;
    k.connected = true;
    k.beta = 0.0;
    connectivity.write(k);
    run_control.write(swarm_msg_RunControl{tick, 1});
    ++tick;
    std::this_thread::sleep_for(5ms);
  }
  ASSERT_EQ(testing::WaitExit(run, 10s), 0) << testing::ReadText(dir / "run.log");
  EXPECT_GT(tick, 10u) << "the outsider wrote while the run went";
  EXPECT_EQ(frames_seen, 0u) << "an unsecured participant received pose frames";
  EXPECT_EQ(testing::WaitExit(insider, 60s), 1) << testing::ReadText(dir / "insider.log");
  EXPECT_NE(testing::ReadText(dir / "insider.log").find("Not Allowed By Security"),
            std::string::npos)
      << testing::ReadText(dir / "insider.log");
  EXPECT_EQ(testing::WaitExit(set_secured, 60s), 0) << testing::ReadText(dir / "set-secured.log");
  EXPECT_EQ(testing::WaitExit(set_plain, 60s), 1) << testing::ReadText(dir / "set-plain.log");

  for (const char* process : {"simworld", "coordinator", "agent-1", "recorder"}) {
    const std::string log = testing::ReadText(out / "processes" / (std::string(process) + ".log"));
    EXPECT_NE(log.find("domain " + std::to_string(kDomain) + ": secured as CN=" + process +
                       ",O=experiment2 (topic data ENCRYPT)"),
              std::string::npos)
        << process << ":\n"
        << log.substr(0, 400);
  }
  const auto summary = nlohmann::json::parse(testing::ReadText(out / "summary.json"));
  EXPECT_EQ(summary["ticks"], 4001) << "a forged 'finished' would have cut the run";
  ASSERT_EQ(summary["updates"].size(), 1u) << "the secured update only";
  EXPECT_EQ(summary["updates"][0]["tick"], 3000);
  EXPECT_EQ(summary["collisions"], 0);
  EXPECT_EQ(summary["disconnected_ticks"], 0);
  const auto sim = testing::RunCommand(Program("swarm") + " sim " + scenario + " --out " +
                                       (dir / "sim").string());
  ASSERT_EQ(sim.exit_code, 0) << sim.output;
  EXPECT_TRUE(testing::ReadText(dir / "sim" / "log.csv") == testing::ReadText(out / "log.csv"))
      << "the secured lockstep run's log.csv differs from swarm sim's: a forged sample got in";
  fs::remove_all(dir);
}

TEST(SecureRun, AProcessWithoutItsFilesOrWithAnotherIdentitysPermissionsRefusesToStart) {
  const fs::path dir = TestDir("refuse");
  const fs::path keys = Keys(dir);
  const std::string scenario = std::string(SWARM_SOURCE_DIR) + "/scenarios/experiment2.yaml";
  const auto coordinator = [&](const std::string& identity) {
    return testing::RunCommand(Program("swarm-coordinator") + " --scenario " + scenario +
                               " --domain " + std::to_string(kDomain) + " --keys " + keys.string() +
                               " --identity " + identity);
  };
  const auto none = coordinator("agent-9");
  EXPECT_EQ(none.exit_code, 2) << none.output;
  EXPECT_NE(none.output.find("cannot join the secured domain: "), std::string::npos) << none.output;
  EXPECT_NE(none.output.find((keys / "identities" / "agent-9").string()), std::string::npos)
      << none.output;

  // The coordinator's certificate with agent 1's (validly signed) permissions.
  fs::copy_file(keys / "identities" / "agent-1" / "permissions.p7s",
                keys / "identities" / "coordinator" / "permissions.p7s",
                fs::copy_options::overwrite_existing);
  const auto swapped = coordinator("coordinator");
  EXPECT_EQ(swapped.exit_code, 2) << swapped.output;
  EXPECT_NE(swapped.output.find("CN=agent-1"), std::string::npos) << swapped.output;

  // The operator's commands check the operator identity the same way.
  fs::remove_all(keys / "identities" / "estop");
  const auto estop = testing::RunCommand(Program("swarm") + " estop --domain " +
                                         std::to_string(kDomain) + " --keys " + keys.string());
  EXPECT_EQ(estop.exit_code, 2) << estop.output;
  EXPECT_NE(estop.output.find("swarm: cannot join the secured domain: "), std::string::npos)
      << estop.output;

  const auto half = testing::RunCommand(Program("swarm-coordinator") + " --scenario " + scenario +
                                        " --keys " + keys.string());
  EXPECT_EQ(half.exit_code, 2) << "--keys needs --identity: " << half.output;
  fs::remove_all(dir);
}

}  // namespace
}  // namespace swarm
