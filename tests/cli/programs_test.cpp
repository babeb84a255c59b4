// What every runtime program does with its command line, as a user meets it: --help, an
// unknown flag, and a scenario file that is not there.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "support/process.hpp"

namespace swarm {
namespace {

using testing::Program;
using testing::RunCommand;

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

// Until Connectivity(k) carries the step factor, a scenario that needs one is refused rather
// than run as if it did not (docs/controllers.md, "Saturation and the guard").
TEST_P(RuntimeProgram, CommonSaturationOrGuardIsRefused) {
  const std::filesystem::path file = std::filesystem::temp_directory_path() /
                                     ("swarm_programs_test_guard_" + GetParam().name + ".yaml");
  {
    std::ifstream in(std::string(SWARM_SOURCE_DIR) + "/scenarios/crossing.yaml");
    std::ofstream out(file);
    out << in.rdbuf() << "guard: {}\n";
  }
  const auto r = RunCommand(Program(GetParam().name) + " " + GetParam().required_args +
                            " --domain 230 --scenario " + file.string());
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("swarm sim"), std::string::npos) << r.output;
  std::filesystem::remove(file);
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

}  // namespace
}  // namespace swarm
