// What every runtime program does with its command line, as a user meets it: --help, an
// unknown flag, a scenario file that is not there, and one with common saturation and the guard.

#include <gtest/gtest.h>
#include <signal.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "support/child.hpp"
#include "support/process.hpp"

namespace swarm {
namespace {

using testing::Program;
using testing::RunCommand;
using namespace std::chrono_literals;

struct ProgramCase {
  std::string name;
  std::string required_args;  ///< What the program needs besides --scenario.
  friend void PrintTo(const ProgramCase& c, std::ostream* os) { *os << c.name; }
};

class RuntimeProgram : public ::testing::TestWithParam<ProgramCase> {};

TEST_P(RuntimeProgram, HelpExitsZero) {
  const auto r = RunCommand(Program(GetParam().name) + " --help");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("--domain"), std::string::npos) << r.output;
}

TEST_P(RuntimeProgram, UnknownFlagIsBadInput) {
  const auto r = RunCommand(Program(GetParam().name) + " --no-such-flag");
  EXPECT_EQ(r.exit_code, 2) << r.output;
}

TEST_P(RuntimeProgram, MissingScenarioFileExitsTwoNamingIt) {
  const std::string missing = "/nonexistent/no_such_scenario.yaml";
  const auto r = RunCommand(Program(GetParam().name) + " " + GetParam().required_args +
                            " --domain 230 --scenario " + missing);
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find(missing), std::string::npos) << r.output;
}

// A scenario with common saturation and the guard runs in every process (Connectivity(k)
// carries the step factor): past the scenario, the program runs until it is stopped, and a
// SIGTERM ends it with 0 (a refused scenario would have ended it with 2 first).
TEST_P(RuntimeProgram, CommonSaturationAndGuardAreAccepted) {
  const auto dir = testing::TestDir("programs_test_step_" + GetParam().name.substr(6));
  const auto file = dir / "crossing.yaml";
  {
    std::ifstream in(std::string(SWARM_SOURCE_DIR) + "/scenarios/crossing.yaml");
    std::ofstream out(file);
    out << in.rdbuf() << "guard: {margin: 0.01}\n";
  }
  std::string text = testing::ReadText(file);
  const std::string limits = "limits: {v_max: 0.5}";
  ASSERT_NE(text.find(limits), std::string::npos);
  text.replace(text.find(limits), limits.size(), "limits: {v_max: 0.5, saturation: common}");
  std::ofstream(file) << text;

  std::vector<std::string> argv{Program(GetParam().name), "--domain", "230", "--scenario",
                                file.string()};
  std::istringstream extra(GetParam().required_args);
  for (std::string word; extra >> word;) argv.push_back(word);
  const auto log = dir / "program.log";
  testing::Child child(GetParam().name, argv, log);
  ASSERT_TRUE(testing::WaitForText(log, "scenario 'crossing': ", 10s)) << testing::ReadText(log);
  child.Signal(SIGTERM);
  EXPECT_EQ(testing::WaitExit(child, 10s), std::optional<int>(0)) << testing::ReadText(log);
  std::filesystem::remove_all(dir);
}

INSTANTIATE_TEST_SUITE_P(
    Processes, RuntimeProgram,
    ::testing::Values(ProgramCase{"swarm-simworld", ""}, ProgramCase{"swarm-coordinator", ""},
                      ProgramCase{"swarm-agent", "--id 1"},
                      ProgramCase{"swarm-recorder", "--out /tmp/swarm_programs_test_unused"},
                      ProgramCase{"swarm-view", "--port 0"}),
    [](const auto& info) {
      std::string n = info.param.name.substr(6);  // drop "swarm-"
      return n;
    });

TEST(SwarmView, BadBindAddressIsBadInput) {
  const auto r = RunCommand(Program("swarm") + " view --bind not-an-address --port 0 --domain 230");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("not-an-address"), std::string::npos) << r.output;
}

TEST(EStopCommand, NoReaderExitsOneAndSaysNothingWasStopped) {
  const auto r = RunCommand(Program("swarm") + " estop --domain 80 --timeout 0.5");
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("no reader of swarm/estop on domain 80 within 0.5 s"), std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("nothing was stopped"), std::string::npos) << r.output;
}

TEST(EStopCommand, BadRobotsExitTwoNamingThem) {
  const auto r = RunCommand(Program("swarm") + " estop --domain 80 --robots 1,x");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("--robots: robot ids '1,x': 'x' is neither an id"), std::string::npos)
      << r.output;
}

}  // namespace
}  // namespace swarm
