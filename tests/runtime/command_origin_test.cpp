// The command readers' partition check: a command counts only when its robot's partition is
// one its writer publishes in, whatever robot_id the payload claims. DDS domain 82, loopback.
#include "swarm/runtime/command_origin.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <set>
#include <thread>
#include <utility>

#include "swarm/dds/dds.hpp"
#include "swarm/runtime/bus.hpp"
#include "swarm/runtime/clock.hpp"
#include "swarm/runtime/topics.hpp"

namespace swarm::runtime {
namespace {

namespace t = topics;
using namespace std::chrono_literals;

swarm_msg_Command Command(int robot, std::uint64_t tick) {
  swarm_msg_Command c{};
  c.robot_id = robot;
  c.tick = tick;
  return c;
}

TEST(CommandOrigin, AcceptsOnlyRobotsOfTheWritersPartitions) {
  Bus bus(82);
  dds::Reader<swarm_msg_Command> reader(bus.command(), t::CommandReaderQos(64));
  CommandOrigin origin(reader.handle());
  dds::Writer<swarm_msg_Command> agent2(bus.command(), t::CommandWriterQos(2));
  dds::Writer<swarm_msg_Command> both(bus.command(), t::CommandWriterQos(std::vector<int>{1, 3}));
  dds::Writer<swarm_msg_Command> lookalike(bus.command(),
                                           t::CommandQos(16).partition({"robot-02"}));
  dds::Writer<swarm_msg_Command> outside(bus.command(), t::CommandQos(16));  // default partition
  ASSERT_TRUE(reader.wait_for_publications(3, 20s));
  ASSERT_TRUE(agent2.wait_for_subscriptions(1, 20s) && both.wait_for_subscriptions(1, 20s) &&
              lookalike.wait_for_subscriptions(1, 20s));
  EXPECT_EQ(outside.matched_subscriptions(), 0u) << "the default partition reaches no reader";

  // tick = a sample's number; the ones that must pass:
  agent2.write(Command(2, 0));
  agent2.write(Command(1, 1));  // agent 2 claiming robot 1
  both.write(Command(1, 2));
  both.write(Command(3, 3));
  both.write(Command(2, 4));
  lookalike.write(Command(2, 5));  // "robot-02" is not robot 2's partition
  outside.write(Command(1, 6));
  const std::set<std::uint64_t> expected = {0, 2, 3};

  std::set<std::uint64_t> accepted;
  std::size_t seen = 0;
  for (int i = 0; i < 2000 && seen < 6; ++i) {
    seen += reader.take([&](const swarm_msg_Command& c, const dds_sample_info_t& info) {
      if (origin.Accept(c, info, MonotonicNs())) accepted.insert(c.tick);
    });
    std::this_thread::sleep_for(2ms);
  }
  EXPECT_EQ(seen, 6u);
  EXPECT_EQ(accepted, expected);
  EXPECT_EQ(origin.misrouted(), 3u);
}

}  // namespace
}  // namespace swarm::runtime
