#pragma once
/// @file Live updates of goals and gains (`swarm set`; idl/TOPICS.md "Live updates"): the
/// requester publishes an UpdateRequest, the coordinator (the arbiter) checks it as a schedule
/// entry against the scenario as it will stand at the tick it gives it, and publishes either an
/// accepted Update (sequence, tick) or a refusal on swarm/update_status. Every process that
/// computes ticks follows swarm/update and adds each accepted update to its LiveScenario, so all
/// switch at the same tick; the text travels, not the parsed update, and every process parses
/// it with the same loader against the same state, so they agree on what it means.

#include <cstdint>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "swarm.h"
#include "swarm/core/schedule.hpp"
#include "swarm/dds/pubsub.hpp"
#include "swarm/runtime/bus.hpp"

namespace swarm::runtime {

/// Longest update text accepted, bytes (a formation of kMaxRobots goals fits well within it).
inline constexpr std::size_t kMaxUpdateTextBytes = 1 << 20;

/// An accepted update as it travels on swarm/update (owned).
struct LiveUpdate {
  std::uint32_t sequence = 0;
  std::int64_t tick = 0;
  std::string request_id;
  std::string source;
  std::string yaml;
};

/// What the arbiter decided: the parsed update (its tick and sequence set) or why not.
struct UpdateDecision {
  std::optional<ScheduledUpdate> update;  ///< Accepted: apply it (LiveScenario::Add).
  std::string reason;                     ///< Refused: the failed check, with its place.
};

/// What a request asks for, as the arbiter sees it.
struct UpdateAsk {
  std::string source;
  std::string yaml;
  std::int64_t requested_tick = 0;
};

/// Decides `ask` for a run whose next uncomputed tick is `earliest_tick` (ticks before it are
/// computed: the update cannot reach them). Its tick is the requested one, or the earliest
/// after every pending update and `earliest_tick` if that is later; it is checked against
/// `live.At(tick)` as a schedule entry is (LoadUpdateText) and refused when the text is too long
/// or bad, or the tick falls after the run's end. `sequence` is the number it gets if accepted.
UpdateDecision DecideUpdate(const LiveScenario& live, const UpdateAsk& ask,
                            std::int64_t earliest_tick, std::uint32_t sequence);

/// Reads swarm/update for a process that computes ticks (agents, the recorder, a standby
/// coordinator, the view) and adds each accepted update to its LiveScenario once.
class UpdateFollower {
 public:
  /// `who` names the process in logs ("" logs nothing).
  UpdateFollower(Bus& bus, std::string who);

  /// Adds the updates that arrived to `live`, in sequence order. `next_tick`: the first tick
  /// this process has not computed yet; an update for an earlier tick is applied from the next
  /// Advance() on, and counted and logged as late. An update this process's loader refuses (it
  /// cannot, unless a process runs a different scenario) is logged and counted, never applied.
  /// Returns how many were added. Takes from the reader only when it holds samples (its read
  /// condition), so calling it on every tick costs one status check.
  std::size_t Poll(LiveScenario& live, std::int64_t next_tick);

  /// Every update added so far, in sequence order (their texts: the run's record).
  const std::vector<LiveUpdate>& added() const { return added_; }
  /// Updates that arrived ahead of a sequence number still missing (held, not yet added).
  std::size_t waiting() const { return waiting_.size(); }
  std::uint64_t late() const { return late_; }
  std::uint64_t refused() const { return refused_; }
  dds::Reader<swarm_msg_Update>& reader() { return reader_; }

 private:
  std::string who_;
  dds::Reader<swarm_msg_Update> reader_;
  std::vector<LiveUpdate> waiting_;  ///< Arrived ahead of a missing sequence number.
  std::vector<LiveUpdate> added_;
  std::uint64_t late_ = 0;
  std::uint64_t refused_ = 0;
};

/// The coordinator's side: answers every request on swarm/update_request once (DecideUpdate),
/// publishes accepted updates on swarm/update (latched while it lives) and every verdict on
/// swarm/update_status, and adds accepted updates to its own LiveScenario.
class UpdateArbiter {
 public:
  explicit UpdateArbiter(Bus& bus);

  /// Answers the requests that arrived, oldest first (by the time `swarm set` wrote them);
  /// `next_tick` as in UpdateFollower::Poll. Returns how many were answered. Takes only when
  /// the request reader holds samples.
  std::size_t Poll(LiveScenario& live, std::int64_t next_tick);
  std::uint32_t accepted() const { return sequence_; }
  dds::Reader<swarm_msg_UpdateRequest>& reader() { return requests_; }

 private:
  void Answer(LiveScenario& live, const std::string& id, const UpdateAsk& ask,
              std::int64_t next_tick);

  dds::Reader<swarm_msg_UpdateRequest> requests_;
  dds::Writer<swarm_msg_Update> updates_;
  dds::Writer<swarm_msg_UpdateVerdict> verdicts_;
  std::set<std::string> answered_;
  std::uint32_t sequence_ = 0;
};

}  // namespace swarm::runtime
