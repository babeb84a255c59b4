// `swarm deploy --secure` (issue 11): the shipped lab example emitted secured. Each host's key
// directory holds exactly its own processes' identities (private keys 0600) beside the CA
// certificates and the governance, in the keystore's layout (so a process checks its files there
// as it does in a keystore), and no private key of another host or of a CA lands in any emitted
// file; the launch scripts and units start each process with --keys and --identity. Emitting
// again keeps the keystore's CAs and issues fresh identities; bad combinations exit 2 naming
// the keystore. No DDS.
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <string>

#include "support/emitted_words.hpp"
#include "support/files.hpp"
#include "support/process.hpp"
#include "swarm/security/check.hpp"
#include "swarm/security/keystore.hpp"

namespace swarm::deploy {
namespace {

namespace fs = std::filesystem;
using testing::Program;
using testing::ReadText;
using testing::RunCommand;

const std::string kExample = std::string(SWARM_SOURCE_DIR) + "/deploy/examples/lab.yaml";

/// The lab example's processes, host by host (deploy/examples/lab.yaml).
const std::map<std::string, std::set<std::string>> kIdentities = {
    {"base", {"mocap", "coordinator", "recorder"}},
    {"robot1", {"agent-1", "driver-1"}},
    {"robot2", {"agent-2", "driver-2"}},
    {"robot3", {"agent-3", "driver-3"}},
    {"robot4", {"agent-4", "driver-4"}}};

mode_t Mode(const fs::path& p) {
  struct stat st {};
  EXPECT_EQ(::stat(p.c_str(), &st), 0) << p;
  return st.st_mode & 0777;
}

/// `swarm deploy` of the lab example into `out`, with `flags`.
testing::ProcessResult Deploy(const fs::path& out, const std::string& flags) {
  return RunCommand(Program("swarm") + " deploy " + kExample + " --emit " + out.string() + " " +
                    flags);
}

/// Every regular file under `dir`, relative to it.
std::set<std::string> FilesUnder(const fs::path& dir) {
  std::set<std::string> files;
  for (const auto& f : fs::recursive_directory_iterator(dir)) {
    if (f.is_regular_file()) files.insert(fs::relative(f.path(), dir).string());
  }
  return files;
}

TEST(SecureDeploy, EachHostGetsOnlyItsOwnIdentitiesAndTheProcessesUseThem) {
  const fs::path dir = testing::TestDir("secure_deploy_lab");
  const fs::path out = dir / "out", keystore = dir / "keystore";
  const auto r = Deploy(out, "--secure --keys " + keystore.string() + " --data sign --days 30");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("keystore " + keystore.string() + " (created"), std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("topic data sign, 12 identities valid until "), std::string::npos)
      << r.output;  // 11 processes and the operator's

  // Every private key of the keystore (CAs and identities), to find any that leaked.
  std::map<std::string, std::string> private_keys;  // PEM -> whose
  for (const auto& f : fs::recursive_directory_iterator(keystore)) {
    const std::string text = ReadText(f.path());
    if (f.is_regular_file() && text.find("PRIVATE KEY") != std::string::npos) {
      private_keys[text] = fs::relative(f.path(), keystore).string();
    }
  }
  ASSERT_EQ(private_keys.size(), 2u + 12u);

