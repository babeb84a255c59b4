#include "command_inbox.hpp"

#include <spdlog/spdlog.h>

#include "loop_latency.hpp"
#include "swarm/runtime/clock.hpp"
#include "swarm/runtime/topics.hpp"
#include "swarm/runtime/wire.hpp"

namespace swarm::simworld {

CommandInbox::CommandInbox(runtime::Bus& bus, const Scenario& scenario, LoopLatency& latency,
                           WorldStats& stats)
    : scenario_(scenario),
      ids_(scenario),
      latency_(latency),
      reader_(bus.command(), runtime::topics::EveryRobotCommandReaderQos()),
      origin_(reader_.handle()),
      latest_(scenario.robots.size()),
      stats_(stats) {}

void CommandInbox::Drain() {
  const std::int64_t now = runtime::MonotonicNs();
  std::uint64_t bad = 0;
  reader_.take([&](const swarm_msg_Command& s, const dds_sample_info_t& info) {
    const auto k = ids_(s.robot_id);
    if (!k) {
      ++stats_.dropped_unknown_id;
      ++bad;
      return;
    }
    const auto index = static_cast<std::size_t>(*k);
    if (scenario_.robots[index].script) {
      ++stats_.ignored_scripted;
      ++bad;
      return;
    }
    if (!origin_.Accept(s, info, now)) {  // logs itself
      ++stats_.dropped_misrouted;
      return;
    }
    const auto c = runtime::ReadCommand(s);
    if (!c) {
      ++stats_.dropped_nonfinite;
      ++bad;
      return;
    }
    latest_[index] = Latest{true, *c, s.tick, now};
    ++stats_.commands_accepted;
    latency_.OnCommand(index, s.tick, now);
  });
  if (const auto n = dropped_log_.Count(now, bad)) {
    spdlog::warn(
        "dropped {} command(s) since the last warning (totals: {} non-finite, {} unknown robot "
        "id, {} for a scripted robot)",
        n, stats_.dropped_nonfinite.load(), stats_.dropped_unknown_id.load(),
        stats_.ignored_scripted.load());
  }
}

bool CommandInbox::AllFor(std::uint64_t tick) const {
  for (std::size_t k = 0; k < latest_.size(); ++k) {
    if (scenario_.robots[k].script) continue;
    if (!latest_[k].have || latest_[k].tick != tick) return false;
  }
  return true;
}

std::vector<int> CommandInbox::MissingFor(std::uint64_t tick) const {
  std::vector<int> ids;
  for (std::size_t k = 0; k < latest_.size(); ++k) {
    if (scenario_.robots[k].script) continue;
    if (!latest_[k].have || latest_[k].tick != tick) ids.push_back(scenario_.robots[k].id);
  }
  return ids;
}

}  // namespace swarm::simworld
