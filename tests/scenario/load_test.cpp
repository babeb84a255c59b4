#include "swarm/scenario/load.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <string>

#include "swarm/core/schedule.hpp"

namespace swarm {
namespace {

// Line numbers below refer to this text (line 1 is "name: ...").
const std::string kFixture = R"(name: experiment2
model: unicycle
controller: bounded
parameters:
  kc: 1.0
  kf: 1.0
  ka: 1.0
  alpha: 0.0
  alpha_bar: 1.0
  rho1: 0.7
  rho2: 2.3
  R: 1.0
  r: 0.45
  ktheta: 5.0
  kp: 2.0
limits:
  v_max: 0.5
  omega_max: 4.0
  dead_zone_v: 0.01
  dead_zone_omega: 0.05
rate: 100
integration_step: 0.001
duration: 60
robots:
  - id: 1
    start: [0.0, 0.0, 0.0]
    goal: [1.0, 1.0]
  - id: 4
    start: [1.2, 0.0, 1.5708]
    motion: {v: 0.3, omega: 0.25}
  - id: 7
    start: [0.0, 1.2, -0.5]
)";

const char* kSource = "fixture.yaml";

/// kFixture with exactly one occurrence of `from` replaced by `to`.
std::string With(const std::string& from, const std::string& to,
                 const std::string& base = kFixture) {
  const auto pos = base.find(from);
  EXPECT_NE(pos, std::string::npos) << "fixture lacks: " << from;
  if (pos == std::string::npos) return base;
  EXPECT_EQ(base.find(from, pos + 1), std::string::npos) << "fixture has twice: " << from;
  std::string out = base;
  out.replace(pos, from.size(), to);
  return out;
}

ScenarioError Catch(const std::string& yaml) {
  try {
    LoadScenarioText(yaml, kSource);
  } catch (const ScenarioError& e) {
    return e;
  } catch (const std::exception& e) {
    ADD_FAILURE() << "threw a non-ScenarioError: " << e.what();
    return ScenarioError("", "", "", "");
  }
  ADD_FAILURE() << "no ScenarioError for:\n" << yaml;
  return ScenarioError("", "", "", "");
}

/// Expects a ScenarioError naming the fixture file, `field` and `value` (line 0: any line).
void ExpectErrorImpl(const std::string& yaml, const std::string& field, const std::string& value,
                     int line) {
  const ScenarioError e = Catch(yaml);
  const std::string what = e.what();
  EXPECT_EQ(e.file(), kSource) << what;
  EXPECT_EQ(e.field(), field) << what;
  EXPECT_EQ(e.value(), value) << what;
  EXPECT_NE(what.find(kSource), std::string::npos) << what;
  EXPECT_NE(what.find(field), std::string::npos) << what;
  EXPECT_NE(what.find(value), std::string::npos) << what;
  EXPECT_FALSE(e.problem().empty()) << what;
  if (line > 0) {
    EXPECT_EQ(e.line(), line) << what;
    EXPECT_EQ(what.rfind(std::string(kSource) + ":" + std::to_string(line) + ":", 0), 0u) << what;
  }
}

#define EXPECT_SCENARIO_ERROR(yaml, field, value, line) \
  do {                                                  \
    SCOPED_TRACE(field);                                \
    ExpectErrorImpl((yaml), (field), (value), (line));  \
  } while (0)

// ---------------------------------------------------------------------------------------------
// Valid input

TEST(LoadScenario, FixtureRoundTripsEveryField) {
  const Scenario s = LoadScenarioText(kFixture, kSource);
  EXPECT_EQ(s.name, "experiment2");
  EXPECT_EQ(s.model, RobotModel::kUnicycle);
  EXPECT_EQ(s.controller.law, ConnectivityLaw::kBounded);
  EXPECT_DOUBLE_EQ(s.controller.gains.kc, 1.0);
  EXPECT_DOUBLE_EQ(s.controller.gains.kf, 1.0);
  EXPECT_DOUBLE_EQ(s.controller.gains.ka, 1.0);
  EXPECT_DOUBLE_EQ(s.controller.connectivity.alpha, 0.0);
  EXPECT_DOUBLE_EQ(s.controller.connectivity.alpha_bar, 1.0);
  EXPECT_DOUBLE_EQ(s.controller.bump.rho1_m, 0.7);
  EXPECT_DOUBLE_EQ(s.controller.bump.rho2_m, 2.3);
  EXPECT_DOUBLE_EQ(s.controller.avoidance.R_m, 1.0);
  EXPECT_DOUBLE_EQ(s.controller.avoidance.r_m, 0.45);
  EXPECT_DOUBLE_EQ(s.unicycle.ktheta, 5.0);
  EXPECT_DOUBLE_EQ(s.unicycle.kp, 2.0);
  EXPECT_DOUBLE_EQ(s.limits.v_max_mps, 0.5);
  EXPECT_DOUBLE_EQ(s.limits.omega_max_radps, 4.0);
  EXPECT_DOUBLE_EQ(s.limits.dead_zone_v_mps, 0.01);
  EXPECT_DOUBLE_EQ(s.limits.dead_zone_omega_radps, 0.05);
  EXPECT_DOUBLE_EQ(s.tick_rate_hz, 100.0);
  EXPECT_DOUBLE_EQ(s.integration_step_s, 0.001);
  EXPECT_EQ(s.SubstepsPerTick(), 10);
  EXPECT_DOUBLE_EQ(s.duration_s, 60.0);
  EXPECT_EQ(s.TickCount(), 6000);

  ASSERT_EQ(s.robots.size(), 3u);
  EXPECT_EQ(s.robots[0].id, 1);
  EXPECT_DOUBLE_EQ(s.robots[0].start.x_m, 0.0);
  EXPECT_DOUBLE_EQ(s.robots[0].start.y_m, 0.0);
  EXPECT_DOUBLE_EQ(s.robots[0].start.theta_rad, 0.0);
  ASSERT_TRUE(s.robots[0].goal_m.has_value());
  EXPECT_DOUBLE_EQ(s.robots[0].goal_m->x(), 1.0);
  EXPECT_DOUBLE_EQ(s.robots[0].goal_m->y(), 1.0);
  EXPECT_FALSE(s.robots[0].script.has_value());

  EXPECT_EQ(s.robots[1].id, 4);
  EXPECT_DOUBLE_EQ(s.robots[1].start.x_m, 1.2);
  EXPECT_DOUBLE_EQ(s.robots[1].start.y_m, 0.0);
  EXPECT_DOUBLE_EQ(s.robots[1].start.theta_rad, 1.5708);
  EXPECT_FALSE(s.robots[1].goal_m.has_value());
  ASSERT_TRUE(s.robots[1].script.has_value());
  EXPECT_DOUBLE_EQ(s.robots[1].script->v_mps, 0.3);
  EXPECT_DOUBLE_EQ(s.robots[1].script->omega_radps, 0.25);

  EXPECT_EQ(s.robots[2].id, 7);
  EXPECT_DOUBLE_EQ(s.robots[2].start.theta_rad, -0.5);
  EXPECT_FALSE(s.robots[2].goal_m.has_value());
  EXPECT_FALSE(s.robots[2].script.has_value());
  EXPECT_EQ(s.IndexOf(7), 2);
}

TEST(LoadScenario, OptionalFieldsTakeTheirDefaults) {
  const std::string yaml = R"(name: minimal
model: single_integrator
controller: lambda2_max
parameters: {kc: 1, kf: 0, ka: 0.1, alpha: 0, alpha_bar: 20, rho1: 0.7, rho2: 2.3, R: 0.7, r: 0.4}
duration: 10
robots:
  - {id: 0, start: [0, 0, 0]}
  - {id: 12, start: [1, 0, 0], motion: {v: 0, omega: 0}}
)";
  const Scenario s = LoadScenarioText(yaml, kSource);
  EXPECT_EQ(s.model, RobotModel::kSingleIntegrator);
  EXPECT_EQ(s.controller.law, ConnectivityLaw::kLambda2Max);
  EXPECT_EQ(s.unicycle.kp, UnicycleGains{}.kp);
  EXPECT_EQ(s.unicycle.ktheta, UnicycleGains{}.ktheta);
  EXPECT_TRUE(std::isinf(s.limits.v_max_mps));
  EXPECT_TRUE(std::isinf(s.limits.omega_max_radps));
  EXPECT_EQ(s.limits.dead_zone_v_mps, 0.0);
  EXPECT_EQ(s.limits.dead_zone_omega_radps, 0.0);
  EXPECT_EQ(s.saturation, SaturationMode::kPerRobot);
  EXPECT_FALSE(s.guard.enabled);
  EXPECT_DOUBLE_EQ(s.tick_rate_hz, 100.0);
  EXPECT_DOUBLE_EQ(s.integration_step_s, 0.01);
  EXPECT_EQ(s.SubstepsPerTick(), 1);
  EXPECT_EQ(s.TickCount(), 1000);
  ASSERT_EQ(s.robots.size(), 2u);
  EXPECT_EQ(s.robots[1].id, 12);
  ASSERT_TRUE(s.robots[1].script.has_value());
  EXPECT_EQ(s.robots[1].script->v_mps, 0.0);
}

