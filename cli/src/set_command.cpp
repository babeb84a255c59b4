// `swarm set`: new goals or gains for a running swarm (runtime/live_update.hpp). Publishes an
// UpdateRequest, waits (bounded) for the coordinator's verdict and reports it.
#include <chrono>
#include <cstdio>
#include <fstream>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "commands.hpp"
#include "swarm/runtime/bus.hpp"
#include "swarm/runtime/clock.hpp"
#include "swarm/runtime/live_update.hpp"
#include "swarm/runtime/topics.hpp"

namespace swarm::cli {
namespace {

namespace t = runtime::topics;
using Clock = std::chrono::steady_clock;

struct SetOptions {
  int domain = 0;
  std::optional<std::int64_t> at_tick;
  double timeout_s = 5.0;
  std::string keys_dir;
  // goals
  std::string goals_file;
  std::string formation;
  std::optional<double> side_m, spacing_m, angle_rad;
  std::vector<double> center_m;
  // gains
  std::vector<std::string> gains;
};

/// The update text of `swarm set goals`, or an error message.
bool GoalsText(const SetOptions& o, std::string& text, std::string& source, std::string& error) {
  if (o.goals_file.empty() == o.formation.empty()) {
    error = "give a goals FILE or --formation KIND (not both)";
    return false;
  }
  if (!o.goals_file.empty()) {
    std::ifstream in(o.goals_file);
    if (!in) {
      error = o.goals_file + ": cannot be read";
      return false;
    }
    std::ostringstream s;
    s << in.rdbuf();
    text = s.str();
    source = o.goals_file;
    return true;
  }
  std::ostringstream s;
  s.precision(17);
  s << "formation: {kind: " << o.formation;
  if (o.side_m) s << ", side: " << *o.side_m;
  if (o.spacing_m) s << ", spacing: " << *o.spacing_m;
  if (o.angle_rad) s << ", angle: " << *o.angle_rad;
  if (!o.center_m.empty()) s << ", center: [" << o.center_m[0] << ", " << o.center_m[1] << "]";
  s << "}\n";
  text = s.str();
  source = "swarm set goals --formation";
  return true;
}

/// The update text of `swarm set gains k=v ...`, or an error message.
bool GainsText(const SetOptions& o, std::string& text, std::string& source, std::string& error) {
  std::string body;
  for (const std::string& kv : o.gains) {
    const auto eq = kv.find('=');
    if (eq == std::string::npos || eq == 0 || eq + 1 == kv.size()) {
      error = "gains: '" + kv + "': expected KEY=VALUE (e.g. kf=1.5 alpha_bar=0.05)";
      return false;
    }
    body += (body.empty() ? "" : ", ") + kv.substr(0, eq) + ": " + kv.substr(eq + 1);
  }
  text = "gains: {" + body + "}\n";
  source = "swarm set gains";
  return true;
}

std::string RequestId() {
  return ProcessTag("swarm set") + " at " + std::to_string(runtime::WallClockNs());
}

int RunSet(const SetOptions& o, const std::string& text, const std::string& source) {
  runtime::Bus bus(o.domain, "swarm set", OperatorQos(o.keys_dir));
  dds::Writer<swarm_msg_UpdateRequest> writer(bus.update_request(), t::LatchedQos());
  dds::Reader<swarm_msg_UpdateVerdict> verdicts(bus.update_status(), t::LatchedQos());
  const std::string id = RequestId();
  swarm_msg_UpdateRequest request{};
  request.request_id = const_cast<char*>(id.c_str());
  request.source = const_cast<char*>(source.c_str());
  request.yaml = const_cast<char*>(text.c_str());
  request.requested_tick = o.at_tick.value_or(0);
  writer.write(request);  // latched: a coordinator that matches later still gets it
  std::fprintf(stderr,
               "swarm set: request %s sent on domain %d; waiting up to %g s for the verdict\n",
               id.c_str(), o.domain, o.timeout_s);

  const auto deadline = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                           std::chrono::duration<double>(o.timeout_s));
  while (Clock::now() < deadline) {
    std::optional<int> exit;
    verdicts.take([&](const swarm_msg_UpdateVerdict& v, const dds_sample_info_t&) {
      if (exit || v.request_id == nullptr || id != v.request_id) return;
      if (v.accepted) {
        std::printf("swarm set: accepted as update %u: applies from tick %lld\n", v.sequence_number,
                    static_cast<long long>(v.tick));
        exit = kExitOk;
      } else {
        std::fprintf(stderr, "swarm set: refused by the coordinator: %s\n",
                     v.reason != nullptr ? v.reason : "");
        exit = kExitBadInput;
      }
    });
    if (exit) return *exit;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  std::fprintf(stderr,
               "swarm set: no coordinator answered on domain %d within %g s (%s): no run there, "
               "or DDS cannot reach it (CYCLONEDDS_URI); nothing was changed\n",
               o.domain, o.timeout_s,
               writer.matched_subscriptions() == 0 ? "no reader of swarm/update_request"
                                                   : "the request was not answered");
  return kExitFailure;
}

}  // namespace

CommandMain AddSetCommand(CLI::App& app) {
  auto opt = std::make_shared<SetOptions>();
  CLI::App* cmd = app.add_subcommand(
      "set",
      "New goals or gains for a running swarm: the coordinator checks the update as a "
      "scenario's schedule entry, gives it a tick (at least its --update-lead after the newest "
      "frame, or --at-tick) and every agent, the recorder and the view switch at that tick. "
      "Exit 0 when accepted, 2 when refused or on bad flags (the reason is printed), 1 when no "
      "coordinator answered within --timeout.");
  cmd->require_subcommand(1);
  cmd->add_option("--domain", opt->domain, "DDS domain id of the swarm")
      ->check(CLI::Range(0, 232))
      ->capture_default_str();
  cmd->add_option("--at-tick", opt->at_tick,
                  "First tick to compute with the update (default: as soon as the coordinator "
                  "can); a tick already near is moved later")
      ->check(CLI::NonNegativeNumber);
  AddOperatorKeys(*cmd, opt->keys_dir);
  cmd->add_option("--timeout", opt->timeout_s, "Seconds to wait for the coordinator's verdict")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();

  CLI::App* goals = cmd->add_subcommand(
      "goals",
      "New goals: a FILE with the keys of a schedule entry (goals: [{id: 1, goal: [x, y]}, ...], "
      "or formation:, optionally gains:), or --formation square|line about --center");
  goals->add_option("FILE", opt->goals_file, "YAML file of the update")->check(CLI::ExistingFile);
  goals->add_option("--formation", opt->formation, "Formation of every controlled robot")
      ->check(CLI::IsMember({"square", "line"}));
  goals->add_option("--side", opt->side_m, "square: side, m");
  goals->add_option("--spacing", opt->spacing_m, "line: spacing, m");
  goals->add_option("--angle", opt->angle_rad, "line: direction, rad");
  goals->add_option("--center", opt->center_m, "Formation centre x y, m")->expected(2);

  CLI::App* gains = cmd->add_subcommand(
      "gains",
      "New gains and radii: KEY=VALUE for any of kc, kf, ka, alpha, alpha_bar, rho1, rho2, R, r "
      "(and ktheta, kp for unicycles); the rest stay");
  gains->add_option("KEY=VALUE", opt->gains, "e.g. kf=1.5 alpha_bar=0.05")->required();

  return [opt, cmd, goals, gains]() -> int {
    if (!cmd->parsed()) return -1;
    std::string text, source, error;
    const bool ok = goals->parsed() ? GoalsText(*opt, text, source, error)
                                    : GainsText(*opt, text, source, error);
    if (!ok) {
      std::fprintf(stderr, "swarm set %s: %s\n", goals->parsed() ? "goals" : "gains",
                   error.c_str());
      return kExitBadInput;
    }
    if (text.size() > runtime::kMaxUpdateTextBytes) {
      std::fprintf(stderr, "swarm set: %s: %zu bytes; at most %zu\n", source.c_str(), text.size(),
                   runtime::kMaxUpdateTextBytes);
      return kExitBadInput;
    }
    return RunSet(*opt, text, source);
  };
}

}  // namespace swarm::cli
