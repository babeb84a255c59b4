#include "swarm/runtime/live_update.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <tuple>

#include "swarm/runtime/topics.hpp"
#include "swarm/scenario/load.hpp"

namespace swarm::runtime {

namespace t = topics;

namespace {

std::string Text(const char* s) { return s != nullptr ? s : ""; }

/// Whether `reader` holds samples (its read condition is triggered): cheaper than a take on a
/// reader that rarely has any.
template <class T>
bool HoldsSamples(const dds::Reader<T>& reader) {
  return dds::Check(dds_triggered(reader.read_condition()), "dds_triggered") > 0;
}

/// What an update changes, for logs: "goals of 4 robots, gains".
std::string Describe(const ScheduledUpdate& u) {
  std::string what;
  if (!u.goals.empty()) what = "goals of " + std::to_string(u.goals.size()) + " robot(s)";
  if (u.controller || u.unicycle) what += what.empty() ? "gains" : ", gains";
  return what.empty() ? "nothing" : what;
}

}  // namespace

UpdateDecision DecideUpdate(const LiveScenario& live, const UpdateAsk& ask,
                            std::int64_t earliest_tick, std::uint32_t sequence) {
  if (ask.yaml.size() > kMaxUpdateTextBytes) {
    return {std::nullopt, ask.source + ": the update is " + std::to_string(ask.yaml.size()) +
                              " bytes; at most " + std::to_string(kMaxUpdateTextBytes)};
  }
  // Strictly after every pending update, as a scenario's schedule is, so the run's updates
  // appended to its scenario replay as they ran.
  std::int64_t tick = std::max(ask.requested_tick, earliest_tick);
  if (const auto last = live.LastPendingTick()) tick = std::max(tick, *last + 1);
  const Scenario& base = live.current();
  if (tick > base.TickCount()) {
    return {std::nullopt, ask.source + ": the run ends at tick " +
                              std::to_string(base.TickCount()) + "; tick " + std::to_string(tick) +
                              " is too late"};
  }
  try {
    ScheduledUpdate u = LoadUpdateText(ask.yaml, ask.source, live.At(tick));
    u.tick = tick;
    u.sequence = sequence;
    return {std::move(u), {}};
  } catch (const ScenarioError& e) {
    return {std::nullopt, e.what()};
  }
}

UpdateFollower::UpdateFollower(Bus& bus, std::string who)
    : who_(std::move(who)), reader_(bus.update(), t::LatchedQos()) {}

std::size_t UpdateFollower::Poll(LiveScenario& live, std::int64_t next_tick) {
  // Updates are rare and the held ones change only when one arrives: look only then.
  if (!HoldsSamples(reader_)) return 0;
  reader_.take([&](const swarm_msg_Update& w, const dds_sample_info_t&) {
    LiveUpdate u{w.sequence_number, w.tick, Text(w.request_id), Text(w.source), Text(w.yaml)};
    if (u.sequence <= added_.size()) return;  // a repeat (a second arbiter's, or re-sent)
    waiting_.push_back(std::move(u));
  });
  std::sort(waiting_.begin(), waiting_.end(),
            [](const LiveUpdate& a, const LiveUpdate& b) { return a.sequence < b.sequence; });
  std::size_t added = 0;
  while (!waiting_.empty() && waiting_.front().sequence <= added_.size() + 1) {
    LiveUpdate u = std::move(waiting_.front());
    waiting_.erase(waiting_.begin());
    if (u.sequence <= added_.size()) continue;  // two samples of one sequence
    try {
      ScheduledUpdate parsed = LoadUpdateText(u.yaml, u.source, live.At(u.tick));
      parsed.tick = u.tick;
      parsed.sequence = u.sequence;
      const bool late = u.tick < next_tick;
      if (late) ++late_;
      if (!who_.empty()) {
        if (late) {
          spdlog::warn(
              "{}: update {} ({}) was due at tick {} but arrived after tick {} was computed: "
              "applied from the next tick on; this process now differs from the others for "
              "those ticks",
              who_, u.sequence, Describe(parsed), u.tick, next_tick - 1);
        } else {
          spdlog::info("{}: update {} ({}) applies from tick {}", who_, u.sequence,
                       Describe(parsed), u.tick);
        }
      }
      live.Add(std::move(parsed));
      ++added;
    } catch (const ScenarioError& e) {
      ++refused_;
      if (!who_.empty()) {
        spdlog::error("{}: update {} accepted by the coordinator is refused here: {}", who_,
                      u.sequence, e.what());
      }
    }
    added_.push_back(std::move(u));  // the sequence is taken either way
  }
  return added;
}

UpdateArbiter::UpdateArbiter(Bus& bus)
    : requests_(bus.update_request(), t::LatchedQos()),
      updates_(bus.update(), t::LatchedQos()),
      verdicts_(bus.update_status(), t::LatchedQos()) {}

std::size_t UpdateArbiter::Poll(LiveScenario& live, std::int64_t next_tick) {
  if (!HoldsSamples(requests_)) return 0;
  struct Pending {
    std::int64_t written_ns;
    std::string id;
    UpdateAsk ask;
  };
  std::vector<Pending> pending;
  requests_.take([&](const swarm_msg_UpdateRequest& w, const dds_sample_info_t& info) {
    std::string id = Text(w.request_id);
    if (answered_.insert(id).second) {  // else answered already
      pending.push_back({info.source_timestamp, std::move(id),
                         UpdateAsk{Text(w.source), Text(w.yaml), w.requested_tick}});
    }
  });
  // In the order they were made (a take returns them per instance): requests queued before a
  // run get their sequence numbers as `swarm set` was called.
  std::sort(pending.begin(), pending.end(), [](const Pending& a, const Pending& b) {
    return std::tie(a.written_ns, a.id) < std::tie(b.written_ns, b.id);
  });
  for (Pending& p : pending) Answer(live, p.id, p.ask, next_tick);
  return pending.size();
}

void UpdateArbiter::Answer(LiveScenario& live, const std::string& id, const UpdateAsk& ask,
                           std::int64_t next_tick) {
  UpdateDecision d = DecideUpdate(live, ask, next_tick, sequence_ + 1);
  swarm_msg_UpdateVerdict verdict{};
  verdict.request_id = const_cast<char*>(id.c_str());
  verdict.reason = const_cast<char*>(d.reason.c_str());
  verdict.tick = -1;
  if (d.update) {
    ++sequence_;
    verdict.accepted = true;
    verdict.sequence_number = sequence_;
    verdict.tick = d.update->tick;
    swarm_msg_Update u{};
    u.sequence_number = sequence_;
    u.tick = d.update->tick;
    u.request_id = verdict.request_id;
    u.source = const_cast<char*>(ask.source.c_str());
    u.yaml = const_cast<char*>(ask.yaml.c_str());
    spdlog::info("update {} from {} ({}) accepted: applies from tick {}", sequence_, id,
                 Describe(*d.update), d.update->tick);
    live.Add(std::move(*d.update));
    updates_.write(u);  // before the verdict: whoever hears "accepted" can find the update
  } else {
    spdlog::warn("update request {} refused: {}", id, d.reason);
  }
  verdicts_.write(verdict);
}

}  // namespace swarm::runtime
