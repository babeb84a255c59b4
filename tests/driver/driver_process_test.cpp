// swarm-driver, run as the real binary: bad input and its exit codes; a fake Create on a
// pseudo-terminal (fake_create.hpp) that decodes every byte; a plain DDS reader with the ROS 2
// type name for cmd_vel. The test publishes the poses and commands itself.
// DDS domains 210-218, one per test (215 + 216: swarm and ROS 2 domains of one test); the
// emergency stop's tests 60-64.
#include <gtest/gtest.h>
#include <signal.h>
#include <termios.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <optional>
#include <thread>

#include "fake_create.hpp"
#include "ros2.h"
#include "support/child.hpp"
#include "support/commands.hpp"
#include "support/process.hpp"
#include "swarm/dds/ros2.hpp"
#include "swarm/msg/messages.hpp"
#include "swarm/runtime/bus.hpp"
#include "swarm/runtime/clock.hpp"
#include "swarm/runtime/estop.hpp"
#include "swarm/runtime/run_end.hpp"
#include "swarm/runtime/topics.hpp"
#include "swarm/runtime/wire.hpp"
#include "swarm/scenario/load.hpp"

namespace swarm::testing {
namespace {

using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;
using Twist = geometry_msgs_msg_dds__Twist_;
using driver::oi::WheelSpeeds;

const std::string kDriver = Program("swarm-driver");
const std::string kExp1 = std::string(SWARM_SOURCE_DIR) + "/scenarios/experiment1.yaml";
const std::string kExp2 = std::string(SWARM_SOURCE_DIR) + "/scenarios/experiment2.yaml";
const std::string kCrossing = std::string(SWARM_SOURCE_DIR) + "/scenarios/crossing.yaml";

std::filesystem::path WriteFile(const std::filesystem::path& path, const std::string& text) {
  std::ofstream(path) << text;
  return path;
}

std::vector<std::string> DriverArgs(int domain, int id, const std::filesystem::path& config,
                                    const std::string& scenario = kExp2) {
  return {kDriver,    "--domain",      std::to_string(domain), "--id",  std::to_string(id),
          "--config", config.string(), "--scenario",           scenario};
}

std::string CreateConfig(const std::string& port, const std::string& mode) {
  return "kind: create_oi\ncommand_timeout: 0.5\npose_timeout: 1.0\ncreate_oi:\n  port: " + port +
         "\n  baud: 57600\n  mode: " + mode + "\n  wheelbase: 0.25\n  max_wheel_speed: 0.5\n";
}

Command Unicycle(double v, double omega) { return Command{0, 0, v, omega}; }

/// An engaged stop of `robot_ids` (empty: every robot), or a release, after `latch`'s state.
runtime::StopState StopOf(runtime::StopLatch& latch, bool engaged,
                          std::vector<std::int32_t> robot_ids = {}) {
  latch.Poll();
  runtime::StopState s;
  s.sequence = latch.state().sequence + 1;
  s.engaged = engaged;
  s.robot_ids = std::move(robot_ids);
  s.issuer = "driver_process_test";
  s.reason = "test";
  return s;
}

/// The test's side of the swarm: it publishes pose frames and commands, and the run's end, and
/// holds swarm/estop as an agent does (a driver passes no command before a holder answered).
class SwarmSide {
 public:
  SwarmSide(int domain, const std::string& scenario_file)
      : bus(domain),
        scenario(LoadScenarioFile(scenario_file)),
        pose_writer(bus.pose(), runtime::topics::PoseQos(runtime::topics::kTickWriterDepth)),
        command_writer(bus.command(), testing::EveryAgentCommandQos()),
        run_control_writer(bus.run_control(), runtime::topics::LatchedQos()),
        estop(bus, "") {}

  /// Until the driver has matched our pose and command writers, on both sides (its log
  /// reports the reader side).
  bool WaitForDriver(const std::filesystem::path& log) {
    return pose_writer.wait_for_subscriptions(1, 20s) &&
           command_writer.wait_for_subscriptions(1, 20s) &&
           WaitForText(log, "pose publications matched: 1", 20s) &&
           WaitForText(log, "command publications matched: 1", 20s);
  }

  /// Frame k: every robot at its start pose, robot `id` valid or not, with `heading_rad`.
  void PublishFrame(std::uint64_t k, int id, bool valid = true,
                    std::optional<double> heading_rad = std::nullopt) {
    std::vector<Pose2> poses;
    for (const RobotSpec& r : scenario.robots) poses.push_back(r.start);
    msg::PoseFrame frame = runtime::MakePoseFrame(scenario, k, runtime::WallClockNs(), poses);
    for (swarm_msg_RobotPose& p : frame.poses) {
      if (p.id != id) continue;
      p.valid = valid;
      if (heading_rad) p.theta_rad = *heading_rad;
    }
    pose_writer.write(msg::WireView(frame));
  }
  void PublishCommand(int id, std::uint64_t k, const Command& c) {
    command_writer.write(runtime::MakeCommand(id, k, c));
  }
  void PublishRunControl(std::uint64_t tick, runtime::RunState state) {
    run_control_writer.write(swarm_msg_RunControl{tick, static_cast<std::int32_t>(state)});
  }

