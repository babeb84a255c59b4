// swarm-simworld: the World class driven in-process (the test plays coordinator and agents on
// the same Bus) and the real binary (signals, bad input, lockstep timeouts).
// DDS domains: 119-129, one per test.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <map>
#include <memory>
#include <thread>
#include <vector>

#include "support/bus_peer.hpp"
#include "support/child.hpp"
#include "support/commands.hpp"
#include "support/process.hpp"
#include "support/ready_peers.hpp"
#include "swarm/dds/dds.hpp"
#include "swarm/msg/messages.hpp"
#include "swarm/runtime/bus.hpp"
#include "swarm/runtime/clock.hpp"
#include "swarm/runtime/run_end.hpp"
#include "swarm/runtime/topics.hpp"
#include "swarm/runtime/wire.hpp"
#include "swarm/scenario/load.hpp"
#include "swarm/sim/runner.hpp"
#include "world.hpp"

namespace swarm {
namespace {

namespace t = runtime::topics;
using namespace std::chrono_literals;
using namespace swarm::testing;

/// World::Run on its own thread; stopped and joined on destruction. With `bus`, the test plays
/// every process the world waits for and says they are ready.
class WorldThread {
 public:
  explicit WorldThread(simworld::World& world, runtime::Bus* bus = nullptr)
      : world_(world),
        ready_(bus != nullptr ? std::make_unique<ReadyPeers>(*bus, world.ExpectedReady())
                              : nullptr),
        thread_([this] { rc_ = world_.Run(); }) {}
  ~WorldThread() { Join(); }
  int Join() {
    if (thread_.joinable()) {
      if (!done_requested_) world_.RequestStop();
      thread_.join();
    }
    return rc_;
  }
  /// Joins without requesting a stop (the run ends by itself).
  int JoinFinished() {
    done_requested_ = true;
    return Join();
  }

