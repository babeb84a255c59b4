#pragma once
/// @file Warnings about dropped reports, shared by the bridge's VRPN connections and its ROS 2
/// source: at most one line per source, reason and second; the counts are in the bridge's periodic
/// summary.

#include <cstddef>
#include <cstdint>
#include <map>
#include <string>
#include <utility>

#include "swarm/mocap/config.hpp"

namespace swarm::mocap::internal {

/// The warning text of a report that CheckReport refused (`check` is not kAccepted).
inline const char* DropReason(ReportCheck check) {
  return check == ReportCheck::kNonFinite ? "NaN/inf value" : "quaternion far from unit length";
}

/// Rate-limited "dropped a report" warnings of one source.
class DropLog {
 public:
  /// `source` names the source in every line (a server's host:port, a ROS 2 topic).
  explicit DropLog(std::string source) : source_(std::move(source)) {}

  /// Most distinct reasons remembered: reasons name what the peer sent (a tracker and sensor, a
  /// body name), so a peer could otherwise grow the map without bound. Past it, new reasons
  /// share one line, kOtherReasons.
  static constexpr std::size_t kMaxReasons = 256;
  static constexpr const char* kOtherReasons = "other reasons (too many distinct ones to name)";

  /// Logs "SOURCE: dropped a report: REASON (counted, not published)" unless the same reason
  /// was logged less than a second before `now_mono_ns`.
  void Note(const std::string& reason, std::int64_t now_mono_ns);

 private:
  std::string source_;
  std::map<std::string, std::int64_t> last_ns_;  ///< Reason -> when it was last logged.
};

}  // namespace swarm::mocap::internal