  const security::Keystore store(keystore);
  for (const auto& [host, names] : kIdentities) {
    const fs::path keys = out / host / "keys";
    std::set<std::string> want = {"identity_ca.pem", "permissions_ca.pem", "governance.p7s"};
    for (const std::string& name : names) {
      for (const char* f : {"cert.pem", "key.pem", "permissions.p7s"}) {
        want.insert("identities/" + name + "/" + f);
      }
    }
    EXPECT_EQ(FilesUnder(keys), want) << host;
    // No emitted file of this host holds a private key but its own processes' key.pem.
    for (const std::string& rel : FilesUnder(out / host)) {
      const auto leaked = private_keys.find(ReadText(out / host / rel));
      if (leaked == private_keys.end()) continue;
      const std::string own = leaked->second;  // identities/NAME/key.pem in the keystore
      EXPECT_EQ("keys/" + own, rel) << host << " holds the keystore's " << own;
      EXPECT_TRUE(own.rfind("identities/", 0) == 0 &&
                  names.count(fs::path(own).parent_path().filename().string()))
          << host << " holds " << own;
    }
    for (const std::string& name : names) {
      const security::Keystore at_host(keys);
      EXPECT_EQ(Mode(at_host.identity_dir(name) / "key.pem"), 0600u) << host << " " << name;
      EXPECT_EQ(ReadText(at_host.identity_dir(name) / "cert.pem"),
                ReadText(store.identity_dir(name) / "cert.pem"));
      // What the process checks before it joins, at the host's directory.
      const security::CheckedIdentity id = security::CheckSecurityFiles(at_host.files(name));
      EXPECT_EQ(id.subject, "CN=" + name + ",OU=" + host + ",O=lab");
      EXPECT_EQ(id.data_protection, "SIGN");
    }

    // launch.sh passes each process its identity in keys/ beside the script; the units the
    // same under install_dir.
    const std::string launch = ReadText(out / host / "launch.sh");
    EXPECT_EQ(RunCommand("bash -n " + (out / host / "launch.sh").string()).exit_code, 0) << host;
    for (const std::string& name : names) {
      const auto at = launch.find("\nstart " + name + " ");
      ASSERT_NE(at, std::string::npos) << launch;
      const std::string line = launch.substr(at + 7, launch.find('\n', at + 1) - at - 7);
      const auto words = testing::ShellWords(line, {{"bin", "/usr/local/bin"}, {"here", "/HERE"}});
      ASSERT_TRUE(words) << line;
      const std::vector<std::string> flags = {"--keys", "/HERE/keys", "--identity", name};
      EXPECT_NE(std::search(words->begin(), words->end(), flags.begin(), flags.end()), words->end())
          << line;
      const std::string unit =
          ReadText(out / host / "systemd" / ("swarm-lab-" + name + ".service"));
      const auto exec = unit.find("\nExecStart=");
      ASSERT_NE(exec, std::string::npos) << unit;
      const auto unit_words = testing::UnitWords(
          std::string_view(unit).substr(exec + 11, unit.find('\n', exec + 1) - exec - 11), true);
      ASSERT_TRUE(unit_words) << unit;
      const std::vector<std::string> unit_flags = {"--keys", "/opt/swarm/" + host + "/keys",
                                                   "--identity", name};
      EXPECT_NE(
          std::search(unit_words->begin(), unit_words->end(), unit_flags.begin(), unit_flags.end()),
          unit_words->end())
          << unit;
    }
    EXPECT_NE(ReadText(out / host / "README.txt").find("Security:  keys/"), std::string::npos);
  }
  // The operator's identity stays in the keystore.
  EXPECT_TRUE(fs::exists(store.identity_dir("estop") / "key.pem"));

