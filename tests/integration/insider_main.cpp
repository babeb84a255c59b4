// swarm-test-insider (test-only, issue 11 "Tests that try to get in", item 3): a participant
// that lies in the payload. It joins like any runtime process (--keys DIR --identity NAME, its
// files checked first), publishes swarm/command in robot P's partition, where its permissions
// allow it (--partition P), and puts robot R's id in every sample (--as-robot R): for each pose
// frame k it sees, a command (R, k) at full speed, and it repeats the newest one every
// millisecond, so one of them lands in every reader's history between robot R's genuine commands.
// Runs until SIGINT/SIGTERM; the last line counts what it wrote.
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdint>
#include <thread>

#include "swarm/runtime/exit_codes.hpp"
#include "swarm/runtime/process_main.hpp"
#include "swarm/runtime/topics.hpp"

int main(int argc, char** argv) {
  namespace rt = swarm::runtime;
  namespace t = rt::topics;
  CLI::App app{"swarm-test-insider: publishes commands for --as-robot in --partition's partition"};
  rt::CommonOptions common;
  int partition = 2;
  int as_robot = 1;
  rt::AddCommonOptions(app, common, rt::ScenarioNeed::kOptionalFile);
  app.add_option("--partition", partition, "Publish in robot P's command partition")
      ->capture_default_str();
  app.add_option("--as-robot", as_robot, "robot_id written into every command")
      ->capture_default_str();
  const rt::ProcessSpec spec{"swarm-test-insider", rt::ScenarioNeed::kOptionalFile, {}};
  return rt::ProcessMain(app, argc, argv, spec, common, [&](rt::ProcessContext& c) {
    swarm::dds::Writer<swarm_msg_Command> writer(c.bus.command(), t::CommandWriterQos(partition));
    swarm::dds::Reader<swarm_msg_PoseFrame> poses(c.bus.pose(), t::PoseQos(1));
    spdlog::info("publishing commands for robot {} in partition '{}'", as_robot,
                 t::CommandPartition(partition));
    std::uint64_t newest = 0;
    std::uint64_t written = 0;
    std::uint64_t frames = 0;
    const auto lie = [&] {
      // Full speed ahead and a full turn: nothing like the controller's command.
      writer.write(swarm_msg_Command{as_robot, newest, 0.5, 0.5, 0.5, 3.9});
      ++written;
    };
    while (!c.stop.Requested()) {
      poses.take([&](const swarm_msg_PoseFrame& f, const dds_sample_info_t&) {
        ++frames;
        newest = f.tick;
        lie();
      });
      lie();
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    spdlog::info("wrote {} commands for robot {} in partition '{}' ({} pose frames seen)", written,
                 as_robot, t::CommandPartition(partition), frames);
    return rt::kExitOk;
  });
}
