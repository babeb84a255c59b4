// swarm/pose samples from the network: Cyclone's decoding (cdr.hpp), then ReadPoseFrame
// (runtime/src/wire.cpp). Properties: every entry is counted once (present, dropped or marked
// invalid); what is present is finite and belongs to the robot whose id it carried.
#include <cmath>

#include "swarm/msg/messages.hpp"
#include "swarm/runtime/wire.hpp"
#include "wire.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static swarm::fuzz::CdrReader reader(&swarm_msg_PoseFrame_desc);
  const swarm::Scenario& scenario = swarm::fuzz::WireScenario();
  reader.Read<swarm_msg_PoseFrame>(data, size, [&](const swarm_msg_PoseFrame& wire) {
    const swarm::msg::PoseFrame frame = swarm::msg::FromWire(wire);
    FUZZ_CHECK(frame.poses.size() == wire.poses._length, "FromWire copies every entry");
    const swarm::runtime::FrameReading r =
        swarm::runtime::ReadPoseFrame(scenario, swarm::fuzz::WireIds(), frame);
    FUZZ_CHECK(r.tick == frame.tick && r.stamp_ns == frame.stamp_ns, "tick and stamp kept");
    FUZZ_CHECK(r.poses.size() == scenario.robots.size() && r.present.size() == r.poses.size(),
               "one slot per robot");
    std::size_t present = 0;
    for (std::size_t k = 0; k < r.poses.size(); ++k) {
      if (!r.present[k]) continue;
      ++present;
      const swarm::Pose2& p = r.poses[k];
      FUZZ_CHECK(std::isfinite(p.x_m) && std::isfinite(p.y_m) && std::isfinite(p.theta_rad),
                 "a present pose is finite");
      FUZZ_CHECK(std::abs(p.x_m) <= swarm::runtime::kArenaLimitM &&
                     std::abs(p.y_m) <= swarm::runtime::kArenaLimitM,
                 "a present pose is inside the arena limit");
      bool carried = false;  // some valid entry with this robot's id holds exactly this pose
      for (const swarm_msg_RobotPose& e : frame.poses) {
        carried |= e.id == scenario.robots[k].id && e.valid && e.x_m == p.x_m && e.y_m == p.y_m &&
                   e.theta_rad == p.theta_rad;
      }
      FUZZ_CHECK(carried, "a present pose came from an entry with the robot's id");
    }
    const std::size_t accounted = static_cast<std::size_t>(r.dropped_nonfinite) +
                                  static_cast<std::size_t>(r.dropped_unknown_id) +
                                  static_cast<std::size_t>(r.marked_invalid);
    FUZZ_CHECK(present + accounted <= frame.poses.size(),
               "each entry is present, dropped or invalid, and counted once");
    FUZZ_CHECK(r.Complete() == (present == scenario.robots.size()), "Complete() means all present");
    FUZZ_CHECK(r.HadBadEntries() == (r.dropped_nonfinite + r.dropped_unknown_id > 0),
               "HadBadEntries() means something was dropped");
  });
  return 0;
}