TEST(LoadScenario, SaturationAndGuard) {
  Scenario s = LoadScenarioText(With("  dead_zone_omega: 0.05\n",
                                     "  dead_zone_omega: 0.05\n  saturation: common\n"
                                     "guard: {margin: 0.25, descent: true}\n"),
                                kSource);
  EXPECT_EQ(s.saturation, SaturationMode::kCommon);
  EXPECT_TRUE(s.guard.enabled);
  EXPECT_DOUBLE_EQ(s.guard.margin, 0.25);
  EXPECT_TRUE(s.guard.descent);
  s = LoadScenarioText(
      With("  v_max: 0.5\n", "  v_max: 0.5\n  saturation: per_robot\n") + "guard: {}\n", kSource);
  EXPECT_EQ(s.saturation, SaturationMode::kPerRobot);
  EXPECT_TRUE(s.guard.enabled) << "an empty guard map turns it on with its defaults";
  EXPECT_EQ(s.guard.margin, 0.0);
  EXPECT_FALSE(s.guard.descent);
}

TEST(LoadScenario, BadSaturationAndGuardValues) {
  const std::string limits = "  dead_zone_omega: 0.05\n";
  EXPECT_EQ(std::string(Catch(With(limits, limits + "  saturation: shared\n")).what()),
            "fixture.yaml:21:15: limits.saturation = shared: must be one of per_robot, common");
  EXPECT_SCENARIO_ERROR(With(limits, limits + "  saturation: 1\n"), "limits.saturation", "1", 21);
  const std::string rate = "rate: 100\n";
  const auto guard = [&](const std::string& text) { return With(rate, text + "\n" + rate); };
  EXPECT_EQ(std::string(Catch(guard("guard: {margin: 1.0}")).what()),
            "fixture.yaml:21:17: guard.margin = 1.0: alpha (0.0) + margin must be smaller than "
            "alpha_bar (1.0)");
  EXPECT_SCENARIO_ERROR(guard("guard: {margin: -0.1}"), "guard.margin", "-0.1", 21);
  EXPECT_SCENARIO_ERROR(guard("guard: {margin: .nan}"), "guard.margin", ".nan", 21);
  EXPECT_SCENARIO_ERROR(guard("guard: {margin: \"0.1\"}"), "guard.margin", "0.1", 21);
  EXPECT_SCENARIO_ERROR(guard("guard: {descent: yes please}"), "guard.descent", "yes please", 21);
  EXPECT_SCENARIO_ERROR(guard("guard: {margn: 0.1}"), "guard.margn", "0.1", 21);
  EXPECT_SCENARIO_ERROR(guard("guard: on"), "guard", "on", 21);
  EXPECT_SCENARIO_ERROR(guard("guard:"), "guard", "null", 21);
  EXPECT_SCENARIO_ERROR(guard("guard: {margin: 0.1}\nguard: {}"), "guard", "{}", 22);
  // The floor is alpha + margin.
  EXPECT_SCENARIO_ERROR(With("  alpha: 0.0", "  alpha: 0.5", guard("guard: {margin: 0.5}")),
                        "guard.margin", "0.5", 21);
  EXPECT_NO_THROW(LoadScenarioText(
      With("  alpha: 0.0", "  alpha: 0.5", guard("guard: {margin: 0.4}")), kSource));
}

