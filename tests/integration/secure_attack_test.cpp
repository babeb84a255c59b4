// Tests that try to get into a secured domain (issue 11, "Tests that try to get in", items 3-5),
// each against `swarm run --keys` in lockstep, whose log.csv must stay swarm sim's:
//
// 3. An insider: a process authenticated with agent 2's identity (swarm-test-insider) publishes
//    in robot 2's partition, where it may, commands whose robot_id is 1. Robot 1 never executes
//    one, and simworld and the recorder count and log the drop. (Publishing in robot 1's
//    partition is refused outright: secure_test.cpp.)
// 4. Bad key material: an agent started with a certificate from another CA, an expired
//    certificate, expired permissions, permissions edited after signing, or another identity's
//    permissions refuses to start: exit 2, naming the file and the reason.
// 5. Replay: in a network namespace the test makes (root; skipped otherwise), every UDP datagram
//    of a secured run (other gains: other commands) is captured on loopback and resent, to the
//    same ports, into a second secured run while it goes, together with the second run's own
//    datagrams again (duplicates). The second run completes as swarm sim.
//
// DDS domains 90-92.
#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <optional>
#include <regex>
#include <set>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "deploy/netns_lab.hpp"
#include "support/child.hpp"
#include "support/files.hpp"
#include "support/process.hpp"
#include "support/secure_keys.hpp"
#include "support/udp_capture.hpp"
#include "swarm/runtime/access_policy.hpp"
#include "swarm/scenario/load.hpp"
#include "swarm/security/keystore.hpp"

