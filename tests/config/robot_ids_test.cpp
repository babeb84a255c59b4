// Robot ids as flags and deployment files give them (swarm/config/robot_ids.hpp).
#include "swarm/config/robot_ids.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <set>
#include <vector>

namespace swarm::config {
namespace {

using Ids = std::vector<int>;

TEST(RobotIds, ParsesIdsRangesAndListsInTheOrderGiven) {
  EXPECT_EQ(ParseRobotIds("3").ids, (Ids{3}));
  EXPECT_EQ(ParseRobotIds("0").ids, (Ids{0}));
  EXPECT_EQ(ParseRobotIds("1-4").ids, (Ids{1, 2, 3, 4}));
  EXPECT_EQ(ParseRobotIds("7-7").ids, (Ids{7}));
  EXPECT_EQ(ParseRobotIds("9,1-3,5").ids, (Ids{9, 1, 2, 3, 5}));
  EXPECT_EQ(ParseRobotIds("5,1,5").ids, (Ids{5, 1, 5}));  // twice: the caller decides
  EXPECT_EQ(ParseRobotIds("2147483646-2147483647").ids, (Ids{2147483646, 2147483647}));
  EXPECT_TRUE(ParseRobotIds("1-16").error.empty());
}

TEST(RobotIds, RejectsWhatIsNotAListOfIdsSayingWhichPart) {
  for (const char* bad : {"", ",", "1,", ",1", "1,,2", "a", "1 2", "-1", "1;2", "99999999999", "1-",
                          "-", "1--2", "1-2-3", "+1", "1-a", " 1"}) {
    const RobotIds r = ParseRobotIds(bad);
    EXPECT_TRUE(r.ids.empty()) << bad;
    EXPECT_NE(r.error.find(std::string("robot ids '") + bad + "'"), std::string::npos)
        << bad << ": " << r.error;
  }
  EXPECT_NE(ParseRobotIds("1,x,3").error.find("'x' is neither an id"), std::string::npos);
  EXPECT_NE(ParseRobotIds("8-2").error.find("the range '8-2' goes down"), std::string::npos);
  EXPECT_NE(ParseRobotIds("0-2000000000").error.find("more ids than any scenario"),
            std::string::npos);
}

TEST(RobotIds, DescribesRunsAsRangesAndReadsBack) {
  EXPECT_EQ(DescribeRobotIds({}), "");
  EXPECT_EQ(DescribeRobotIds({4}), "4");
  EXPECT_EQ(DescribeRobotIds({1, 2, 3, 5}), "1-3,5");
  EXPECT_EQ(DescribeRobotIds({5, 1, 2}), "5,1-2");
  // Property: any list of distinct ids >= 0 reads back as itself, in its order.
  std::mt19937 rng(14);
  for (int trial = 0; trial < 200; ++trial) {
    std::set<int> seen;
    Ids ids;
    const int n = std::uniform_int_distribution<int>(1, 40)(rng);
    for (int k = 0; k < n; ++k) {
      const int id = std::uniform_int_distribution<int>(0, 60)(rng);
      if (seen.insert(id).second) ids.push_back(id);
    }
    if (trial % 2 == 0) std::sort(ids.begin(), ids.end());  // long runs half the time
    const RobotIds back = ParseRobotIds(DescribeRobotIds(ids));
    EXPECT_TRUE(back.error.empty()) << back.error;
    EXPECT_EQ(back.ids, ids) << DescribeRobotIds(ids);
  }
}

}  // namespace
}  // namespace swarm::config
