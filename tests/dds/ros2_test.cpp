// ROS 2 wire conventions (dds/include/swarm/dds/ros2.hpp, idl/ros2.idl): topic names, the
// registered type names, and that a Twist goes on the wire as XCDR1 with ROS 2's layout.
// Domain 111 (loopback).
#include "ros2.h"

#include <dds/ddsi/ddsi_serdata.h>
#include <gtest/gtest.h>

#include <cstring>
#include <stdexcept>
#include <thread>
#include <vector>

#include "swarm/dds/dds.hpp"
#include "swarm/dds/ros2.hpp"

namespace swarm::dds {
namespace {

using namespace std::chrono_literals;

TEST(Ros2TopicName, IsRtPlusTheFullyQualifiedName) {
  EXPECT_EQ(ros2::TopicName("/robot1", "cmd_vel"), "rt/robot1/cmd_vel");
  EXPECT_EQ(ros2::TopicName("robot1", "cmd_vel"), "rt/robot1/cmd_vel");
  EXPECT_EQ(ros2::TopicName("", "cmd_vel"), "rt/cmd_vel");
  EXPECT_EQ(ros2::TopicName("/", "cmd_vel"), "rt/cmd_vel");
  EXPECT_EQ(ros2::TopicName("/lab/create_3", "cmd_vel"), "rt/lab/create_3/cmd_vel");
  EXPECT_EQ(ros2::TopicName("/ignored", "/vicon/robot1/pose"), "rt/vicon/robot1/pose");
}

TEST(Ros2TopicName, RejectsWhatRosRejectsNamingIt) {
  for (const auto& [ns, name] :
       std::vector<std::pair<std::string, std::string>>{{"/robot1", ""},
                                                        {"/robot1", "cmd vel"},
                                                        {"/robot1", "1cmd"},
                                                        {"/robot1", "cmd/"},
                                                        {"/robot-1", "cmd_vel"},
                                                        {"/robot1/", "cmd_vel"},
                                                        {"//robot1//x", "cmd_vel"},
                                                        {"/robot1", "/"}}) {
    try {
      ros2::TopicName(ns, name);
      ADD_FAILURE() << "accepted ns '" << ns << "' name '" << name << "'";
    } catch (const std::invalid_argument& e) {
      const std::string what = e.what();
      EXPECT_TRUE(what.find("'" + name + "'") != std::string::npos ||
                  what.find("'" + ns + "'") != std::string::npos)
          << what;
    }
  }
}

TEST(Ros2TopicName, FollowsRmwsRulesLengthIncluded) {
  // rmw_validate_full_topic_name / rmw_validate_namespace: what each rule says, and the
  // 247-character limit on the fully qualified name (245 on a namespace).
  const auto absolute = [](std::size_t n, char c) {  // "/" then n times c
    std::string s(n + 1, c);
    s[0] = '/';
    return s;
  };
  EXPECT_EQ(ros2::NamespaceProblem(""), "");
  EXPECT_EQ(ros2::NamespaceProblem("/"), "");
  EXPECT_EQ(ros2::NamespaceProblem("_hidden/x1"), "");
  EXPECT_EQ(ros2::NamespaceProblem("/a//b"), "has an empty token ('//')");
  EXPECT_EQ(ros2::NamespaceProblem("/a/9b"), "has a token starting with a digit ('9b')");
  EXPECT_EQ(ros2::NamespaceProblem("/a/"), "ends with '/'");
  EXPECT_EQ(ros2::NamespaceProblem("/a\nb"),
            "contains byte 0x0A (allowed: A-Z, a-z, 0-9, '_', '/')");
  EXPECT_EQ(ros2::NamespaceProblem(absolute(244, 'n')), "");
  EXPECT_EQ(ros2::NamespaceProblem(absolute(245, 'n')), "is 246 characters long; ROS 2 allows 245");
  EXPECT_EQ(ros2::TopicNameProblem("/r", ""), "is empty");
  EXPECT_EQ(ros2::TopicNameProblem("/r", "{node}/cmd"),
            "uses the substitution '{', which only a ROS node expands: give the expanded name");
  EXPECT_EQ(ros2::TopicNameProblem("/r", "~/cmd"),
            "uses the substitution '~', which only a ROS node expands: give the expanded name");
  EXPECT_EQ(ros2::TopicNameProblem("", absolute(246, 't')), "");
  EXPECT_EQ(ros2::TopicNameProblem("", absolute(247, 't')),
            "is 248 characters long; ROS 2 allows 247");
  EXPECT_EQ(ros2::TopicNameProblem(absolute(200, 'n'), std::string(45, 't')), "");
  EXPECT_EQ(ros2::TopicNameProblem(absolute(200, 'n'), std::string(46, 't')),
            "is 248 characters long with its namespace; ROS 2 allows 247");
  // An absolute name ignores the namespace, its length too.
  EXPECT_EQ(ros2::TopicNameProblem(absolute(240, 'n'), "/t"), "");
  // The DDS name is at most 249 characters: below the 256 of RTPS.
  EXPECT_EQ(ros2::TopicName("", absolute(246, 't')).size(), 249u);
  try {
    ros2::TopicName("/r", std::string(70000, 't'));
    ADD_FAILURE() << "accepted a 70000-character name";
  } catch (const std::invalid_argument& e) {
    EXPECT_LT(std::string(e.what()).size(), 300u) << "the message quotes the name whole";
    EXPECT_NE(std::string(e.what()).find("70003 characters long"), std::string::npos) << e.what();
  }
}

TEST(Ros2Types, RegisterRosidlTypeNamesKeyless) {
  const std::pair<const dds_topic_descriptor_t*, const char*> types[] = {
      {&geometry_msgs_msg_dds__Twist__desc, "geometry_msgs::msg::dds_::Twist_"},
      {&geometry_msgs_msg_dds__PoseStamped__desc, "geometry_msgs::msg::dds_::PoseStamped_"},
      {&std_msgs_msg_dds__Header__desc, "std_msgs::msg::dds_::Header_"},
      {&builtin_interfaces_msg_dds__Time__desc, "builtin_interfaces::msg::dds_::Time_"},
  };
  for (const auto& [desc, name] : types) {
    EXPECT_STREQ(desc->m_typename, name);
    EXPECT_EQ(desc->m_nkeys, 0u) << name;
  }
}

/// The serialized form of the first sample `reader` receives: encapsulation header + body.
std::vector<unsigned char> TakeSerialized(dds_entity_t reader) {
  struct ddsi_serdata* sd = nullptr;
  dds_sample_info_t info;
  for (int i = 0; i < 5000; ++i) {
    const dds_return_t n = dds_takecdr(reader, &sd, 1, &info, DDS_ANY_STATE);
    if (n < 0) throw Error("dds_takecdr", n);
    if (n == 1) break;
    std::this_thread::sleep_for(1ms);
  }
  if (sd == nullptr) return {};
  std::vector<unsigned char> bytes(ddsi_serdata_size(sd));
  ddsi_serdata_to_ser(sd, 0, bytes.size(), bytes.data());
  ddsi_serdata_unref(sd);
  return bytes;
}

TEST(Ros2Types, TwistIsXcdr1WithRosLayout) {
  Participant participant(111);
  Topic<geometry_msgs_msg_dds__Twist_> topic(participant, ros2::TopicName("/r1", "cmd_vel"),
                                             &geometry_msgs_msg_dds__Twist__desc);
  Writer<geometry_msgs_msg_dds__Twist_> writer(topic, ros2::DefaultQos());
  Reader<geometry_msgs_msg_dds__Twist_> reader(topic, ros2::DefaultQos());
  ASSERT_TRUE(writer.wait_for_subscriptions(1, 10s));
  geometry_msgs_msg_dds__Twist_ twist{{0.25, 0.0, 0.0}, {0.0, 0.0, -0.5}};
  writer.write(twist);
  const std::vector<unsigned char> bytes = TakeSerialized(reader.handle());
  // 4-byte encapsulation header then six doubles: 52 bytes, no DHEADER (XCDR2 would add one
  // per struct and use identifier 0x0007/0x0009).
  ASSERT_EQ(bytes.size(), 52u);
  EXPECT_EQ(bytes[0], 0x00);
  EXPECT_EQ(bytes[1], 0x01);  // CDR_LE: XCDR1, little endian
  double fields[6];
  std::memcpy(fields, bytes.data() + 4, sizeof fields);
  EXPECT_EQ(fields[0], 0.25);
  EXPECT_EQ(fields[5], -0.5);
}

}  // namespace
}  // namespace swarm::dds
