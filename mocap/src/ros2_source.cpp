#include "swarm/mocap/ros2_source.hpp"

#include <spdlog/spdlog.h>

#include <array>
#include <functional>
#include <map>
#include <string>

#include "ros2.h"
#include "swarm/dds/pubsub.hpp"
#include "swarm/dds/ros2.hpp"
#include "swarm/mocap/drop_log.hpp"

namespace swarm::mocap {

namespace {

using PoseStamped = geometry_msgs_msg_dds__PoseStamped_;
using RigidBodies = mocap4r2_msgs_msg_dds__RigidBodies_;
using NamedPoseArray = motion_capture_tracking_interfaces_msg_dds__NamedPoseArray_;
using RosPose = geometry_msgs_msg_dds__Pose_;

constexpr int kReaderDepth = 10;

/// Calls each(name, pose) for every body a sample carries: a PoseStamped's one (unnamed: null).
template <class Each>
void ForEachEntry(const PoseStamped& s, Each&& each) {
  each(static_cast<const char*>(nullptr), s.pose);
}
template <class Each>
void ForEachEntry(const RigidBodies& s, Each&& each) {
  for (std::uint32_t i = 0; i < s.rigidbodies._length; ++i) {
    each(s.rigidbodies._buffer[i].rigid_body_name, s.rigidbodies._buffer[i].pose);
  }
}
template <class Each>
void ForEachEntry(const NamedPoseArray& s, Each&& each) {
  for (std::uint32_t i = 0; i < s.poses._length; ++i) {
    each(s.poses._buffer[i].name, s.poses._buffer[i].pose);
  }
}

const dds_topic_descriptor_t* Descriptor(const PoseStamped*) {
  return &geometry_msgs_msg_dds__PoseStamped__desc;
}
const dds_topic_descriptor_t* Descriptor(const RigidBodies*) {
  return &mocap4r2_msgs_msg_dds__RigidBodies__desc;
}
const dds_topic_descriptor_t* Descriptor(const NamedPoseArray*) {
  return &motion_capture_tracking_interfaces_msg_dds__NamedPoseArray__desc;
}

}  // namespace

/// One ROS 2 topic: its reader, the robots it feeds and its bookkeeping.
struct Ros2PoseSource::Stream {
  /// `robot`: the robot of a PoseStamped topic; `by_name`: body name -> robot otherwise.
  Stream(std::string topic_name, int robot, std::map<std::string, int> by_name)
      : name(std::move(topic_name)),
        robot(robot),
        by_name(std::move(by_name)),
        drops("ROS 2 topic " + name) {}
  virtual ~Stream() = default;
  Stream(const Stream&) = delete;
  Stream& operator=(const Stream&) = delete;
  /// Calls each(name, pose, stamp_ns) for every body of every sample received since the last
  /// call (name null for a PoseStamped; stamp: the header's, else `wall`).
  using Each = std::function<void(const char*, const RosPose&, std::int64_t)>;
  virtual void Take(std::int64_t wall, const Each& each) = 0;
  virtual dds_entity_t reader() const = 0;
  virtual std::uint32_t matched() const = 0;

  /// The robots this topic feeds.
  std::vector<int> Robots() const {
    if (by_name.empty()) return {robot};
    std::vector<int> ids;
    for (const auto& [n, id] : by_name) ids.push_back(id);
    return ids;
  }

  std::string name;  ///< The ROS 2 topic name, for messages.
  int robot;
  std::map<std::string, int> by_name;
  internal::DropLog drops;
  std::uint32_t publishers = 0;  ///< Matched publishers at the last poll.
};

namespace {

template <class Msg>
class TypedStream final : public Ros2PoseSource::Stream {
 public:
  TypedStream(const dds::Participant& participant, const std::string& ros_topic,
              const std::string& dds_topic, const dds::Qos& qos, int robot,
              std::map<std::string, int> by_name)
      : Stream(ros_topic, robot, std::move(by_name)),
        topic_(participant, dds_topic, Descriptor(static_cast<const Msg*>(nullptr))),
        reader_(topic_, qos) {}

  void Take(std::int64_t wall, const Each& each) override {
    reader_.take([&](const Msg& s, const dds_sample_info_t&) {
      const std::int64_t stamp = StampNs(s.header.stamp.sec, s.header.stamp.nanosec, wall);
      ForEachEntry(
          s, [&](const char* body_name, const RosPose& pose) { each(body_name, pose, stamp); });
    });
  }
  dds_entity_t reader() const override { return reader_.handle(); }
  std::uint32_t matched() const override { return reader_.matched_publications(); }