  runtime::Bus bus;
  Scenario scenario;
  dds::Writer<swarm_msg_PoseFrame> pose_writer;
  dds::Writer<swarm_msg_Command> command_writer;
  dds::Writer<swarm_msg_RunControl> run_control_writer;
  runtime::StopLatch estop;
};

/// A plain DDS reader of a ROS 2 Twist topic, as a ROS 2 node would subscribe.
class TwistReader {
 public:
  struct Received {
    Twist twist;
    Clock::time_point time;
  };

  TwistReader(const dds::Participant& participant, const std::string& dds_topic)
      : topic(participant, dds_topic, &geometry_msgs_msg_dds__Twist__desc),
        reader(topic, dds::ros2::DefaultQos()) {}

  /// Takes what arrived into `received`.
  void Poll() {
    for (const Twist& t : reader.take_copies()) received.push_back({t, Clock::now()});
  }
  /// The first twist from index `from` on satisfying `pred`, waiting up to `timeout`.
  std::optional<Received> WaitFor(const std::function<bool(const Twist&)>& pred, std::size_t from,
                                  std::chrono::milliseconds timeout) {
    const auto deadline = Clock::now() + timeout;
    for (;;) {
      Poll();
      for (std::size_t i = from; i < received.size(); ++i) {
        if (pred(received[i].twist)) return received[i];
      }
      if (Clock::now() >= deadline) return std::nullopt;
      std::this_thread::sleep_for(1ms);
    }
  }

  dds::Topic<Twist> topic;
  dds::Reader<Twist> reader;
  std::vector<Received> received;
};

bool IsZero(const Twist& t) {
  return t.linear.x == 0 && t.linear.y == 0 && t.linear.z == 0 && t.angular.x == 0 &&
         t.angular.y == 0 && t.angular.z == 0;
}
/// The Twist of a unicycle command: exactly linear.x = v, angular.z = omega, nothing else.
bool IsUnicycle(const Twist& t, const Command& c) {
  return t.linear.x == c.v_mps && t.angular.z == c.omega_radps && t.linear.y == 0 &&
         t.linear.z == 0 && t.angular.x == 0 && t.angular.y == 0;
}

std::string Describe(const FakeCreate::Events& events) {
  std::string s;
  for (const OiEvent& e : events) s += e.Describe() + " ";
  return s;
}

/// The port as the driver must leave it: raw (no output processing, no echo, not canonical),
/// 8 data bits, no parity, 1 stop bit, no hardware flow control, at `speed`.
void ExpectRaw8N1(int fd, speed_t speed) {
  termios tio{};
  ASSERT_EQ(tcgetattr(fd, &tio), 0);
  EXPECT_EQ(cfgetospeed(&tio), speed);
  EXPECT_EQ(cfgetispeed(&tio), speed);
  EXPECT_EQ(tio.c_oflag & OPOST, 0u);
  EXPECT_EQ(tio.c_lflag & (ICANON | ECHO | ISIG), 0u);
  EXPECT_EQ(tio.c_cflag & CSIZE, static_cast<tcflag_t>(CS8));
  EXPECT_EQ(tio.c_cflag & (PARENB | CSTOPB | CRTSCTS), 0u);
}

/// `yaml` as the driver's config `file` in a fresh directory for the test `name`.
std::filesystem::path ConfigFile(const std::string& name, const std::string& file,
                                 const std::string& yaml) {
  return WriteFile(TestDir(name) / file, yaml);
}

/// A Create config on `port` in `mode`, as d.yaml in a fresh directory for the test `name`.
std::filesystem::path CreateConfigFile(const std::string& name, const std::string& port,
                                       const std::string& mode) {
  return ConfigFile(name, "d.yaml", CreateConfig(port, mode));
}

/// swarm-driver `args` --config `config` --scenario `scenario`, run to its end.
ProcessResult RunDriver(const std::string& args, const std::filesystem::path& config,
                        const std::string& scenario = kExp2) {
  return RunCommand(kDriver + " " + args + " --config " + config.string() + " --scenario " +
                    scenario);
}

/// `r` exited with `code` and its output contains `text`.
::testing::AssertionResult ExitedWith(const ProcessResult& r, int code, const std::string& text) {
  if (r.exit_code == code && r.output.find(text) != std::string::npos) {
    return ::testing::AssertionSuccess();
  }
  return ::testing::AssertionFailure() << "exit code " << r.exit_code << " (expected " << code
                                       << "), output (expected to contain \"" << text << "\"):\n"
                                       << r.output;
}

/// swarm-driver on a fake Create, with experiment 2 and the test's side of the swarm on `domain`;
/// the config and the driver's log in a fresh directory for the test `name`.
struct CreateRig {
  CreateRig(const std::string& name, const std::string& mode, int domain, int id)
      : dir(TestDir(name)),
        config(WriteFile(dir / "create.yaml", CreateConfig(create.path(), mode))),
        swarm(domain, kExp2),
        log(dir / "driver.log"),
        driver("driver", DriverArgs(domain, id, config), log) {}

