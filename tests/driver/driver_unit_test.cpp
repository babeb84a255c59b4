// swarm-driver's parts in-process: the command gate's rules, the Open Interface bytes, the
// Twist mapping, the config loader's errors, and the serial port on a pseudo-terminal.
#include <gtest/gtest.h>
#include <poll.h>
#include <pty.h>
#include <unistd.h>

#include <cmath>
#include <ostream>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "swarm/driver/actuator.hpp"
#include "swarm/driver/config.hpp"
#include "swarm/driver/gate.hpp"
#include "swarm/driver/oi.hpp"
#include "swarm/driver/serial.hpp"

namespace swarm::driver {
namespace oi {
// For readable failures.
void PrintTo(const WheelSpeeds& w, std::ostream* os) {
  *os << "{right " << w.right_mmps << ", left " << w.left_mmps << "} mm/s";
}
}  // namespace oi
namespace {

constexpr std::int64_t Ms(double ms) { return static_cast<std::int64_t>(ms * 1'000'000); }

Command Unicycle(double v, double omega) { return Command{0, 0, v, omega}; }

void ExpectCommandEq(const Command& got, const Command& want) {
  EXPECT_EQ(got.vx_mps, want.vx_mps);
  EXPECT_EQ(got.vy_mps, want.vy_mps);
  EXPECT_EQ(got.v_mps, want.v_mps);
  EXPECT_EQ(got.omega_radps, want.omega_radps);
}

void ExpectStopped(const GateOutput& out, GateStatus status) {
  EXPECT_EQ(out.status, status) << Describe(out.status);
  ExpectCommandEq(out.command, Command{});
}

// command_timeout 0.5 s, pose_timeout 0.1 s unless a test says otherwise.
CommandGate DefaultGate() { return CommandGate(0.5, 0.1); }

TEST(DriverGate, NothingPassesBeforeTheFirstCommand) {
  CommandGate gate = DefaultGate();
  ExpectStopped(gate.Evaluate(0), GateStatus::kNoCommand);
  gate.OnFrame(0, true, 0.0, Ms(1));
  ExpectStopped(gate.Evaluate(Ms(2)), GateStatus::kNoCommand);
}

TEST(DriverGate, CommandOfAValidFreshFramePassesOnceFresh) {
  CommandGate gate = DefaultGate();
  gate.OnFrame(5, true, 0.3, 0);
  gate.OnCommand(5, Unicycle(0.2, 0.1), Ms(1));
  const GateOutput first = gate.Evaluate(Ms(2));
  EXPECT_EQ(first.status, GateStatus::kMoving);
  ExpectCommandEq(first.command, Unicycle(0.2, 0.1));
  EXPECT_TRUE(first.fresh);
  EXPECT_EQ(first.heading_rad, 0.3);
  const GateOutput again = gate.Evaluate(Ms(3));
  EXPECT_EQ(again.status, GateStatus::kMoving);
  EXPECT_FALSE(again.fresh);
  EXPECT_EQ(gate.counts().accepted, 1);
  // A single integrator's command (vx only) is not zero either.
  gate.OnFrame(6, true, 0.3, Ms(4));
  gate.OnCommand(6, Command{0.1, 0, 0, 0}, Ms(4));
  EXPECT_EQ(gate.Evaluate(Ms(5)).status, GateStatus::kMoving);
}

TEST(DriverGate, InvalidOwnPoseStopsAtOnceAndNeverPassesTheCommand) {
  CommandGate gate = DefaultGate();
  gate.OnFrame(4, true, 0.0, 0);
  gate.OnCommand(4, Unicycle(0.2, 0.0), Ms(1));
  ASSERT_EQ(gate.Evaluate(Ms(2)).status, GateStatus::kMoving);
  // Frame 5 has this robot invalid: its command is dropped and the older one ends too.
  gate.OnFrame(5, false, 0.0, Ms(10));
  gate.OnCommand(5, Unicycle(0.3, 0.0), Ms(11));
  ExpectStopped(gate.Evaluate(Ms(12)), GateStatus::kInvalidPose);
  ExpectStopped(gate.Evaluate(Ms(20)), GateStatus::kInvalidPose);
  EXPECT_EQ(gate.counts().invalid_pose, 1);
}

TEST(DriverGate, CommandBeforeItsFrameIsDeferredKeepingThePreviousOutput) {
  CommandGate gate = DefaultGate();
  gate.OnCommand(7, Unicycle(0.1, 0.0), 0);
  ExpectStopped(gate.Evaluate(Ms(1)), GateStatus::kNoCommand);
  gate.OnFrame(7, true, 0.0, Ms(5));
  GateOutput out = gate.Evaluate(Ms(6));
  EXPECT_EQ(out.status, GateStatus::kMoving);
  EXPECT_TRUE(out.fresh);
  ExpectCommandEq(out.command, Unicycle(0.1, 0.0));
  // Command 8 ahead of frame 8: command 7 (valid) keeps going meanwhile.
  gate.OnCommand(8, Unicycle(0.2, 0.0), Ms(10));
  out = gate.Evaluate(Ms(11));
  EXPECT_EQ(out.status, GateStatus::kMoving);
  EXPECT_FALSE(out.fresh);
  ExpectCommandEq(out.command, Unicycle(0.1, 0.0));
  gate.OnFrame(8, true, 0.0, Ms(12));
  out = gate.Evaluate(Ms(13));
  EXPECT_TRUE(out.fresh);
  ExpectCommandEq(out.command, Unicycle(0.2, 0.0));
  EXPECT_EQ(gate.counts().accepted, 2);
}

TEST(DriverGate, DeferredCommandIsDroppedOncePoseTimeoutPasses) {
  CommandGate gate = DefaultGate();
  gate.OnCommand(7, Unicycle(0.1, 0.0), 0);
  ExpectStopped(gate.Evaluate(Ms(100)), GateStatus::kNoCommand);  // exactly the timeout: waits
  ExpectStopped(gate.Evaluate(Ms(100) + 1), GateStatus::kStalePose);
  EXPECT_EQ(gate.counts().stale_pose, 1);
  gate.OnFrame(7, true, 0.0, Ms(102));  // too late: the command is gone
  ExpectStopped(gate.Evaluate(Ms(103)), GateStatus::kStalePose);
  EXPECT_EQ(gate.counts().accepted, 0);
}

TEST(DriverGate, CommandWhoseFrameWasSkippedIsDroppedAtOnce) {
  CommandGate gate = DefaultGate();
  gate.OnFrame(8, true, 0.0, 0);
  gate.OnCommand(7, Unicycle(0.1, 0.0), Ms(1));  // frame 7 never came; it will not come now
  ExpectStopped(gate.Evaluate(Ms(1)), GateStatus::kStalePose);
  EXPECT_EQ(gate.counts().stale_pose, 1);
}

TEST(DriverGate, CommandStopsPassingOnceItsFrameIsOlderThanPoseTimeout) {
  CommandGate gate = DefaultGate();
  // Poses stop: the command's frame ages out, no newer one came.
  gate.OnFrame(5, true, 0.0, 0);
  gate.OnCommand(5, Unicycle(0.1, 0.0), Ms(50));
  EXPECT_EQ(gate.Evaluate(Ms(100)).status, GateStatus::kMoving);
  ExpectStopped(gate.Evaluate(Ms(100) + 1), GateStatus::kStalePose);
  EXPECT_EQ(gate.counts().stale_pose, 1);
  // Commands stop while poses flow: newer frames do not make command 6's pose fresh, and it
  // is the command that is stale.
  gate.OnFrame(6, true, 0.0, Ms(200));
  gate.OnCommand(6, Unicycle(0.1, 0.0), Ms(201));
  EXPECT_EQ(gate.Evaluate(Ms(202)).status, GateStatus::kMoving);
  gate.OnFrame(7, true, 0.0, Ms(290));
  EXPECT_EQ(gate.Evaluate(Ms(300)).status, GateStatus::kMoving);
  ExpectStopped(gate.Evaluate(Ms(300) + 1), GateStatus::kStaleCommand);
  EXPECT_EQ(gate.counts().stale_command, 1);
  // A command arriving when its frame is already older than pose_timeout never passes.
  gate.OnCommand(7, Unicycle(0.1, 0.0), Ms(391));
  ExpectStopped(gate.Evaluate(Ms(391)), GateStatus::kStalePose);
  EXPECT_EQ(gate.counts().accepted, 2);
  EXPECT_EQ(gate.counts().stale_pose, 2);
}

TEST(DriverGate, CommandStopsPassingAfterCommandTimeout) {
  CommandGate gate(0.5, 10.0);  // pose_timeout long: only the command's age matters
  gate.OnFrame(5, true, 0.0, 0);
  gate.OnCommand(5, Unicycle(0.1, 0.0), 0);
  EXPECT_EQ(gate.Evaluate(Ms(500)).status, GateStatus::kMoving);
  ExpectStopped(gate.Evaluate(Ms(500) + 1), GateStatus::kStaleCommand);
  EXPECT_EQ(gate.counts().stale_command, 1);
  // A fresh command passes again.
  gate.OnFrame(6, true, 0.0, Ms(600));
  gate.OnCommand(6, Unicycle(0.2, 0.0), Ms(601));
  EXPECT_EQ(gate.Evaluate(Ms(602)).status, GateStatus::kMoving);
}

TEST(DriverGate, ZeroCommandAlwaysPassesAtOnce) {
  CommandGate gate = DefaultGate();
  // No frame at all, or an invalid one: a zero still passes.
  gate.OnCommand(3, Command{}, 0);
  GateOutput out = gate.Evaluate(Ms(1));
  ExpectStopped(out, GateStatus::kCommandedZero);
  EXPECT_TRUE(out.fresh);
  gate.OnFrame(4, false, 0.0, Ms(2));
  gate.OnCommand(4, Command{}, Ms(2));
  ExpectStopped(gate.Evaluate(Ms(3)), GateStatus::kCommandedZero);
  // A zero supersedes a moving command and a deferred one at once.
  gate.OnFrame(5, true, 0.0, Ms(10));
  gate.OnCommand(5, Unicycle(0.2, 0.0), Ms(10));
  ASSERT_EQ(gate.Evaluate(Ms(11)).status, GateStatus::kMoving);
  gate.OnCommand(6, Unicycle(0.3, 0.0), Ms(12));  // deferred, frame 6 not here
  gate.OnCommand(6, Command{}, Ms(13));
  ExpectStopped(gate.Evaluate(Ms(14)), GateStatus::kCommandedZero);
  gate.OnFrame(6, true, 0.0, Ms(15));  // the deferred command does not come back
  ExpectStopped(gate.Evaluate(Ms(16)), GateStatus::kCommandedZero);
  // A zero expiring drops nothing.
  ExpectStopped(gate.Evaluate(Ms(13 + 501)), GateStatus::kStaleCommand);
  EXPECT_EQ(gate.counts().zero, 3);
  EXPECT_EQ(gate.counts().stale_command, 0);
  EXPECT_EQ(gate.counts().stale_pose, 0);
}

TEST(DriverGate, DeferredCommandReplacedBeforeItsFrameCountsAsStalePose) {
  CommandGate gate = DefaultGate();
  gate.OnCommand(7, Unicycle(0.1, 0.0), 0);
  gate.OnCommand(8, Unicycle(0.2, 0.0), Ms(10));
  EXPECT_EQ(gate.counts().stale_pose, 1);
  ExpectStopped(gate.Evaluate(Ms(11)), GateStatus::kStalePose);
  gate.OnFrame(8, true, 0.0, Ms(12));
  const GateOutput out = gate.Evaluate(Ms(13));
  EXPECT_EQ(out.status, GateStatus::kMoving);
  ExpectCommandEq(out.command, Unicycle(0.2, 0.0));
  // A deferred command whose frame came in the meantime is judged, not counted as replaced.
  gate.OnCommand(9, Unicycle(0.3, 0.0), Ms(20));
  gate.OnFrame(9, true, 0.0, Ms(21));
  gate.OnCommand(10, Unicycle(0.4, 0.0), Ms(22));
  EXPECT_EQ(gate.counts().stale_pose, 1);
  EXPECT_EQ(gate.counts().accepted, 2);
}

TEST(DriverGate, HeadingIsTheNewestValidFrames) {
  CommandGate gate(0.5, 1.0);
  gate.OnFrame(5, true, 0.1, 0);
  gate.OnCommand(5, Command{0.2, 0, 0, 0}, Ms(1));
  EXPECT_EQ(gate.Evaluate(Ms(2)).heading_rad, 0.1);
  gate.OnFrame(6, true, 0.2, Ms(10));
  EXPECT_EQ(gate.Evaluate(Ms(11)).heading_rad, 0.2);
  gate.OnFrame(7, false, 9.0, Ms(20));  // invalid: its heading is not used
  const GateOutput out = gate.Evaluate(Ms(21));
  EXPECT_EQ(out.status, GateStatus::kMoving);
  EXPECT_EQ(out.heading_rad, 0.2);
}

TEST(DriverOi, WheelSpeedsOfUnicycleCommands) {
  EXPECT_EQ(oi::WheelSpeedsFor(0.2, 0.0, 0.235, 0.5), (oi::WheelSpeeds{200, 200}));
  // v_r = v + omega b/2 = 0.2 + 0.8 * 0.125, v_l = 0.2 - 0.1.
  EXPECT_EQ(oi::WheelSpeedsFor(0.2, 0.8, 0.25, 0.5), (oi::WheelSpeeds{300, 100}));
  EXPECT_EQ(oi::WheelSpeedsFor(0.0, -2.0, 0.25, 0.5), (oi::WheelSpeeds{-250, 250}));
  EXPECT_EQ(oi::WheelSpeedsFor(-0.1, 0.0, 0.258, 0.5), (oi::WheelSpeeds{-100, -100}));
  EXPECT_EQ(oi::WheelSpeedsFor(0.0, 0.0, 0.235, 0.5), (oi::WheelSpeeds{0, 0}));
  // Nearest mm/s: 0.1 + 1.0 * 0.1175 = 0.2175 -> 217 or 218, 0.1 - 0.1175 -> -18 or -17.
  const oi::WheelSpeeds w = oi::WheelSpeedsFor(0.1, 1.0, 0.235, 0.5);
  EXPECT_NEAR(w.right_mmps, 217.5, 0.5);
  EXPECT_NEAR(w.left_mmps, -17.5, 0.5);
}

TEST(DriverOi, FasterWheelScaledToTheLimitKeepingTheTurningRadius) {
  // v_r = 0.4 + 2.4 * 0.125 = 0.7, v_l = 0.1: both times 0.5 / 0.7.
  EXPECT_EQ(oi::WheelSpeedsFor(0.4, 2.4, 0.25, 0.5), (oi::WheelSpeeds{500, 71}));
  EXPECT_EQ(oi::WheelSpeedsFor(-0.4, -2.4, 0.25, 0.5), (oi::WheelSpeeds{-500, -71}));
  // At the limit: unchanged; a lower configured limit scales to it.
  EXPECT_EQ(oi::WheelSpeedsFor(0.2, 0.8, 0.25, 0.3), (oi::WheelSpeeds{300, 100}));
  EXPECT_EQ(oi::WheelSpeedsFor(0.4, 0.0, 0.25, 0.3), (oi::WheelSpeeds{300, 300}));
  // Far outside the range: still within the OI's +-500, same ratio (-17.5 / 217.5).
  const oi::WheelSpeeds w = oi::WheelSpeedsFor(100.0, 1000.0, 0.235, 0.5);
  EXPECT_EQ(w.right_mmps, 500);
  EXPECT_EQ(w.left_mmps, std::lround(500.0 * (100.0 - 117.5) / (100.0 + 117.5)));
  EXPECT_EQ(oi::WheelSpeedsFor(-5.0, 0.0, 0.235, 0.5), (oi::WheelSpeeds{-500, -500}));
  // The turning radius v / omega = b/2 (v_r + v_l) / (v_r - v_l) is kept.
  const oi::WheelSpeeds s = oi::WheelSpeedsFor(0.45, 1.6, 0.235, 0.5);
  ASSERT_EQ(s.right_mmps, 500);
  const double radius = 0.1175 * (s.right_mmps + s.left_mmps) / (s.right_mmps - s.left_mmps);
  EXPECT_NEAR(radius, 0.45 / 1.6, 0.003);
}

TEST(DriverOi, DriveDirectIsRightThenLeftBigEndianTwosComplement) {
  using Bytes = std::array<std::uint8_t, 5>;
  EXPECT_EQ(oi::DriveDirect({300, 100}), (Bytes{145, 0x01, 0x2C, 0x00, 0x64}));
  EXPECT_EQ(oi::DriveDirect({-100, -500}), (Bytes{145, 0xFF, 0x9C, 0xFE, 0x0C}));
  EXPECT_EQ(oi::DriveDirect({-1, 500}), (Bytes{145, 0xFF, 0xFF, 0x01, 0xF4}));
  EXPECT_EQ(oi::DriveDirect({}), (Bytes{145, 0, 0, 0, 0}));
}

TEST(DriverOi, SessionOpensWithStartAndModeAndEndsStoppedInPassive) {
  using Two = std::array<std::uint8_t, 2>;
  EXPECT_EQ(oi::StartSession(OiMode::kSafe), (Two{128, 131}));
  EXPECT_EQ(oi::StartSession(OiMode::kFull), (Two{128, 132}));
  EXPECT_EQ(oi::EndSession(), (std::array<std::uint8_t, 6>{145, 0, 0, 0, 0, 128}));
}

TEST(DriverOi, DecoderReadsBackWhatTheDriverSendsAndFlagsOtherBytes) {
  using Op = oi::Received::Op;
  using Kind = oi::Decoder::Step::Kind;
  std::vector<std::uint8_t> bytes;
  const auto add = [&](const auto& b) { bytes.insert(bytes.end(), b.begin(), b.end()); };
  add(oi::StartSession(OiMode::kFull));
  add(oi::DriveDirect({-500, 37}));
  bytes.push_back(7);  // no opcode
  add(oi::EndSession());
  oi::Decoder decoder;
  std::vector<oi::Received> got;
  std::vector<std::uint8_t> unknown;
  for (std::uint8_t b : bytes) {
    const auto step = decoder.Feed(b);
    if (step.kind == Kind::kCommand) got.push_back(step.command);
    if (step.kind == Kind::kUnknownOpcode) unknown.push_back(step.byte);
  }
  EXPECT_FALSE(decoder.InCommand());
  ASSERT_EQ(got.size(), 5u);
  EXPECT_EQ(got[0].op, Op::kStart);
  EXPECT_EQ(got[1].op, Op::kFull);
  EXPECT_EQ(got[2].op, Op::kDriveDirect);
  EXPECT_EQ(got[2].wheels, (oi::WheelSpeeds{-500, 37}));
  EXPECT_EQ(got[3].wheels, (oi::WheelSpeeds{0, 0}));
  EXPECT_EQ(got[4].op, Op::kStart);
  EXPECT_EQ(unknown, std::vector<std::uint8_t>{7});
  // Inside a Drive Direct every byte is data, opcodes' values included.
  EXPECT_EQ(decoder.Feed(oi::kDriveDirect).kind, Kind::kNeedMore);
  for (std::uint8_t b : {oi::kStart, oi::kSafe, oi::kFull}) {
    EXPECT_EQ(decoder.Feed(b).kind, Kind::kNeedMore);
  }
  const auto last = decoder.Feed(oi::kDriveDirect);
  ASSERT_EQ(last.kind, Kind::kCommand);
  EXPECT_EQ(last.command.wheels, (oi::WheelSpeeds{-32637, -31599}));  // 0x8083, 0x8491
}

TEST(DriverTwist, UnicycleIsLinearXAndAngularZ) {
  const auto t = TwistFor(RobotModel::kUnicycle, Unicycle(0.3, -0.4), 1.0);
  EXPECT_EQ(t.linear.x, 0.3);
  EXPECT_EQ(t.angular.z, -0.4);
  EXPECT_EQ(t.linear.y, 0.0);
  EXPECT_EQ(t.linear.z, 0.0);
  EXPECT_EQ(t.angular.x, 0.0);
  EXPECT_EQ(t.angular.y, 0.0);
}

TEST(DriverTwist, SingleIntegratorIsRotatedIntoTheBodyFrame) {
  const Command c{0.2, 0.1, 0, 0};
  auto t = TwistFor(RobotModel::kSingleIntegrator, c, 0.0);
  EXPECT_EQ(t.linear.x, 0.2);
  EXPECT_EQ(t.linear.y, 0.1);
  // Facing +y: world +x is the body's right (-y), world +y is ahead.
  t = TwistFor(RobotModel::kSingleIntegrator, c, M_PI / 2);
  EXPECT_NEAR(t.linear.x, 0.1, 1e-12);
  EXPECT_NEAR(t.linear.y, -0.2, 1e-12);
  t = TwistFor(RobotModel::kSingleIntegrator, c, M_PI);
  EXPECT_NEAR(t.linear.x, -0.2, 1e-12);
  EXPECT_NEAR(t.linear.y, -0.1, 1e-12);
  EXPECT_EQ(t.linear.z, 0.0);
  EXPECT_EQ(t.angular.z, 0.0);
}

TEST(DriverConfig, CreateOiWithDefaults) {
  const DriverConfig c = LoadDriverConfigText(
      "kind: create_oi\ncreate_oi:\n  port: /dev/ttyUSB0\n  baud: 115200\n  wheelbase: 0.235\n",
      "c.yaml");
  EXPECT_EQ(c.command_timeout_s, 0.5);
  EXPECT_EQ(c.pose_timeout_s, 0.1);
  const auto& oi = std::get<CreateOiConfig>(c.robot);
  EXPECT_EQ(oi.port, "/dev/ttyUSB0");
  EXPECT_EQ(oi.baud, 115200);
  EXPECT_EQ(oi.mode, OiMode::kSafe);
  EXPECT_EQ(oi.wheelbase_m, 0.235);
  EXPECT_EQ(oi.max_wheel_speed_mps, 0.5);
}

TEST(DriverConfig, CreateOiEveryField) {
  const DriverConfig c = LoadDriverConfigText(
      "kind: create_oi\ncommand_timeout: 0.25\npose_timeout: 0.05\ncreate_oi:\n"
      "  port: /dev/ttyS1\n  baud: 57600\n  mode: full\n  wheelbase: 0.258\n"
      "  max_wheel_speed: 0.3\n",
      "c.yaml");
  EXPECT_EQ(c.command_timeout_s, 0.25);
  EXPECT_EQ(c.pose_timeout_s, 0.05);
  const auto& oi = std::get<CreateOiConfig>(c.robot);
  EXPECT_EQ(oi.baud, 57600);
  EXPECT_EQ(oi.mode, OiMode::kFull);
  EXPECT_EQ(oi.wheelbase_m, 0.258);
  EXPECT_EQ(oi.max_wheel_speed_mps, 0.3);
}

TEST(DriverConfig, Ros2CmdVel) {
  DriverConfig c =
      LoadDriverConfigText("kind: ros2_cmd_vel\nros2_cmd_vel:\n  namespace: /robot1\n", "r.yaml");
  auto cv = std::get<CmdVelConfig>(c.robot);
  EXPECT_EQ(cv.dds_topic, "rt/robot1/cmd_vel");
  EXPECT_FALSE(cv.domain.has_value());
  c = LoadDriverConfigText(
      "kind: ros2_cmd_vel\nros2_cmd_vel: {namespace: /lab/tb4, topic: vel, domain: 7}\n", "r.yaml");
  cv = std::get<CmdVelConfig>(c.robot);
  EXPECT_EQ(cv.dds_topic, "rt/lab/tb4/vel");
  EXPECT_EQ(cv.domain, 7);
  c = LoadDriverConfigText("kind: ros2_cmd_vel\nros2_cmd_vel: {namespace: /}\n", "r.yaml");
  EXPECT_EQ(std::get<CmdVelConfig>(c.robot).dds_topic, "rt/cmd_vel");
}

struct BadConfig {
  std::string yaml;
  std::string message;  ///< The whole first part: "FILE:LINE:COL: FIELD[ = VALUE]: problem".
};

TEST(DriverConfig, ErrorsNameFileLineColumnFieldAndValue) {
  const std::string oi = "kind: create_oi\ncreate_oi:\n  port: /dev/ttyUSB0\n";
  const std::string ros = "kind: ros2_cmd_vel\nros2_cmd_vel:\n";
  const std::vector<BadConfig> cases = {
      {"kind: create_oi\nspeed: 1\n", "d.yaml:2:1: speed = 1: unknown field"},
      {"command_timeout: 1\n", "d.yaml:1:1: kind: is required"},
      {"kind: roomba\n", "d.yaml:1:7: kind = roomba: must be one of create_oi, ros2_cmd_vel"},
      {"kind: create_oi\n", "d.yaml:1:1: create_oi: is required"},
      {oi + "  baud: 115200\n  wheelbase: 0.2\nros2_cmd_vel: {namespace: /r}\n",
       "d.yaml:6:15: ros2_cmd_vel: is only allowed with kind: ros2_cmd_vel (kind is create_oi)"},
      {"kind: create_oi\ncreate_oi:\n  baud: 115200\n  wheelbase: 0.2\n",
       "d.yaml:3:3: create_oi.port: is required"},
      {oi + "  wheelbase: 0.2\n", "d.yaml:3:3: create_oi.baud: is required"},
      {oi + "  baud: 14400\n  wheelbase: 0.2\n",
       "d.yaml:4:9: create_oi.baud = 14400: must be one of the Open Interface's rates"},
      {oi + "  baud: fast\n  wheelbase: 0.2\n",
       "d.yaml:4:9: create_oi.baud = fast: must be an integer >= 0"},
      {oi + "  baud: 115200\n  mode: turbo\n  wheelbase: 0.2\n",
       "d.yaml:5:9: create_oi.mode = turbo: must be one of safe, full"},
      {oi + "  baud: 115200\n", "d.yaml:3:3: create_oi.wheelbase: is required"},
      {oi + "  baud: 115200\n  wheelbase: -0.2\n",
       "d.yaml:5:14: create_oi.wheelbase = -0.2: must be from 0.05 to 1"},
      {oi + "  baud: 115200\n  wheelbase: 235\n",
       "d.yaml:5:14: create_oi.wheelbase = 235: must be from 0.05 to 1"},
      {oi + "  baud: 115200\n  wheelbase: 0.2\n  max_wheel_speed: 0.6\n",
       "d.yaml:6:20: create_oi.max_wheel_speed = 0.6: must be <= 0.5 m/s"},
      {oi + "  baud: 115200\n  wheelbase: 0.2\n  speed: 1\n",
       "d.yaml:6:3: create_oi.speed = 1: unknown field"},
      {"kind: create_oi\ncommand_timeout: 0\n",
       "d.yaml:2:18: command_timeout = 0: must be from 0.01 to 2"},
      {"kind: create_oi\ncommand_timeout: 1e9\n",
       "d.yaml:2:18: command_timeout = 1e9: must be from 0.01 to 2"},
      {"kind: create_oi\npose_timeout: 5\n",
       "d.yaml:2:15: pose_timeout = 5: must be from 0.01 to 1"},
      {"kind: create_oi\npose_timeout: soon\n",
       "d.yaml:2:15: pose_timeout = soon: must be a number"},
      {ros + "  topic: cmd_vel\n", "d.yaml:3:3: ros2_cmd_vel.namespace: is required"},
      {ros + "  namespace: /1robot\n",
       "d.yaml:3:14: ros2_cmd_vel.namespace = /1robot: must be a ROS 2 namespace (\"/\" for none), "
       "but it has a token starting with a digit ('1robot')"},
      {ros + "  namespace: /robot1/\n",
       "d.yaml:3:14: ros2_cmd_vel.namespace = /robot1/: must be a ROS 2 namespace (\"/\" for "
       "none), "
       "but it ends with '/'"},
      {ros + "  namespace: /" + std::string(245, 'n') + "\n",
       "d.yaml:3:14: ros2_cmd_vel.namespace = /nnnnn"},
      {ros + "  namespace: /robot1\n  topic: cmd vel\n",
       "d.yaml:4:10: ros2_cmd_vel.topic = cmd vel: must be a ROS 2 topic name, but it contains ' ' "
       "(allowed: A-Z, a-z, 0-9, '_', '/')"},
      {ros + "  namespace: /robot1\n  topic: ~/cmd_vel\n",
       "d.yaml:4:10: ros2_cmd_vel.topic = ~/cmd_vel: must be a ROS 2 topic name, but it uses the "
       "substitution '~'"},
      {ros + "  namespace: /robot1\n  topic: " + std::string(70000, 't') + "\n",
       "d.yaml:4:10: ros2_cmd_vel.topic = ttttt"},
      {ros + "  namespace: /" + std::string(240, 'n') + "\n",  // with the default topic cmd_vel
       "d.yaml:3:3: ros2_cmd_vel.topic = cmd_vel: must be a ROS 2 topic name, but it is 249 "
       "characters long with its namespace; ROS 2 allows 247"},
      {ros + "  namespace: /robot1\n  domain: 300\n",
       "d.yaml:4:11: ros2_cmd_vel.domain = 300: must be a DDS domain id from 0 to 232"},
      {"kind: [create_oi\n", "d.yaml:2:1: "},
      {"- kind\n", "d.yaml:1:1: the file must be a YAML mapping of fields: `[kind]`"},
  };
  for (const BadConfig& c : cases) {
    try {
      LoadDriverConfigText(c.yaml, "d.yaml");
      ADD_FAILURE() << "accepted:\n" << c.yaml;
    } catch (const ConfigError& e) {
      EXPECT_EQ(std::string(e.what()).rfind(c.message, 0), 0u)
          << "got:  " << e.what() << "\nwant: " << c.message << "...\nfor:\n"
          << c.yaml;
    }
  }
}

TEST(DriverConfig, RosNamesAreBoundedByRos2sLengthLimits) {
  // 247 characters for a fully qualified topic name, 245 for a namespace (rmw's limits).
  const auto error = [](const std::string& ns, const std::string& topic) -> std::string {
    try {
      LoadDriverConfigText(
          "kind: ros2_cmd_vel\nros2_cmd_vel: {namespace: " + ns + ", topic: " + topic + "}\n",
          "d.yaml");
    } catch (const ConfigError& e) {
      return e.what();
    }
    return "";
  };
  const std::string ns = "/" + std::string(244, 'n');  // 245: the longest namespace
  EXPECT_EQ(error(ns, "x"), "");                       // 247: the longest topic name
  EXPECT_EQ(std::get<CmdVelConfig>(LoadDriverConfigText("kind: ros2_cmd_vel\nros2_cmd_vel: "
                                                        "{namespace: " +
                                                            ns + ", topic: x}\n",
                                                        "d.yaml")
                                       .robot)
                .dds_topic.size(),
            2u + 247u);
  EXPECT_NE(error(ns, "xy").find("ros2_cmd_vel.topic = xy: must be a ROS 2 topic name, but it is "
                                 "248 characters long with its namespace; ROS 2 allows 247"),
            std::string::npos);
  EXPECT_NE(error(ns + "n", "x").find("but it is 246 characters long; ROS 2 allows 245"),
            std::string::npos);
  EXPECT_NE(error("/", "/" + std::string(70000, 't'))
                .find("but it is 70001 characters long; ROS 2 allows 247"),
            std::string::npos);
}

TEST(DriverConfig, MissingFileIsNamed) {
  try {
    LoadDriverConfigFile("/nonexistent/driver.yaml");
    ADD_FAILURE() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/driver.yaml"), std::string::npos)
        << e.what();
  }
}

/// A pseudo-terminal pair; the slave's path stands in for a serial port.
struct Pty {
  Pty() {
    char name[256] = {};
    if (openpty(&master, &slave, name, nullptr, nullptr) != 0) throw std::runtime_error("openpty");
    path = name;
  }
  ~Pty() {
    ::close(master);
    ::close(slave);
  }
  int master = -1;
  int slave = -1;
  std::string path;
};

TEST(DriverSerial, WriteAllDeliversEveryByteInOrderThroughAFullBuffer) {
  Pty pty;
  SerialPort port(pty.path, 115200);
  // Far more than the pty's buffer: writes are partial or EAGAIN until the reader catches up.
  std::vector<std::uint8_t> bytes(1 << 20);
  for (std::size_t i = 0; i < bytes.size(); ++i) bytes[i] = static_cast<std::uint8_t>(i * 7);
  std::vector<std::uint8_t> got;
  std::thread reader([&] {
    std::uint8_t buf[4096];
    while (got.size() < bytes.size()) {
      pollfd p{pty.master, POLLIN, 0};
      if (::poll(&p, 1, 5000) <= 0) break;
      const ssize_t n = ::read(pty.master, buf, sizeof buf);
      if (n <= 0) break;
      got.insert(got.end(), buf, buf + n);
    }
  });
  port.WriteAll(bytes, std::chrono::milliseconds(10000));
  reader.join();
  EXPECT_TRUE(got == bytes) << got.size() << " of " << bytes.size() << " bytes, or out of order";
}

TEST(DriverSerial, StuckPortTimesOutNamingIt) {
  Pty pty;
  SerialPort port(pty.path, 57600);
  const std::vector<std::uint8_t> bytes(1 << 20, 0x55);  // nobody reads
  const auto start = std::chrono::steady_clock::now();
  try {
    port.WriteAll(bytes, std::chrono::milliseconds(200));
    ADD_FAILURE() << "no timeout";
  } catch (const SerialError& e) {
    EXPECT_NE(std::string(e.what()).find("serial port " + pty.path + ": write timed out"),
              std::string::npos)
        << e.what();
  }
  const auto elapsed = std::chrono::steady_clock::now() - start;
  EXPECT_GE(elapsed, std::chrono::milliseconds(190));
}

TEST(DriverSerial, OpenErrorsNameThePort) {
  const auto message = [](const std::string& path) {
    try {
      SerialPort port(path, 115200);
    } catch (const SerialError& e) {
      return std::string(e.what());
    }
    return std::string("opened");
  };
  EXPECT_EQ(
      message("/nonexistent/ttyUSB0").rfind("serial port /nonexistent/ttyUSB0: cannot open", 0),
      0u);
  EXPECT_EQ(message("/dev/null").rfind("serial port /dev/null: not a serial port", 0), 0u)
      << message("/dev/null");
}

}  // namespace
}  // namespace swarm::driver
