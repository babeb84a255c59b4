// `swarm deploy`: the deployment file's checks (every message names file:line:col and the
// field), the files it emits per host (a Cyclone configuration Cyclone accepts, launch scripts
// bash accepts, units systemd-analyze accepts), and an emitted launch script that runs a whole
// deployment on one host over loopback (DDS domain 221).
#include "swarm/deploy/deployment.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <fstream>
#include <map>
#include <regex>
#include <sstream>

#include "support/child.hpp"
#include "support/emitted_words.hpp"
#include "support/process.hpp"
#include "swarm/dds/dds.hpp"
#include "swarm/deploy/emit.hpp"

namespace swarm::deploy {
namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;
using swarm::testing::ReadText;
using swarm::testing::RunCommand;
using swarm::testing::ShellWords;
using swarm::testing::TestDir;
using swarm::testing::UnitWords;

/// Base host with the world, coordinator and recorder, one host per robot with its agent.
std::string LabYaml(const std::string& extra_top = "", const std::string& base_extra = "") {
  std::string y =
      "name: lab\nscenario: experiment2.yaml\ndomain: 7\nbin_dir: " + std::string(SWARM_BIN_DIR) +
      "\n" + extra_top +
      "hosts:\n"
      "  - name: base\n    address: 10.0.0.1\n    interface: wlan0\n    run:\n"
      "      - {process: coordinator}\n      - {process: simworld}\n"
      "      - {process: recorder, out: run}\n" +
      base_extra;
  for (int id = 1; id <= 4; ++id) {
    y += "  - {name: robot" + std::to_string(id) + ", address: 10.0.0.1" + std::to_string(id) +
         ", interface: wlan0, run: [{process: agent, id: " + std::to_string(id) + "}]}\n";
  }
  return y;
}

fs::path Write(const fs::path& dir, const std::string& yaml) {
  fs::copy_file(std::string(SWARM_SOURCE_DIR) + "/scenarios/experiment2.yaml",
                dir / "experiment2.yaml", fs::copy_options::overwrite_existing);
  const fs::path file = dir / "lab.yaml";
  std::ofstream(file) << yaml;
  return file;
}

TEST(Deployment, LoadsHostsProcessesAndDefaults) {
  const fs::path dir = TestDir("deploy_load");
  const Deployment d = LoadDeploymentFile(Write(dir, LabYaml()));
  EXPECT_EQ(d.name, "lab");
  EXPECT_EQ(d.domain, 7);
  EXPECT_EQ(d.lease_s, 1.0);  // a lost robot computer is noticed within 1 s
  ASSERT_EQ(d.hosts.size(), 5u);
  EXPECT_EQ(d.WorldHost().name, "base");
  EXPECT_EQ(d.MaxProcessesPerHost(), 3);
  EXPECT_EQ(d.hosts[2].run[0].kind, ProcessSpec::Kind::kAgent);
  EXPECT_EQ(d.hosts[2].run[0].ids, std::vector<int>{2});
  EXPECT_EQ(d.scenario.robots.size(), 4u);
}

struct BadCase {
  std::string name;
  std::string yaml;
  std::string expect;  ///< regex the message must match (after the file name)
};

TEST(Deployment, BadFilesNameFileLineFieldAndValue) {
  const fs::path dir = TestDir("deploy_bad");
  const std::string lab = LabYaml();
  auto replace = [&](const std::string& from, const std::string& to) {
    std::string y = lab;
    const auto at = y.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    return y.replace(at, from.size(), to);
  };
  const std::vector<BadCase> cases = {
      {"unknown field", "colour: red\n" + lab,
       R"(:1:1: colour = red: unknown field \(known: name, )"},
      {"bad name", replace("name: lab", "name: Lab!"), R"(:1:\d+: name = Lab!: must match)"},
      {"missing scenario", replace("scenario: experiment2.yaml\n", ""), R"(scenario: is required)"},
      {"no such scenario", replace("experiment2.yaml", "nope.yaml"),
       R"(:2:\d+: scenario = nope.yaml: no such file)"},
      {"scenario name too long (found by fuzz/deploy_config: an exception, not an error)",
       replace("experiment2.yaml", std::string(300, 'a') + ".yaml"),
       R"(:2:\d+: scenario = a+\.\.\.: cannot be read \(.*\): File name too long)"},
      {"domain", replace("domain: 7", "domain: 300"),
       R"(:3:\d+: domain = 300: must be a DDS domain id from 0 to 232)"},
      {"lease", LabYaml("lease: 0\n"), R"(lease = 0: must be from 0.1 to 10)"},
      {"relative bin_dir", replace("bin_dir: " + std::string(SWARM_BIN_DIR), "bin_dir: bin"),
       R"(bin_dir = bin: must be an absolute path)"},
      {"bad address", replace("10.0.0.12,", "10.0.0.300,"),
       R"(hosts\[2\].address = 10.0.0.300: must be a dotted IPv4 address)"},
      {"duplicate address", replace("10.0.0.12,", "10.0.0.11,"),
       R"(hosts\[2\].address = 10.0.0.11: is used twice)"},
      {"duplicate host", replace("name: robot2", "name: robot1"),
       R"(hosts\[2\].name = robot1: is used twice)"},
      {"bad interface", replace("interface: wlan0\n", "interface: wlan 0\n"),
       R"(hosts\[0\].interface = wlan 0: is not an interface name)"},
      {"unknown process", replace("{process: coordinator}", "{process: planner}"),
       R"(hosts\[0\].run\[0\].process = planner: must be one of coordinator)"},
      {"id on coordinator", replace("{process: coordinator}", "{process: coordinator, id: 1}"),
       R"(hosts\[0\].run\[0\].id = 1: does not apply to process coordinator)"},
      {"agent without id", replace("{process: agent, id: 2}", "{process: agent}"),
       R"(hosts\[2\].run\[0\].id: is required for process agent)"},
      {"driver without config",
       replace("{process: agent, id: 2}]", "{process: agent, id: 2}, {process: driver, id: 2}]"),
       R"(hosts\[2\].run\[1\].config: is required for process driver)"},
      {"unknown robot", replace("id: 2}", "id: 9}"),
       R"(hosts\[2\].run\[0\].id = 9: is not a robot of the scenario)"},
      {"second agent", replace("id: 2}", "id: 1}"),
       R"(hosts\[2\].run\[0\].id = 1: has a second agent)"},
      {"second agent in a list", replace("id: 2}", "id: 2-3}"),
       R"(hosts\[3\].run\[0\].id = 3: has a second agent)"},
      {"unknown robot in a list", replace("id: 4}", "id: 4-5}"),
       R"(hosts\[4\].run\[0\].id = 4-5: robot 5 is not a robot of the scenario)"},
      {"bad id list", replace("id: 2}", "id: 2-x}"),
       R"(hosts\[2\].run\[0\].id = 2-x: robot ids '2-x': '2-x' is neither an id)"},
      {"driver takes one id",
       replace("{process: agent, id: 2}]",
               "{process: agent, id: 2}, {process: driver, id: 2-3, config: lab.yaml}]"),
       R"(hosts\[2\].run\[1\].id = 2-3: must be an integer)"},
      {"robot without agent",
       replace("[{process: agent, id: 4}]", "[{process: coordinator, strength: 50}]"),
       R"(hosts = robot 4: no host runs its agent)"},
      {"two worlds", LabYaml("", "      - {process: simworld}\n"),
       R"(hosts = 2 world processes: need exactly one simworld or mocap)"},
      {"same strength", LabYaml("", "      - {process: coordinator}\n"),
       R"(hosts\[0\].run\[3\].strength = 100: two coordinators with one strength)"},
      {"newline in bin_dir",
       replace("bin_dir: " + std::string(SWARM_BIN_DIR), "bin_dir: \"/opt/a\\nb\""),
       R"(:4:\d+: bin_dir = /opt/a b: contains a control character \(code 10\))"},
      {"comma in install_dir", LabYaml("install_dir: /opt/a,b\n"),
       R"(install_dir = /opt/a,b: must not contain ',')"},
      {"invalid UTF-8 in args",  // the Reader checks the whole file
       replace("{process: coordinator}", "{process: coordinator, args: [a\xC3(]}"),
       R"(:10:40: is not valid UTF-8)"},
      {"overlong out", replace("out: run", "out: " + std::string(4000, 'x')),
       R"(hosts\[0\].run\[2\].out = x+\.\.\.: is 4000 bytes long; at most 3840)"},
      {"start_wait", LabYaml("start_wait: 1e9\n"), R"(start_wait = 1e9: must be from 1 to 3600)"},
      {"long host name", replace("name: robot2", "name: " + std::string(64, 'r')),
       R"(hosts\[2\].name = r+: must match \[A-Za-z0-9_-\]\{1,63\})"},
      {"quote in bin_dir", replace("bin_dir: " + std::string(SWARM_BIN_DIR), "bin_dir: /opt/it's"),
       R"(:4:\d+: bin_dir = /opt/it's: must not contain quotes or '\\': systemd refuses)"},
      {"not a mapping", "- a\n- b\n", R"(the file must be a YAML mapping)"},
      {"yaml syntax", "name: [lab\n", R"(:\d+:\d+: )"},
  };
  for (const BadCase& c : cases) {
    const fs::path file = Write(dir, c.yaml);
    try {
      LoadDeploymentFile(file);
      ADD_FAILURE() << c.name << ": accepted";
    } catch (const ConfigError& e) {
      const std::string what = e.what();
      EXPECT_EQ(what.rfind(file.string(), 0), 0u) << c.name << ": " << what;
      EXPECT_TRUE(std::regex_search(what, std::regex(c.expect))) << c.name << ": " << what;
    }
  }
  // Through the command: exit 2 and the message.
  const auto r =
      RunCommand(testing::Program("swarm") + " deploy " + Write(dir, cases[0].yaml).string() +
                 " --emit " + (dir / "out").string());
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("colour = red: unknown field"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir / "out"));
}