TEST(LoadScenario, RateChangesDefaultStepAndAcceptsDividingSteps) {
  Scenario s =
      LoadScenarioText(With("rate: 100\nintegration_step: 0.001\n", "rate: 50\n"), kSource);
  EXPECT_DOUBLE_EQ(s.tick_rate_hz, 50.0);
  EXPECT_DOUBLE_EQ(s.integration_step_s, 0.02);
  s = LoadScenarioText(With("integration_step: 0.001", "integration_step: 0.0025"), kSource);
  EXPECT_EQ(s.SubstepsPerTick(), 4);
  s = LoadScenarioText(With("integration_step: 0.001", "integration_step: 0.01"), kSource);
  EXPECT_EQ(s.SubstepsPerTick(), 1);
}

TEST(LoadScenario, LoadsFromAFileAndNamesItInErrors) {
  const std::string dir = ::testing::TempDir();
  const std::string good = dir + "/swarm_scenario_load_test_good.yaml";
  {
    std::ofstream out(good);
    out << kFixture;
  }
  const Scenario s = LoadScenarioFile(good);
  EXPECT_EQ(s.name, "experiment2");
  EXPECT_EQ(s.robots.size(), 3u);

  const std::string bad = dir + "/swarm_scenario_load_test_bad.yaml";
  {
    std::ofstream out(bad);
    out << With("  rho1: 0.7", "  rho1: 2.5");
  }
  try {
    LoadScenarioFile(bad);
    ADD_FAILURE() << "no error";
  } catch (const ScenarioError& e) {
    EXPECT_EQ(e.file(), bad);
    EXPECT_EQ(std::string(e.what()),
              bad + ":10:9: parameters.rho1 = 2.5: must be smaller than rho2 (2.3)");
  }
  std::remove(good.c_str());
  std::remove(bad.c_str());
}

// ---------------------------------------------------------------------------------------------
// Files and YAML syntax

TEST(LoadScenario, MissingFileIsAScenarioError) {
  const std::string path = ::testing::TempDir() + "/swarm_scenario_does_not_exist.yaml";
  try {
    LoadScenarioFile(path);
    ADD_FAILURE() << "no error";
  } catch (const ScenarioError& e) {
    EXPECT_EQ(e.file(), path);
    EXPECT_EQ(e.field(), "");
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("cannot open"), std::string::npos) << e.what();
  }
}

TEST(LoadScenario, DirectoryIsAScenarioError) {
  EXPECT_THROW(LoadScenarioFile(::testing::TempDir()), ScenarioError);
}

TEST(LoadScenario, SyntaxErrorNamesTheLine) {
  const ScenarioError e = Catch(With("  kf: 1.0", "  kf: [1.0"));
  EXPECT_EQ(e.file(), kSource);
  EXPECT_EQ(e.field(), "");
  EXPECT_GT(e.line(), 0);
  EXPECT_NE(std::string(e.what()).find("YAML syntax error"), std::string::npos) << e.what();
  EXPECT_EQ(std::string(e.what()).rfind(std::string(kSource) + ":" + std::to_string(e.line()), 0),
            0u);

  const ScenarioError indent = Catch(With("  kc: 1.0", "   kc: 1.0"));
  EXPECT_EQ(indent.line(), 6) << indent.what();
}

TEST(LoadScenario, DeepNestingIsAnErrorNotACrash) {
  EXPECT_THROW(LoadScenarioText(std::string(100000, '['), kSource), ScenarioError);
}

TEST(LoadScenario, EmptyScalarAndMultiDocumentInputAreErrors) {
  EXPECT_THROW(LoadScenarioText("", kSource), ScenarioError);
  EXPECT_THROW(LoadScenarioText("# only a comment\n", kSource), ScenarioError);
  EXPECT_SCENARIO_ERROR("just a string", "", "just a string", 1);
  EXPECT_SCENARIO_ERROR("- 1\n- 2\n", "", "[1, 2]", 1);
  EXPECT_THROW(LoadScenarioText(kFixture + "---\n" + kFixture, kSource), ScenarioError);
}

// ---------------------------------------------------------------------------------------------
// Structure: missing, unknown, duplicated fields

TEST(LoadScenario, MissingRequiredFields) {
  EXPECT_SCENARIO_ERROR(With("name: experiment2\n", ""), "name", "", 1);
  EXPECT_SCENARIO_ERROR(With("duration: 60\n", ""), "duration", "", 1);
  EXPECT_SCENARIO_ERROR(With("  kf: 1.0\n", ""), "parameters.kf", "", 5);
  EXPECT_SCENARIO_ERROR(With("  r: 0.45\n", ""), "parameters.r", "", 5);
  EXPECT_SCENARIO_ERROR(With("  ktheta: 5.0\n", ""), "parameters.ktheta", "", 5);
  EXPECT_SCENARIO_ERROR(With("  kp: 2.0\n", ""), "parameters.kp", "", 5);
  EXPECT_SCENARIO_ERROR(With("    start: [1.2, 0.0, 1.5708]\n", ""), "robots[1].start", "", 28);
  EXPECT_SCENARIO_ERROR(With("  - id: 7\n    start", "  - start"), "robots[2].id", "", 31);
  EXPECT_SCENARIO_ERROR(With("{v: 0.3, omega: 0.25}", "{v: 0.3}"), "robots[1].motion.omega", "",
                        30);
  const std::string no_robots = kFixture.substr(0, kFixture.find("robots:"));
  EXPECT_SCENARIO_ERROR(no_robots, "robots", "", 1);
}