 private:
  dds::Topic<Msg> topic_;
  dds::Reader<Msg> reader_;
};

}  // namespace

Ros2PoseSource::Ros2PoseSource(const dds::Participant& participant, const Ros2Config& config,
                               const FrameMapping& frame, double quaternion_tolerance)
    : frame_(frame), tolerance_(quaternion_tolerance) {
  const bool best_effort = config.reliability == Ros2Reliability::kBestEffort;
  const dds::Qos qos =
      best_effort ? dds::ros2::SensorDataQos(kReaderDepth) : dds::ros2::DefaultQos(kReaderDepth);
  const char* how = best_effort ? "best effort" : "reliable";
  const char* type = Ros2MessageName(config.message);
  if (config.message == Ros2Message::kPoseStamped) {
    for (const Ros2BodyConfig& b : config.bodies) {
      streams_.push_back(std::make_unique<TypedStream<PoseStamped>>(
          participant, b.topic, b.dds_topic, qos, b.robot, std::map<std::string, int>{}));
      spdlog::info("ROS 2 topic {} ({}, DDS topic {}, domain {}, {}): robot {}", b.topic, type,
                   b.dds_topic, participant.domain_id(), how, b.robot);
    }
    return;
  }
  std::map<std::string, int> by_name;
  std::string names;
  for (const Ros2BodyConfig& b : config.bodies) {
    by_name[b.name] = b.robot;
    names += (names.empty() ? "" : ", ") + b.name + " -> robot " + std::to_string(b.robot);
  }
  if (config.message == Ros2Message::kRigidBodies) {
    streams_.push_back(std::make_unique<TypedStream<RigidBodies>>(
        participant, config.topic, config.dds_topic, qos, 0, std::move(by_name)));
  } else {
    streams_.push_back(std::make_unique<TypedStream<NamedPoseArray>>(
        participant, config.topic, config.dds_topic, qos, 0, std::move(by_name)));
  }
  spdlog::info("ROS 2 topic {} ({}, DDS topic {}, domain {}, {}): {}", config.topic, type,
               config.dds_topic, participant.domain_id(), how, names);
}

Ros2PoseSource::~Ros2PoseSource() = default;

void Ros2PoseSource::Accept(Stream& stream, const char* body_name, const std::array<double, 3>& pos,
                            std::array<double, 4> quat, std::int64_t stamp_ns, BodyTable& table,
                            std::int64_t now) {
  int robot = stream.robot;
  if (body_name != nullptr) {
    const auto it = stream.by_name.find(body_name);
    if (it == stream.by_name.end()) {
      ++counters_.dropped_unknown_name;
      stream.drops.Note("unknown body name '" + std::string(body_name) + "' (not in ros2.bodies)",
                        now);
      return;
    }
    robot = it->second;
  }
  const ReportCheck check = CheckReport(pos, quat, tolerance_);
  if (check != ReportCheck::kAccepted) {
    ++(check == ReportCheck::kNonFinite ? counters_.dropped_nonfinite
                                        : counters_.dropped_bad_quaternion);
    stream.drops.Note(internal::DropReason(check), now);
    return;
  }
  ++counters_.reports;
  table.Update(robot, frame_.Map(pos, quat), stamp_ns, now);
}

void Ros2PoseSource::Poll(BodyTable& table, std::int64_t now, std::int64_t wall) {
  for (const auto& stream : streams_) {
    Stream& s = *stream;
    s.Take(wall, [&](const char* body_name, const RosPose& pose, std::int64_t stamp) {
      const auto& p = pose.position;
      const auto& o = pose.orientation;
      Accept(s, body_name, {p.x, p.y, p.z}, {o.x, o.y, o.z, o.w}, stamp, table, now);
    });
    const std::uint32_t publishers = s.matched();
    if (publishers != s.publishers) {
      const std::vector<int> robots = s.Robots();
      if (publishers == 0) {
        std::string ids;
        for (int id : robots) {
          table.MarkStale(id);
          ids += (ids.empty() ? "" : ", ") + std::to_string(id);
        }
        spdlog::warn("ROS 2 topic {}: its publisher went away; robot{} {} marked stale", s.name,
                     robots.size() == 1 ? "" : "s", ids + (robots.size() == 1 ? " is" : " are"));
      } else {
        spdlog::info("ROS 2 topic {}: {} publisher(s) matched", s.name, publishers);
      }
      s.publishers = publishers;
    }
    dds_requested_incompatible_qos_status_t incompatible{};
    dds::Check(dds_get_requested_incompatible_qos_status(s.reader(), &incompatible),
               "dds_get_requested_incompatible_qos_status");
    if (incompatible.total_count_change > 0) {
      spdlog::warn("ROS 2 topic {}: a publisher offers incompatible QoS ({}); not matched", s.name,
                   incompatible.last_policy_id == DDS_RELIABILITY_QOS_POLICY_ID
                       ? "best effort: set ros2.reliability: best_effort"
                       : "policy id " + std::to_string(incompatible.last_policy_id));
    }
  }
}

}  // namespace swarm::mocap