TEST(Deployment, CycloneConfigPinsTheInterfaceListsEveryPeerAndTheLease) {
  const fs::path dir = TestDir("deploy_xml");
  const Deployment d = LoadDeploymentFile(Write(dir, LabYaml("lease: 0.8\n")));
  const std::string xml = CycloneConfigXml(d, d.hosts[1]);
  EXPECT_NE(xml.find("<NetworkInterface name=\"wlan0\"/>"), std::string::npos);
  EXPECT_NE(xml.find("<AllowMulticast>false</AllowMulticast>"), std::string::npos);
  for (const char* a : {"10.0.0.1\"", "10.0.0.11\"", "10.0.0.12\"", "10.0.0.13\"", "10.0.0.14\""}) {
    EXPECT_NE(xml.find(std::string("<Peer address=\"") + a), std::string::npos) << a;
  }
  EXPECT_NE(xml.find("<LeaseDuration>800ms</LeaseDuration>"), std::string::npos);
  EXPECT_NE(xml.find("<MaxAutoParticipantIndex>4</MaxAutoParticipantIndex>"), std::string::npos);
  EXPECT_NE(xml.find("<Domain id=\"any\">"), std::string::npos);  // a second (ROS) domain too
  EXPECT_EQ(xml.find("XmitLossiness"), std::string::npos);
}

