#pragma once
/// @file Goals and gains that change while a run goes (Scenario::schedule; Add() takes a live
/// update of `swarm set`, runtime/live_update.hpp). An update takes effect at the
/// start of its tick: every process that computes tick k (the in-process runner, the coordinator,
/// each agent, the recorder) advances its LiveScenario to k before it computes, so all of them
/// switch at the same tick and a lockstep run equals `swarm sim` bit for bit.

#include <cstdint>
#include <optional>
#include <utility>
#include <vector>

#include "swarm/core/scenario.hpp"

namespace swarm {

/// Applies `update` to `scenario` (goals, controller, unicycle gains). Asserts its indices.
void ApplyUpdate(const ScheduledUpdate& update, Scenario& scenario);

/// A process's view of a run whose goals and gains change: the scenario as of the last tick
/// Advance() saw, and the updates still to come. Copyable.
class LiveScenario {
 public:
  /// `scenario.schedule` (by increasing tick, as the loader leaves it) is what is to come.
  explicit LiveScenario(Scenario scenario);

  /// Applies every pending update due at or before `tick`, in tick order, and returns the
  /// scenario to compute `tick` with. O(1) when nothing is due.
  const Scenario& Advance(std::int64_t tick);
  /// The scenario as of the last Advance().
  const Scenario& current() const { return current_; }
  /// The scenario as it will stand at the start of `tick` (at or after the last Advance()) with
  /// the updates pending now: what a new update for `tick` is checked against.
  Scenario At(std::int64_t tick) const;
  /// The tick of the last update still to come; nullopt when none is.
  std::optional<std::int64_t> LastPendingTick() const;
  /// Adds a validated live update to the pending ones (kept in tick order, after pending ones of
  /// the same tick). One whose tick has passed is applied by the next Advance().
  void Add(ScheduledUpdate update);

  /// An update applied, with the tick it was applied at (later than its own tick only for a
  /// live update that arrived late).
  struct Applied {
    ScheduledUpdate update;
    std::int64_t at_tick = 0;
  };
  /// Updates applied so far, in order.
  const std::vector<Applied>& applied() const { return applied_; }

 private:
  Scenario current_;
  std::vector<ScheduledUpdate> pending_;  // by tick
  std::size_t next_ = 0;                  // first pending_ entry not applied
  std::vector<Applied> applied_;
};

}  // namespace swarm
