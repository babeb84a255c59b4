#pragma once
// A keystore for a secured run made the way an operator makes one: `swarm keys init DIR` and
// `swarm keys issue DIR --scenario FILE` (identities for every process of the scenario).

#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "support/process.hpp"

namespace swarm::testing {

/// `dir`/keys with the CAs and every identity of `scenario` (a scenario file).
inline std::filesystem::path ScenarioKeys(const std::filesystem::path& dir,
                                          const std::string& scenario,
                                          const std::string& name = "keys") {
  const std::filesystem::path keys = dir / name;
  const auto init = RunCommand(Program("swarm") + " keys init " + keys.string());
  EXPECT_EQ(init.exit_code, 0) << init.output;
  const auto issue =
      RunCommand(Program("swarm") + " keys issue " + keys.string() + " --scenario " + scenario);
  EXPECT_EQ(issue.exit_code, 0) << issue.output;
  return keys;
}

}  // namespace swarm::testing
