#pragma once
/// @file The bridge: the loop that keeps one VrpnConnection (vrpn_connection.hpp) per VRPN
/// server (HOST:PORT) of the config, polls the ROS 2 source (ros2_source.hpp) when the
/// config has ROS 2 bodies, turns both sources' reports into poses in one BodyTable and
/// publishes one PoseFrame per period (FramePublisher). A config without trackers opens no TCP
/// connection.
///
/// Stale bodies on the topic: every PoseFrame carries one RobotPose per configured robot id,
/// ascending. A body whose last accepted report is older than stale_after (monotonic receive
/// time), one never seen, and every body of a server whose connection dropped, has
/// valid = false with its last pose kept (zeros if never seen) - agents treat it as they treat
/// a missing simworld pose. Frame tick: the bridge's own counter from 0; stamp_ns: the newest
/// tracker time stamp (VRPN header time, CLOCK_REALTIME on the server; a ROS 2 sample's
/// header.stamp) among valid bodies, a body's receive time where the source sends none (0), the
/// bridge's wall clock when none is valid.
/// Connections: non-blocking connect to the configured addresses only; a lost or refused
/// server, and one that does not complete the VRPN handshake within handshake_timeout, is
/// retried with exponential backoff from 0.1 s up to reconnect_max (what each failure logs:
/// vrpn_connection.hpp). A stream with an
/// impossible length field cannot be resynchronised: it is counted as a framing error and the
/// connection is dropped and re-established. Bad reports are dropped and counted
/// (vrpn::Counters, Ros2Counters), never published; the totals are logged every 10 s when
/// something was dropped since, and when the bridge stops.

#include <cstdint>
#include <functional>
#include <memory>
#include <vector>

#include "swarm/dds/entity.hpp"
#include "swarm/mocap/body_table.hpp"
#include "swarm/mocap/config.hpp"
#include "swarm/mocap/vrpn.hpp"
#include "swarm/msg/messages.hpp"

namespace swarm::mocap {

/// The publishing half of the bridge: one frame of a BodyTable per period on its own tick
/// counter from 0, and a line for every body that goes stale or comes back.
class FramePublisher {
 public:
  using Publish = std::function<void(const msg::PoseFrame&)>;
  /// `stale_after_s`: for the stale warning's text only (the table decides).
  FramePublisher(Publish publish, double rate_hz, double stale_after_s);
  /// The first frame is due at `now_mono_ns`.
  void Start(std::int64_t now_mono_ns) { next_due_ns_ = now_mono_ns; }
  /// Publishes the table's frame when one is due at `now_mono_ns`: at most one per call; a
  /// loop that fell behind skips the missed periods (no burst).
  void Step(BodyTable& bodies, std::int64_t now_mono_ns);
  /// When the next frame is due (monotonic ns).
  std::int64_t next_due_ns() const { return next_due_ns_; }
  /// Frames published so far (the next frame's tick).
  std::uint64_t frames() const { return tick_; }

 private:
  Publish publish_;
  std::int64_t period_ns_;
  double stale_after_s_;
  std::int64_t next_due_ns_ = 0;
  std::uint64_t tick_ = 0;
};

class Ros2PoseSource;
class VrpnConnection;

class Bridge {
 public:
  using Publish = FramePublisher::Publish;
  /// `ros2_participant`: where the ROS 2 source's readers go (the run's participant or one on
  /// the tracking nodes' domain); required when config.ros2 has bodies (std::invalid_argument
  /// otherwise), and must outlive the bridge.
  Bridge(BridgeConfig config, Publish publish, const dds::Participant* ros2_participant = nullptr);
  ~Bridge();
  Bridge(const Bridge&) = delete;
  Bridge& operator=(const Bridge&) = delete;
  /// Runs until stop() returns true (checked at least every 50 ms).
  void Run(const std::function<bool()>& stop);
  /// Sum of every VRPN connection's counters.
  vrpn::Counters Totals() const;
  std::uint64_t frames() const { return publisher_.frames(); }

 private:
  void Step(std::int64_t now);
  void LogCounters(const char* when) const;
  std::uint64_t Dropped() const;

  BridgeConfig config_;
  BodyTable bodies_;
  FramePublisher publisher_;
  std::vector<std::unique_ptr<VrpnConnection>> connections_;
  std::unique_ptr<Ros2PoseSource> ros2_;  ///< Null without ROS 2 bodies.
  std::int64_t next_stats_ = 0;
  std::uint64_t dropped_at_last_stats_ = 0;
};

}  // namespace swarm::mocap
