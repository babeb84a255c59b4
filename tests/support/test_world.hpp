#pragma once
// The test plays simworld and the coordinator on its own Bus: it publishes the scenario
// (latched), pose frames and connectivity computed with the core, and reads commands.

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <optional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "support/child.hpp"
#include "support/commands.hpp"
#include "swarm/core/scenario.hpp"
#include "swarm/msg/messages.hpp"
#include "swarm/runtime/bus.hpp"
#include "swarm/runtime/clock.hpp"
#include "swarm/runtime/run_end.hpp"
#include "swarm/runtime/topics.hpp"
#include "swarm/runtime/wire.hpp"
#include "swarm/scenario/load.hpp"
#include "swarm/sim/record.hpp"

namespace swarm::testing {

inline dds::Qos StrongConnectivityQos() {
  dds::Qos q = runtime::topics::ConnectivityQos(runtime::topics::kTickWriterDepth);
  q.ownership_strength(20);
  return q;
}

class TestWorld {
 public:
  TestWorld(int domain, const std::string& scenario_path, const std::string& yaml_override = "")
      : bus(domain),
        yaml(yaml_override.empty() ? ReadFile(scenario_path) : yaml_override),
        scenario(LoadScenarioText(yaml, scenario_path)),
        scenario_writer(bus.scenario(), runtime::topics::LatchedQos()),
        pose_writer(bus.pose(), runtime::topics::PoseQos(runtime::topics::kTickWriterDepth)),
        connectivity_writer(bus.connectivity(), StrongConnectivityQos()),
        command_writer(bus.command(), EveryAgentCommandQos()),
        command_reader(bus.command(), runtime::topics::CommandReaderQos(256)),
        run_control_writer(bus.run_control(), runtime::topics::LatchedQos()) {
    const msg::ScenarioDoc doc{scenario.name, yaml};
    scenario_writer.write(msg::WireView(doc));
  }

  static std::string ReadFile(const std::string& path) {
    std::ifstream in(path);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
  }

  /// Waits until an agent has matched our pose, connectivity and command endpoints, on both
  /// sides: a writer can see a reader before the reader knows the writer, and a volatile
  /// reader drops what arrives before that. `agent_log` is the agent's log, where it reports
  /// its reader-side matches.
  bool WaitForAgent(const std::filesystem::path& agent_log,
                    std::chrono::seconds timeout = std::chrono::seconds(20)) {
    return pose_writer.wait_for_subscriptions(1, timeout) &&
           connectivity_writer.wait_for_subscriptions(1, timeout) &&
           command_reader.wait_for_publications(1, timeout) &&
           WaitForText(agent_log, "pose publications matched: 1", timeout) &&
           WaitForText(agent_log, "connectivity publications matched: 1", timeout);
  }

  ConnectivityTerms Terms(const std::vector<Pose2>& poses) const {
    return ComputeConnectivityTerms(PositionsOf(poses), scenario.controller);
  }

  void PublishFrame(const msg::PoseFrame& frame) { pose_writer.write(msg::WireView(frame)); }
  void PublishFrame(std::uint64_t k, const std::vector<Pose2>& poses) {
    PublishFrame(runtime::MakePoseFrame(scenario, k, runtime::WallClockNs(), poses));
  }
  /// Connectivity(k) as the coordinator computes it from `poses`.
  void PublishConnectivity(std::uint64_t k, const std::vector<Pose2>& poses) {
    PublishConnectivity(k, poses, ComputeStepScale(scenario, poses, Terms(poses)));
  }
  /// Connectivity(k) with the coordinator's terms for `poses` and the step factor `step`.
  void PublishConnectivity(std::uint64_t k, const std::vector<Pose2>& poses,
                           const StepScale& step) {
    const Positions x = PositionsOf(poses);
    Lambda2WarmStart cold;
    const double lambda2 = Lambda2Of(x, scenario.controller.bump, cold);
    const msg::Connectivity c =
        runtime::MakeConnectivity(scenario, k, 0, Terms(poses), lambda2, step);
    connectivity_writer.write(msg::WireView(c));
  }
  void PublishTick(std::uint64_t k, const std::vector<Pose2>& poses) {
    PublishFrame(k, poses);
    PublishConnectivity(k, poses);
  }
  void PublishRunControl(std::uint64_t tick, runtime::RunState state) {
    run_control_writer.write(swarm_msg_RunControl{tick, static_cast<std::int32_t>(state)});
  }

  /// Core's command of robot index `i` for these poses, scaled by the tick's step factor.
  Command Expected(int i, const std::vector<Pose2>& poses) const {
    const ConnectivityTerms terms = Terms(poses);
    return ScaleCommand(scenario, i, RobotCommand(scenario, i, poses, PositionsOf(poses), terms),
                        ComputeStepScale(scenario, poses, terms).Factor());
  }

  /// Takes commands (kept in `received`) until one satisfies `pred`; nullopt on timeout.
  std::optional<swarm_msg_Command> WaitCommand(
      const std::function<bool(const swarm_msg_Command&)>& pred,
      std::chrono::milliseconds timeout = std::chrono::milliseconds(3000)) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    for (;;) {
      std::optional<swarm_msg_Command> hit;
      for (const auto& c : command_reader.take_copies()) {
        received.push_back(c);
        if (!hit && pred(c)) hit = c;
      }
      if (hit) return hit;
      if (std::chrono::steady_clock::now() >= deadline) return std::nullopt;
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
  }
  std::optional<swarm_msg_Command> WaitCommandFor(
      int robot_id, std::uint64_t tick,
      std::chrono::milliseconds timeout = std::chrono::milliseconds(3000)) {
    return WaitCommand(
        [&](const swarm_msg_Command& c) { return c.robot_id == robot_id && c.tick == tick; },
        timeout);
  }

  runtime::Bus bus;
  std::string yaml;
  Scenario scenario;
  dds::Writer<swarm_msg_ScenarioDoc> scenario_writer;
  dds::Writer<swarm_msg_PoseFrame> pose_writer;
  dds::Writer<swarm_msg_Connectivity> connectivity_writer;
  dds::Writer<swarm_msg_Command> command_writer;
  dds::Reader<swarm_msg_Command> command_reader;
  dds::Writer<swarm_msg_RunControl> run_control_writer;
  std::vector<swarm_msg_Command> received;
};

inline bool IsZero(const swarm_msg_Command& c) {
  return c.vx_mps == 0.0 && c.vy_mps == 0.0 && c.v_mps == 0.0 && c.omega_radps == 0.0;
}
inline bool IsZero(const Command& c) {
  return c.vx_mps == 0.0 && c.vy_mps == 0.0 && c.v_mps == 0.0 && c.omega_radps == 0.0;
}

/// The reference trajectory: state of every tick, stepping with every robot's core command.
inline std::vector<std::vector<Pose2>> ReferencePoses(const Scenario& scenario, int ticks) {
  std::vector<std::vector<Pose2>> out;
  SwarmState state = InitialState(scenario);
  const int n = static_cast<int>(scenario.robots.size());
  for (int k = 0; k < ticks; ++k) {
    out.push_back(state.poses);
    const Positions x = PositionsOf(state.poses);
    const ConnectivityTerms terms = ComputeConnectivityTerms(x, scenario.controller);
    std::vector<Command> commands(n);
    for (int i = 0; i < n; ++i) commands[i] = RobotCommand(scenario, i, state.poses, x, terms);
    StepWorld(scenario, commands, state);
  }
  return out;
}

}  // namespace swarm::testing