TEST(LoadScenario, UnicycleGainsAreOptionalForSingleIntegrators) {
  const std::string yaml =
      With("  ktheta: 5.0\n  kp: 2.0\n", "",
           With("model: unicycle", "model: single_integrator", With("omega: 0.25", "omega: 0")));
  const Scenario s = LoadScenarioText(yaml, kSource);
  EXPECT_EQ(s.model, RobotModel::kSingleIntegrator);
  EXPECT_EQ(s.unicycle.ktheta, UnicycleGains{}.ktheta);
}

TEST(LoadScenario, UnknownFieldsAtEveryLevel) {
  EXPECT_SCENARIO_ERROR(With("  kf: 1.0", "  kff: 1.0"), "parameters.kff", "1.0", 6);
  EXPECT_NE(std::string(Catch(With("  kf: 1.0", "  kff: 1.0")).what()).find("did you mean 'kf'"),
            std::string::npos);
  EXPECT_SCENARIO_ERROR(With("duration: 60", "duration: 60\ncolour: red"), "colour", "red", 24);
  EXPECT_SCENARIO_ERROR(With("  v_max: 0.5", "  vmax: 0.5"), "limits.vmax", "0.5", 17);
  EXPECT_SCENARIO_ERROR(With("    goal: [1.0, 1.0]", "    gaol: [1.0, 1.0]"), "robots[0].gaol",
                        "[1.0, 1.0]", 27);
  EXPECT_SCENARIO_ERROR(With("omega: 0.25", "w: 0.25"), "robots[1].motion.w", "0.25", 30);
}

TEST(LoadScenario, DuplicateFieldsAreErrors) {
  EXPECT_SCENARIO_ERROR(With("  kc: 1.0", "  kc: 1.0\n  kc: 2.0"), "parameters.kc", "2.0", 6);
}

// ---------------------------------------------------------------------------------------------
// Types

TEST(LoadScenario, WrongTypes) {
  EXPECT_SCENARIO_ERROR(With("  kc: 1.0", "  kc: fast"), "parameters.kc", "fast", 5);
  EXPECT_SCENARIO_ERROR(With("  kc: 1.0", "  kc: \"1.0\""), "parameters.kc", "1.0", 5);
  EXPECT_SCENARIO_ERROR(With("  kc: 1.0", "  kc: true"), "parameters.kc", "true", 5);
  EXPECT_SCENARIO_ERROR(With("  kc: 1.0", "  kc: [1.0]"), "parameters.kc", "[1.0]", 5);
  EXPECT_SCENARIO_ERROR(With("  kc: 1.0", "  kc:"), "parameters.kc", "null", 5);
  EXPECT_SCENARIO_ERROR(With("  kc: 1.0", "  kc: ~"), "parameters.kc", "null", 5);
  EXPECT_SCENARIO_ERROR(With("    goal: [1.0, 1.0]", "    goal: null"), "robots[0].goal", "null",
                        27);
  EXPECT_SCENARIO_ERROR(With("start: [0.0, 0.0, 0.0]", "start: [0.0, ~, 0.0]"),
                        "robots[0].start[1]", "null", 26);
  EXPECT_SCENARIO_ERROR(With("  kc: 1.0", "  kc: 1e999"), "parameters.kc", "1e999", 5);
  EXPECT_SCENARIO_ERROR(With("duration: 60", "duration: 60s"), "duration", "60s", 23);
  EXPECT_SCENARIO_ERROR(With("start: [0.0, 0.0, 0.0]", "start: 0.0"), "robots[0].start", "0.0", 26);
  EXPECT_SCENARIO_ERROR(With("start: [0.0, 0.0, 0.0]", "start: [0.0, 0.0]"), "robots[0].start",
                        "[0.0, 0.0]", 26);
  EXPECT_SCENARIO_ERROR(With("start: [0.0, 0.0, 0.0]", "start: [0.0, x, 0.0]"),
                        "robots[0].start[1]", "x", 26);
  EXPECT_SCENARIO_ERROR(With("goal: [1.0, 1.0]", "goal: [1.0, 1.0, 0.0]"), "robots[0].goal",
                        "[1.0, 1.0, 0.0]", 27);
  EXPECT_SCENARIO_ERROR(With("motion: {v: 0.3, omega: 0.25}", "motion: 0.3"), "robots[1].motion",
                        "0.3", 30);
  EXPECT_SCENARIO_ERROR(With("limits:\n  v_max: 0.5\n  omega_max: 4.0\n  dead_zone_v: 0.01\n"
                             "  dead_zone_omega: 0.05\n",
                             "limits: none\n"),
                        "limits", "none", 16);
  EXPECT_SCENARIO_ERROR(With("name: experiment2", "name: [a, b]"), "name", "[a, b]", 1);
  EXPECT_SCENARIO_ERROR(With("model: unicycle", "model: bicycle"), "model", "bicycle", 2);
  EXPECT_SCENARIO_ERROR(With("controller: bounded", "controller: lambda2"), "controller", "lambda2",
                        3);
}

