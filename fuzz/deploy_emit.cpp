// The deployment emitter (deploy/src/emit.cpp) on hostile paths and arguments: the input is
// split at NUL bytes into bin_dir, install_dir, the recorder's out, the deployment file's name
// and the first agent's args, which go (YAML-escaped, so any byte arrives) into a fixed
// two-host deployment. Whatever the loader accepts must emit launch scripts and units that run
// only the programs they name with exactly those words (emitted.hpp); what it refuses must be
// refused with the file's name.
#include <string>
#include <vector>

#include "deploy_files.hpp"
#include "emitted.hpp"

namespace {

/// `s` as a double-quoted YAML scalar that reads back as `s` (bytes from 0x80 up are passed
/// through; YAML escapes would turn them into code points).
std::string YamlString(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    const auto u = static_cast<unsigned char>(c);
    if (c == '"' || c == '\\') {
      out += '\\';
      out += c;
    } else if (u < 0x20 || u == 0x7F) {
      static const char* kHex = "0123456789ABCDEF";
      out += std::string("\\x") + kHex[u >> 4] + kHex[u & 15];
    } else {
      out += c;
    }
  }
  return out + "\"";
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::vector<std::string> fields(1);
  for (std::size_t i = 0; i < size; ++i) {
    if (data[i] == 0) {
      fields.emplace_back();
    } else {
      fields.back() += static_cast<char>(data[i]);
    }
  }
  fields.resize(std::max<std::size_t>(fields.size(), 5));
  std::string file = fields[3].substr(0, 200);  // a file name: no '/' (NUL was the separator)
  for (char& c : file) c = c == '/' ? '_' : c;
  if (file.empty() || file == "." || file == "..") file = "lab.yaml";
  std::string args;
  for (std::size_t i = 4; i < fields.size(); ++i) {
    args += (args.empty() ? "" : ", ") + YamlString(fields[i]);
  }
  const std::string yaml =
      "name: lab\nscenario: experiment2.yaml\nbin_dir: " + YamlString(fields[0]) +
      "\ninstall_dir: " + YamlString(fields[1]) +
      "\nhosts:\n"
      "  - name: base\n    address: 10.0.0.1\n    interface: wlan0\n    run:\n"
      "      - {process: coordinator}\n      - {process: simworld}\n"
      "      - {process: recorder, out: " +
      YamlString(fields[2]) +
      "}\n"
      "      - {process: agent, id: 1, args: [" +
      args +
      "]}\n"
      "      - {process: agent, id: 2}\n      - {process: agent, id: 3}\n"
      "  - name: robot4\n    address: 10.0.0.14\n    interface: wlan0\n    run:\n"
      "      - {process: agent, id: 4}\n      - {process: driver, id: 4, config: create3.yaml}\n";
  swarm::fuzz::LoadDeployment(
      yaml, file, [](const swarm::deploy::Deployment& d) { swarm::fuzz::CheckEmitted(d); });
  return 0;
}
