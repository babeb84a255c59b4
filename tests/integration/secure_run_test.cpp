// `swarm run --secure` (issue 11): a fresh keystore in the run's out directory, each process
// joined with its own identity from it, and a lockstep experiment 2 (shortened) writes swarm
// sim's log.csv byte for byte; --secure with --keys is refused. DDS domain 20.
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <string>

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

TEST(SecureRunFlag, FreshKeystoreInTheOutDirAndLockstepEqualsSwarmSim) {
  const fs::path dir = testing::TestDir("secure_run_flag");
  const fs::path scenario = testing::ShortScenario(dir, "experiment2", 5.0);
  const fs::path out = dir / "out";
  testing::Child run("swarm run --secure",
                     {Program("swarm"), "run", scenario.string(), "--out", out.string(),
                      "--lockstep", "--domain", std::to_string(kDomain), "--secure"},
                     dir / "run.log");
  ASSERT_EQ(testing::WaitExit(run, 240s), 0) << ReadText(dir / "run.log");
  const std::string said = ReadText(dir / "run.log");
  EXPECT_NE(said.find("swarm run: secured (topic data encrypted) with a fresh keystore in " +
                      (out / "keys").string()),
            std::string::npos)
      << said;
  EXPECT_EQ(Mode(out / "keys" / "identity_ca.key"), 0600u);
  EXPECT_EQ(Mode(out / "keys" / "identities" / "agent-3" / "key.pem"), 0600u);
  for (const char* process : {"simworld", "coordinator", "agent-1", "agent-4", "recorder"}) {
    const std::string log = ReadText(out / "processes" / (std::string(process) + ".log"));
    EXPECT_NE(log.find("domain " + std::to_string(kDomain) + ": secured as CN=" + process +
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
