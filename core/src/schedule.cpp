#include "swarm/core/schedule.hpp"

#include <algorithm>
#include <cassert>

namespace swarm {

void ApplyUpdate(const ScheduledUpdate& update, Scenario& scenario) {
  for (const auto& [index, goal] : update.goals) {
    assert(index >= 0 && static_cast<std::size_t>(index) < scenario.robots.size());
    assert(!scenario.robots[static_cast<std::size_t>(index)].script);
    scenario.robots[static_cast<std::size_t>(index)].goal_m = goal;
  }
  if (update.controller) {
    assert(update.controller->law == scenario.controller.law);
    scenario.controller = *update.controller;
  }
  if (update.unicycle) scenario.unicycle = *update.unicycle;
}

LiveScenario::LiveScenario(Scenario scenario)
    : current_(std::move(scenario)), pending_(std::move(current_.schedule)) {
  current_.schedule.clear();
}

const Scenario& LiveScenario::Advance(std::int64_t tick) {
  while (next_ < pending_.size() && pending_[next_].tick <= tick) {
    ApplyUpdate(pending_[next_], current_);
    applied_.push_back({pending_[next_], tick});
    ++next_;
  }
  return current_;
}

Scenario LiveScenario::At(std::int64_t tick) const {
  Scenario s = current_;
  for (std::size_t i = next_; i < pending_.size() && pending_[i].tick <= tick; ++i) {
    ApplyUpdate(pending_[i], s);
  }
  return s;
}

std::optional<std::int64_t> LiveScenario::LastPendingTick() const {
  if (next_ == pending_.size()) return std::nullopt;
  return pending_.back().tick;
}

void LiveScenario::Add(ScheduledUpdate update) {
  const auto at = std::upper_bound(
      pending_.begin() + static_cast<std::ptrdiff_t>(next_), pending_.end(), update.tick,
      [](std::int64_t tick, const ScheduledUpdate& u) { return tick < u.tick; });
  pending_.insert(at, std::move(update));
}

}  // namespace swarm
