#pragma once
// A scratch directory for the deployment harnesses: the files a deployment names (the scenario
// and the example driver and bridge configs, copied from the source tree) and the deployment
// file itself, rewritten for every input.

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "check.hpp"
#include "swarm/deploy/deployment.hpp"

namespace swarm::fuzz {

/// The scratch directory, made on first use with experiment2.yaml, create2.yaml, create3.yaml
/// and mocap.yaml in it.
inline const std::filesystem::path& DeployDir() {
  namespace fs = std::filesystem;
  static const fs::path dir = [] {
    const fs::path d =
        fs::temp_directory_path() / ("swarm_fuzz_deploy_" + std::to_string(getpid()));
    fs::create_directories(d);
    const fs::path source = SWARM_SOURCE_DIR;
    fs::copy_file(source / "scenarios/experiment2.yaml", d / "experiment2.yaml",
                  fs::copy_options::overwrite_existing);
    for (const char* f : {"create2.yaml", "create3.yaml", "mocap.yaml"}) {
      fs::copy_file(source / "deploy/examples" / f, d / f, fs::copy_options::overwrite_existing);
    }
    return d;
  }();
  return dir;
}

/// Loads `yaml` as the deployment file `file_name` in DeployDir(), then calls check(deployment)
/// when it is accepted. A refusal must name a file: the deployment, or one it names (its
/// scenario).
template <class Check>
void LoadDeployment(const std::string& yaml, const std::string& file_name, Check&& check) {
  const std::filesystem::path file = DeployDir() / file_name;
  std::ofstream(file, std::ios::binary | std::ios::trunc) << yaml;
  try {
    check(deploy::LoadDeploymentFile(file));
  } catch (const deploy::ConfigError& e) {
    FUZZ_CHECK(!e.file().empty() && std::string(e.what()).rfind(e.file(), 0) == 0,
               "the message starts with the file it is about");
  }
  std::filesystem::remove(file);
}

}  // namespace swarm::fuzz
