#pragma once
/// @file Robot ids as users type them on a command line (`swarm-agent --id`, `swarm estop
/// --robots`).

#include <string>
#include <vector>

namespace swarm::config {

/// Robot ids (>= 0) as a flag gives them: one id ("3"), an ascending range ("1-16") or a list
/// of either ("1,3,5-8"). Either the ids in the order given (an id given twice is there twice:
/// whether that is wrong is the caller's to say), or `error` naming the part of `text` at fault.
struct RobotIds {
  std::vector<int> ids;
  std::string error;
};
RobotIds ParseRobotIds(const std::string& text);

/// `ids` written back as ParseRobotIds reads them, runs of consecutive ids as ranges:
/// {1, 2, 3, 5} -> "1-3,5".
std::string DescribeRobotIds(const std::vector<int>& ids);

}  // namespace swarm::config
