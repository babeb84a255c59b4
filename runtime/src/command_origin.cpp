#include "swarm/runtime/command_origin.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <charconv>

#include "swarm/runtime/topics.hpp"

namespace swarm::runtime {
namespace {

/// K for "robot-K" (exactly topics::CommandPartition(K)), else nothing.
std::optional<int> RobotOfPartition(const std::string& name) {
  constexpr std::string_view kPrefix = "robot-";
  if (name.rfind(kPrefix, 0) != 0) return std::nullopt;
  int id = 0;
  const char* first = name.data() + kPrefix.size();
  const char* last = name.data() + name.size();
  const auto [end, ec] = std::from_chars(first, last, id);
  if (ec != std::errc() || end != last || topics::CommandPartition(id) != name) return std::nullopt;
  return id;
}

}  // namespace

const CommandOrigin::WriterScope& CommandOrigin::ScopeOf(dds_instance_handle_t writer) {
  if (const auto it = writers_.find(writer); it != writers_.end()) return it->second;
  WriterScope scope;
  if (dds_builtintopic_endpoint_t* ep = dds_get_matched_publication_data(reader_, writer)) {
    uint32_t n = 0;
    char** names = nullptr;
    if (dds_qget_partition(ep->qos, &n, &names) && n > 0) {
      for (uint32_t i = 0; i < n; ++i) {
        scope.partitions += (i > 0 ? "," : "") + std::string(names[i]);
        if (const auto id = RobotOfPartition(names[i])) scope.robot_ids.push_back(*id);
        dds_free(names[i]);
      }
      dds_free(names);
    }
    dds_builtintopic_free_endpoint(ep);
  }
  // A writer that is no longer matched is not cached: nothing more will come from it.
  else {
    static const WriterScope kUnknown{{}, "(writer no longer matched)"};
    return kUnknown;
  }
  return writers_.emplace(writer, std::move(scope)).first->second;
}

bool CommandOrigin::Accept(const swarm_msg_Command& command, const dds_sample_info_t& info,
                           std::int64_t now_ns) {
  const WriterScope& scope = ScopeOf(info.publication_handle);
  if (std::find(scope.robot_ids.begin(), scope.robot_ids.end(), command.robot_id) !=
      scope.robot_ids.end()) {
    return true;
  }
  if (const auto n = log_.Count(now_ns)) {
    spdlog::warn(
        "dropped {} command(s) whose robot_id is not their partition's robot: the last for "
        "robot {} (tick {}) from a writer in partition '{}' ({} in total)",
        n, command.robot_id, command.tick, scope.partitions, log_.total());
  }
  return false;
}

}  // namespace swarm::runtime