 private:
  simworld::World& world_;
  std::unique_ptr<ReadyPeers> ready_;
  int rc_ = -1;
  bool done_requested_ = false;
  std::thread thread_;
};

/// Test-side endpoints on the World's bus.
struct Peer {
  explicit Peer(runtime::Bus& bus)
      : poses(bus.pose(), t::PoseQos(256)),
        commands(bus.command(), swarm::testing::EveryAgentCommandQos()),
        run_control(bus.run_control(), t::LatchedQos()),
        waitset(bus.participant()) {
    waitset.attach(poses, 1);
    waitset.attach(run_control, 2);
  }
  dds::Reader<swarm_msg_PoseFrame> poses;
  dds::Writer<swarm_msg_Command> commands;
  dds::Reader<swarm_msg_RunControl> run_control;
  dds::WaitSet waitset;
};

using Rig = swarm::testing::BusPeer<Peer>;

std::optional<swarm_msg_RunControl> TakeRunControl(Peer& peer) {
  std::optional<swarm_msg_RunControl> rc;
  for (const auto& s : peer.run_control.take_copies()) rc = s;
  return rc;
}

/// What the agents of a lockstep run compute (the reference runner's per-tick work).
std::vector<Command> AgentCommands(const Scenario& s, const std::vector<Pose2>& poses) {
  const Positions x = PositionsOf(poses);
  const ConnectivityTerms terms = ComputeConnectivityTerms(x, s.controller);
  std::vector<Command> out;
  for (int i = 0; i < static_cast<int>(s.robots.size()); ++i) {
    out.push_back(RobotCommand(s, i, poses, x, terms));
  }
  return out;
}

/// Plays every agent of a lockstep run until RunControl arrives; hook(frame) runs before the
/// answers to each frame are written.
struct LockstepResult {
  std::vector<msg::PoseFrame> frames;
  std::optional<swarm_msg_RunControl> run_control;
};
template <class Hook>
LockstepResult PlayAgents(const Scenario& s, Peer& peer, Hook&& hook) {
  LockstepResult r;
  std::size_t answered = 0;
  const auto deadline = std::chrono::steady_clock::now() + 60s;
  while (!r.run_control && std::chrono::steady_clock::now() < deadline) {
    peer.waitset.wait(200ms);
    peer.poses.take([&](const swarm_msg_PoseFrame& w, const dds_sample_info_t&) {
      r.frames.push_back(msg::FromWire(w));
    });
    // Answer every frame not yet answered (in order).
    for (; answered < r.frames.size(); ++answered) {
      const msg::PoseFrame& f = r.frames[answered];
      const runtime::FrameReading reading = runtime::ReadPoseFrame(s, IdIndex(s), f);
      const std::vector<Command> cmds = AgentCommands(s, reading.poses);
      hook(f);
      for (std::size_t i = 0; i < s.robots.size(); ++i) {
        if (s.robots[i].script) continue;
        peer.commands.write(runtime::MakeCommand(s.robots[i].id, f.tick, cmds[i]));
      }
    }
    r.run_control = TakeRunControl(peer);
  }
  return r;
}

void ExpectMatchesReference(const Scenario& s, const std::vector<msg::PoseFrame>& frames) {
  std::vector<std::vector<Pose2>> ref;
  sim::RunReference(s, [&](const sim::TickRecord& rec) { ref.push_back(rec.poses); });
  ASSERT_EQ(frames.size(), ref.size());
  for (std::size_t k = 0; k < frames.size(); ++k) {
    ASSERT_EQ(frames[k].tick, k);
    ASSERT_EQ(frames[k].poses.size(), s.robots.size());
    for (std::size_t i = 0; i < s.robots.size(); ++i) {
      const swarm_msg_RobotPose& p = frames[k].poses[i];
      EXPECT_EQ(p.id, s.robots[i].id);
      EXPECT_TRUE(p.valid);
      EXPECT_NEAR(p.x_m, ref[k][i].x_m, 1e-9) << "tick " << k << " robot " << p.id;
      EXPECT_NEAR(p.y_m, ref[k][i].y_m, 1e-9) << "tick " << k << " robot " << p.id;
      EXPECT_NEAR(p.theta_rad, ref[k][i].theta_rad, 1e-9) << "tick " << k << " robot " << p.id;
    }
  }
}

simworld::WorldOptions LockstepOptions() {
  simworld::WorldOptions o;
  o.lockstep = true;
  o.pose_readers = 1;     // the test's reader
  o.command_writers = 1;  // the test's single writer plays every agent
  o.expect_recorder = false;
  o.linger_s = 0.1;
  return o;
}

/// A Rig and a lockstep World of its scenario running on its own thread (stopped and joined
/// first). Bind with `auto& [setup, world, run] = rig;`.
struct LockstepRig {
  LockstepRig(const std::string& test_name, const std::string& scenario, double duration_s,
              int domain)
      : setup(test_name, scenario, duration_s, domain),
        world(setup.bus, setup.s, DocOf(setup.file), LockstepOptions()),
        run(world, &setup.bus) {}
  Rig setup;
  simworld::World world;
  WorldThread run;
};

void RunLockstepAgainstReference(const std::string& name, double duration_s, int domain) {
  LockstepRig rig("simworld_" + name, name, duration_s, domain);
  auto& [setup, world, run] = rig;
  auto& [dir, file, s, bus, peer] = setup;
  const LockstepResult r = PlayAgents(s, peer, [](const msg::PoseFrame&) {});
  EXPECT_EQ(run.JoinFinished(), 0);
  ASSERT_TRUE(r.run_control);
  EXPECT_EQ(r.run_control->state, static_cast<int32_t>(runtime::RunState::kFinished));
  EXPECT_EQ(r.run_control->tick, static_cast<uint64_t>(s.TickCount()));
  ExpectMatchesReference(s, r.frames);
}

// (a) Lockstep: the frames equal the reference runner's poses at every tick.
TEST(SimworldTest, LockstepMatchesReferenceRunner) {
  RunLockstepAgainstReference("experiment2", 1.0, 120);
}

// (a) with a scripted robot (experiment1, robot 4): simworld applies the script itself.
TEST(SimworldTest, LockstepWithScriptedRobotMatchesReferenceRunner) {
  RunLockstepAgainstReference("experiment1", 0.5, 121);
}

// The scenario document is published latched with the file's text.
TEST(SimworldTest, PublishesScenarioDocLatched) {
  LockstepRig rig("simworld_doc", "experiment2", 0.1, 122);
  auto& [setup, world, run] = rig;
  auto& [dir, file, s, bus, peer] = setup;
  PlayAgents(s, peer, [](const msg::PoseFrame&) {});
  EXPECT_EQ(run.JoinFinished(), 0);
  // A reader created after the run still gets the document (the World is alive).
  dds::Reader<swarm_msg_ScenarioDoc> late(bus.scenario(), t::LatchedQos());
  std::vector<msg::ScenarioDoc> docs;
  ASSERT_TRUE(dds::internal::PollUntil(
      [&] {
        late.take([&](const swarm_msg_ScenarioDoc& d, const dds_sample_info_t&) {
          docs.push_back(msg::FromWire(d));
        });
        return !docs.empty();
      },
      5s));
  EXPECT_EQ(docs[0].name, "experiment2");
  EXPECT_EQ(LoadScenarioText(docs[0].yaml, "doc").TickCount(), s.TickCount());
}

// (c) A command with NaN and one for an unknown id are dropped and counted; the run goes on
// with the robot's valid command and still matches the reference.
TEST(SimworldTest, NonFiniteAndUnknownCommandsAreDroppedAndCounted) {
  LockstepRig rig("simworld_nan", "experiment2", 0.1, 123);
  auto& [setup, world, run] = rig;
  auto& [dir, file, s, bus, peer] = setup;
  const LockstepResult r = PlayAgents(s, peer, [&](const msg::PoseFrame& f) {
    if (f.tick != 3) return;
    swarm_msg_Command bad = runtime::MakeCommand(s.robots[0].id, f.tick, Command{});
    bad.v_mps = std::nan("");
    peer.commands.write(bad);
    peer.commands.write(runtime::MakeCommand(99, f.tick, Command{0.1, 0.0, 0.1, 0.0}));
    // Keep-last 1 per robot: let simworld take the bad sample before the good one replaces it.
    EXPECT_TRUE(dds::internal::PollUntil(
        [&] {
          return world.stats().dropped_nonfinite.load() == 1 &&
                 world.stats().dropped_unknown_id.load() == 1;
        },
        5s));
  });
  EXPECT_EQ(run.JoinFinished(), 0);
  EXPECT_EQ(world.stats().dropped_nonfinite.load(), 1u);
  EXPECT_EQ(world.stats().dropped_unknown_id.load(), 1u);
  ASSERT_TRUE(r.run_control);
  EXPECT_EQ(r.run_control->state, static_cast<int32_t>(runtime::RunState::kFinished));
  ExpectMatchesReference(s, r.frames);
}

// (b) Real time: without commands nobody moves; a robot whose agent stops commanding stops
// within the command timeout.
TEST(SimworldTest, RealTimeCommandTimeoutStopsRobot) {
  Rig rig("simworld_rt", "experiment2", 2.5, 124);
  auto& [dir, file, s, bus, peer] = rig;
  simworld::WorldOptions o;
  o.command_timeout_s = 0.2;
  o.command_max_age_s = 10.0;  // the reception timeout alone (the frame age: the next test)
  o.linger_s = 0.1;
  o.wait_peers_s = 0.2;  // only the test's reader will match; real time starts anyway
  simworld::World world(bus, s, DocOf(file), o);
  WorldThread run(world);

  struct Seen {
    msg::PoseFrame frame;
    std::int64_t received_ns;
  };
  std::vector<Seen> seen;
  std::optional<swarm_msg_RunControl> rc;
  std::int64_t first_ns = 0, first_cmd_ns = 0, last_cmd_ns = 0;
  const int mover = s.robots[0].id;
  const auto deadline = std::chrono::steady_clock::now() + 20s;
  while (!rc && std::chrono::steady_clock::now() < deadline) {
    peer.waitset.wait(50ms);
    const std::int64_t now = runtime::MonotonicNs();
    peer.poses.take([&](const swarm_msg_PoseFrame& w, const dds_sample_info_t&) {
      seen.push_back({msg::FromWire(w), now});
    });
    if (!seen.empty() && first_ns == 0) first_ns = seen.front().received_ns;
    // Command robot `mover` from 0.6 s to 1.1 s after the first frame, once per frame.
    if (first_ns != 0 && now - first_ns >= 600'000'000 && now - first_ns < 1'100'000'000) {
      peer.commands.write(
          runtime::MakeCommand(mover, seen.back().frame.tick, Command{0.0, 0.0, 0.3, 0.0}));
      if (first_cmd_ns == 0) first_cmd_ns = runtime::MonotonicNs();
      last_cmd_ns = runtime::MonotonicNs();
    }
    rc = TakeRunControl(peer);
  }
  EXPECT_EQ(run.JoinFinished(), 0);
  ASSERT_TRUE(rc);
  EXPECT_EQ(rc->state, static_cast<int32_t>(runtime::RunState::kFinished));
  ASSERT_EQ(seen.size(), static_cast<std::size_t>(s.TickCount() + 1));
  ASSERT_NE(first_cmd_ns, 0);

  auto same = [](const swarm_msg_RobotPose& p, const Pose2& q) {
    return p.x_m == q.x_m && p.y_m == q.y_m && p.theta_rad == q.theta_rad;
  };
  std::int64_t last_move_ns = 0;
  bool moved = false;
  for (std::size_t k = 0; k < seen.size(); ++k) {
    for (std::size_t i = 0; i < s.robots.size(); ++i) {
      const swarm_msg_RobotPose& p = seen[k].frame.poses[i];
      if (s.robots[i].id != mover || seen[k].received_ns < first_cmd_ns) {
        EXPECT_TRUE(same(p, s.robots[i].start)) << "robot " << p.id << " moved at tick " << k;
      } else if (k > 0) {
        const swarm_msg_RobotPose& q = seen[k - 1].frame.poses[i];
        if (p.x_m != q.x_m || p.y_m != q.y_m) {
          moved = true;
          last_move_ns = seen[k].received_ns;
        }
      }
    }
  }
  EXPECT_TRUE(moved);
  // It kept moving for about the timeout after the last command, then stopped.
  const double stop_after_s = static_cast<double>(last_move_ns - last_cmd_ns) * 1e-9;
  EXPECT_GE(stop_after_s, o.command_timeout_s - 0.1);
  EXPECT_EQ(world.stats().timeouts.load(), 1u);
}

// A command that answers an old frame moves nothing, however recently it arrived: an agent
// that was frozen (SIGSTOP) answers the frames queued meanwhile as if they were fresh.
TEST(SimworldTest, RealTimeCommandForAnOldFrameIsNotApplied) {
  Rig rig("simworld_rt_old", "experiment2", 2.0, 119);
  auto& [dir, file, s, bus, peer] = rig;
  simworld::WorldOptions o;
  o.command_max_age_s = 0.1;  // 10 ticks at 100 Hz
  o.linger_s = 0.1;
  o.wait_peers_s = 0.2;
  simworld::World world(bus, s, DocOf(file), o);
  WorldThread run(world);

  const int mover = s.robots[0].id;
  const Command forward{0.0, 0.0, 0.3, 0.0};
  std::vector<msg::PoseFrame> seen;
  std::optional<std::uint64_t> first_current;  // tick of the first command for a new frame
  std::optional<swarm_msg_RunControl> rc;
  const auto deadline = std::chrono::steady_clock::now() + 20s;
  while (!rc && std::chrono::steady_clock::now() < deadline) {
    peer.waitset.wait(50ms);
    peer.poses.take([&](const swarm_msg_PoseFrame& w, const dds_sample_info_t&) {
      seen.push_back(msg::FromWire(w));
    });
    if (!seen.empty()) {
      const std::uint64_t k = seen.back().tick;
      // Ticks 40-99: every command answers the frame 30 ticks back. From 100: the newest.
      if (k >= 40 && k < 100) {
        peer.commands.write(runtime::MakeCommand(mover, k - 30, forward));
      } else if (k >= 100 && k < 150) {
        if (!first_current) first_current = k;
        peer.commands.write(runtime::MakeCommand(mover, k, forward));
      }
    }
    rc = TakeRunControl(peer);
  }
  EXPECT_EQ(run.JoinFinished(), 0);
  ASSERT_TRUE(rc);
  ASSERT_TRUE(first_current);
  ASSERT_EQ(seen.size(), static_cast<std::size_t>(s.TickCount() + 1));
  const std::size_t i = *s.IndexOf(mover);
  const auto moved = [&](std::size_t k) {
    return seen[k].poses[i].x_m != seen[k - 1].poses[i].x_m ||
           seen[k].poses[i].y_m != seen[k - 1].poses[i].y_m;
  };
  for (std::size_t k = 1; k <= *first_current; ++k) {
    EXPECT_FALSE(moved(k)) << "robot " << mover << " moved at tick " << k
                           << " on a command for a frame 30 ticks old";
  }
  bool moved_later = false;
  for (std::size_t k = *first_current + 1; k < seen.size(); ++k) moved_later |= moved(k);
  EXPECT_TRUE(moved_later) << "commands for the newest frame did not move robot " << mover;
  EXPECT_GT(world.stats().old_commands.load(), 0u);
}

// --- the binary ---------------------------------------------------------------------------

// The two binaries in lockstep, the test playing every agent from the coordinator's samples:
// the trajectory equals the reference runner's (the protocol of docs/runtime.md end to end).
TEST(SimworldTest, LockstepBinariesWithCoordinatorMatchReferenceRunner) {
  Rig rig("simworld_e2e", "experiment1", 0.5, 129);
  auto& [dir, file, s, bus, peer] = rig;
  std::vector<runtime::ReadyKey> agents = runtime::ExpectedReady(s, false);
  agents.erase(agents.begin());  // the coordinator is the real one
  const ReadyPeers ready(bus, agents);
  dds::Reader<swarm_msg_Connectivity> conn(bus.connectivity(), t::ConnectivityQos(256));
  peer.waitset.attach(conn, 3);
  const auto coordinator_log = dir / "coordinator.log";
  Child coordinator(
      "swarm-coordinator",
      {Program("swarm-coordinator"), "--scenario", file.string(), "--domain", "129", "--lockstep"},
      coordinator_log);
  const auto world_log = dir / "simworld.log";
  Child world(
      "swarm-simworld",
      {Program("swarm-simworld"), "--scenario", file.string(), "--domain", "129", "--lockstep",
       "--no-recorder", "--peers", "2", "--command-writers", "1", "--linger", "0.2"},
      world_log);
  std::map<std::uint64_t, msg::PoseFrame> frames;
  std::map<std::uint64_t, msg::Connectivity> terms;
  std::vector<msg::PoseFrame> in_order;
  std::optional<swarm_msg_RunControl> rc;
  std::uint64_t next = 0;
  const auto deadline = std::chrono::steady_clock::now() + 30s;
  while (!rc && std::chrono::steady_clock::now() < deadline) {
    peer.waitset.wait(100ms);
    peer.poses.take([&](const swarm_msg_PoseFrame& w, const dds_sample_info_t&) {
      in_order.push_back(msg::FromWire(w));
      frames[w.tick] = in_order.back();
    });
    conn.take([&](const swarm_msg_Connectivity& c, const dds_sample_info_t&) {
      terms[c.tick] = msg::FromWire(c);
    });
    while (frames.count(next) != 0 && terms.count(next) != 0) {
      const runtime::FrameReading f = runtime::ReadPoseFrame(s, IdIndex(s), frames[next]);
      const auto ct = runtime::ReadConnectivity(IdIndex(s), terms[next]);
      ASSERT_TRUE(ct);
      const Positions x = PositionsOf(f.poses);
      for (int i = 0; i < static_cast<int>(s.robots.size()); ++i) {
        if (s.robots[i].script) continue;
        const Command raw = RobotCommand(s, i, f.poses, x, ct->terms);
        peer.commands.write(
            runtime::MakeCommand(s.robots[i].id, next, ScaleCommand(s, i, raw, ct->step.Factor())));
      }
      ++next;
    }
    rc = TakeRunControl(peer);
  }
  ASSERT_TRUE(rc) << ReadText(world_log) << ReadText(coordinator_log);
  EXPECT_EQ(rc->state, static_cast<int32_t>(runtime::RunState::kFinished));
  const auto world_rc = WaitExit(world, 5s);
  const auto coordinator_rc = WaitExit(coordinator, 5s);
  ASSERT_TRUE(world_rc);
  ASSERT_TRUE(coordinator_rc);
  EXPECT_EQ(*world_rc, 0) << ReadText(world_log);
  EXPECT_EQ(*coordinator_rc, 0) << ReadText(coordinator_log);
  EXPECT_EQ(terms.size(), static_cast<std::size_t>(s.TickCount() + 1));
  ExpectMatchesReference(s, in_order);
}

// (f) SIGTERM: RunControl aborted, exit 0 within 2 s.
TEST(SimworldTest, SigtermPublishesAbortedAndExitsZero) {
  Rig rig("simworld_sigterm", "experiment2", 60, 125);
  auto& [dir, file, s, bus, peer] = rig;
  const auto child_log = dir / "out.log";
  Child child("swarm-simworld",
              {Program("swarm-simworld"), "--scenario", file.string(), "--domain", "125",
               "--wait-peers", "0.2"},
              child_log);
  int frames = 0;
  ASSERT_TRUE(dds::internal::PollUntil(
      [&] {
        frames += static_cast<int>(
            peer.poses.take([](const swarm_msg_PoseFrame&, const dds_sample_info_t&) {}));
        return frames >= 10;
      },
      10s))
      << ReadText(child_log);
  child.Signal(SIGTERM);
  const auto rc = WaitExit(child, 10s);
  ASSERT_TRUE(rc) << "still running 10 s after SIGTERM\n" << ReadText(child_log);
  EXPECT_EQ(*rc, 0) << ReadText(child_log);
  std::optional<swarm_msg_RunControl> control;
  dds::internal::PollUntil([&] { return (control = TakeRunControl(peer)).has_value(); }, 1s);
  ASSERT_TRUE(control) << ReadText(child_log);
  EXPECT_EQ(control->state, static_cast<int32_t>(runtime::RunState::kAborted));
  EXPECT_GT(control->tick, 0u);
}

// Lockstep without agents: the error names the missing robots, RunControl aborted, exit 1.
TEST(SimworldTest, LockstepCommandTimeoutNamesMissingRobotsAndExitsOne) {
  Rig rig("simworld_lsto", "experiment1", 1, 126);
  auto& [dir, file, s, bus, peer] = rig;
  const ReadyPeers ready(bus, runtime::ExpectedReady(s, /*recorder=*/true));
  const auto child_log = dir / "out.log";
  Child child(
      "swarm-simworld",
      {Program("swarm-simworld"), "--scenario", file.string(), "--domain", "126", "--lockstep",
       "--peers", "1", "--command-writers", "0", "--lockstep-timeout", "0.5", "--linger", "0.1"},
      child_log);
  ASSERT_NO_FATAL_FAILURE(ExpectExit(child, 10s, 1, child_log));
  const std::string out = ReadText(child_log);
  EXPECT_NE(out.find("no command for tick 0"), std::string::npos) << out;
  EXPECT_NE(out.find("robot(s) 1, 2, 3"), std::string::npos) << out;  // 4 is scripted
  std::optional<swarm_msg_RunControl> control;
  dds::internal::PollUntil([&] { return (control = TakeRunControl(peer)).has_value(); }, 1s);
  // The latched sample may be gone with the process; if it arrived it says aborted.
  if (control) {
    EXPECT_EQ(control->state, static_cast<int32_t>(runtime::RunState::kAborted));
  }
}

// Lockstep: peers that never match -> error, exit 1.
TEST(SimworldTest, LockstepPeersMissingExitsOne) {
  const auto dir = TestDir("simworld_peers");
  const auto file = ShortScenario(dir, "experiment2", 1);
  const auto child_log = dir / "out.log";
  Child child("swarm-simworld",
              {Program("swarm-simworld"), "--scenario", file.string(), "--domain", "127",
               "--lockstep", "--wait-peers", "0.3", "--linger", "0"},
              child_log);
  ASSERT_NO_FATAL_FAILURE(ExpectExit(child, 10s, 1, child_log));
  EXPECT_NE(ReadText(child_log).find("0 of 6 pose readers"), std::string::npos)
      << ReadText(child_log);
}

TEST(SimworldTest, ScenarioOptionIsRequired) {
  const auto dir = TestDir("simworld_noopt");
  const auto child_log = dir / "out.log";
  Child child("swarm-simworld", {Program("swarm-simworld"), "--domain", "128"}, child_log);
  ASSERT_NO_FATAL_FAILURE(ExpectExit(child, 10s, 2, child_log));
  EXPECT_NE(ReadText(child_log).find("--scenario"), std::string::npos) << ReadText(child_log);
}

}  // namespace
}  // namespace swarm
