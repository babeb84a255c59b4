#include "swarm/driver/actuator.hpp"

#include <spdlog/spdlog.h>

#include <cmath>
#include <exception>

#include "swarm/dds/ros2.hpp"

namespace swarm::driver {

bool StopsNow(const GateOutput& out) {
  return out.fresh && out.status == GateStatus::kEmergencyStop;
}

CreateOiActuator::CreateOiActuator(SerialPort port, const CreateOiConfig& config)
    : port_(std::move(port)), config_(config) {
  port_.WriteAll(oi::StartSession(config_.mode));
  spdlog::info("Open Interface on {} at {} baud: Start, {} mode", port_.path(), config_.baud,
               config_.mode == OiMode::kSafe ? "Safe" : "Full");
}

CreateOiActuator::~CreateOiActuator() {
  if (ended_) return;
  try {
    Shutdown();
  } catch (const std::exception& e) {
    spdlog::error("could not stop the robot on {}: {}", port_.path(), e.what());
  }
}

void CreateOiActuator::Send(oi::WheelSpeeds speeds, std::int64_t now_ns) {
  port_.WriteAll(oi::DriveDirect(speeds));
  last_ = speeds;
  last_sent_ns_ = now_ns;
  ++drive_commands_;
}

void CreateOiActuator::Apply(const GateOutput& out, std::int64_t now_ns) {
  const oi::WheelSpeeds speeds =
      out.status == GateStatus::kMoving
          ? oi::WheelSpeedsFor(out.command.v_mps, out.command.omega_radps, config_.wheelbase_m,
                               config_.max_wheel_speed_mps)
          : oi::WheelSpeeds{};
  if (!last_ || speeds != *last_ || now_ns - last_sent_ns_ >= kOiRefreshNs || StopsNow(out)) {
    Send(speeds, now_ns);
  }
}

void CreateOiActuator::Shutdown() {
  ended_ = true;
  port_.WriteAll(oi::EndSession());
  spdlog::info(
      "Open Interface on {}: Drive Direct 0 0, Start (Passive mode); {} Drive Direct "
      "commands sent",
      port_.path(), drive_commands_ + 1);
}

geometry_msgs_msg_dds__Twist_ TwistFor(RobotModel model, const Command& c, double heading_rad) {
  geometry_msgs_msg_dds__Twist_ t{};
  if (model == RobotModel::kUnicycle) {
    t.linear.x = c.v_mps;
    t.angular.z = c.omega_radps;
  } else {
    const double cos_h = std::cos(heading_rad), sin_h = std::sin(heading_rad);
    t.linear.x = cos_h * c.vx_mps + sin_h * c.vy_mps;
    t.linear.y = -sin_h * c.vx_mps + cos_h * c.vy_mps;
  }
  return t;
}

CmdVelActuator::CmdVelActuator(const dds::Participant& participant, const CmdVelConfig& config,
                               RobotModel model)
    : topic_(participant, config.dds_topic, &geometry_msgs_msg_dds__Twist__desc),
      writer_(topic_, dds::ros2::DefaultQos()),
      model_(model) {
  spdlog::info("publishing geometry_msgs/msg/Twist on {} (ROS 2 {}), domain {}", config.dds_topic,
               config.dds_topic.substr(2), participant.domain_id());
}

CmdVelActuator::~CmdVelActuator() {
  if (ended_) return;
  try {
    Shutdown();
  } catch (const std::exception& e) {
    spdlog::error("could not publish the zero Twist: {}", e.what());
  }
}

void CmdVelActuator::Publish(const geometry_msgs_msg_dds__Twist_& twist) {
  writer_.write(twist);
  ++published_;
}

void CmdVelActuator::Apply(const GateOutput& out, std::int64_t now_ns) {
  if (const std::uint32_t matched = writer_.matched_subscriptions(); matched != matched_) {
    spdlog::info("cmd_vel subscriptions matched: {}", matched);
    matched_ = matched;
  }
  if (out.status == GateStatus::kMoving) {
    moving_ = true;
    if (out.fresh) Publish(TwistFor(model_, out.command, out.heading_rad));
    return;
  }
  if (moving_ || StopsNow(out) || !last_zero_ns_ ||
      now_ns - *last_zero_ns_ >= kStoppedTwistPeriodNs) {
    Publish(geometry_msgs_msg_dds__Twist_{});
    last_zero_ns_ = now_ns;
  }
  moving_ = false;
}

void CmdVelActuator::Shutdown() {
  ended_ = true;
  Publish(geometry_msgs_msg_dds__Twist_{});
  // Deliver it before the writer goes away.
  dds_wait_for_acks(writer_.handle(), DDS_MSECS(500));
  spdlog::info("published the zero Twist; {} Twists published", published_);
}

}  // namespace swarm::driver
