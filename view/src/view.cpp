#include "swarm/view/view.hpp"

#include <arpa/inet.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <optional>

#include "swarm/dds/waitset.hpp"
#include "swarm/msg/messages.hpp"
#include "swarm/runtime/clock.hpp"
#include "swarm/runtime/exit_codes.hpp"
#include "swarm/runtime/live_update.hpp"
#include "swarm/runtime/topics.hpp"
#include "swarm/view/foxglove_server.hpp"
#include "swarm/view/messages.hpp"
#include "swarm/view/model.hpp"

namespace swarm::view {

namespace t = runtime::topics;

namespace {

/// Readers that never hold a writer back: keep-last 1 (per robot on swarm/command), so the
/// view only ever holds the newest sample, and volatile (no history to catch up on). They stay
/// reliable so the last frame of a run is shown, not lost: a reliable keep-last writer never
/// blocks for a reader (idl/TOPICS.md).
dds::Qos Lightweight(dds::Qos qos) { return qos.volatile_durability().keep_last(1); }

/// Longest sleep between looks at the readers (when nothing is due sooner).
constexpr dds::Duration kMaxSleep = std::chrono::milliseconds(100);

}  // namespace

std::filesystem::path DefaultWebDir(const std::filesystem::path& program) {
  return program.parent_path().parent_path() / "share" / "swarm" / "view";
}

bool IsIpAddress(const std::string& address) {
  in6_addr any{};
  return inet_pton(AF_INET, address.c_str(), &any) == 1 ||
         inet_pton(AF_INET6, address.c_str(), &any) == 1;
}

bool IsLoopback(const std::string& address) {
  in_addr v4{};
  if (inet_pton(AF_INET, address.c_str(), &v4) == 1) return (ntohl(v4.s_addr) >> 24) == 127;
  in6_addr v6{};
  return inet_pton(AF_INET6, address.c_str(), &v6) == 1 && IN6_IS_ADDR_LOOPBACK(&v6);
}

int RunView(runtime::Bus& bus, const Scenario& scenario, const ViewOptions& options,
            runtime::StopSignals& stop) {
  dds::Reader<swarm_msg_PoseFrame> poses(bus.pose(), Lightweight(t::PoseQos(1)));
  dds::Reader<swarm_msg_Connectivity> connectivity(bus.connectivity(),
                                                   Lightweight(t::ConnectivityQos(1)));
  dds::Reader<swarm_msg_Command> commands(bus.command(), Lightweight(t::CommandReaderQos(1)));
  dds::Reader<swarm_msg_RunControl> run_control(bus.run_control(), t::LatchedQos());

  ServerOptions server_options;
  server_options.bind_address = options.bind_address;
  server_options.port = options.port;
  server_options.web_dir = options.web_dir;
  server_options.metadata = {{"scenario", scenario.name},
                             {"robots", std::to_string(scenario.robots.size())}};
  std::optional<FoxgloveServer> server;
  try {
    server.emplace(server_options, ViewChannels());
  } catch (const std::runtime_error& e) {
    spdlog::error("{}", e.what());
    return runtime::kExitFailure;
  }
  const std::string host = options.bind_address.find(':') != std::string::npos
                               ? "[" + options.bind_address + "]"
                               : options.bind_address;
  if (!IsLoopback(options.bind_address)) {
    spdlog::warn(
        "listening on {} (not loopback): anyone who can reach this host on port {} can "
        "watch the run",
        options.bind_address, server->port());
  }
  spdlog::info("serving http://{}:{}/ (the page) and ws://{}:{} ({}) for '{}'", host,
               server->port(), host, server->port(), kSubprotocol, scenario.name);

  // The loop wakes once per update it may send, not per sample: the readers keep the newest
  // sample, which is all an update shows. Run control and stop signals wake it at once.
  dds::WaitSet waitset(bus.participant());
  waitset.attach(run_control);
  waitset.attach(stop.guard());

  ViewModel model(scenario, options.command_timeout_s);
  runtime::UpdateFollower updates(bus, "view");  // live goals (swarm set), shown from their tick
  const auto period = std::chrono::duration_cast<std::chrono::steady_clock::duration>(
      std::chrono::duration<double>(1.0 / options.rate_hz));
  auto next_publish = std::chrono::steady_clock::now();
  std::int64_t frame_wall_ns = runtime::WallClockNs();
  std::optional<std::chrono::steady_clock::time_point> exit_at;
  bool published_scenario = false;
  while (!stop.Requested()) {
    waitset.wait(std::clamp(
        std::chrono::duration_cast<dds::Duration>(next_publish - std::chrono::steady_clock::now()),
        dds::Duration(0), kMaxSleep));
    updates.Poll(model.live(), model.has_frame() ? static_cast<std::int64_t>(model.tick()) + 1 : 0);
    poses.take([&](const swarm_msg_PoseFrame& w, const dds_sample_info_t&) {
      model.OnPoseFrame(msg::FromWire(w), runtime::MonotonicNs());
      frame_wall_ns = runtime::WallClockNs();
    });
    connectivity.take([&](const swarm_msg_Connectivity& w, const dds_sample_info_t&) {
      model.OnConnectivity(msg::FromWire(w));
    });
    commands.take(
        [&](const swarm_msg_Command& c, const dds_sample_info_t&) { model.OnCommand(c); });
    run_control.take(
        [&](const swarm_msg_RunControl& r, const dds_sample_info_t&) { model.OnRunControl(r); });

    const auto now = std::chrono::steady_clock::now();
    const bool due = now >= next_publish;
    if (due) next_publish = now + period;
    if (due && (model.TakeChanged() || !published_scenario)) {
      const std::int64_t mono = runtime::MonotonicNs();
      for (std::size_t c = 0; c < kChannelCount; ++c) {
        // Latched channels are kept for later subscribers, so they are always encoded.
        const bool latched = c == kRunChannel || c == kScenarioChannel;
        if (!ChannelReady(static_cast<Channel>(c), model)) continue;
        if (!latched && !server->HasSubscribers(c)) continue;
        if (c == kScenarioChannel && published_scenario) continue;
        server->Publish(c, static_cast<std::uint64_t>(frame_wall_ns),
                        ChannelMessage(static_cast<Channel>(c), model, frame_wall_ns, mono));
      }
      published_scenario = true;
    }
    if (model.ended() && options.exit_after_run_s >= 0 && !exit_at) {
      exit_at = now + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                          std::chrono::duration<double>(options.exit_after_run_s));
      spdlog::info("run {} at tick {}; exiting in {} s", model.Status(runtime::MonotonicNs()).state,
                   model.tick(), options.exit_after_run_s);
    }
    if (exit_at && now >= *exit_at) break;
  }
  const ServerStats s = server->stats();
  spdlog::info(
      "{} frames sent, {} dropped for slow clients, {} bad client messages, {} HTTP "
      "requests, {} connections refused",
      s.frames_sent, s.frames_dropped, s.bad_messages, s.http_requests, s.rejected);
  return runtime::kExitOk;
}

}  // namespace swarm::view