TEST(LoadScenario, RobotIdsMustBeNonNegativeIntegers) {
  EXPECT_SCENARIO_ERROR(With("  - id: 4", "  - id: 4.5"), "robots[1].id", "4.5", 28);
  EXPECT_SCENARIO_ERROR(With("  - id: 4", "  - id: -4"), "robots[1].id", "-4", 28);
  EXPECT_SCENARIO_ERROR(With("  - id: 4", "  - id: four"), "robots[1].id", "four", 28);
  EXPECT_SCENARIO_ERROR(With("  - id: 4", "  - id: 99999999999"), "robots[1].id", "99999999999",
                        28);
}

TEST(LoadScenario, NanAndInfinityAreRejectedEverywhere) {
  EXPECT_SCENARIO_ERROR(With("  kc: 1.0", "  kc: .nan"), "parameters.kc", ".nan", 5);
  EXPECT_SCENARIO_ERROR(With("  rho2: 2.3", "  rho2: .inf"), "parameters.rho2", ".inf", 11);
  EXPECT_SCENARIO_ERROR(With("  v_max: 0.5", "  v_max: .Inf"), "limits.v_max", ".Inf", 17);
  EXPECT_SCENARIO_ERROR(With("duration: 60", "duration: -.inf"), "duration", "-.inf", 23);
  EXPECT_SCENARIO_ERROR(With("rate: 100", "rate: .NaN"), "rate", ".NaN", 21);
  EXPECT_SCENARIO_ERROR(With("start: [0.0, 0.0, 0.0]", "start: [0.0, .nan, 0.0]"),
                        "robots[0].start[1]", ".nan", 26);
  EXPECT_SCENARIO_ERROR(With("goal: [1.0, 1.0]", "goal: [+.inf, 1.0]"), "robots[0].goal[0]",
                        "+.inf", 27);
  EXPECT_SCENARIO_ERROR(With("omega: 0.25", "omega: .nan"), "robots[1].motion.omega", ".nan", 30);
}

// ---------------------------------------------------------------------------------------------
// Parameter constraints

TEST(LoadScenario, Rho1MustBeSmallerThanRho2) {
  const ScenarioError e = Catch(With("  rho1: 0.7", "  rho1: 2.5"));
  EXPECT_EQ(std::string(e.what()),
            "fixture.yaml:10:9: parameters.rho1 = 2.5: must be smaller than rho2 (2.3)");
  EXPECT_EQ(e.line(), 10);
  EXPECT_EQ(e.column(), 9);
  EXPECT_SCENARIO_ERROR(With("  rho1: 0.7", "  rho1: 2.3"), "parameters.rho1", "2.3", 10);
  EXPECT_SCENARIO_ERROR(With("  rho1: 0.7", "  rho1: 0"), "parameters.rho1", "0", 10);
}

TEST(LoadScenario, AlphaMustBeSmallerThanAlphaBar) {
  EXPECT_SCENARIO_ERROR(With("  alpha: 0.0", "  alpha: 1.0"), "parameters.alpha", "1.0", 8);
  EXPECT_SCENARIO_ERROR(With("  alpha: 0.0", "  alpha: 3"), "parameters.alpha", "3", 8);
  EXPECT_SCENARIO_ERROR(With("  alpha: 0.0", "  alpha: -0.1"), "parameters.alpha", "-0.1", 8);
}

TEST(LoadScenario, SmallRMustBeSmallerThanBigR) {
  EXPECT_SCENARIO_ERROR(With("  r: 0.45", "  r: 1.0"), "parameters.r", "1.0", 13);
  EXPECT_SCENARIO_ERROR(With("  r: 0.45", "  r: 1.5"), "parameters.r", "1.5", 13);
  EXPECT_SCENARIO_ERROR(With("  r: 0.45", "  r: 0"), "parameters.r", "0", 13);
}

TEST(LoadScenario, NegativeGainsAreErrors) {
  EXPECT_SCENARIO_ERROR(With("  kc: 1.0", "  kc: -1"), "parameters.kc", "-1", 5);
  EXPECT_SCENARIO_ERROR(With("  kf: 1.0", "  kf: -0.5"), "parameters.kf", "-0.5", 6);
  EXPECT_SCENARIO_ERROR(With("  ka: 1.0", "  ka: -1e-3"), "parameters.ka", "-1e-3", 7);
  EXPECT_SCENARIO_ERROR(With("  ktheta: 5.0", "  ktheta: 0"), "parameters.ktheta", "0", 14);
  EXPECT_SCENARIO_ERROR(With("  kp: 2.0", "  kp: -2"), "parameters.kp", "-2", 15);
  // Zero gains are fine (Table I has kf = 0).
  EXPECT_NO_THROW(LoadScenarioText(With("  kf: 1.0", "  kf: 0"), kSource));
}

TEST(LoadScenario, NonPositiveRateDurationAndLimits) {
  EXPECT_SCENARIO_ERROR(With("rate: 100", "rate: 0"), "rate", "0", 21);
  EXPECT_SCENARIO_ERROR(With("rate: 100", "rate: -100"), "rate", "-100", 21);
  EXPECT_SCENARIO_ERROR(With("duration: 60", "duration: 0"), "duration", "0", 23);
  EXPECT_SCENARIO_ERROR(With("duration: 60", "duration: -1"), "duration", "-1", 23);
  EXPECT_SCENARIO_ERROR(With("duration: 60", "duration: 0.001"), "duration", "0.001", 23);
  EXPECT_SCENARIO_ERROR(With("  v_max: 0.5", "  v_max: 0"), "limits.v_max", "0", 17);
  EXPECT_SCENARIO_ERROR(With("  omega_max: 4.0", "  omega_max: -4"), "limits.omega_max", "-4", 18);
  EXPECT_SCENARIO_ERROR(With("  dead_zone_v: 0.01", "  dead_zone_v: -0.01"), "limits.dead_zone_v",
                        "-0.01", 19);
  EXPECT_SCENARIO_ERROR(With("  dead_zone_omega: 0.05", "  dead_zone_omega: -1"),
                        "limits.dead_zone_omega", "-1", 20);
  EXPECT_SCENARIO_ERROR(With("  dead_zone_v: 0.01", "  dead_zone_v: 0.5"), "limits.dead_zone_v",
                        "0.5", 19);
}