  // Again, with the keystore: its CAs are kept, the identities issued afresh, and a key left in
  // a host's directory (a process since moved) is gone.
  const std::string ca = ReadText(store.identity_ca_cert());
  const std::string key = ReadText(store.identity_dir("agent-1") / "key.pem");
  fs::create_directories(out / "robot1" / "keys" / "identities" / "agent-2");
  fs::copy_file(store.identity_dir("agent-2") / "key.pem",
                out / "robot1" / "keys" / "identities" / "agent-2" / "key.pem");
  const auto again = Deploy(out, "--secure --keys " + keystore.string());
  ASSERT_EQ(again.exit_code, 0) << again.output;
  EXPECT_NE(again.output.find("(existing CAs kept"), std::string::npos) << again.output;
  EXPECT_EQ(ReadText(store.identity_ca_cert()), ca);
  EXPECT_NE(ReadText(store.identity_dir("agent-1") / "key.pem"), key);
  EXPECT_EQ(ReadText(out / "robot1" / "keys" / "identities" / "agent-1" / "key.pem"),
            ReadText(store.identity_dir("agent-1") / "key.pem"));
  EXPECT_FALSE(fs::exists(out / "robot1" / "keys" / "identities" / "agent-2"));
  EXPECT_NO_THROW(
      security::CheckSecurityFiles(security::Keystore(out / "robot1" / "keys").files("agent-1")));
  fs::remove_all(dir);
}

TEST(SecureDeploy, DefaultKeystoreIsBesideTheHostDirectoriesAndUnsecuredEmitsHaveNoKeys) {
  const fs::path dir = testing::TestDir("secure_deploy_default");
  const auto r = Deploy(dir / "out", "--secure");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(fs::exists(dir / "out" / "keystore" / "identity_ca.key"));
  EXPECT_TRUE(fs::exists(dir / "out" / "robot2" / "keys" / "identities" / "agent-2" / "key.pem"));
  const std::string subject = security::CertificateSubject(
      ReadText(dir / "out" / "keystore" / "identities" / "agent-2" / "cert.pem"));
  EXPECT_EQ(subject, "CN=agent-2,OU=robot2,O=lab");
  const auto plain = Deploy(dir / "plain", "");
  ASSERT_EQ(plain.exit_code, 0) << plain.output;
  EXPECT_FALSE(fs::exists(dir / "plain" / "robot2" / "keys"));
  EXPECT_EQ(ReadText(dir / "plain" / "robot2" / "launch.sh").find("--keys"), std::string::npos);
  fs::remove_all(dir);
}

TEST(SecureDeploy, BadCombinationsExitTwoNamingTheKeystore) {
  const fs::path dir = testing::TestDir("secure_deploy_bad");
  // --keys, --data and --days are --secure's.
  for (const std::string& flags :
       {"--keys " + (dir / "ks").string(), std::string("--days 3"), std::string("--data sign")}) {
    const auto r = Deploy(dir / "out", flags);
    EXPECT_EQ(r.exit_code, 2) << flags << ": " << r.output;
    EXPECT_NE(r.output.find("requires --secure"), std::string::npos) << r.output;
  }
  EXPECT_FALSE(fs::exists(dir / "out"));

  // A keystore of another organisation (another deployment or a scenario's).
  const fs::path other = dir / "other";
  ASSERT_EQ(
      RunCommand(Program("swarm") + " keys init " + other.string() + " --org field").exit_code, 0);
  const auto foreign = Deploy(dir / "out", "--secure --keys " + other.string());
  EXPECT_EQ(foreign.exit_code, 2) << foreign.output;
  EXPECT_NE(foreign.output.find("keystore '" + other.string() + "'"), std::string::npos)
      << foreign.output;
  EXPECT_NE(foreign.output.find("'CN=swarm identity CA,O=field', not 'CN=swarm identity CA,O=lab'"),
            std::string::npos)
      << foreign.output;
  EXPECT_FALSE(fs::exists(dir / "out"));

  // A host's key directory (CA certificates without their keys) is no keystore.
  ASSERT_EQ(Deploy(dir / "good", "--secure").exit_code, 0);
  const fs::path host_keys = dir / "good" / "robot1" / "keys";
  const auto copy = Deploy(dir / "out", "--secure --keys " + host_keys.string());
  EXPECT_EQ(copy.exit_code, 2) << copy.output;
  EXPECT_NE(copy.output.find("no identity CA key identity_ca.key"), std::string::npos)
      << copy.output;
  EXPECT_FALSE(fs::exists(host_keys / "identity_ca.key")) << "it must not become a keystore";

  // A ROS 2 driver whose robot would have to join the secured domain: its config is named.
  for (const char* f : {"lab.yaml", "create2.yaml", "create3.yaml", "mocap.yaml"}) {
    fs::copy_file(std::string(SWARM_SOURCE_DIR) + "/deploy/examples/" + f, dir / f);
  }
  std::string lab = ReadText(dir / "lab.yaml");
  lab.replace(lab.find("../../scenarios/"), 16, std::string(SWARM_SOURCE_DIR) + "/scenarios/");
  lab.replace(lab.find("domain: 1"), 9, "domain: 0");  // create3.yaml's ROS_DOMAIN_ID
  std::ofstream(dir / "lab.yaml") << lab;
  const auto ros = RunCommand(Program("swarm") + " deploy " + (dir / "lab.yaml").string() +
                              " --emit " + (dir / "out").string() + " --secure");
  EXPECT_EQ(ros.exit_code, 2) << ros.output;
  EXPECT_NE(ros.output.find((dir / "create3.yaml").string() + ": ros2_cmd_vel.domain = 0"),
            std::string::npos)
      << ros.output;
  EXPECT_FALSE(fs::exists(dir / "out"));
  EXPECT_EQ(RunCommand(Program("swarm") + " deploy " + (dir / "lab.yaml").string() + " --emit " +
                       (dir / "plain").string())
                .exit_code,
            0)
      << "unsecured, the driver shares the swarm's domain as before";

  // A keystore inside a host's directory would be copied to that host with the CA keys.
  const auto inside =
      Deploy(dir / "good", "--secure --keys " + (dir / "good" / "base" / "ks").string());
  EXPECT_EQ(inside.exit_code, 2) << inside.output;
  EXPECT_NE(inside.output.find("is inside host base's directory"), std::string::npos)
      << inside.output;
  EXPECT_FALSE(fs::exists(dir / "good" / "base" / "ks"));
  fs::remove_all(dir);
}

}  // namespace
}  // namespace swarm::deploy
