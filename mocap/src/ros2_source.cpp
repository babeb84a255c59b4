#include "swarm/mocap/ros2_source.hpp"

#include <spdlog/spdlog.h>

#include <array>
#include <string>

#include "ros2.h"
#include "swarm/dds/pubsub.hpp"
#include "swarm/dds/ros2.hpp"
#include "swarm/mocap/drop_log.hpp"

namespace swarm::mocap {

namespace {

using PoseStamped = geometry_msgs_msg_dds__PoseStamped_;

constexpr int kReaderDepth = 10;

}  // namespace

struct Ros2PoseSource::Body {
  Body(const dds::Participant& participant, const Ros2BodyConfig& config, const dds::Qos& qos)
      : robot(config.robot),
        name(config.topic),
        topic(participant, config.dds_topic, &geometry_msgs_msg_dds__PoseStamped__desc),
        reader(topic, qos),
        drops("ROS 2 topic " + config.topic) {}
  int robot;
  std::string name;  ///< The ROS 2 topic name, for messages.
  dds::Topic<PoseStamped> topic;
  dds::Reader<PoseStamped> reader;
  internal::DropLog drops;
  std::uint32_t publishers = 0;  ///< Matched publishers at the last poll.
};

Ros2PoseSource::Ros2PoseSource(const dds::Participant& participant, const Ros2Config& config,
                               const FrameMapping& frame, double quaternion_tolerance)
    : frame_(frame), tolerance_(quaternion_tolerance) {
  const bool best_effort = config.reliability == Ros2Reliability::kBestEffort;
  const dds::Qos qos =
      best_effort ? dds::ros2::SensorDataQos(kReaderDepth) : dds::ros2::DefaultQos(kReaderDepth);
  for (const Ros2BodyConfig& b : config.bodies) {
    bodies_.push_back(std::make_unique<Body>(participant, b, qos));
    spdlog::info("ROS 2 topic {} (DDS topic {}, domain {}, {}): robot {}", b.topic, b.dds_topic,
                 participant.domain_id(), best_effort ? "best effort" : "reliable", b.robot);
  }
}

Ros2PoseSource::~Ros2PoseSource() = default;

void Ros2PoseSource::Poll(BodyTable& table, std::int64_t now, std::int64_t wall) {
  for (const auto& body : bodies_) {
    Body& b = *body;
    b.reader.take([&](const PoseStamped& s, const dds_sample_info_t&) {
      const auto& p = s.pose.position;
      const auto& o = s.pose.orientation;
      const std::array<double, 3> pos{p.x, p.y, p.z};
      std::array<double, 4> quat{o.x, o.y, o.z, o.w};
      const ReportCheck check = CheckReport(pos, quat, tolerance_);
      if (check != ReportCheck::kAccepted) {
        ++(check == ReportCheck::kNonFinite ? counters_.dropped_nonfinite
                                            : counters_.dropped_bad_quaternion);
        b.drops.Note(internal::DropReason(check), now);
        return;
      }
      ++counters_.reports;
      table.Update(b.robot, frame_.Map(pos, quat),
                   StampNs(s.header.stamp.sec, s.header.stamp.nanosec, wall), now);
    });
    const std::uint32_t publishers = b.reader.matched_publications();
    if (publishers != b.publishers) {
      if (publishers == 0) {
        table.MarkStale(b.robot);
        spdlog::warn("ROS 2 topic {}: its publisher went away; robot {} is marked stale", b.name,
                     b.robot);
      } else {
        spdlog::info("ROS 2 topic {}: {} publisher(s) matched", b.name, publishers);
      }
      b.publishers = publishers;
    }
    dds_requested_incompatible_qos_status_t incompatible{};
    dds::Check(dds_get_requested_incompatible_qos_status(b.reader.handle(), &incompatible),
               "dds_get_requested_incompatible_qos_status");
    if (incompatible.total_count_change > 0) {
      spdlog::warn("ROS 2 topic {}: a publisher offers incompatible QoS ({}); not matched", b.name,
                   incompatible.last_policy_id == DDS_RELIABILITY_QOS_POLICY_ID
                       ? "best effort: set ros2.reliability: best_effort"
                       : "policy id " + std::to_string(incompatible.last_policy_id));
    }
  }
}

}  // namespace swarm::mocap