  /// Until the session's first three events (Start, the mode, the first Drive Direct).
  bool WaitForSessionStart() const {
    return create.WaitUntil([](const auto& ev) { return ev.size() >= 3; }, 20s);
  }
  /// The first Drive Direct of `wheels` from event `from` on, waiting up to 3 s.
  std::optional<OiEvent> WaitForDrive(WheelSpeeds wheels, std::size_t from) const {
    return create.WaitFor([&](const OiEvent& e) { return e.IsDrive(wheels); }, from, 3s);
  }
  /// The events so far and the driver's log, for failure messages.
  std::string Trace() const { return Describe(create.events()) + ReadText(log); }

  FakeCreate create;
  std::filesystem::path dir;
  std::filesystem::path config;
  SwarmSide swarm;
  std::filesystem::path log;
  Child driver;
};

/// The driver's end: exit 0, and the session closed with Drive Direct 0 0, then Start (Passive
/// mode).
void ExpectExitedStoppedAndPassive(CreateRig& rig) {
  EXPECT_EQ(WaitExit(rig.driver, 5000ms), std::optional<int>(0)) << ReadText(rig.log);
  ASSERT_TRUE(rig.create.WaitUntil([](const auto& e) { return e.back().Is(OiEvent::kStart); }, 2s))
      << Describe(rig.create.events());
  const FakeCreate::Events ev = rig.create.events();
  ASSERT_GE(ev.size(), 2u);
  EXPECT_TRUE(ev[ev.size() - 2].IsDrive({0, 0})) << Describe(ev);
}

TEST(DriverProcess, HelpExitsZero) {
  const ProcessResult r = RunCommand(kDriver + " --help");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("--config"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("--id"), std::string::npos) << r.output;
}

TEST(DriverProcess, LockstepIsRefused) {
  const auto config = CreateConfigFile("driver_lockstep", "/dev/null", "safe");
  EXPECT_TRUE(ExitedWith(RunDriver("--id 1 --lockstep", config), 2, "--lockstep: refused"));
}

TEST(DriverProcess, BadConfigExitsTwoNamingFileLineAndField) {
  const auto config = CreateConfigFile("driver_bad_config", "/dev/null", "turbo");
  EXPECT_TRUE(
      ExitedWith(RunDriver("--id 1", config), 2,
                 config.string() + ":7:9: create_oi.mode = turbo: must be one of safe, full"));
}

TEST(DriverProcess, OverlongRosTopicExitsTwoBeforeJoiningDds) {
  // It reached dds_create_writer, which crashed on a 70 000-character topic name.
  const auto config =
      ConfigFile("driver_long_topic", "d.yaml",
                 "kind: ros2_cmd_vel\nros2_cmd_vel:\n  namespace: /robot1\n  topic: " +
                     std::string(70000, 't') + "\n");
  const ProcessResult r = RunDriver("--domain 217 --id 1", config);
  EXPECT_TRUE(ExitedWith(r, 2, config.string() + ":4:10: ros2_cmd_vel.topic = ttt"));
  EXPECT_TRUE(ExitedWith(r, 2, "is 70008 characters long with its namespace; ROS 2 allows 247"));
}

TEST(DriverProcess, UnknownIdExitsTwo) {
  const auto config = CreateConfigFile("driver_unknown_id", "/dev/null", "safe");
  EXPECT_TRUE(ExitedWith(RunDriver("--domain 217 --id 99", config), 2,
                         "robot id 99 is not a robot of scenario 'experiment2'"));
}

TEST(DriverProcess, ScriptedIdExitsTwo) {
  const auto config = CreateConfigFile("driver_scripted_id", "/dev/null", "safe");
  EXPECT_TRUE(
      ExitedWith(RunDriver("--domain 218 --id 4", config, kExp1), 2, "is a scripted robot"));
}

TEST(DriverProcess, CreateRefusesASingleIntegratorScenarioBeforeOpeningThePort) {
  const auto config = CreateConfigFile("driver_create_si", "/nonexistent/ttyUSB9", "safe");
  const ProcessResult r = RunDriver("--domain 213 --id 1", config, kCrossing);
  EXPECT_TRUE(ExitedWith(r, 2, "single-integrator scenario"));
  EXPECT_EQ(r.output.find("ttyUSB9"), std::string::npos) << r.output;
}

TEST(DriverProcess, PortThatCannotBeOpenedExitsOneNamingIt) {
  const auto config = CreateConfigFile("driver_bad_port", "/nonexistent/ttyUSB9", "safe");
  EXPECT_TRUE(ExitedWith(RunDriver("--domain 212 --id 1", config), 1,
                         "serial port /nonexistent/ttyUSB9: cannot open"));
}

// The whole session on a fake Create: Start + Safe first, the wheel speeds of every command,
// never a command whose pose is invalid, a stop once commands stop, and SIGTERM.
TEST(DriverCreate, DrivesTheCommandsAndStopsTheRobot) {
  CreateRig rig("driver_create", "safe", 210, 2);
  FakeCreate& create = rig.create;
  SwarmSide& swarm = rig.swarm;

  // Start, Safe, and the robot held still before any command.
  ASSERT_TRUE(rig.WaitForSessionStart()) << rig.Trace();
  FakeCreate::Events ev = create.events();
  EXPECT_TRUE(ev[0].Is(OiEvent::kStart)) << Describe(ev);
  EXPECT_TRUE(ev[1].Is(OiEvent::kSafe)) << Describe(ev);
  EXPECT_TRUE(ev[2].IsDrive({0, 0})) << Describe(ev);
  ExpectRaw8N1(create.slave_fd(), B57600);
  ASSERT_TRUE(swarm.WaitForDriver(rig.log)) << ReadText(rig.log);

  struct Step {
    Command command;
    WheelSpeeds wheels;  // wheelbase 0.25 m: v_r = v + omega / 8, v_l = v - omega / 8
  };
  const Step steps[] = {
      {Unicycle(0.2, 0.8), {300, 100}},     // forward, turning left
      {Unicycle(-0.1, 0.0), {-100, -100}},  // backwards: negative speeds
      {Unicycle(0.0, -2.0), {-250, 250}},   // turning clockwise on the spot
      {Unicycle(0.4, 2.4), {500, 71}},      // right wheel 0.7 m/s: both scaled by 0.5 / 0.7
      {Unicycle(0.01, 0.0), {10, 10}},      // 0x0A bytes: output processing would mangle them
  };
  std::vector<WheelSpeeds> allowed = {{0, 0}};
  std::uint64_t k = 0;
  for (const Step& s : steps) {
    const std::size_t mark = create.events().size();
    allowed.push_back(s.wheels);
    swarm.PublishFrame(k, 2);
    swarm.PublishCommand(2, k, s.command);
    ASSERT_TRUE(rig.WaitForDrive(s.wheels, mark))
        << "no Drive Direct for step " << k << ": " << rig.Trace();
    ++k;
  }

  {  // This robot invalid in the command's frame: a stop, never the command's wheels.
    const std::size_t mark = create.events().size();
    swarm.PublishFrame(k, 2, /*valid=*/false);
    swarm.PublishCommand(2, k, Unicycle(0.15, 0.0));
    ASSERT_TRUE(rig.WaitForDrive({0, 0}, mark)) << rig.Trace();
    std::this_thread::sleep_for(300ms);
    for (const OiEvent& e : create.events()) EXPECT_FALSE(e.IsDrive({150, 150}));
    EXPECT_TRUE(WaitForText(rig.log, "stopped: invalid pose", 1s)) << ReadText(rig.log);
    ++k;
  }

  {  // Commands stop: a stop once command_timeout (0.5 s) has passed, the command refreshed
     // every 0.2 s until then.
    const std::size_t mark = create.events().size();
    allowed.push_back({300, 300});
    swarm.PublishFrame(k, 2);
    const auto sent = Clock::now();
    swarm.PublishCommand(2, k, Unicycle(0.3, 0.0));
    ASSERT_TRUE(rig.WaitForDrive({300, 300}, mark)) << rig.Trace();
    const auto stop = rig.WaitForDrive({0, 0}, mark);
    ASSERT_TRUE(stop) << rig.Trace();
    const auto elapsed = stop->time - sent;
    EXPECT_GE(elapsed, 500ms);
    int moving = 0;
    for (const OiEvent& e : create.events()) moving += e.IsDrive({300, 300}) && e.time < stop->time;
    EXPECT_GE(moving, 2) << "not refreshed: " << Describe(create.events());
    EXPECT_TRUE(WaitForText(rig.log, "stopped: stale command", 1s)) << ReadText(rig.log);
    ++k;
  }

  {  // SIGTERM while moving: Drive Direct 0 0, then Start (Passive mode), exit 0.
    allowed.push_back({200, 200});
    const std::size_t mark = create.events().size();
    swarm.PublishFrame(k, 2);
    swarm.PublishCommand(2, k, Unicycle(0.2, 0.0));
    ASSERT_TRUE(rig.WaitForDrive({200, 200}, mark)) << rig.Trace();
    rig.driver.Signal(SIGTERM);
    ASSERT_NO_FATAL_FAILURE(ExpectExitedStoppedAndPassive(rig));
  }

  ev = create.events();
  for (std::size_t i = 2; i + 1 < ev.size(); ++i) {
    EXPECT_TRUE(ev[i].Is(OiEvent::kDriveDirect)) << i << ": " << Describe(ev);
    EXPECT_NE(std::find(allowed.begin(), allowed.end(), ev[i].wheels), allowed.end())
        << ev[i].Describe() << " is no command's wheels";
  }
  for (const std::string& e : create.errors()) ADD_FAILURE() << e;
  const std::string out = ReadText(rig.log);
  EXPECT_NE(out.find("totals:"), std::string::npos) << out;
  EXPECT_NE(out.find("1 invalid pose"), std::string::npos) << out;
}

// Full mode, and the end of the run (RunControl finished) stops the robot and ends the session.
TEST(DriverCreate, FullModeAndTheRunsEnd) {
  CreateRig rig("driver_create_full", "full", 211, 1);
  ASSERT_TRUE(rig.WaitForSessionStart()) << rig.Trace();
  const FakeCreate::Events ev = rig.create.events();
  EXPECT_TRUE(ev[0].Is(OiEvent::kStart)) << Describe(ev);
  EXPECT_TRUE(ev[1].Is(OiEvent::kFull)) << Describe(ev);
  ASSERT_TRUE(rig.swarm.WaitForDriver(rig.log)) << ReadText(rig.log);
  rig.swarm.PublishFrame(0, 1);
  rig.swarm.PublishCommand(1, 0, Unicycle(0.2, 0.0));
  ASSERT_TRUE(rig.WaitForDrive({200, 200}, 2)) << rig.Trace();
  rig.swarm.PublishRunControl(0, runtime::RunState::kFinished);
  ASSERT_NO_FATAL_FAILURE(ExpectExitedStoppedAndPassive(rig));
  EXPECT_NE(ReadText(rig.log).find("run finished"), std::string::npos) << ReadText(rig.log);
  for (const std::string& e : rig.create.errors()) ADD_FAILURE() << e;
}

// ROS 2 cmd_vel for a differential-drive base: each command as a Twist, zeros at 2 Hz while
// stopped, a zero once commands stop, a zero on SIGTERM.
TEST(DriverRos2, PublishesTheCommandsAsTwistsAndZeroWhenStopped) {
  const auto config = ConfigFile("driver_ros2", "ros2.yaml",
                                 "kind: ros2_cmd_vel\ncommand_timeout: 0.5\npose_timeout: 1.0\n"
                                 "ros2_cmd_vel:\n  namespace: /robot1\n");
  SwarmSide swarm(214, kExp2);
  TwistReader twists(swarm.bus.participant(), "rt/robot1/cmd_vel");
  const auto log = config.parent_path() / "driver.log";
  Child driver("driver", DriverArgs(214, 1, config), log);
  ASSERT_TRUE(swarm.WaitForDriver(log)) << ReadText(log);
  ASSERT_TRUE(twists.reader.wait_for_publications(1, 20s)) << ReadText(log);
  ASSERT_TRUE(WaitForText(log, "cmd_vel subscriptions matched: 1", 20s)) << ReadText(log);

  // Stopped (no command yet): a zero Twist every 0.5 s.
  twists.Poll();
  const std::size_t idle_from = twists.received.size();
  std::this_thread::sleep_for(1600ms);
  twists.Poll();
  const std::size_t idle = twists.received.size() - idle_from;
  EXPECT_GE(idle, 2u);
  EXPECT_LE(idle, 5u);
  for (std::size_t i = idle_from; i < twists.received.size(); ++i) {
    EXPECT_TRUE(IsZero(twists.received[i].twist));
  }

  const std::vector<Command> commands = {Unicycle(0.3, -0.4), Unicycle(-0.2, 1.5)};
  Clock::time_point last_sent;
  std::size_t mark = 0;
  for (std::uint64_t k = 0; k < commands.size(); ++k) {
    mark = twists.received.size();
    swarm.PublishFrame(k, 1);
    last_sent = Clock::now();
    swarm.PublishCommand(1, k, commands[k]);
    ASSERT_TRUE(
        twists.WaitFor([&](const Twist& t) { return IsUnicycle(t, commands[k]); }, mark, 3s))
        << "no Twist for command " << k << "\n"
        << ReadText(log);
  }
  // Commands stop: a zero Twist once command_timeout (0.5 s) has passed.
  const auto zero = twists.WaitFor(IsZero, mark, 3s);
  ASSERT_TRUE(zero) << ReadText(log);
  EXPECT_GE(zero->time - last_sent, 500ms);

  // SIGTERM while moving: a zero Twist at once (before command_timeout could give one).
  swarm.PublishFrame(2, 1);
  swarm.PublishCommand(1, 2, Unicycle(0.1, 0.2));
  mark = twists.received.size();
  const auto moving =
      twists.WaitFor([](const Twist& t) { return IsUnicycle(t, Unicycle(0.1, 0.2)); }, mark, 3s);
  ASSERT_TRUE(moving) << ReadText(log);
  const auto stale_stops = [&] { return Occurrences(ReadText(log), "stopped: stale command"); };
  const std::size_t stale_before = stale_stops();
  driver.Signal(SIGTERM);
  const auto last = twists.WaitFor(IsZero, mark, 5s);
  ASSERT_TRUE(last) << ReadText(log);
  EXPECT_EQ(WaitExit(driver, 5000ms), std::optional<int>(0)) << ReadText(log);
  EXPECT_NE(ReadText(log).find("stop signal"), std::string::npos);
  // The zero came from the signal, not from command_timeout expiring first.
  EXPECT_EQ(stale_stops(), stale_before) << ReadText(log);

  twists.Poll();
  for (const auto& r : twists.received) {
    const Twist& t = r.twist;
    EXPECT_TRUE(IsZero(t) || IsUnicycle(t, commands[0]) || IsUnicycle(t, commands[1]) ||
                IsUnicycle(t, Unicycle(0.1, 0.2)))
        << "unexpected Twist " << t.linear.x << " " << t.angular.z;
  }
}

// A holonomic base (single-integrator scenario) on another ROS 2 domain: world-frame (vx, vy)
// rotated into the body frame with the robot's heading.
TEST(DriverRos2, HolonomicBaseOnItsOwnRosDomain) {
  const auto config = ConfigFile("driver_ros2_holonomic", "ros2.yaml",
                                 "kind: ros2_cmd_vel\npose_timeout: 1.0\n"
                                 "ros2_cmd_vel: {namespace: /holo, topic: vel, domain: 216}\n");
  SwarmSide swarm(215, kCrossing);
  dds::Participant ros(216);
  TwistReader twists(ros, "rt/holo/vel");
  TwistReader swarm_domain(swarm.bus.participant(), "rt/holo/vel");
  const auto log = config.parent_path() / "driver.log";
  Child driver("driver", DriverArgs(215, 3, config, kCrossing), log);
  ASSERT_TRUE(swarm.WaitForDriver(log)) << ReadText(log);
  ASSERT_TRUE(WaitForText(log, "cmd_vel subscriptions matched: 1", 20s)) << ReadText(log);

  const Command c{0.2, 0.1, 0, 0};
  struct Step {
    double heading_rad;
    double x, y;  // body frame
  };
  const Step steps[] = {{M_PI / 2, 0.1, -0.2}, {M_PI, -0.2, -0.1}};
  for (std::uint64_t k = 0; k < 2; ++k) {
    const Step& s = steps[k];
    const std::size_t mark = twists.received.size();
    swarm.PublishFrame(k, 3, true, s.heading_rad);
    swarm.PublishCommand(3, k, c);
    const auto got = twists.WaitFor(
        [&](const Twist& t) {
          return std::abs(t.linear.x - s.x) < 1e-12 && std::abs(t.linear.y - s.y) < 1e-12 &&
                 t.angular.z == 0 && t.linear.z == 0;
        },
        mark, 3s);
    ASSERT_TRUE(got) << "no Twist for heading " << s.heading_rad << "\n" << ReadText(log);
  }
  EXPECT_EQ(swarm_domain.reader.matched_publications(), 0u);
  driver.Signal(SIGTERM);
  EXPECT_EQ(WaitExit(driver, 5000ms), std::optional<int>(0)) << ReadText(log);
}

// --- The emergency stop (swarm/estop) ---

const WheelSpeeds kTurnLeft{300, 100};  // Unicycle(0.2, 0.8) at wheelbase 0.25 m

/// Moves robot `id` with frame and command `k` (Unicycle(0.2, 0.8)).
void Move(SwarmSide& swarm, int id, std::uint64_t k) {
  swarm.PublishFrame(k, id);
  swarm.PublishCommand(id, k, Unicycle(0.2, 0.8));
}

/// No Drive Direct other than 0 0 from event `from` on.
::testing::AssertionResult OnlyZerosFrom(const FakeCreate::Events& ev, std::size_t from) {
  for (std::size_t i = from; i < ev.size(); ++i) {
    if (ev[i].op == OiEvent::kDriveDirect && !ev[i].IsDrive({0, 0})) {
      return ::testing::AssertionFailure() << "event " << i << " moves: " << Describe(ev);
    }
  }
  return ::testing::AssertionSuccess();
}

/// Commands `k0`.. while stopped: the driver says it ignores them (its reader keeps the newest
/// command only, so how many it saw is not fixed), and the wheels stay at 0 0 from `from` on.
void ExpectIgnored(CreateRig& rig, std::uint64_t k0, std::size_t from) {
  for (std::uint64_t k = k0; k < k0 + 3; ++k) Move(rig.swarm, 2, k);
  ASSERT_TRUE(WaitForText(rig.log, "under the emergency stop", 10s)) << rig.Trace();
  EXPECT_TRUE(OnlyZerosFrom(rig.create.events(), from));
}

// Drive Direct 0 0 on receipt of the stop (not at the next refresh or command timeout),
// commands ignored while it holds, and new commands move the robot once it is released.
TEST(DriverEStop, CreateZerosOnReceiptAndIgnoresCommandsUntilReleased) {
  CreateRig rig("estop_create", "safe", 60, 2);
  ASSERT_TRUE(rig.WaitForSessionStart()) << rig.Trace();
  ASSERT_TRUE(rig.swarm.WaitForDriver(rig.log)) << ReadText(rig.log);
  Move(rig.swarm, 2, 0);
  ASSERT_TRUE(rig.WaitForDrive(kTurnLeft, 0)) << rig.Trace();

  const std::size_t mark = rig.create.events().size();
  rig.swarm.estop.Publish(StopOf(rig.swarm.estop, true));
  const auto zero = rig.WaitForDrive({0, 0}, mark);
  ASSERT_TRUE(zero) << rig.Trace();
  ASSERT_TRUE(WaitForText(rig.log, "stopped: emergency stop", 5s)) << rig.Trace();
  const std::size_t zero_at = rig.create.events().size() - 1;
  ASSERT_NO_FATAL_FAILURE(ExpectIgnored(rig, 1, mark));

  rig.swarm.estop.Publish(StopOf(rig.swarm.estop, false));
  ASSERT_TRUE(WaitForText(rig.log, "emergency stop released for robot 2", 5s)) << rig.Trace();
  const std::size_t released_at = rig.create.events().size();
  EXPECT_TRUE(OnlyZerosFrom(rig.create.events(), zero_at));  // release alone moves nothing
  Move(rig.swarm, 2, 10);
  ASSERT_TRUE(rig.WaitForDrive(kTurnLeft, released_at)) << rig.Trace();

  rig.driver.Signal(SIGTERM);
  ASSERT_NO_FATAL_FAILURE(ExpectExitedStoppedAndPassive(rig));
  for (const std::string& e : rig.create.errors()) ADD_FAILURE() << e;
}

// A stop latched before the driver starts, by `swarm estop`, which has exited since: the test's
// swarm side (an agent's latch) holds it. The driver never moves until the release.
TEST(DriverEStop, StopLatchedBeforeTheDriverStarts) {
  FakeCreate create;
  const auto dir = TestDir("estop_latched");
  const auto config = WriteFile(dir / "create.yaml", CreateConfig(create.path(), "safe"));
  const auto log = dir / "driver.log";
  SwarmSide swarm(61, kExp2);
  // The swarm side re-publishes the stop, as every holder does, while the command waits for it.
  std::atomic<bool> issuing{true};
  std::thread holder([&] {
    while (issuing) {
      swarm.estop.Poll();
      std::this_thread::sleep_for(1ms);
    }
  });
  const ProcessResult issued = RunCommand(Program("swarm") + " estop --domain 61 --robots 2 " +
                                          "--reason 'latched before the driver'");
  issuing = false;
  holder.join();
  ASSERT_EQ(issued.exit_code, 0) << issued.output;
  EXPECT_NE(issued.output.find("acknowledged by 1 reader(s); re-published (latched) by 1 of 1"),
            std::string::npos)
      << issued.output;
  ASSERT_TRUE(swarm.estop.Stops(2));

  Child driver("driver", DriverArgs(61, 2, config), log);
  ASSERT_TRUE(swarm.WaitForDriver(log)) << ReadText(log);
  ASSERT_TRUE(WaitForText(log, "EMERGENCY STOP engaged for robot(s) 2", 10s)) << ReadText(log);
  for (std::uint64_t k = 0; k < 3; ++k) Move(swarm, 2, k);
  ASSERT_TRUE(WaitForText(log, "under the emergency stop", 10s)) << ReadText(log);

  swarm.estop.Publish(StopOf(swarm.estop, false));
  ASSERT_TRUE(WaitForText(log, "emergency stop released for robot 2", 5s)) << ReadText(log);
  const std::size_t released_at = create.events().size();
  EXPECT_TRUE(OnlyZerosFrom(create.events(), 0));  // every command sent so far ignored
  Move(swarm, 2, 10);
  ASSERT_TRUE(
      create.WaitFor([](const OiEvent& e) { return e.IsDrive(kTurnLeft); }, released_at, 5s))
      << Describe(create.events()) << ReadText(log);
  driver.Signal(SIGTERM);
  EXPECT_EQ(WaitExit(driver, 5000ms), std::optional<int>(0)) << ReadText(log);
}

// The driver acts on swarm/estop alone: with the processes that fed it (world, agent) gone, a
// stop from a third process still zeroes it at once, before its command timeout (2 s) would.
TEST(DriverEStop, ReachesTheDriverWhenTheAgentAndWorldAreGone) {
  FakeCreate create;
  const auto dir = TestDir("estop_orphan");
  const auto config = WriteFile(dir / "create.yaml",
                                "kind: create_oi\ncommand_timeout: 2.0\npose_timeout: 1.0\n"
                                "create_oi:\n  port: " +
                                    create.path() + "\n  baud: 57600\n  wheelbase: 0.25\n");
  const auto log = dir / "driver.log";
  std::optional<SwarmSide> swarm(std::in_place, 62, kExp2);
  runtime::Bus issuer_bus(swarm->bus.participant().domain());  // one Domain per id a process
  runtime::StopLatch issuer(issuer_bus, "");
  Child driver("driver", DriverArgs(62, 2, config), log);
  ASSERT_TRUE(swarm->WaitForDriver(log)) << ReadText(log);
  ASSERT_TRUE(issuer.writer().wait_for_subscriptions(2, 20s));  // the driver's, the swarm's
  Move(*swarm, 2, 0);
  ASSERT_TRUE(create.WaitFor([](const OiEvent& e) { return e.IsDrive(kTurnLeft); }, 0, 5s))
      << Describe(create.events()) << ReadText(log);

  swarm.reset();  // world and agent gone, and the latch they held
  const std::size_t mark = create.events().size();
  issuer.Publish(StopOf(issuer, true));
  ASSERT_TRUE(create.WaitFor(
      [](const OiEvent& e) {
        return e.IsDrive({0, 0});
      },
      mark, 5s))
      << Describe(create.events()) << ReadText(log);
  ASSERT_TRUE(WaitForText(log, "stopped: emergency stop", 5s)) << ReadText(log);
  EXPECT_EQ(Occurrences(ReadText(log), "stopped: stale"), 0u) << ReadText(log);
  driver.Signal(SIGTERM);
  EXPECT_EQ(WaitExit(driver, 5000ms), std::optional<int>(0)) << ReadText(log);
}

// ROS 2 cmd_vel: a stop of other robots leaves this one moving; one that covers it gives a zero
// Twist on receipt and nothing else until the release; then commands pass again.
TEST(DriverEStop, Ros2ZeroTwistOnReceiptAndScopedStops) {
  const auto config = ConfigFile("estop_ros2", "ros2.yaml",
                                 "kind: ros2_cmd_vel\ncommand_timeout: 0.5\npose_timeout: 1.0\n"
                                 "ros2_cmd_vel:\n  namespace: /robot1\n");
  SwarmSide swarm(63, kExp2);
  TwistReader twists(swarm.bus.participant(), "rt/robot1/cmd_vel");
  const auto log = config.parent_path() / "driver.log";
  Child driver("driver", DriverArgs(63, 1, config), log);
  ASSERT_TRUE(swarm.WaitForDriver(log)) << ReadText(log);
  ASSERT_TRUE(twists.reader.wait_for_publications(1, 20s)) << ReadText(log);
  ASSERT_TRUE(WaitForText(log, "cmd_vel subscriptions matched: 1", 20s)) << ReadText(log);
  const Command go = Unicycle(0.2, 0.8);
  const auto moves = [&](const Twist& t) { return IsUnicycle(t, go); };
  std::uint64_t k = 0;
  const auto move_and_see = [&] {
    const std::size_t mark = twists.received.size();
    swarm.PublishFrame(k, 1);
    swarm.PublishCommand(1, k++, go);
    return twists.WaitFor(moves, mark, 5s).has_value();
  };
  ASSERT_TRUE(move_and_see()) << ReadText(log);

  swarm.estop.Publish(StopOf(swarm.estop, true, {2, 3}));  // not this robot
  ASSERT_TRUE(WaitForText(log, "EMERGENCY STOP engaged for robot(s) 2, 3", 5s)) << ReadText(log);
  ASSERT_TRUE(move_and_see()) << ReadText(log);

  twists.Poll();
  const std::size_t mark = twists.received.size();
  swarm.estop.Publish(StopOf(swarm.estop, true, {1, 2, 3}));
  ASSERT_TRUE(twists.WaitFor(IsZero, mark, 5s)) << ReadText(log);
  for (int i = 0; i < 3; ++i) {
    swarm.PublishFrame(k, 1);
    swarm.PublishCommand(1, k++, go);
  }
  ASSERT_TRUE(WaitForText(log, "under the emergency stop", 5s)) << ReadText(log);
  swarm.estop.Publish(StopOf(swarm.estop, false));
  ASSERT_TRUE(WaitForText(log, "emergency stop released for robot 1", 5s)) << ReadText(log);
  twists.Poll();
  for (std::size_t i = mark; i < twists.received.size(); ++i) {
    EXPECT_TRUE(IsZero(twists.received[i].twist)) << "Twist " << i << " while stopped";
  }
  ASSERT_TRUE(move_and_see()) << ReadText(log);
  driver.Signal(SIGTERM);
  EXPECT_EQ(WaitExit(driver, 5000ms), std::optional<int>(0)) << ReadText(log);
}

}  // namespace
}  // namespace swarm::testing
