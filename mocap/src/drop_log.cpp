#include "swarm/mocap/drop_log.hpp"

#include <spdlog/spdlog.h>

namespace swarm::mocap::internal {

void DropLog::Note(const std::string& given, std::int64_t now_mono_ns) {
  const bool full = last_ns_.size() >= kMaxReasons && last_ns_.count(given) == 0;
  const std::string& reason = full ? std::string(kOtherReasons) : given;
  const auto [last, fresh] = last_ns_.emplace(reason, now_mono_ns);
  if (!fresh && now_mono_ns - last->second < 1'000'000'000) return;
  last->second = now_mono_ns;
  spdlog::warn("{}: dropped a report: {} (counted, not published)", source_, reason);
}

}  // namespace swarm::mocap::internal
