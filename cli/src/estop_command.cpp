// `swarm estop`: engages or releases the emergency stop of a domain (swarm/estop, idl/TOPICS.md
// "Emergency stop"), waits (bounded) until the processes there have it, and says how many.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <functional>
#include <memory>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "commands.hpp"
#include "swarm/config/robot_ids.hpp"
#include "swarm/runtime/bus.hpp"
#include "swarm/runtime/clock.hpp"
#include "swarm/runtime/estop.hpp"
#include "swarm/runtime/peer_watch.hpp"

namespace swarm::cli {
namespace {

using Clock = std::chrono::steady_clock;

/// How long the matched readers must stay the same before the stop is issued (discovery of the
/// domain's processes is done when nothing new has matched for this long; loopback: < 50 ms).
constexpr auto kSettle = std::chrono::milliseconds(250);

struct EStopOptions {
  int domain = 0;
  std::string reason;
  std::string robots;
  bool release = false;
  double timeout_s = 5.0;
  std::string keys_dir;
};

/// The handles an entity's matched peers have, without `own` (this process's other endpoint).
std::set<dds_instance_handle_t> Matched(dds_entity_t entity, bool writer,
                                        dds_instance_handle_t own) {
  dds_instance_handle_t handles[256];
  const dds_return_t n = writer ? dds_get_matched_subscriptions(entity, handles, 256)
                                : dds_get_matched_publications(entity, handles, 256);
  std::set<dds_instance_handle_t> out;
  for (dds_return_t i = 0; i < std::min<dds_return_t>(n, 256); ++i) {
    if (handles[i] != own) out.insert(handles[i]);
  }
  return out;
}

dds_instance_handle_t HandleOf(dds_entity_t entity) {
  dds_instance_handle_t h = 0;
  dds::Check(dds_get_instance_handle(entity, &h), "dds_get_instance_handle");
  return h;
}

/// Polls `latch` every millisecond until `done()` or `deadline`; calls `every` each 100 ms.
bool PollUntil(runtime::StopLatch& latch,
               const std::function<void(const runtime::StopLatch::Heard&)>& each,
               const std::function<bool()>& done, Clock::time_point deadline,
               const std::function<void()>& every = {}) {
  auto next = Clock::now() + std::chrono::milliseconds(100);
  for (;;) {
    latch.Poll(each);
    if (done()) return true;
    const auto now = Clock::now();
    if (now >= deadline) return false;
    if (every && now >= next) {
      every();
      next = now + std::chrono::milliseconds(100);
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
}

int RunEStop(const EStopOptions& o) {
  std::vector<std::int32_t> ids;
  if (!o.robots.empty()) {
    const config::RobotIds parsed = config::ParseRobotIds(o.robots);
    if (!parsed.error.empty()) {
      std::fprintf(stderr, "swarm estop: --robots: %s (e.g. 1,2,5 or 1-16)\n",
                   parsed.error.c_str());
      return kExitBadInput;
    }
    // A robot named twice is still one robot: an emergency stop is not refused for that.
    std::set<std::int32_t> distinct(parsed.ids.begin(), parsed.ids.end());
    ids.assign(distinct.begin(), distinct.end());
  }
  const auto timeout =
      std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(o.timeout_s));
  runtime::Bus bus(o.domain, "swarm estop", OperatorQos(o.keys_dir));
  runtime::StopLatch latch(bus, "");  // the command reports itself; no log lines
  const dds_entity_t writer = latch.writer().handle();
  const dds_entity_t reader = latch.reader().handle();
  const dds_instance_handle_t own_reader = HandleOf(reader), own_writer = HandleOf(writer);
  const auto readers = [&] { return Matched(writer, true, own_reader); };
  const auto holders = [&] { return Matched(reader, false, own_writer); };

  // Someone must listen, and every holder's current state must be in before the next one is
  // derived from it (each holder's writer keeps exactly one sample: its state).
  const auto deadline = Clock::now() + timeout;
  std::set<dds_instance_handle_t> heard;
  std::set<dds_instance_handle_t> echoed;
  const runtime::StopState* issued = nullptr;
  const auto each = [&](const runtime::StopLatch::Heard& h) {
    if (h.own) return;
    heard.insert(h.publication);
    if (issued && h.state.sequence == issued->sequence && h.state.issuer == issued->issuer) {
      echoed.insert(h.publication);
    }
  };
  const auto includes = [](const std::set<dds_instance_handle_t>& big,
                           const std::set<dds_instance_handle_t>& small) {
    return std::includes(big.begin(), big.end(), small.begin(), small.end());
  };
  if (!PollUntil(
          latch, each, [&] { return !readers().empty(); }, deadline)) {
    std::fprintf(stderr,
                 "swarm estop: no reader of swarm/estop on domain %d within %g s: no driver, "
                 "agent, world or recorder runs there, or DDS cannot reach them "
                 "(CYCLONEDDS_URI); nothing was %s\n",
                 o.domain, o.timeout_s, o.release ? "released" : "stopped");
    return kExitFailure;
  }
  // Discovery goes on after the first match: wait until the set of readers has held still for
  // kSettle, and every holder's state has arrived.
  auto seen = readers();
  auto still_since = Clock::now();
  PollUntil(
      latch, each,
      [&] {
        if (auto now = readers(); now != seen) {
          seen = std::move(now);
          still_since = Clock::now();
        }
        return Clock::now() - still_since >= kSettle && includes(heard, holders());
      },
      deadline);

  runtime::StopRequest request{o.release, ids, o.reason, ProcessTag("swarm estop"),
                               runtime::WallClockNs()};
  const auto next = runtime::NextStop(latch.state(), request);
  if (const auto* error = std::get_if<std::string>(&next)) {
    std::fprintf(stderr, "swarm estop: --release --robots %s: %s (current: %s)\n", o.robots.c_str(),
                 error->c_str(), latch.state().Describe().c_str());
    return kExitBadInput;
  }
  const runtime::StopState state = std::get<runtime::StopState>(next);
  issued = &state;
  latch.Publish(state);
  // Acknowledged by every matched reader (reliable), then re-published by every holder; the
  // sample is re-sent every 100 ms meanwhile (receivers ignore repeats).
  const bool acked =
      dds_wait_for_acks(writer, static_cast<dds_duration_t>(o.timeout_s * 1e9)) == DDS_RETCODE_OK;
  const bool latched = PollUntil(
      latch, each, [&] { return includes(echoed, holders()); }, Clock::now() + timeout,
      [&] { latch.Publish(state); });
  const std::size_t reached = readers().size();
  const std::size_t holding = holders().size();
  std::printf(
      "swarm estop: %s\n  domain %d: %s by %zu reader(s); re-published (latched) by %zu of %zu "
      "holder(s)\n",
      state.Describe().c_str(), o.domain, acked ? "acknowledged" : "NOT acknowledged by all",
      reached, echoed.size(), holding);
  if (reached == 0) {
    std::fprintf(stderr, "swarm estop: every reader left before it acknowledged the stop\n");
    return kExitFailure;
  }
  if (!acked || !latched) {
    std::fprintf(stderr,
                 "swarm estop: not confirmed by every process within %g s (a process is "
                 "unreachable or stuck); check them, and run the command again\n",
                 o.timeout_s);
    return kExitFailure;
  }
  return kExitOk;
}

}  // namespace

CommandMain AddEStopCommand(CLI::App& app) {
  auto opt = std::make_shared<EStopOptions>();
  CLI::App* cmd = app.add_subcommand(
      "estop",
      "Emergency stop: latch a stop on swarm/estop of a domain. Every driver sends zero at once "
      "(Drive Direct 0 0 / zero Twist) and ignores commands, agents command zero and the "
      "simulated world holds the robots, until `swarm estop --release`. It stays latched while "
      "any driver, agent, world or recorder of the domain lives, and reaches those that start "
      "later. Waits until every reader acknowledged it and every holder re-published it "
      "(bounded by --timeout); exit 0 when confirmed, 1 when no process heard it or not all "
      "confirmed, 2 on bad flags.");
  cmd->add_option("--domain", opt->domain, "DDS domain id of the swarm")
      ->check(CLI::Range(0, 232))
      ->capture_default_str();
  cmd->add_option("--reason", opt->reason, "Why (logged by every process)");
  cmd->add_option("--robots", opt->robots,
                  "Only these robots (scenario ids, e.g. 1,2,5 or 1-16), added to those already "
                  "stopped; with --release: release only these");
  cmd->add_flag("--release", opt->release,
                "Release the stop (of every robot, or of --robots): commands pass again");
  AddOperatorKeys(*cmd, opt->keys_dir);
  cmd->add_option("--timeout", opt->timeout_s,
                  "Seconds to wait for readers, then for their confirmation")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  return [opt, cmd]() -> int { return cmd->parsed() ? RunEStop(*opt) : -1; };
}

}  // namespace swarm::cli