TEST(LoadScenario, IntegrationStepMustDivideTheTickPeriod) {
  EXPECT_SCENARIO_ERROR(With("integration_step: 0.001", "integration_step: 0.003"),
                        "integration_step", "0.003", 22);
  EXPECT_SCENARIO_ERROR(With("integration_step: 0.001", "integration_step: 0.02"),
                        "integration_step", "0.02", 22);
  EXPECT_SCENARIO_ERROR(With("integration_step: 0.001", "integration_step: 0"), "integration_step",
                        "0", 22);
  EXPECT_SCENARIO_ERROR(With("integration_step: 0.001", "integration_step: 0.0010001"),
                        "integration_step", "0.0010001", 22);
}

// ---------------------------------------------------------------------------------------------
// Robots

TEST(LoadScenario, DuplicateRobotIds) {
  EXPECT_SCENARIO_ERROR(With("  - id: 7", "  - id: 4"), "robots[2].id", "4", 31);
}

TEST(LoadScenario, FewerThanTwoRobots) {
  const std::string one = kFixture.substr(0, kFixture.find("  - id: 4"));
  EXPECT_SCENARIO_ERROR(one, "robots", "1 robot(s)", 25);
  EXPECT_SCENARIO_ERROR(one.substr(0, one.find("  - id: 1")) + "  []\n", "robots", "0 robot(s)", 0);
  EXPECT_SCENARIO_ERROR(one.substr(0, one.find("robots:")) + "robots: {a: 1}\n", "robots", "{a: 1}",
                        24);
}

TEST(LoadScenario, GoalAndMotionAreExclusive) {
  EXPECT_SCENARIO_ERROR(With("    motion: {v: 0.3, omega: 0.25}",
                             "    goal: [2, 2]\n    motion: {v: 0.3, omega: 0.25}"),
                        "robots[1].motion", "{v: 0.3, omega: 0.25}", 31);
}

TEST(LoadScenario, ScriptedSingleIntegratorMustHaveZeroOmega) {
  const std::string yaml = With("model: unicycle", "model: single_integrator");
  EXPECT_SCENARIO_ERROR(yaml, "robots[1].motion.omega", "0.25", 30);
}

TEST(LoadScenario, RobotsStartingWithinRNameBothIds) {
  EXPECT_SCENARIO_ERROR(With("start: [1.2, 0.0, 1.5708]", "start: [0.3, 0.2, 1.5708]"),
                        "robots[0].start (id 1) and robots[1].start (id 4)",
                        "[0.0, 0.0, 0.0] and [0.3, 0.2, 1.5708]", 29);
  // Exactly r apart is inside the barrier's singular set too.
  EXPECT_SCENARIO_ERROR(With("start: [0.0, 1.2, -0.5]", "start: [1.2, 0.45, -0.5]"),
                        "robots[1].start (id 4) and robots[2].start (id 7)",
                        "[1.2, 0.0, 1.5708] and [1.2, 0.45, -0.5]", 32);
}

TEST(LoadScenario, DisconnectedStartIsAnError) {
  EXPECT_SCENARIO_ERROR(With("start: [0.0, 1.2, -0.5]", "start: [0.0, 10.0, -0.5]"),
                        "robots[*].start", "D = 0", 25);
  // Pairwise distance exactly rho2 has zero weight.
  EXPECT_SCENARIO_ERROR(With("start: [0.0, 1.2, -0.5]", "start: [-2.3, 0.0, -0.5]",
                             With("start: [1.2, 0.0, 1.5708]", "start: [2.3, 0.0, 1.5708]")),
                        "robots[*].start", "D = 0", 25);
}

TEST(LoadScenario, StartWithDAtOrBelowAlphaIsAnError) {
  // Three robots give D <= 3^2 = 9, so alpha = 50 can never be met.
  const std::string yaml = With("  alpha: 0.0\n  alpha_bar: 1.0", "  alpha: 50\n  alpha_bar: 100");
  const ScenarioError e = Catch(yaml);
  EXPECT_EQ(e.field(), "robots[*].start");
  EXPECT_EQ(e.value().rfind("D = ", 0), 0u) << e.value();
  EXPECT_NE(std::string(e.what()).find("alpha (50)"), std::string::npos) << e.what();
  // A small alpha below the start's D is accepted.
  EXPECT_NO_THROW(LoadScenarioText(
      With("  alpha: 0.0\n  alpha_bar: 1.0", "  alpha: 0.001\n  alpha_bar: 1.0"), kSource));
}

// ---------------------------------------------------------------------------------------------
// Bounds that stop a mistyped value from running for days or exhausting memory

TEST(LoadScenario, DurationAndTickCountAreBounded) {
  EXPECT_NO_THROW(LoadScenarioText(With("duration: 60", "duration: 86400"), kSource));
  EXPECT_SCENARIO_ERROR(With("duration: 60", "duration: 86401"), "duration", "86401", 23);
  EXPECT_SCENARIO_ERROR(With("duration: 60", "duration: 1e12"), "duration", "1e12", 23);
  // A day at 1 kHz is 8.64e7 ticks: over the run's tick budget.
  EXPECT_SCENARIO_ERROR(
      With("rate: 100", "rate: 1000",
           With("duration: 60", "duration: 86400", With("integration_step: 0.001", ""))),
      "duration", "86400", 23);
}

