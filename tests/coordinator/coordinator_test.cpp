// swarm-coordinator: the real binary; the test publishes pose frames (playing simworld) and reads
// swarm/connectivity (playing the agents). DDS domains: 130-139, one per test.
#include "coordinator.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <map>
#include <thread>
#include <vector>

#include "support/bus_peer.hpp"
#include "support/child.hpp"
#include "support/process.hpp"
#include "support/scenario_runs.hpp"
#include "swarm/dds/dds.hpp"
#include "swarm/msg/messages.hpp"
#include "swarm/runtime/bus.hpp"
#include "swarm/runtime/clock.hpp"
#include "swarm/runtime/run_end.hpp"
#include "swarm/runtime/topics.hpp"
#include "swarm/runtime/wire.hpp"
#include "swarm/scenario/load.hpp"

namespace swarm {
namespace {

namespace t = runtime::topics;
using namespace std::chrono_literals;
using namespace swarm::testing;

struct Received {
  msg::Connectivity sample;
  dds_instance_handle_t publication = 0;
  std::int32_t strength = -1;  ///< Of the writer, from its matched-publication QoS.
  std::int64_t received_ns = 0;
};

/// The test's simworld (pose writer) and agent (connectivity reader).
struct Peer {
  explicit Peer(runtime::Bus& bus)
      : poses(bus.pose(), t::PoseQos(t::kTickWriterDepth)),
        connectivity(bus.connectivity(), t::ConnectivityQos(256)) {}

  /// Takes everything available, resolving each writer's strength.
  std::vector<Received> Take() {
    std::vector<Received> out;
    const std::int64_t now = runtime::MonotonicNs();
    connectivity.take([&](const swarm_msg_Connectivity& c, const dds_sample_info_t& info) {
      Received r{msg::FromWire(c), info.publication_handle, -1, now};
      auto it = strengths.find(info.publication_handle);
      if (it == strengths.end()) {
        if (dds_builtintopic_endpoint_t* ep =
                dds_get_matched_publication_data(connectivity.handle(), info.publication_handle)) {
          int32_t s = -1;
          dds_qget_ownership_strength(ep->qos, &s);
          it = strengths.emplace(info.publication_handle, s).first;
          dds_builtintopic_free_endpoint(ep);
        }
      }
      if (it != strengths.end()) r.strength = it->second;
      out.push_back(std::move(r));
    });
    return out;
  }

  /// Waits for the sample of `tick` (returns it), collecting everything else into `others`.
  std::optional<Received> WaitFor(std::uint64_t tick, std::vector<Received>& others,
                                  dds::Duration timeout = 3s) {
    std::optional<Received> hit;
    dds::internal::PollUntil(
        [&] {
          for (Received& r : Take()) {
            if (r.sample.tick == tick && !hit) {
              hit = std::move(r);
            } else {
              others.push_back(std::move(r));
            }
          }
          return hit.has_value();
        },
        timeout);
    return hit;
  }

  void Publish(const Scenario& s, std::uint64_t tick, const std::vector<Pose2>& p) {
    const msg::PoseFrame frame = runtime::MakePoseFrame(s, tick, 1000 + 7 * tick, p);
    poses.write(msg::WireView(frame));
  }

