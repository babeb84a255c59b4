#pragma once
/// @file The swarm-view process: reads the run's topics with readers that can never hold the
/// control loop back (volatile, keep-last 1; latched scenario and run control), looks at them
/// once per update it may send,
/// keeps a ViewModel, and serves it over the Foxglove WebSocket protocol and its web page
/// (FoxgloveServer) at most `rate_hz` times a second, encoding only channels with subscribers.

#include <cstdint>
#include <filesystem>
#include <string>

#include "swarm/core/scenario.hpp"
#include "swarm/runtime/bus.hpp"
#include "swarm/runtime/signals.hpp"

namespace swarm::view {

struct ViewOptions {
  std::string bind_address = "127.0.0.1";
  std::uint16_t port = 8765;  ///< Foxglove's default port; 0: any free port (logged).
  std::filesystem::path web_dir;
  double rate_hz = 30.0;           ///< Most updates per second sent to clients.
  double command_timeout_s = 0.5;  ///< As the world's: older commands mark a robot stale.
  /// After the run ended: seconds until the view exits; negative: keep serving until stopped.
  double exit_after_run_s = -1.0;
};

/// Where the web page is when `program` runs from BIN: BIN/../share/swarm/view (the install
/// layout, mirrored in the build tree).
std::filesystem::path DefaultWebDir(const std::filesystem::path& program);

/// True for an IPv4 or IPv6 address in numeric form.
bool IsIpAddress(const std::string& address);

/// True for a loopback address (127.0.0.0/8, ::1); false for anything else, including
/// addresses that do not parse.
bool IsLoopback(const std::string& address);

/// Serves until a stop signal or the end of the run (see exit_after_run_s); returns the exit
/// status (1 when it cannot listen).
int RunView(runtime::Bus& bus, const Scenario& scenario, const ViewOptions& options,
            runtime::StopSignals& stop);

}  // namespace swarm::view
