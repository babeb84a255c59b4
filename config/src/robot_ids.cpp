#include "swarm/config/robot_ids.hpp"

#include <charconv>
#include <optional>
#include <string_view>

namespace swarm::config {

namespace {

/// The whole of `text` as an int, or nullopt.
std::optional<int> WholeInt(std::string_view text) {
  int value = 0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (ec != std::errc() || end != text.data() + text.size()) return std::nullopt;
  return value;
}

/// 'part' (built by appending: `"'" + std::string(...)` trips a false -Wrestrict in g++ 12).
std::string Quoted(std::string_view part) {
  std::string out = "'";
  out.append(part).append("'");
  return out;
}

/// Longer ranges are a typo (and would be a vector of billions of ids before the scenario
/// check).
constexpr int kMaxRangeIds = 1'000'000;

}  // namespace

RobotIds ParseRobotIds(const std::string& text) {
  RobotIds result;
  auto fail = [&](const std::string& why) {
    result.ids.clear();
    result.error = "robot ids " + Quoted(text) + ": " + why;
    return result;
  };
  std::string_view rest = text;
  for (;;) {
    const std::size_t comma = rest.find(',');
    const std::string_view part = rest.substr(0, comma);
    const std::size_t dash = part.find('-');
    const auto lo = WholeInt(part.substr(0, dash));
    const auto hi = dash == std::string_view::npos ? lo : WholeInt(part.substr(dash + 1));
    if (!lo || !hi || *lo < 0 || *hi < 0) {
      return fail(Quoted(part) + " is neither an id (>= 0) nor a range A-B of ids");
    }
    if (*hi < *lo) return fail("the range " + Quoted(part) + " goes down");
    if (*hi - *lo >= kMaxRangeIds) {
      return fail("the range " + Quoted(part) + " has more ids than any scenario");
    }
    for (int id = *lo;; ++id) {
      result.ids.push_back(id);
      if (id == *hi) break;  // not ++ past it: *hi may be INT_MAX
    }
    if (comma == std::string_view::npos) return result;
    rest = rest.substr(comma + 1);
  }
}

std::string DescribeRobotIds(const std::vector<int>& ids) {
  std::string out;
  for (std::size_t k = 0; k < ids.size();) {
    std::size_t end = k + 1;
    while (end < ids.size() && ids[end] == ids[end - 1] + 1) ++end;
    if (!out.empty()) out += ',';
    out += std::to_string(ids[k]);
    if (end - k > 1) out += '-' + std::to_string(ids[end - 1]);
    k = end;
  }
  return out;
}

}  // namespace swarm::config