  dds::Writer<swarm_msg_PoseFrame> poses;
  dds::Reader<swarm_msg_Connectivity> connectivity;
  std::map<dds_instance_handle_t, int32_t> strengths;
};

/// swarm-coordinator with `options`, as child `name`, its output in `log`.
Child Coordinator(const std::string& name, std::vector<std::string> options,
                  const std::filesystem::path& log) {
  options.insert(options.begin(), Program("swarm-coordinator"));
  return Child(name, options, log);
}

/// A test's directory, experiment2 shortened to 5 s, and its Peer on the Bus of `domain`.
struct Rig : swarm::testing::BusPeer<Peer> {
  Rig(const std::string& test_name, int domain) : BusPeer(test_name, "experiment2", 5, domain) {}
};

/// Start poses spread out by `scale` about their centroid (larger: weaker graph).
std::vector<Pose2> Scaled(const Scenario& s, double scale) {
  std::vector<Pose2> p;
  for (const RobotSpec& r : s.robots) p.push_back(r.start);
  double cx = 0, cy = 0;
  for (const Pose2& q : p) cx += q.x_m / p.size(), cy += q.y_m / p.size();
  for (std::size_t i = 0; i < p.size(); ++i) {
    p[i].x_m = cx + scale * (p[i].x_m - cx) + 0.01 * static_cast<double>(i);
    p[i].y_m = cy + scale * (p[i].y_m - cy);
  }
  return p;
}

void ExpectSameDouble(double a, double b, const std::string& what) {
  if (std::isinf(a) || std::isinf(b)) {
    EXPECT_EQ(a, b) << what;
  } else {
    EXPECT_NEAR(a, b, 1e-12 * std::max(1.0, std::abs(b))) << what;
  }
}

// (d) Connectivity(k) carries the tick and the pose stamp and equals ComputeConnectivityTerms
// and Lambda2 on the published poses; a frame with a NaN pose gets no sample.
TEST(CoordinatorTest, PublishesTermsOfEachFrameAndNothingForBadFrame) {
  Rig rig("coordinator_terms", 130);
  auto& [dir, file, s, bus, peer] = rig;
  const auto child_log = dir / "out.log";
  Child child = Coordinator(
      "swarm-coordinator",
      {"--scenario", file.string(), "--domain", "130", "--lockstep", "--strength", "20"},
      child_log);
  ASSERT_TRUE(peer.poses.wait_for_subscriptions(1, 10s)) << ReadText(child_log);
  ASSERT_TRUE(peer.connectivity.wait_for_publications(1, 10s)) << ReadText(child_log);

  const std::vector<double> scales{1.0, 0.8, 1.1, 1.2, 0.7, 3.0, 1.0};
  std::vector<Received> others;
  for (std::size_t k = 0; k < scales.size(); ++k) {
    const std::vector<Pose2> p = Scaled(s, scales[k]);
    peer.Publish(s, k, p);
    const auto got = peer.WaitFor(k, others);
    ASSERT_TRUE(got) << "no connectivity for tick " << k << "\n" << ReadText(child_log);
    const Positions x = PositionsOf(p);
    const ConnectivityTerms want = ComputeConnectivityTerms(x, s.controller);
    const double want_l2 = Lambda2(Laplacian(x, s.controller.bump));
    const msg::Connectivity& c = got->sample;
    const std::string at = "tick " + std::to_string(k);
    EXPECT_EQ(c.pose_stamp_ns, static_cast<std::int64_t>(1000 + 7 * k)) << at;
    EXPECT_EQ(c.connected, want.connected) << at;
    ExpectSameDouble(c.log_det_m, want.log_det_m, at + " log D");
    ExpectSameDouble(c.beta, want.beta, at + " beta");
    ExpectSameDouble(c.log_det_scale, want.log_det_scale, at + " scale");
    ExpectSameDouble(c.lambda2, want_l2, at + " lambda2");
    ASSERT_EQ(c.edges.size(), want.edges.size()) << at;
    for (std::size_t e = 0; e < want.edges.size(); ++e) {
      EXPECT_EQ(c.edges[e].i, s.robots[want.edges[e].i].id) << at;
      EXPECT_EQ(c.edges[e].j, s.robots[want.edges[e].j].id) << at;
      ExpectSameDouble(c.edges[e].resistance, want.edges[e].resistance, at + " R");
    }
    if (k == 5) {
      EXPECT_FALSE(c.connected) << "scale 3 should disconnect the square";
    }
  }
  EXPECT_TRUE(others.empty());

  // Tick 100: robot 2's pose is NaN -> nothing; tick 101 valid -> its sample.
  std::vector<Pose2> bad = Scaled(s, 1.0);
  bad[1].x_m = std::nan("");
  peer.Publish(s, 100, bad);
  peer.Publish(s, 101, Scaled(s, 1.0));
  const auto got = peer.WaitFor(101, others);
  ASSERT_TRUE(got) << ReadText(child_log);
  for (const Received& r : others) EXPECT_NE(r.sample.tick, 100u);
  // Lockstep reader keeps every frame, so frame 100 was seen and skipped with a warning.
  const std::string out = ReadText(child_log);
  EXPECT_NE(out.find("pose frame 100"), std::string::npos) << out;
  EXPECT_NE(out.find("connectivity lost"), std::string::npos) << out;
  EXPECT_NE(out.find("connectivity restored"), std::string::npos) << out;

  child.Signal(SIGTERM);
  ExpectExit(child, 2s, 0, child_log);
}

// (e) Exclusive ownership: only the stronger coordinator is heard; after it is killed the
// standby takes over within about the liveliness lease.
TEST(CoordinatorTest, StrongerCoordinatorWinsAndStandbyTakesOverAfterKill) {
  Rig rig("coordinator_owner", 131);
  auto& [dir, file, s, bus, peer] = rig;
  const auto strong_log = dir / "strong.log";
  Child strong = Coordinator(
      "strong", {"--scenario", file.string(), "--domain", "131", "--strength", "200"}, strong_log);
  const auto weak_log = dir / "weak.log";
  Child weak = Coordinator(
      "weak", {"--scenario", file.string(), "--domain", "131", "--strength", "100"}, weak_log);
  ASSERT_TRUE(peer.poses.wait_for_subscriptions(2, 10s))
      << ReadText(strong_log) << ReadText(weak_log);
  ASSERT_TRUE(peer.connectivity.wait_for_publications(2, 10s))
      << ReadText(strong_log) << ReadText(weak_log);
  const std::vector<Pose2> p = Scaled(s, 1.0);
  std::vector<Received> all;
  std::uint64_t tick = 0;
  auto publish_for = [&](std::chrono::milliseconds span) {
    const auto until = std::chrono::steady_clock::now() + span;
    while (std::chrono::steady_clock::now() < until) {
      peer.Publish(s, tick++, p);
      std::this_thread::sleep_for(20ms);
      for (Received& r : peer.Take()) all.push_back(std::move(r));
    }
  };
  publish_for(1000ms);
  ASSERT_GE(all.size(), 20u);
  // Ownership is decided per sample as it arrives: before the instance has an owner, the first
  // sample of tick 0 may come from the standby (same values). Once the primary's sample is
  // accepted, it owns the instance and nothing of the standby gets through.
  std::size_t first_strong = 0;
  while (first_strong < all.size() && all[first_strong].strength != 200) ++first_strong;
  ASSERT_LT(first_strong, all.size());
  EXPECT_LE(all[first_strong].sample.tick, 1u);
  for (std::size_t i = first_strong; i < all.size(); ++i) {
    EXPECT_EQ(all[i].strength, 200) << "tick " << all[i].sample.tick;
  }
  const std::size_t before = all.size();

  const std::int64_t kill_ns = runtime::MonotonicNs();
  strong.Signal(SIGKILL);
  publish_for(2500ms);
  std::optional<std::int64_t> takeover_ns;
  for (std::size_t i = before; i < all.size(); ++i) {
    if (all[i].strength == 100 && !takeover_ns) takeover_ns = all[i].received_ns;
    if (takeover_ns) {
      EXPECT_EQ(all[i].strength, 100) << "tick " << all[i].sample.tick;
    }
  }
  ASSERT_TRUE(takeover_ns) << ReadText(weak_log);
  const double takeover_s = static_cast<double>(*takeover_ns - kill_ns) * 1e-9;
  std::printf("standby took over %.3f s after SIGKILL of the primary\n", takeover_s);
  // Samples keep coming from the standby.
  EXPECT_GE(all.size() - before, 40u);

  weak.Signal(SIGTERM);
  ExpectExit(weak, 2s, 0, weak_log);
}

// RunControl finished (latched) ends the coordinator with exit 0; scenario from the topic.
TEST(CoordinatorTest, ScenarioFromTopicAndExitOnRunControl) {
  Rig rig("coordinator_rc", 132);
  auto& [dir, file, s, bus, peer] = rig;
  dds::Writer<swarm_msg_ScenarioDoc> doc_writer(bus.scenario(), t::LatchedQos());
  dds::Writer<swarm_msg_RunControl> rc_writer(bus.run_control(), t::LatchedQos());
  const msg::ScenarioDoc doc = DocOf(file);
  doc_writer.write(msg::WireView(doc));
  const auto child_log = dir / "out.log";
  Child child = Coordinator("swarm-coordinator", {"--domain", "132"}, child_log);
  ASSERT_TRUE(peer.poses.wait_for_subscriptions(1, 10s)) << ReadText(child_log);
  ASSERT_TRUE(peer.connectivity.wait_for_publications(1, 10s)) << ReadText(child_log);
  peer.Publish(s, 0, Scaled(s, 1.0));
  std::vector<Received> others;
  ASSERT_TRUE(peer.WaitFor(0, others)) << ReadText(child_log);
  rc_writer.write(swarm_msg_RunControl{0, static_cast<int32_t>(runtime::RunState::kFinished)});
  ExpectExit(child, 3s, 0, child_log);
}

// (f) SIGTERM while waiting for frames, and while waiting for the scenario: exit 0 in 2 s.
TEST(CoordinatorTest, SigtermExitsZeroWithinTwoSeconds) {
  Rig rig("coordinator_sigterm", 133);
  auto& [dir, file, s, bus, peer] = rig;
  const auto running_log = dir / "running.log";
  Child running =
      Coordinator("running", {"--scenario", file.string(), "--domain", "133"}, running_log);
  const auto waiting_log = dir / "waiting.log";
  Child waiting = Coordinator("waiting", {"--domain", "134", "--scenario-wait", "30"}, waiting_log);
  ASSERT_TRUE(peer.poses.wait_for_subscriptions(1, 10s)) << ReadText(running_log);
  std::this_thread::sleep_for(300ms);
  running.Signal(SIGTERM);
  waiting.Signal(SIGTERM);
  const auto a = WaitExit(running, 10s);
  const auto b = WaitExit(waiting, 10s);
  ASSERT_TRUE(a) << ReadText(running_log);
  ASSERT_TRUE(b) << ReadText(waiting_log);
  EXPECT_EQ(*a, 0) << ReadText(running_log);
  EXPECT_EQ(*b, 0) << ReadText(waiting_log);
}

TEST(CoordinatorTest, NoScenarioOnTopicExitsOne) {
  const auto dir = TestDir("coordinator_noscenario");
  const auto child_log = dir / "out.log";
  Child child =
      Coordinator("swarm-coordinator", {"--domain", "136", "--scenario-wait", "0.3"}, child_log);
  ExpectExit(child, 10s, 1, child_log);
}

// A second coordinator of the same strength refuses to run (two of one strength would be heard
// at random), naming the first; one started as a standby with a lower strength runs.
TEST(CoordinatorTest, SecondCoordinatorOfTheSameStrengthRefusesToRun) {
  Rig rig("coordinator_same", 137);
  auto& [dir, file, s, bus, peer] = rig;
  const auto first_log = dir / "first.log";
  Child first = Coordinator("first", {"--scenario", file.string(), "--domain", "137"}, first_log);
  ASSERT_TRUE(peer.connectivity.wait_for_publications(1, 10s)) << ReadText(first_log);
  // The first is past its own rival window: else, on a loaded machine, the two can see each
  // other inside both windows and the first refuses instead.
  ASSERT_TRUE(WaitForText(first_log, "rival check done", 20s)) << ReadText(first_log);
  const auto second_log = dir / "second.log";
  Child second =
      Coordinator("second", {"--scenario", file.string(), "--domain", "137"}, second_log);
  ASSERT_NO_FATAL_FAILURE(ExpectExit(second, 20s, 2, second_log));
  const std::string out = ReadText(second_log);
  EXPECT_NE(out.find("with strength 100 too"), std::string::npos) << out;
  EXPECT_NE(out.find("swarm-coordinator --scenario"), std::string::npos) << out;  // who
  const auto standby_log = dir / "standby.log";
  Child standby = Coordinator(
      "standby", {"--scenario", file.string(), "--domain", "137", "--strength", "50"}, standby_log);
  ASSERT_TRUE(WaitForText(standby_log, "primary coordinator", 20s)) << ReadText(standby_log);
  EXPECT_TRUE(Running(standby));
  EXPECT_TRUE(Running(first));
}

// The Coordinator class in-process: a frame from the test's world gets its terms back, and the
// run's end ends Run().
TEST(CoordinatorTest, InProcessCoordinatorAnswersFramesAndEndsWithTheRun) {
  Rig rig("coordinator_inproc", 138);
  auto& [dir, file, s, bus, peer] = rig;
  runtime::Bus own(bus.participant().domain());
  coordinator::Coordinator c(own, s, coordinator::CoordinatorOptions{});
  int rc = -1;
  std::thread run([&] { rc = c.Run(); });
  ASSERT_TRUE(peer.poses.wait_for_subscriptions(1, 10s));
  ASSERT_TRUE(peer.connectivity.wait_for_publications(1, 10s));
  std::vector<Received> others;
  std::optional<Received> got;
  for (int attempt = 0; attempt < 50 && !got; ++attempt) {
    peer.Publish(s, 0, Scaled(s, 1.0));
    got = peer.WaitFor(0, others, 200ms);
  }
  ASSERT_TRUE(got);
  const ConnectivityTerms expected = ComputeConnectivityTerms(
      PositionsOf(
          runtime::ReadPoseFrame(s, IdIndex(s), runtime::MakePoseFrame(s, 0, 0, Scaled(s, 1.0)))
              .poses),
      s.controller);
  EXPECT_EQ(got->sample.log_det_m, expected.log_det_m);
  EXPECT_EQ(got->sample.beta, expected.beta);
  EXPECT_EQ(got->sample.edges.size(), expected.edges.size());
  dds::Writer<swarm_msg_RunControl> rc_writer(bus.run_control(), t::LatchedQos());
  rc_writer.write(swarm_msg_RunControl{0, static_cast<int32_t>(runtime::RunState::kFinished)});
  run.join();
  EXPECT_EQ(rc, 0);
  EXPECT_GE(c.stats().published.load(), 1u);
}

// The reference run of `s` (swarm sim) replayed to an in-process Coordinator of `s`: the ticks
// `picked` are published as frames 0, 1, ... and each Connectivity sample must carry the step
// factor the runner used at that tick, bit for bit; the coordinator's counters agree with the
// samples. Returns the steps received, in order.
std::vector<swarm_msg_StepScale> ReplayedSteps(runtime::Bus& bus, Peer& peer, const Scenario& s,
                                               const std::vector<sim::TickRecord>& picked) {
  runtime::Bus own(bus.participant().domain());
  coordinator::Coordinator c(own, s, coordinator::CoordinatorOptions{});
  int rc = -1;
  std::thread run([&] { rc = c.Run(); });
  std::vector<swarm_msg_StepScale> steps;
  std::vector<Received> all;
  const auto end = [&] {
    dds::Writer<swarm_msg_RunControl> rc_writer(bus.run_control(), t::LatchedQos());
    rc_writer.write(swarm_msg_RunControl{0, static_cast<int32_t>(runtime::RunState::kFinished)});
    run.join();
  };
  if (!peer.poses.wait_for_subscriptions(1, 10s) ||
      !peer.connectivity.wait_for_publications(1, 10s)) {
    end();
    ADD_FAILURE() << "the coordinator did not match";
    return steps;
  }
  for (std::size_t k = 0; k < picked.size(); ++k) {
    std::optional<Received> got;
    // The first frame may be lost at a reader that is still matching: repeat it.
    for (int attempt = 0; attempt < (k == 0 ? 50 : 1) && !got; ++attempt) {
      peer.Publish(s, k, picked[k].poses);
      got = peer.WaitFor(k, all, k == 0 ? dds::Duration(200ms) : dds::Duration(3s));
    }
    if (!got) break;
    all.push_back(*got);
    const swarm_msg_StepScale& step = got->sample.step;
    const StepScale& want = picked[k].step;
    const std::string at = "reference tick " + std::to_string(picked[k].tick);
    EXPECT_EQ(step.saturation, want.saturation) << at;
    EXPECT_EQ(step.guard, want.guard) << at;
    EXPECT_EQ(step.shortenings, want.shortenings) << at;
    EXPECT_EQ(step.connectivity_shortenings, want.connectivity_shortenings) << at;
    EXPECT_EQ(step.feasible, want.feasible) << at;
    steps.push_back(step);
  }
  end();
  EXPECT_EQ(rc, 0);
  EXPECT_EQ(steps.size(), picked.size()) << "a frame got no sample";
  // Every sample it published has arrived (the last answer came after the others).
  std::uint64_t saturated = 0, shortened = 0, shortenings = 0;
  for (const Received& r : all) {
    saturated += r.sample.step.saturation < 1.0 ? 1 : 0;
    shortened += r.sample.step.shortenings > 0 ? 1 : 0;
    shortenings += static_cast<std::uint64_t>(r.sample.step.shortenings);
  }
  EXPECT_EQ(c.stats().published.load(), all.size());
  EXPECT_EQ(c.stats().saturated.load(), saturated);
  EXPECT_EQ(c.stats().shortened.load(), shortened);
  EXPECT_EQ(c.stats().shortenings.load(), shortenings);
  return steps;
}

// Common saturation binds from the start of remark2_offset (goals 10 m away, raw speeds of
// metres a second against v_max = 0.5 m/s): the coordinator publishes s < 1.
TEST(CoordinatorTest, PublishesCommonSaturationBelowOneWhereItBinds) {
  swarm::testing::BusPeer<Peer> rig("coordinator_saturation", "remark2_offset", 0.5, 135);
  auto& [dir, file, base, bus, peer] = rig;
  Scenario s = base;
  s.saturation = SaturationMode::kCommon;
  const sim::testing::Run reference = sim::testing::RunAll(s);
  const auto steps = ReplayedSteps(bus, peer, s, reference.records);
  ASSERT_EQ(steps.size(), reference.records.size());
  for (const swarm_msg_StepScale& step : steps) {
    EXPECT_GT(step.saturation, 0.0);
    EXPECT_LT(step.saturation, 1.0);
    EXPECT_EQ(step.guard, 1.0);
  }
}

// Without limits the guard shortens disconnected_goals' steps where a predicted D would reach the
// barrier: the coordinator publishes the runner's shortened factors, and s = 1 elsewhere.
TEST(CoordinatorTest, PublishesTheGuardsShortenedSteps) {
  swarm::testing::BusPeer<Peer> rig("coordinator_guard", "disconnected_goals", 30, 139);
  auto& [dir, file, base, bus, peer] = rig;
  Scenario s = base;
  s.limits = ActuatorLimits{};
  s.guard.enabled = true;
  const sim::testing::Run reference = sim::testing::RunAll(s);
  // The first ticks, and the first shortened ticks with the tick before each.
  std::vector<sim::TickRecord> picked(reference.records.begin(), reference.records.begin() + 3);
  for (std::size_t k = 1; k < reference.records.size() && picked.size() < 40; ++k) {
    if (reference.records[k].step.shortenings == 0) continue;
    picked.push_back(reference.records[k - 1]);
    picked.push_back(reference.records[k]);
  }
  const auto steps = ReplayedSteps(bus, peer, s, picked);
  ASSERT_EQ(steps.size(), picked.size());
  int shortened = 0;
  for (const swarm_msg_StepScale& step : steps) {
    EXPECT_EQ(step.saturation, 1.0);
    if (step.shortenings > 0) {
      ++shortened;
      EXPECT_LT(step.guard, 1.0);
      EXPECT_GT(step.connectivity_shortenings, 0);
    } else {
      EXPECT_EQ(step.guard, 1.0);
    }
  }
  EXPECT_GT(shortened, 0);
}

}  // namespace
}  // namespace swarm