TEST(LoadScenario, RobotCountIsBounded) {
  std::string yaml = kFixture.substr(0, kFixture.find("robots:")) + "robots:\n";
  for (std::size_t k = 0; k <= kMaxRobots; ++k) {
    yaml += "  - {id: " + std::to_string(k) + ", start: [" + std::to_string(k) + ", 0, 0]}\n";
  }
  const ScenarioError e = Catch(yaml);
  EXPECT_EQ(e.field(), "robots");
  EXPECT_EQ(e.value(), std::to_string(kMaxRobots + 1) + " robots");
}

TEST(LoadScenario, InvalidUtf8IsAnErrorAtLoad) {
  const ScenarioError e = Catch(With("name: experiment2", "name: exp\xFF"));
  EXPECT_EQ(e.line(), 1);
  EXPECT_EQ(e.column(), 10);
  EXPECT_EQ(e.problem(), "is not valid UTF-8");
}

}  // namespace
}  // namespace swarm

// ---------------------------------------------------------------------------------------------
// schedule: updates of goals and gains (core/schedule.hpp)

namespace swarm {
namespace {

/// kFixture with a schedule section appended (its first line is line 33).
std::string WithSchedule(const std::string& schedule) {
  return kFixture + "schedule:\n" + schedule;
}

TEST(LoadSchedule, EntriesResolveInOrderAgainstTheScenarioAsItStands) {
  const Scenario s = LoadScenarioText(WithSchedule(R"(  - time: 10
    goals: [{id: 7, goal: [2.0, 3.0]}]
  - tick: 2000
    gains: {kf: 2.5, rho1: 0.9}
  - time: 30
    formation: {kind: line, spacing: 1.0, center: [1.0, -1.0], angle: 1.5707963267948966}
    gains: {rho2: 2.0, kp: 3.0}
)"),
                                      kSource);
  ASSERT_EQ(s.schedule.size(), 3u);
  EXPECT_EQ(s.schedule[0].tick, 1000);
  EXPECT_EQ(s.schedule[0].sequence, 1u);
  ASSERT_EQ(s.schedule[0].goals.size(), 1u);
  EXPECT_EQ(s.schedule[0].goals[0].first, 2);  // id 7 is robots[2]
  EXPECT_EQ(s.schedule[0].goals[0].second, Eigen::Vector2d(2.0, 3.0));
  EXPECT_FALSE(s.schedule[0].controller);
  // Gains: the whole set, changed keys new and the rest as the scenario had them.
  EXPECT_EQ(s.schedule[1].tick, 2000);
  ASSERT_TRUE(s.schedule[1].controller);
  EXPECT_EQ(s.schedule[1].controller->gains.kf, 2.5);
  EXPECT_EQ(s.schedule[1].controller->gains.kc, 1.0);
  EXPECT_EQ(s.schedule[1].controller->bump.rho1_m, 0.9);
  EXPECT_EQ(s.schedule[1].controller->bump.rho2_m, 2.3);
  ASSERT_TRUE(s.schedule[1].unicycle);
  EXPECT_EQ(s.schedule[1].unicycle->kp, 2.0);
  // The third builds on the second (kf 2.5, rho1 0.9 kept); the line covers the two controlled
  // robots (id 4 is scripted), in file order, spacing 1 m along +y through (1, -1).
  EXPECT_EQ(s.schedule[2].controller->gains.kf, 2.5);
  EXPECT_EQ(s.schedule[2].controller->bump.rho1_m, 0.9);
  EXPECT_EQ(s.schedule[2].controller->bump.rho2_m, 2.0);
  EXPECT_EQ(s.schedule[2].unicycle->kp, 3.0);
  ASSERT_EQ(s.schedule[2].goals.size(), 2u);
  EXPECT_EQ(s.schedule[2].goals[0].first, 0);
  EXPECT_EQ(s.schedule[2].goals[1].first, 2);
  EXPECT_NEAR(s.schedule[2].goals[0].second.x(), 1.0, 1e-12);
  EXPECT_NEAR(s.schedule[2].goals[0].second.y(), -1.5, 1e-12);
  EXPECT_NEAR(s.schedule[2].goals[1].second.y(), -0.5, 1e-12);
  // The scenario itself keeps its own goals and gains.
  EXPECT_EQ(s.controller.gains.kf, 1.0);
  EXPECT_FALSE(s.robots[2].goal_m);
}

TEST(LoadSchedule, LiveScenarioSwitchesAtTheTickAndKeepsTheBase) {
  const Scenario s = LoadScenarioText(WithSchedule(R"(  - tick: 5
    goals: [{id: 1, goal: [4.0, 0.0]}]
    gains: {ka: 0.5}
  - tick: 9
    gains: {ka: 0.25}
)"),
                                      kSource);
  LiveScenario live(s);
  for (std::int64_t k = 0; k < 5; ++k) {
    EXPECT_EQ(*live.Advance(k).robots[0].goal_m, Eigen::Vector2d(1.0, 1.0)) << k;
    EXPECT_EQ(live.current().controller.gains.ka, 1.0) << k;
  }
  EXPECT_EQ(*live.Advance(5).robots[0].goal_m, Eigen::Vector2d(4.0, 0.0));
  EXPECT_EQ(live.current().controller.gains.ka, 0.5);
  // A skipped tick (a real-time reader with depth 1) still applies what was due, in order.
  EXPECT_EQ(live.Advance(12).controller.gains.ka, 0.25);
  ASSERT_EQ(live.applied().size(), 2u);
  EXPECT_EQ(live.applied()[0].at_tick, 5);
  EXPECT_EQ(live.applied()[1].at_tick, 12);
  EXPECT_EQ(live.applied()[1].update.sequence, 2u);
  // A live update added for a tick already passed applies on the next Advance.
  ScheduledUpdate late = LoadUpdateText("gains: {kc: 0.5}\n", "set", live.current());
  late.tick = 10;
  late.sequence = 7;
  live.Add(late);
  EXPECT_EQ(live.Advance(13).controller.gains.kc, 0.5);
  EXPECT_EQ(live.applied().back().at_tick, 13);
  EXPECT_EQ(live.current().controller.gains.ka, 0.25);  // the update changed kc alone
}

TEST(LoadSchedule, BadEntriesRefuseTheFileNamingFieldAndLine) {
  // One entry each, on line 34 (line 33 is "schedule:"): the entry, the field, the value.
  const struct {
    const char* entry;
    const char* field;
    const char* value;
  } kBad[] = {
      {"{time: 10, gains: {rho1: 2.5}}", "schedule[0].gains.rho1", "2.5"},
      {"{time: 10, gains: {rho2: 0.5}}", "schedule[0].gains.rho2", "0.5"},
      {"{time: 10, gains: {r: 1.5}}", "schedule[0].gains.r", "1.5"},
      {"{time: 10, gains: {R: 0.3}}", "schedule[0].gains.R", "0.3"},
      {"{time: 10, gains: {alpha_bar: 0}}", "schedule[0].gains.alpha_bar", "0"},
      {"{time: 10, gains: {kf: -1}}", "schedule[0].gains.kf", "-1"},
      {"{time: 10, gains: {kq: 1}}", "schedule[0].gains.kq", "1"},
      {"{time: 10, goals: [{id: 9, goal: [0, 0]}]}", "schedule[0].goals[0].id", "9"},
      {"{time: 10, goals: [{id: 4, goal: [0, 0]}]}", "schedule[0].goals[0].id", "4"},
      {"{time: 10, goals: [{id: 1, goal: [0, 0]}, {id: 1, goal: [1, 1]}]}",
       "schedule[0].goals[1].id", "1"},
      {"{time: 10, goals: [{id: 1, goal: [.nan, 0]}]}", "schedule[0].goals[0].goal[0]", ".nan"},
      {"{time: 61, gains: {kf: 2}}", "schedule[0].time", "61"},
      {"{formation: {kind: line, spacing: 1}}", "schedule[0].time", ""},
      {"{time: 1}", "schedule[0].goals", ""},
      {"{time: 1, formation: {kind: square, side: 2}}", "schedule[0].formation",
       "{kind: square, side: 2}"},
      {"{time: 1, formation: {kind: circle}}", "schedule[0].formation.kind", "circle"},
      {"{time: 1, formation: {kind: line, spacing: 0}}", "schedule[0].formation.spacing", "0"},
  };
  for (const auto& bad : kBad) {
    EXPECT_SCENARIO_ERROR(WithSchedule(std::string("  - ") + bad.entry + "\n"), bad.field,
                          bad.value, 34);
  }
  EXPECT_SCENARIO_ERROR(WithSchedule("  - {time: 20, gains: {kf: 2}}\n  - {tick: 2000, gains: "
                                     "{kf: 3}}\n"),
                        "schedule[1]", "2000", 35);
  EXPECT_SCENARIO_ERROR(WithSchedule("  - {formation: {kind: line, spacing: 1}}\n"),
                        "schedule[0].time", "", 34);
  EXPECT_SCENARIO_ERROR(WithSchedule("  - {time: 1}\n"), "schedule[0].goals", "", 34);
  EXPECT_SCENARIO_ERROR(WithSchedule("  - {time: 1, formation: {kind: square, side: 2}}\n"),
                        "schedule[0].formation", "{kind: square, side: 2}", 34);
  EXPECT_SCENARIO_ERROR(WithSchedule("  - {time: 1, formation: {kind: circle}}\n"),
                        "schedule[0].formation.kind", "circle", 34);
  EXPECT_SCENARIO_ERROR(WithSchedule("  - {time: 1, formation: {kind: line, spacing: 0}}\n"),
                        "schedule[0].formation.spacing", "0", 34);
  // Checked against the scenario as the entries before left it: rho1 0.9 is fine at first, but
  // not once an earlier entry brought rho2 down to 0.8.
  EXPECT_SCENARIO_ERROR(WithSchedule("  - {time: 1, gains: {rho1: 0.5, rho2: 0.8}}\n"
                                     "  - {time: 2, gains: {rho1: 0.9}}\n"),
                        "schedule[1].gains.rho1", "0.9", 35);
}

TEST(LoadSchedule, LiveUpdatesAreCheckedAsScheduleEntries) {
  const Scenario s = LoadScenarioText(kFixture, kSource);
  const ScheduledUpdate u = LoadUpdateText("formation: {kind: line, spacing: 2}\n", "set", s);
  EXPECT_EQ(u.goals.size(), 2u);
  EXPECT_FALSE(u.controller);
  try {
    LoadUpdateText("gains: {rho1: 3.0}\n", "swarm/update #3", s);
    ADD_FAILURE() << "no error";
  } catch (const ScenarioError& e) {
    EXPECT_EQ(e.field(), "gains.rho1");
    EXPECT_NE(std::string(e.what()).find("swarm/update #3:1:"), std::string::npos) << e.what();
    EXPECT_NE(e.problem().find("rho2 (2.3)"), std::string::npos) << e.what();
  }
  EXPECT_THROW(LoadUpdateText("time: 3\ngains: {kf: 1}\n", "set", s), ScenarioError);
  EXPECT_THROW(LoadUpdateText("{}\n", "set", s), ScenarioError);
}

TEST(LoadSchedule, GuardMarginStaysBelowANewAlphaBar) {
  const std::string guarded = With("rate: 100\n", "guard: {margin: 0.5}\nrate: 100\n");
  EXPECT_SCENARIO_ERROR(guarded + "schedule:\n  - {time: 1, gains: {alpha_bar: 0.4}}\n",
                        "schedule[0].gains.alpha_bar", "0.4", 35);
}

}  // namespace
}  // namespace swarm
