// ROS 2's names, times and QoS as the ROS 2 mode uses them (ros2/design's topic name mapping, rcl's rules).
#include <gtest/gtest.h>

#include "followahead/bridge/ros2_names.hpp"

namespace {

using namespace followahead::bridge::ros2;

TEST(Ros2Names, TopicsExpandAsRclDoes) {
  EXPECT_EQ(resolveTopic("goal_pose", "", "fa_bridge"), "/goal_pose");
  EXPECT_EQ(resolveTopic("goal_pose", "/robot1", "fa_bridge"), "/robot1/goal_pose");
  EXPECT_EQ(resolveTopic("goal_pose", "robot1/", "fa_bridge"), "/robot1/goal_pose");
  EXPECT_EQ(resolveTopic("/tf", "/robot1", "fa_bridge"), "/tf");
  EXPECT_EQ(resolveTopic("~/state", "/robot1", "fa_bridge"), "/robot1/fa_bridge/state");
  EXPECT_EQ(resolveTopic("~state", "/", "fa_bridge"), "/fa_bridge/state") << "ROS 1's private form";
  EXPECT_EQ(resolveTopic("~", "/a/b", "n"), "/a/b/n");
  EXPECT_EQ(ddsTopic(resolveTopic("scan", "/robot1", "n")), "rt/robot1/scan");
  EXPECT_EQ(ddsTypeName("geometry_msgs", "PoseStamped"), "geometry_msgs::msg::dds_::PoseStamped_");
  for (const char* bad : {"", "a//b", "a/", "1a", "a/2b", "a b", "a-b", "~~"}) {
    EXPECT_THROW(resolveTopic(bad, "/", "n"), std::invalid_argument) << bad;
  }
  EXPECT_THROW(resolveTopic("x", "/1ns", "n"), std::invalid_argument);
  EXPECT_THROW(resolveTopic("x", "/", "my-node"), std::invalid_argument);
  EXPECT_EQ(canonicalNamespace(""), "/");
}

TEST(Ros2Names, TimesConvertExactlyAndInRange) {
  EXPECT_EQ(toNanoseconds({1700000000, 5}), 1700000000000000005);
  const Time t = fromNanoseconds(-1);
  EXPECT_EQ(t.sec, -1);
  EXPECT_EQ(t.nanosec, 999999999u);
  const Time s = fromSeconds(12.25);
  EXPECT_EQ(s.sec, 12);
  EXPECT_EQ(s.nanosec, 250000000u);
  const Time now = fromSeconds(1700000000.123456);
  EXPECT_EQ(now.sec, 1700000000);
  EXPECT_NEAR(static_cast<double>(now.nanosec), 123456000.0, 300.0);  // double seconds near 1.7e9: 0.24 us
  EXPECT_FALSE(valid({1, 1000000000u}));
  EXPECT_TRUE(isZero({}));
}

TEST(Ros2Names, QosProfilesAreRos2s) {
  EXPECT_EQ(kDefaultQos.depth, 10);
  EXPECT_TRUE(kDefaultQos.reliable && !kDefaultQos.transient_local);
  EXPECT_TRUE(kTfStaticQos.reliable && kTfStaticQos.transient_local);
  EXPECT_EQ(kTfQos.depth, 100);
  EXPECT_TRUE(kLatchedQos.transient_local && kLatchedQos.reliable && kLatchedQos.depth == 1);
  EXPECT_FALSE(kSensorQos.reliable);
}

}  // namespace
