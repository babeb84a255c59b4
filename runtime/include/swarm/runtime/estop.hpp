#pragma once
/// @file The emergency stop (swarm/estop, idl/TOPICS.md "Emergency stop"): the stop state, how
/// `swarm estop` derives the next one, and the latch every driver, agent, world and recorder
/// holds: it adopts the newest state it hears and re-publishes it, so the stop outlives its
/// issuer and reaches processes that start later.

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "swarm.h"
#include "swarm/dds/pubsub.hpp"
#include "swarm/runtime/bus.hpp"

namespace swarm::runtime {

/// One stop state (swarm_msg_EmergencyStop, owned). Sequence 0, released: no stop known.
struct StopState {
  std::uint64_t sequence = 0;
  bool engaged = false;
  std::vector<std::int32_t> robot_ids;  ///< Scope while engaged, ascending; empty: every robot.
  std::string reason;
  std::string issuer;
  std::int64_t stamp_ns = 0;  ///< ns since the Unix epoch.

  /// Robot `robot_id` must not move.
  bool Stops(std::int32_t robot_id) const;
  /// Replaces `other`: a higher sequence, or the same one with a greater issuer; never with
  /// sequence 0.
  bool NewerThan(const StopState& other) const;
  /// For logs: "engaged for robots 1, 2 (sequence 7, by ISSUER: REASON)".
  std::string Describe() const;
};

StopState FromWire(const swarm_msg_EmergencyStop& w);
/// A wire sample borrowing `s`'s storage; valid while `s` lives unmodified.
swarm_msg_EmergencyStop WireView(const StopState& s);

/// What `swarm estop` asks for.
struct StopRequest {
  bool release = false;
  std::vector<std::int32_t> robot_ids;  ///< Empty: every robot.
  std::string reason;
  std::string issuer;
  std::int64_t now_ns = 0;  ///< Wall clock, ns since the Unix epoch.
};

/// The state after `request` given the `current` one: a stop adds its robots to those already
/// stopped (every robot stays every robot); a release of some robots removes them (the state is
/// released when none is left); a release without robots releases everything. The sequence is
/// above the current one and at least `now_ns`, so issuers that could not read the current state
/// still order by time. A release of some robots while every robot is stopped is refused (the
/// error says so): the stop does not know the scenario's ids.
std::variant<StopState, std::string> NextStop(const StopState& current, const StopRequest& request);

/// A process's hold on swarm/estop: a reader, and a writer that re-publishes every state it
/// adopts (and, from the start, the state it knows, so readers know there is a holder). Attach
/// reader() to the loop's waitset so a stop wakes it at once. Move-only.
class StopLatch {
 public:
  /// `holder` names this process in the log lines of Poll (none when it is empty).
  StopLatch(Bus& bus, std::string holder);

  /// What a sample was, for Poll's callback.
  struct Heard {
    const StopState& state;
    dds_instance_handle_t publication;  ///< The writer that sent it.
    bool own;                           ///< Sent by this latch's writer.
  };

  /// Takes what arrived; adopts (logs and re-publishes) a newer state. Returns the adopted
  /// state when it changed. `each` (optional) sees every valid sample.
  std::optional<StopState> Poll(const std::function<void(const Heard&)>& each = {});
  /// Adopts `state` (newer than the current one) and publishes it.
  void Publish(const StopState& state);

  const StopState& state() const { return state_; }
  bool Stops(std::int32_t robot_id) const { return state_.Stops(robot_id); }
  /// A sample from another process's writer has arrived (it may have carried no stop).
  bool heard_other() const { return heard_other_; }

  const dds::Reader<swarm_msg_EmergencyStop>& reader() const { return reader_; }
  const dds::Writer<swarm_msg_EmergencyStop>& writer() const { return writer_; }

 private:
  std::string holder_;
  dds::Reader<swarm_msg_EmergencyStop> reader_;
  dds::Writer<swarm_msg_EmergencyStop> writer_;
  dds_instance_handle_t own_ = 0;
  StopState state_;
  bool heard_other_ = false;
};

}  // namespace swarm::runtime