TEST(Deployment, CycloneAcceptsTheEmittedConfiguration) {
  // The same emitter, for a host whose interface exists here (lo), with loss injection.
  const fs::path dir = TestDir("deploy_xml_accept");
  std::string yaml = LabYaml();
  yaml = std::regex_replace(yaml, std::regex("wlan0"), "lo");
  // Loopback addresses only: Cyclone sends discovery to every peer.
  yaml = std::regex_replace(yaml, std::regex("10\\.0\\.0\\.1\n"),
                            "127.0.0.1\n    xmit_loss_permille: 20\n");
  yaml = std::regex_replace(yaml, std::regex("10\\.0\\.0\\.1(\\d)"), "127.0.0.1$1");
  ASSERT_EQ(yaml.find("10.0.0."), std::string::npos) << yaml;
  const Deployment d = LoadDeploymentFile(Write(dir, yaml));
  const std::string xml = CycloneConfigXml(d, d.hosts[0]);
  EXPECT_NE(xml.find("<XmitLossiness>20</XmitLossiness>"), std::string::npos);
  dds::Participant participant(221, xml);  // throws if Cyclone rejects any element
  EXPECT_GT(participant.handle(), 0);
}

TEST(Deployment, EmitsEveryHostsFilesAndTheyPassBashAndSystemd) {
  const fs::path dir = TestDir("deploy_emit");
  const fs::path out = dir / "out";
  const auto r = RunCommand(testing::Program("swarm") + " deploy " +
                            Write(dir, LabYaml()).string() + " --emit " + out.string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("robot3       10.0.0.13       wlan0    agent 3"), std::string::npos)
      << r.output;
  EXPECT_TRUE(fs::exists(out / "base" / "scenario.yaml"));
  EXPECT_FALSE(fs::exists(out / "robot1" / "scenario.yaml"));  // it arrives over DDS
  for (const char* host : {"base", "robot1", "robot2", "robot3", "robot4"}) {
    const fs::path h = out / host;
    for (const char* f :
         {"launch.sh", "cyclonedds.xml", "README.txt", "systemd/swarm-lab.target"}) {
      EXPECT_TRUE(fs::exists(h / f)) << host << "/" << f;
    }
    EXPECT_NE(fs::status(h / "launch.sh").permissions() & fs::perms::owner_exec, fs::perms::none);
    const auto syntax = RunCommand("bash -n " + (h / "launch.sh").string());
    EXPECT_EQ(syntax.exit_code, 0) << host << ": " << syntax.output;
    for (const auto& unit : fs::directory_iterator(h / "systemd")) {
      const auto verify = RunCommand("systemd-analyze verify " + unit.path().string());
      EXPECT_EQ(verify.exit_code, 0) << unit.path() << ": " << verify.output;
    }
  }
  const std::string agent_unit = ReadText(out / "robot2" / "systemd" / "swarm-lab-agent-2.service");
  EXPECT_NE(agent_unit.find("ExecStart=" + std::string(SWARM_BIN_DIR) +
                            "/swarm-agent --domain 7 --scenario-wait 120 --id 2"),
            std::string::npos)
      << agent_unit;
  EXPECT_NE(agent_unit.find("Environment=CYCLONEDDS_URI=file:///opt/swarm/robot2/cyclonedds.xml\n"),
            std::string::npos);
  const std::string base = ReadText(out / "base" / "launch.sh");
  // The world waits for coordinator + 4 agents + recorder.
  EXPECT_NE(base.find("--peers 6 --command-writers 4"), std::string::npos) << base;
  // Emitting again replaces the files (no stale leftovers accumulate in them).
  ASSERT_EQ(RunCommand(testing::Program("swarm") + " deploy " + (dir / "lab.yaml").string() +
                       " --emit " + out.string())
                .exit_code,
            0);
  EXPECT_EQ(ReadText(out / "base" / "launch.sh"), base);
}