namespace swarm {
namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;
using testing::Program;

/// `swarm run SCENARIO --lockstep --keys KEYS` on `domain`, output in `out`.
std::vector<std::string> SecuredLockstep(const fs::path& scenario, const fs::path& out, int domain,
                                         const fs::path& keys) {
  return {Program("swarm"), "run",      scenario.string(),      "--out",  out.string(),
          "--lockstep",     "--domain", std::to_string(domain), "--keys", keys.string()};
}

/// swarm sim's log.csv of `scenario` (written under `dir`/`name`).
std::string SimLog(const fs::path& scenario, const fs::path& dir, const std::string& name) {
  const auto sim = testing::RunCommand(Program("swarm") + " sim " + scenario.string() + " --out " +
                                       (dir / name).string());
  EXPECT_EQ(sim.exit_code, 0) << sim.output;
  return testing::ReadText(dir / name / "log.csv");
}

/// The first integer `pattern`'s group 1 matches in `text`, or -1.
long long Number(const std::string& text, const std::string& pattern) {
  std::smatch m;
  return std::regex_search(text, m, std::regex(pattern)) ? std::stoll(m[1].str()) : -1;
}

std::string ProcessLog(const fs::path& out, const std::string& process) {
  return testing::ReadText(out / "processes" / (process + ".log"));
}

TEST(SecureAttack, AnInsiderWithAgent2sIdentityLyingInThePayloadNeverCommandsRobot1) {
  constexpr int kDomain = 90;
  const fs::path dir = testing::TestDir("secure_insider");
  const fs::path scenario = testing::ShortScenario(dir, "experiment2", 10.0);
  const fs::path keys = testing::ScenarioKeys(dir, scenario.string());
  const fs::path out = dir / "out";

  // Joined and publishing before the run starts, so it lies from tick 0 on.
  testing::Child insider(
      "insider",
      {Program("swarm-test-insider"), "--domain", std::to_string(kDomain), "--keys", keys.string(),
       "--identity", "agent-2", "--partition", "2", "--as-robot", "1"},
      dir / "insider.log");
  ASSERT_TRUE(testing::WaitForText(dir / "insider.log", "publishing commands for robot 1", 60s))
      << testing::ReadText(dir / "insider.log");
  testing::Child run("swarm run", SecuredLockstep(scenario, out, kDomain, keys), dir / "run.log");
  ASSERT_EQ(testing::WaitExit(run, 240s), 0) << testing::ReadText(dir / "run.log");
  EXPECT_EQ(testing::ShellCode(insider.Stop(10s)), 0) << testing::ReadText(dir / "insider.log");

  const std::string lies = testing::ReadText(dir / "insider.log");
  EXPECT_GT(Number(lies, R"(\((\d+) pose frames seen\))"), 100) << "the insider was in the run\n"
                                                                << lies;
  const long long written =
      Number(lies, R"(wrote (\d+) commands for robot 1 in partition 'robot-2')");
  EXPECT_GT(written, 100) << lies;

  // Each command reader saw the lies and dropped them, saying where they came from.
  const std::string simworld = ProcessLog(out, "simworld");
  const long long dropped = Number(simworld, R"((\d+) not of their partition's robot)");
  std::cout << "insider: " << written << " lies written, " << dropped << " dropped by simworld\n";
  EXPECT_GT(dropped, 100) << simworld;
  EXPECT_LE(dropped, written) << simworld;
  const std::string warning =
      "command(s) whose robot_id is not their partition's robot: the last for robot 1 (tick ";
  for (const char* process : {"simworld", "recorder"}) {
    const std::string log = ProcessLog(out, process);
    const auto at = log.find(warning);
    ASSERT_NE(at, std::string::npos) << process << ":\n" << log;
    EXPECT_NE(log.find("from a writer in partition 'robot-2'", at), std::string::npos)
        << process << ":\n"
        << log;
  }
  // Robot 1 moved as the controller says, tick for tick.
  EXPECT_TRUE(SimLog(scenario, dir, "sim") == testing::ReadText(out / "log.csv"))
      << "the secured lockstep run's log.csv differs from swarm sim's: a lie got through";
  fs::remove_all(dir);
}

TEST(SecureAttack, AnAgentWithForeignExpiredEditedOrSwappedFilesRefusesToStart) {
  constexpr int kDomain = 91;
  const fs::path dir = testing::TestDir("secure_refusals");
  const fs::path scenario = testing::ShortScenario(dir, "experiment2", 1.0);
  const fs::path keys = testing::ScenarioKeys(dir, scenario.string());
  const fs::path foreign = testing::ScenarioKeys(dir, scenario.string(), "foreign-keys");
  const security::Keystore store(keys);
  const security::SecurityFiles files = store.files("agent-1");
  const Scenario s = LoadScenarioFile(scenario.string());
  const runtime::ProcessIdentity agent1{"agent-1", runtime::Role::kAgent, {1}};
  const std::string subject = runtime::Subject(agent1, s.name);

  // Agent 1 with `files` as they stand now; the output of a refusal.
  const auto start = [&] {
    return testing::RunCommand(Program("swarm-agent") + " --id 1 --scenario " + scenario.string() +
                               " --lockstep --domain " + std::to_string(kDomain) + " --keys " +
                               keys.string() + " --identity agent-1");
  };
  const auto expect_refused = [&](const std::string& file, const std::string& reason) {
    const auto r = start();
    EXPECT_EQ(r.exit_code, 2) << r.output;
    EXPECT_NE(r.output.find("cannot join the secured domain: "), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("'" + file + "'"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find(reason), std::string::npos) << r.output;
  };
  const auto reissue = [&](const security::Validity& validity) {
    security::IssueIdentity(store, "agent-1", subject, runtime::GrantsFor(agent1), validity);
  };

  // (a) A certificate and key from another keystore: its CA has the same name, not the same key.
  for (const char* file : {"cert.pem", "key.pem"}) {
    fs::copy_file(security::Keystore(foreign).identity_dir("agent-1") / file,
                  store.identity_dir("agent-1") / file, fs::copy_options::overwrite_existing);
  }
  expect_refused(files.certificate, "is not valid under CA 'CN=swarm identity CA,O=swarm'");

  // (b) An expired certificate (and permissions): valid for a day, ten days ago.
  const auto now = security::Clock::now();
  reissue({now - std::chrono::hours(24 * 10), now - std::chrono::hours(24 * 9)});
  expect_refused(files.certificate, "certificate has expired");

  // (c) A valid certificate with expired permissions, properly signed.
  reissue(security::ValidFor(5));
  const security::Credential permissions_ca{
      security::ReadTextFile(store.permissions_ca_key(), "key"),
      security::ReadTextFile(store.permissions_ca_cert(), "certificate")};
  security::WritePublicFile(
      files.permissions,
      security::SignSmime(
          permissions_ca,
          security::PermissionsXml("agent-1", subject, runtime::GrantsFor(agent1),
                                   {now - std::chrono::hours(48), now - std::chrono::hours(24)})));
  expect_refused(files.permissions, "expired on ");

  // (d) Permissions edited after signing: robot 1's partition widened to every robot's.
  reissue(security::ValidFor(5));
  std::string signed_text = testing::ReadText(files.permissions);
  const auto at = signed_text.find("robot-1");
  ASSERT_NE(at, std::string::npos) << signed_text;
  signed_text.replace(at, 7, "robot-*");
  security::WritePublicFile(files.permissions, signed_text);
  expect_refused(files.permissions, "its signature does not verify against the CA certificate");

  // (e) Agent 2's permissions (validly signed) with agent 1's certificate.
  reissue(security::ValidFor(5));
  fs::copy_file(store.identity_dir("agent-2") / "permissions.p7s", files.permissions,
                fs::copy_options::overwrite_existing);
  expect_refused(
      files.permissions,
      "is for 'CN=agent-2,O=experiment2', not for this certificate's subject '" + subject + "'");
  fs::remove_all(dir);
}

/// Loopback in the lab's namespace, with fixed unicast ports (participant index "auto"), so a
/// participant of a later run listens where one of an earlier run did.
const char* kLabDdsConfig =
    "CYCLONEDDS_URI=<CycloneDDS><Domain id=\"any\"><General><Interfaces><NetworkInterface "
    "name=\"lo\" multicast=\"true\"/></Interfaces></General><Discovery><ParticipantIndex>auto"
    "</ParticipantIndex><MaxAutoParticipantIndex>30</MaxAutoParticipantIndex></Discovery>"
    "</Domain></CycloneDDS>";

TEST(SecureAttack, ReplayedPacketsOfSecuredRunsChangeNothing) {
  if (const auto why = testing::NetnsLab::Unavailable()) GTEST_SKIP() << *why;
  constexpr int kDomain = 92;
  const fs::path dir = testing::TestDir("secure_replay");
  const fs::path scenario = testing::ShortScenario(dir, "experiment2", 8.0);
  // The recorded run: the same robots and keys, another formation gain, so its commands (and
  // poses) differ from the second run's at every tick.
  fs::create_directories(dir / "recorded");
  std::string text = testing::ReadText(scenario);
  text.replace(text.find("kf: 1.0"), 7, "kf: 3.0");
  const fs::path recorded_scenario = dir / "recorded" / "experiment2.yaml";
  std::ofstream(recorded_scenario) << text;
  const fs::path keys = testing::ScenarioKeys(dir, scenario.string());

  testing::NetnsLab lab({"host"});
  std::optional<testing::UdpResender> resender;
  std::optional<testing::UdpCapture> capture;
  {
    const auto inside = lab.Enter("host");
    resender.emplace();
    capture.emplace("lo", resender->port());
  }
  const auto start = [&](const fs::path& s, const std::string& name) {
    std::vector<std::string> argv = SecuredLockstep(s, dir / name, kDomain, keys);
    argv.insert(argv.begin(), {"/usr/bin/env", kLabDdsConfig});
    return lab.Start("host", name, argv, dir / (name + ".log"));
  };

  testing::Child first = start(recorded_scenario, "first");
  ASSERT_EQ(testing::WaitExit(first, 240s), 0) << testing::ReadText(dir / "first.log");
  const std::vector<testing::UdpDatagram> recorded = capture->Since(0);
  ASSERT_GT(recorded.size(), 1000u) << "datagrams of the first run";

  std::size_t own_from = capture->size();
  const std::size_t second_starts_at = own_from;
  testing::Child second = start(scenario, "second");
  ASSERT_TRUE(testing::WaitForText(dir / "second" / "processes" / "simworld.log",
                                   "peers matched and ready", 120s))
      << testing::ReadText(dir / "second.log");
  // While the second run ticks: the first run's datagrams over and over, and each of the second
  // run's own once more as soon as it is seen.
  std::vector<std::size_t> resent(recorded.size());  // times each of the first run's was sent
  std::size_t duplicates = 0;
  std::size_t next = 0;
  const auto deadline = std::chrono::steady_clock::now() + 240s;
  while (testing::Running(second) && std::chrono::steady_clock::now() < deadline) {
    for (int i = 0; i < 32; ++i, next = (next + 1) % recorded.size()) {
      resent[next] += resender->Send(recorded[next]) ? 1 : 0;
    }
    for (const testing::UdpDatagram& d : capture->Since(own_from)) {
      duplicates += resender->Send(d) ? 1 : 0;
      ++own_from;
    }
    std::this_thread::sleep_for(1ms);
  }
  ASSERT_EQ(testing::WaitExit(second, 10s), 0) << testing::ReadText(dir / "second.log");

  // Where the second run's participants listen: every address and port its own datagrams went
  // to. The replay must have reached them, or it tested nothing.
  std::set<std::pair<std::uint32_t, std::uint16_t>> listening;
  for (const testing::UdpDatagram& d : capture->Since(second_starts_at)) {
    listening.emplace(d.dst.s_addr, d.dst_port);
  }
  std::size_t sent = 0;
  std::size_t reached = 0;
  std::set<std::uint16_t> ports_reached;
  for (std::size_t i = 0; i < recorded.size(); ++i) {
    sent += resent[i];
    if (resent[i] > 0 && listening.count({recorded[i].dst.s_addr, recorded[i].dst_port}) > 0) {
      reached += resent[i];
      ports_reached.insert(recorded[i].dst_port);
    }
  }
  std::cout << "replay: " << recorded.size() << " datagrams recorded, " << sent
            << " resent into the second run (" << reached << " to " << ports_reached.size()
            << " of its " << listening.size() << " listening addresses), " << duplicates
            << " of its own duplicated\n";
  EXPECT_GT(reached, 1000u) << "the replay reached the second run's ports";
  EXPECT_GE(ports_reached.size(), 4u) << "unicast ports as well as the discovery multicast";
  EXPECT_GT(duplicates, 1000u);

  const std::string sim = SimLog(scenario, dir, "sim");
  EXPECT_FALSE(SimLog(recorded_scenario, dir, "recorded-sim") == sim)
      << "the recorded run must carry other commands";
  EXPECT_TRUE(sim == testing::ReadText(dir / "second" / "log.csv"))
      << "the second run's log.csv differs from swarm sim's: a replayed datagram got in";
  capture.reset();
  resender.reset();
  fs::remove_all(dir);
}

}  // namespace
}  // namespace swarm
