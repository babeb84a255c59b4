#include <cstdio>
#include <fstream>
#include <memory>
#include <string>

#include "commands.hpp"
#include "swarm/scenario/generate.hpp"
#include "swarm/scenario/load.hpp"

namespace swarm::cli {
namespace {

struct ScenarioOptions {
  ScenarioRecipe recipe;
  std::string model = "single";
  std::string goals = "scaled";
  std::string out_file;
};

int WriteScenario(ScenarioOptions opt) {
  opt.recipe.model =
      opt.model == "unicycle" ? RobotModel::kUnicycle : RobotModel::kSingleIntegrator;
  opt.recipe.goals = opt.goals == "none" ? ScenarioGoals::kNone : ScenarioGoals::kScaled;
  if (!(opt.recipe.duration_s * opt.recipe.rate_hz <= kMaxTicks)) {
    std::fprintf(stderr, "swarm scenario: --duration %g at --rate %g is more than %g ticks\n",
                 opt.recipe.duration_s, opt.recipe.rate_hz, kMaxTicks);
    return kExitBadInput;
  }
  const std::optional<std::string> yaml = GenerateScenarioYaml(opt.recipe);
  if (!yaml) {
    std::fprintf(stderr,
                 "swarm scenario: no connected layout of %d robots at --density %g in %d draws "
                 "from --seed %llu: raise --density\n",
                 opt.recipe.robots, opt.recipe.density_per_m2, kGeneratedMaxAttempts,
                 static_cast<unsigned long long>(opt.recipe.seed));
    return kExitBadInput;
  }
  std::ofstream out(opt.out_file, std::ios::binary | std::ios::trunc);
  out << *yaml;
  out.close();
  if (!out) {
    std::fprintf(stderr, "swarm scenario: -o %s: cannot write the file\n", opt.out_file.c_str());
    return kExitBadInput;
  }
  return kExitOk;
}

// The flags both layouts share.
void AddCommonOptions(CLI::App& cmd, ScenarioOptions& opt) {
  cmd.add_option("robots", opt.recipe.robots, "Number of robots N")
      ->required()
      ->check(CLI::Range(2, static_cast<int>(kMaxRobots)));
  cmd.add_option("--model", opt.model, "Robot model: single (integrator) or unicycle")
      ->check(CLI::IsMember({"single", "unicycle"}))
      ->capture_default_str();
  cmd.add_option("--rate", opt.recipe.rate_hz, "Control rate, Hz")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  cmd.add_option("--duration", opt.recipe.duration_s, "Run length, s")
      ->check(CLI::Range(0.0, kMaxDurationS) & CLI::PositiveNumber)
      ->capture_default_str();
  cmd.add_option("--goals", opt.goals,
                 "Formation goals: scaled (the start layout 1.2x larger, turned by 0.3 rad "
                 "about its centroid) or none")
      ->check(CLI::IsMember({"scaled", "none"}))
      ->capture_default_str();
  cmd.add_option("-o,--out", opt.out_file, "Scenario file to write (YAML)")->required();
}

}  // namespace

CommandMain AddScenarioCommand(CLI::App& app) {
  auto grid = std::make_shared<ScenarioOptions>();
  auto random = std::make_shared<ScenarioOptions>();
  grid->recipe.layout = ScenarioLayout::kGrid;
  random->recipe.layout = ScenarioLayout::kRandom;
  CLI::App* cmd = app.add_subcommand(
      "scenario",
      "Write a generated scenario: N robots on a grid or at random, connected at the start and "
      "more than r apart, with experiment 4's parameters (Table I).");
  cmd->require_subcommand(1);
  CLI::App* grid_cmd = cmd->add_subcommand("grid", "Robots on a square grid centred on the origin");
  AddCommonOptions(*grid_cmd, *grid);
  grid_cmd->add_option("--spacing", grid->recipe.spacing_m, "Grid pitch, m")
      ->check(CLI::Range(kGeneratedMinSeparation_m, kGeneratedMaxSpacing_m))
      ->capture_default_str();
  CLI::App* random_cmd = cmd->add_subcommand(
      "random",
      "Robots uniform at random over a square centred on the origin, at least 0.5 m apart; "
      "redrawn (seed, seed + 1, ...) until connected");
  AddCommonOptions(*random_cmd, *random);
  random_cmd->add_option("--density", random->recipe.density_per_m2, "Robots per m^2")
      ->check(CLI::Range(0.01, kGeneratedMaxDensity_per_m2))
      ->capture_default_str();
  random_cmd->add_option("--seed", random->recipe.seed, "Random seed: same seed, same file")
      ->capture_default_str();
  return [=]() -> int {
    if (grid_cmd->parsed()) return WriteScenario(*grid);
    if (random_cmd->parsed()) return WriteScenario(*random);
    return -1;
  };
}

}  // namespace swarm::cli