TEST(Deployment, ShippedExampleEmitsAndItsConfigsAreCheckedToo) {
  const fs::path dir = TestDir("deploy_example");
  const std::string example = std::string(SWARM_SOURCE_DIR) + "/deploy/examples/lab.yaml";
  const auto r = RunCommand(testing::Program("swarm") + " deploy " + example + " --emit " +
                            (dir / "out").string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(fs::exists(dir / "out" / "base" / "mocap.yaml"));
  EXPECT_TRUE(fs::exists(dir / "out" / "robot4" / "driver-4.yaml"));
  EXPECT_NE(ReadText(dir / "out" / "robot1" / "launch.sh")
                .find("--id 1 --config \"$here\"/driver-1.yaml"),
            std::string::npos);
  // A bad driver config fails the deployment, naming that file (not only on the robot).
  for (const char* f : {"lab.yaml", "create2.yaml", "create3.yaml", "mocap.yaml"}) {
    fs::copy_file(std::string(SWARM_SOURCE_DIR) + "/deploy/examples/" + f, dir / f,
                  fs::copy_options::overwrite_existing);
  }
  std::string lab = ReadText(dir / "lab.yaml");
  lab.replace(lab.find("../../scenarios/"), 16, std::string(SWARM_SOURCE_DIR) + "/scenarios/");
  std::ofstream(dir / "lab.yaml") << lab;
  std::ofstream(dir / "create2.yaml", std::ios::app) << "colour: red\n";
  const auto bad = RunCommand(testing::Program("swarm") + " deploy " + (dir / "lab.yaml").string() +
                              " --emit " + (dir / "bad").string());
  EXPECT_EQ(bad.exit_code, 2) << bad.output;
  EXPECT_NE(bad.output.find((dir / "create2.yaml").string() + ":"), std::string::npos)
      << bad.output;
  EXPECT_NE(bad.output.find("colour"), std::string::npos) << bad.output;
}

/// `s` as a single-quoted YAML scalar (only ' is special there, written '').
std::string YamlQuote(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("''") : std::string(1, c);
  return out + "'";
}

/// The value of `key=` in a unit's text (its first line with that key).
std::string UnitValue(const std::string& unit, const std::string& key) {
  const auto at = unit.find("\n" + key + "=");
  if (at == std::string::npos) return "";
  const auto start = at + key.size() + 2;
  return unit.substr(start, unit.find('\n', start) - start);
}

/// argv (NUL-separated) of every stub run in `dir` (files argv.*), keyed by program name.
std::multimap<std::string, std::vector<std::string>> StubRuns(const fs::path& dir) {
  std::multimap<std::string, std::vector<std::string>> runs;
  for (const auto& f : fs::directory_iterator(dir)) {
    if (f.path().filename().string().rfind("argv.", 0) != 0) continue;
    std::vector<std::string> argv;
    std::stringstream in(ReadText(f.path()));
    for (std::string word; std::getline(in, word, '\0');) argv.push_back(word);
    runs.emplace(fs::path(argv.at(0)).filename().string(), argv);
  }
  return runs;
}

TEST(Deployment, HostileNamesAndPathsAreQuotedAndRunOnlyTheNamedPrograms) {
  // Every path and argument carries shell and systemd syntax; the launch script runs stubs in
  // a scratch directory that record their argv, and nothing else may run (no canary file).
  const fs::path dir = TestDir("deploy_hostile");
  const std::string canary = (dir / "canary").string();
  // bin_dir: all but quotes and backslashes, which systemd refuses in a program's path.
  const std::string shell = " sp ace $(touch " + canary + ") `touch " + canary + "` ; touch " +
                            canary + " & %h %% $HOME ${HOME} * ~ # ";
  const std::string hostile = shell + "'q\"d \\";
  const fs::path bin = dir / ("bin," + shell);
  const fs::path install = dir / ("opt" + hostile);
  fs::create_directories(bin);
  fs::create_directories(install / "base");
  for (const char* program :
       {"swarm-coordinator", "swarm-simworld", "swarm-recorder", "swarm-agent"}) {
    const fs::path stub = bin / program;
    std::ofstream(stub) << "#!/bin/bash\nprintf '%s\\0' \"$0\" \"$@\" > \"argv.$$\"\n";
    fs::permissions(stub, fs::perms::owner_all);
  }
  const std::vector<std::string> extra = {
      hostile, ";", "$(touch " + canary + ")", "\\", "100%", "'", "\"", "--log-level"};
  std::string args;
  for (const std::string& a : extra) args += (args.empty() ? "" : ", ") + YamlQuote(a);
  const std::string yaml =
      "name: lab\nscenario: experiment2.yaml\ndomain: 7\nbin_dir: " + YamlQuote(bin.string()) +
      "\ninstall_dir: " + YamlQuote(install.string()) +
      "\nhosts:\n  - name: base\n    address: 10.0.0.1\n    interface: wlan0\n    run:\n"
      "      - {process: coordinator}\n      - {process: simworld}\n"
      "      - {process: recorder, out: " +
      YamlQuote("run" + hostile) + "}\n      - {process: agent, id: 1, args: [" + args +
      "]}\n      - {process: agent, id: 2}\n      - {process: agent, id: 3}\n"
      "      - {process: agent, id: 4}\n";
  // The deployment file's own name goes into comments of every emitted file (a relative canary:
  // a file name has no '/').
  const fs::path file = dir / "lab\n$(touch canary) -->.yaml";
  fs::copy_file(Write(dir, yaml), file);
  const Deployment d = LoadDeploymentFile(file);
  EmitAll(d, dir / "out");
  const fs::path host = dir / "out" / "base";

  const std::string launch = (host / "launch.sh").string();
  EXPECT_EQ(RunCommand("bash -n " + launch).exit_code, 0);
  EXPECT_NE(ReadText(host / "cyclonedds.xml").find("lab__(touch canary) -__.yaml"),
            std::string::npos);
  testing::Child run("launch", {"/bin/bash", launch}, dir / "launch.log");
  ASSERT_EQ(testing::WaitExit(run, 30s), 0) << ReadText(dir / "launch.log");
  for (const fs::path& c : {fs::path(canary), host / "canary", fs::current_path() / "canary"}) {
    EXPECT_FALSE(fs::exists(c)) << "the launch script ran a command of a hostile value: " << c;
  }

  const std::vector<std::string> common = {"--domain", "7", "--scenario-wait", "120"};
  auto expect_agent1 = common;
  expect_agent1.insert(expect_agent1.end(), {"--id", "1"});
  expect_agent1.insert(expect_agent1.end(), extra.begin(), extra.end());
  auto expect_recorder = common;
  expect_recorder.insert(expect_recorder.end(), {"--out", host.string() + "/run" + hostile});
  const auto runs = StubRuns(host);
  ASSERT_EQ(runs.size(), 7u) << ReadText(dir / "launch.log");  // nothing else, each once
  EXPECT_EQ(runs.count("swarm-agent"), 4u);
  for (const auto& [program, argv] : runs) {
    EXPECT_EQ(argv[0], (bin / program).string());
    if (program == "swarm-recorder") {
      EXPECT_EQ(std::vector<std::string>(argv.begin() + 1, argv.end()), expect_recorder);
    }
    if (program == "swarm-agent" && argv[6] == "1") {
      EXPECT_EQ(std::vector<std::string>(argv.begin() + 1, argv.end()), expect_agent1);
    }
  }

  // The units: systemd-analyze accepts them (and finds the program under the hostile bin_dir),
  // and systemd's quoting rules read back the same words, rooted at install_dir/base.
  const std::string agent1 = ReadText(host / "systemd" / "swarm-lab-agent-1.service");
  for (const auto& unit : fs::directory_iterator(host / "systemd")) {
    const auto verify = RunCommand("systemd-analyze verify '" + unit.path().string() + "'");
    EXPECT_EQ(verify.exit_code, 0) << unit.path() << ": " << verify.output;
  }
  std::vector<std::string> exec = {(bin / "swarm-agent").string()};
  exec.insert(exec.end(), expect_agent1.begin(), expect_agent1.end());
  EXPECT_EQ(UnitWords(UnitValue(agent1, "ExecStart"), true), exec) << agent1;
  EXPECT_EQ(UnitWords(UnitValue(agent1, "Environment"), false),
            std::vector<std::string>{"CYCLONEDDS_URI=file://" + (install / "base").string() +
                                     "/cyclonedds.xml"});
  // And bash reads the launch line as those words, with $bin and $here as the script sets them.
  const std::string script = ReadText(host / "launch.sh");
  const auto line = script.find("\nstart agent-1 ");
  ASSERT_NE(line, std::string::npos) << script;
  const auto words =
      ShellWords(std::string_view(script).substr(line + 7, script.find('\n', line + 1) - line - 7),
                 {{"bin", bin.string()}, {"here", host.string()}});
  ASSERT_TRUE(words.has_value()) << script;
  exec.insert(exec.begin(), "agent-1");
  EXPECT_EQ(*words, exec);
  std::string workdir = UnitValue(agent1, "WorkingDirectory");
  for (auto at = workdir.find("%%"); at != std::string::npos; at = workdir.find("%%", at + 1)) {
    workdir.erase(at, 1);
  }
  EXPECT_EQ(workdir, (install / "base").string());
  const std::string recorder = ReadText(host / "systemd" / "swarm-lab-recorder.service");
  EXPECT_EQ(UnitWords(UnitValue(recorder, "ExecStart"), true).value().back(),
            (install / "base").string() + "/run" + hostile);
  EXPECT_FALSE(fs::exists(canary));
}

/// A deployment of experiment 2 (`duration_s`) with every process on one host (lo,
/// 127.0.0.1), emitted into dir/out; returns the host's launch script, started.
/// `agents`: the --id of each agent process (one robot each, or a list).
testing::Child LaunchOnLoopback(const fs::path& dir, double duration_s, int domain, bool recorder,
                                const std::vector<std::string>& agents = {"1", "2", "3", "4"}) {
  const fs::path scenario = testing::ShortScenario(dir, "experiment2", duration_s);
  std::ofstream yaml(dir / "lo.yaml");
  yaml << "name: lo\nscenario: " << scenario.string() << "\ndomain: " << domain
       << "\nbin_dir: " << SWARM_BIN_DIR << "\nstart_wait: 20\nhosts:\n  - name: laptop\n"
       << "    address: 127.0.0.1\n    interface: lo\n    run:\n";
  if (recorder) yaml << "      - {process: recorder, out: run}\n";
  yaml << "      - {process: coordinator}\n";
  for (const std::string& ids : agents) yaml << "      - {process: agent, id: " << ids << "}\n";
  yaml << "      - {process: simworld}\n";
  yaml.close();
  const auto r = RunCommand(testing::Program("swarm") + " deploy " + (dir / "lo.yaml").string() +
                            " --emit " + (dir / "out").string());
  if (r.exit_code != 0) throw std::runtime_error("swarm deploy failed: " + r.output);
  return testing::Child("launch", {"/bin/bash", (dir / "out" / "laptop" / "launch.sh").string()},
                        dir / "launch.log");
}

TEST(Deployment, EmittedLaunchScriptRunsAWholeDeploymentOnLoopback) {
  // The launch script alone starts and supervises every process, the run completes and the
  // recorder writes its log. One agent process controls robots 1 and 2.
  const fs::path dir = TestDir("deploy_launch_lo");
  testing::Child launch = LaunchOnLoopback(dir, 2.0, 221, /*recorder=*/true, {"1-2", "3", "4"});
  const auto code = testing::WaitExit(launch, 60s);
  ASSERT_EQ(code, 0) << ReadText(dir / "launch.log");
  const std::string log = ReadText(dir / "launch.log");
  // The world waited for 5 pose readers (recorder, coordinator, 3 agent processes) and one
  // command writer per robot.
  EXPECT_NE(ReadText(dir / "out" / "laptop" / "launch.sh").find("--peers 5 --command-writers 4"),
            std::string::npos);
  for (const char* p : {"recorder", "coordinator", "agent-1-2", "agent-4", "simworld"}) {
    EXPECT_NE(log.find(std::string("launch: ") + p + " exited with status 0"), std::string::npos)
        << p << "\n"
        << log;
  }
  EXPECT_TRUE(fs::exists(dir / "out" / "laptop" / "run" / "summary.json"));
  EXPECT_TRUE(fs::exists(dir / "out" / "laptop" / "logs" / "simworld.log"));
  // Every process announced itself and saw the others (runtime::PeerWatch).
  EXPECT_NE(ReadText(dir / "out" / "laptop" / "logs" / "coordinator.log")
                .find("peer joined: swarm-agent --domain 221 --scenario-wait 20 --id 3 on laptop"),
            std::string::npos);
}

TEST(Deployment, LaunchScriptStopsEveryProcessOnSigterm) {
  const fs::path dir = TestDir("deploy_launch_stop");
  testing::Child launch = LaunchOnLoopback(dir, 60.0, 222, /*recorder=*/false);
  ASSERT_TRUE(
      testing::WaitForText(dir / "out" / "laptop" / "logs" / "simworld.log", "peers matched", 30s));
  ASSERT_EQ(kill(launch.pid(), SIGTERM), 0);
  const auto code = testing::WaitExit(launch, 20s);
  EXPECT_EQ(code, 0) << ReadText(dir / "launch.log");
  const std::string log = ReadText(dir / "launch.log");
  EXPECT_NE(log.find("launch: simworld exited with status 0"), std::string::npos) << log;
  EXPECT_NE(log.find("launch: agent-2 exited with status 0"), std::string::npos) << log;
}

}  // namespace
}  // namespace swarm::deploy
