// The ROS 1 node end to end: a real rosmaster on a free loopback port (ROS_HOME and ROS_LOG_DIR in a temp dir,
// ROS_IP=127.0.0.1), the real fa-server, `fa-bridge --adapter ros`, and this test as the robot: it publishes
// /odom and /person_pose near the walls of the turtlebot3_world map and expects a PoseStamped on
// /move_base_simple/goal within a deadline and the search tree as a MarkerArray (collision edges red,
// occlusion edges blue, the goal green).
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <mutex>

#include <geometry_msgs/PoseStamped.h>
#include <nav_msgs/Odometry.h>
#include <ros/ros.h>
#include <std_msgs/String.h>
#include <visualization_msgs/MarkerArray.h>

#include "../process.hpp"
#include "map_spot.hpp"

namespace {

using namespace std::chrono_literals;

geometry_msgs::Quaternion yawQuat(double yaw) {
  geometry_msgs::Quaternion q;
  q.z = std::sin(yaw / 2);
  q.w = std::cos(yaw / 2);
  return q;
}

TEST(BridgeRos, PublishesAGoalAndTheTreeFromOdometryAndAPersonPose) {
  const auto dir = fa_test::tempDir("bridge-ros");
  const int master_port = fa_test::freePort();
  const std::string master_uri = "http://127.0.0.1:" + std::to_string(master_port);
  ::setenv("ROS_HOME", dir.c_str(), 1);
  ::setenv("ROS_LOG_DIR", (dir / "log").c_str(), 1);
  ::setenv("ROS_MASTER_URI", master_uri.c_str(), 1);
  ::setenv("ROS_IP", "127.0.0.1", 1);
  ::unsetenv("ROS_HOSTNAME");

  const std::string map_yaml = std::string(FA_SOURCE_DIR) + "/examples/maps/turtlebot3_world.yaml";
  const fa_test::Spot robot = fa_test::spotNearAWall(map_yaml);

  fa_test::Child master;
  master.start({"/usr/bin/rosmaster", "--core", "-p", std::to_string(master_port)}, dir / "master.err");
  fa_test::Server server(dir);
  server.start();
  fa_test::Child bridge;
  std::vector<std::string> bridge_argv = {std::string(FA_BINARY_DIR) + "/clients/fa-bridge", "--adapter", "ros",
                                          "--server", server.url(), "--map", "turtlebot3_world", "--expansions", "300"};
  bridge.start(bridge_argv, dir / "bridge.err");

  int argc = 1;
  char name[] = "bridge_ros_test";
  char* argv[] = {name, nullptr};
  ros::init(argc, argv, "fa_bridge_test_driver", ros::init_options::NoSigintHandler);
  const auto until_master = std::chrono::steady_clock::now() + 10s;
  while (!ros::master::check()) {
    ASSERT_LT(std::chrono::steady_clock::now(), until_master) << "rosmaster did not come up: "
                                                              << fa_test::readFile(dir / "master.err");
    std::this_thread::sleep_for(50ms);
  }
  ros::NodeHandle nh;
  std::mutex m;
  std::optional<geometry_msgs::PoseStamped> goal;
  std::optional<visualization_msgs::MarkerArray> markers;
  std::vector<std::string> states;
  auto odom_pub = nh.advertise<nav_msgs::Odometry>("/odom", 10);
  auto person_pub = nh.advertise<geometry_msgs::PoseStamped>("/person_pose", 10);
  auto goal_sub = nh.subscribe<geometry_msgs::PoseStamped>("/move_base_simple/goal", 10,
                                                           [&](const geometry_msgs::PoseStampedConstPtr& g) {
                                                             std::lock_guard l(m);
                                                             if (!goal) goal = *g;
                                                           });
  auto markers_sub = nh.subscribe<visualization_msgs::MarkerArray>(
      "/fa_bridge/tree", 10, [&](const visualization_msgs::MarkerArrayConstPtr& a) {
        std::lock_guard l(m);
        if (!markers) markers = *a;
      });
  auto state_sub = nh.subscribe<std_msgs::String>("/fa_bridge/state", 10, [&](const std_msgs::StringConstPtr& s) {
    std::lock_guard l(m);
    states.push_back(s->data);
  });
  ros::AsyncSpinner spinner(2);
  spinner.start();

  const auto t0 = std::chrono::steady_clock::now();
  const auto deadline = t0 + 15s;
  while (std::chrono::steady_clock::now() < deadline &&
         (odom_pub.getNumSubscribers() == 0 || person_pub.getNumSubscribers() == 0 ||
          goal_sub.getNumPublishers() == 0 || markers_sub.getNumPublishers() == 0)) {
    ASSERT_TRUE(bridge.running()) << fa_test::readFile(dir / "bridge.err");
    std::this_thread::sleep_for(20ms);
  }
  ASSERT_GT(odom_pub.getNumSubscribers(), 0u) << "fa-bridge never subscribed: " << fa_test::readFile(dir / "bridge.err");

  // The person walks toward the robot's back at 0.3 m/s, published at 20 Hz; the robot stands.
  const double c = std::cos(robot.theta), s = std::sin(robot.theta);
  const auto walk_start = std::chrono::steady_clock::now();
  bool done = false;
  while (!done && std::chrono::steady_clock::now() < deadline) {
    const double walked = 0.3 * std::chrono::duration<double>(std::chrono::steady_clock::now() - walk_start).count();
    const ros::Time now = ros::Time::now();
    nav_msgs::Odometry o;
    o.header.stamp = now;
    o.header.frame_id = "map";
    o.pose.pose.position.x = robot.x;
    o.pose.pose.position.y = robot.y;
    o.pose.pose.orientation = yawQuat(robot.theta);
    odom_pub.publish(o);
    geometry_msgs::PoseStamped p;
    p.header.stamp = now;
    p.header.frame_id = "map";
    const double back = std::max(0.9, 1.2 - walked);
    p.pose.position.x = robot.x - back * c;
    p.pose.position.y = robot.y - back * s;
    p.pose.orientation = yawQuat(robot.theta);
    person_pub.publish(p);
    std::this_thread::sleep_for(50ms);
    std::lock_guard l(m);
    done = goal && markers;
  }
  const double took = std::chrono::duration<double>(std::chrono::steady_clock::now() - walk_start).count();
  spinner.stop();

  bridge.stop(SIGINT);
  server.stop();
  master.stop(SIGTERM);
  ros::shutdown();

  std::lock_guard l(m);
  ASSERT_TRUE(goal) << "no goal on /move_base_simple/goal within the deadline; fa-bridge said:\n"
                    << fa_test::readFile(dir / "bridge.err");
  std::cout << "first goal after " << took << " s of publishing\n";
  EXPECT_EQ(goal->header.frame_id, "map");
  EXPECT_FALSE(goal->header.stamp.isZero());
  EXPECT_TRUE(std::isfinite(goal->pose.position.x) && std::isfinite(goal->pose.position.y));
  EXPECT_LT(std::hypot(goal->pose.position.x - robot.x, goal->pose.position.y - robot.y), 2.0)
      << "a goal at most 6 steps of 0.3 m away";
  EXPECT_NEAR(std::hypot(goal->pose.orientation.z, goal->pose.orientation.w), 1.0, 1e-9);
  EXPECT_GT(fa_test::clearanceAt(map_yaml, goal->pose.position.x, goal->pose.position.y), 0.25) << "the goal is collision-free";

  ASSERT_TRUE(markers);
  bool red = false, blue = false, green_goal = false, grey = false;
  for (const auto& mk : markers->markers) {
    if (mk.action == visualization_msgs::Marker::DELETEALL) continue;
    EXPECT_EQ(mk.header.frame_id, "map");
    if (mk.ns == "edges_collision") {
      red = mk.type == visualization_msgs::Marker::LINE_LIST && mk.color.r == 1 && mk.color.g == 0 && mk.color.b == 0 &&
            !mk.points.empty();
    } else if (mk.ns == "edges_occluded") {
      blue = mk.color.b == 1 && mk.color.r == 0 && mk.color.g == 0 && !mk.points.empty();
    } else if (mk.ns == "edges_ok") {
      grey = mk.points.size() >= 2;
    } else if (mk.ns == "goal") {
      green_goal = mk.color.g == 1 && mk.color.r == 0 && mk.color.b == 0;
      EXPECT_NEAR(mk.pose.position.x, goal->pose.position.x, 1e-9);
    }
  }
  EXPECT_TRUE(grey) << "tree edges";
  EXPECT_TRUE(red) << "collision edges in red (the robot faces a wall)";
  EXPECT_TRUE(green_goal);
  bool any_occluded = false;
  for (const auto& mk : markers->markers) any_occluded = any_occluded || mk.ns == "edges_occluded";
  if (any_occluded) {
    EXPECT_TRUE(blue) << "occlusion edges in blue";
  }
  EXPECT_FALSE(states.empty());
  EXPECT_TRUE(std::find(states.begin(), states.end(), "following") != states.end());
  std::filesystem::remove_all(dir);
}

}  // namespace
