// The robot driver's config files (driver/src/config.cpp, through config::Reader). Properties:
// a refusal is a ConfigError naming the file; what is accepted is inside every documented
// bound (timeouts, wheelbase, wheel speed, baud) and a ROS 2 topic is one ROS 2 accepts, with
// its DDS name.
#include <cmath>
#include <string>
#include <variant>

#include "check.hpp"
#include "swarm/dds/ros2.hpp"
#include "swarm/driver/config.hpp"
#include "swarm/driver/serial.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  namespace drv = swarm::driver;
  const std::string yaml(reinterpret_cast<const char*>(data), size);
  try {
    const drv::DriverConfig c = drv::LoadDriverConfigText(yaml, "d.yaml");
    FUZZ_CHECK(c.command_timeout_s >= drv::kMinTimeoutS &&
                   c.command_timeout_s <= drv::kMaxCommandTimeoutS &&
                   c.pose_timeout_s >= drv::kMinTimeoutS &&
                   c.pose_timeout_s <= drv::kMaxPoseTimeoutS,
               "timeouts in bounds");
    if (const auto* oi = std::get_if<drv::CreateOiConfig>(&c.robot)) {
      FUZZ_CHECK(!oi->port.empty() && drv::TermiosSpeed(oi->baud).has_value(), "a port and a baud");
      FUZZ_CHECK(oi->wheelbase_m >= drv::kMinWheelbaseM && oi->wheelbase_m <= drv::kMaxWheelbaseM,
                 "wheelbase in bounds");
      FUZZ_CHECK(oi->max_wheel_speed_mps > 0 && oi->max_wheel_speed_mps <= 0.5,
                 "wheel speed in the OI's range");
    } else {
      const auto& cmd_vel = std::get<drv::CmdVelConfig>(c.robot);
      namespace ros2 = swarm::dds::ros2;
      FUZZ_CHECK(ros2::NamespaceProblem(cmd_vel.ros_namespace).empty() &&
                     ros2::TopicNameProblem(cmd_vel.ros_namespace, cmd_vel.topic).empty(),
                 "ROS 2 names");
      FUZZ_CHECK(cmd_vel.dds_topic == ros2::TopicName(cmd_vel.ros_namespace, cmd_vel.topic) &&
                     cmd_vel.dds_topic.size() <= 2 + ros2::kMaxTopicNameLength,
                 "its DDS topic, within DDS's 255 characters");
      FUZZ_CHECK(!cmd_vel.domain || (*cmd_vel.domain >= 0 && *cmd_vel.domain <= 232), "a domain");
    }
  } catch (const drv::ConfigError& e) {
    FUZZ_CHECK(std::string(e.what()).rfind("d.yaml", 0) == 0, "the message names the file");
  }
  return 0;
}
