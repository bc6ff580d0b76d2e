#pragma once

// The ROS 1 test rig: one real rosmaster per test process (a free loopback port, ROS_HOME and ROS_LOG_DIR in
// a temp dir, ROS_IP=127.0.0.1), this process as the robot (a roscpp driver), and per test the real fa-server
// and `fa-bridge --adapter ros` in a namespace of its own with frames of its own, so that the tests of one
// process do not see each other's topics or transforms. C++17: ROS 1's message headers do not compile as
// C++20.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <functional>
#include <map>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include <actionlib_msgs/GoalID.h>
#include <geometry_msgs/PoseStamped.h>
#include <nav_msgs/OccupancyGrid.h>
#include <ros/ros.h>
#include <std_msgs/String.h>
#include <tf2_ros/transform_broadcaster.h>
#include <visualization_msgs/MarkerArray.h>

#include "../pose2.hpp"
#include "../process.hpp"

namespace fa_ros_test {

using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;

inline geometry_msgs::Quaternion yawQuat(double yaw) {
  geometry_msgs::Quaternion q;
  q.z = std::sin(yaw / 2);
  q.w = std::cos(yaw / 2);
  return q;
}

inline double yawOf(const geometry_msgs::Quaternion& q) {
  return std::atan2(2.0 * (q.w * q.z + q.x * q.y), 1.0 - 2.0 * (q.y * q.y + q.z * q.z));
}

using fa_test::Pose2;

/// The master and ros::init, once per process.
class RosEnvironment : public ::testing::Environment {
 public:
  void SetUp() override;
  void TearDown() override;
  static const std::filesystem::path& dir();

 private:
  fa_test::Child master_;
  std::unique_ptr<ros::AsyncSpinner> spinner_;
};

/// A 12 m x 12 m room at 5 cm with walls on its border and a pillar, origin (-6, -6): a map that fa-server
/// takes as a JSON upload (about 120 KB).
nav_msgs::OccupancyGrid roomMap(const std::string& frame, int cells = 240, double resolution = 0.05);

/// What the node under test published.
struct Seen {
  std::vector<geometry_msgs::PoseStamped> goals;
  std::vector<std::string> states;
  std::vector<visualization_msgs::MarkerArray> trees;
  std::vector<visualization_msgs::MarkerArray> people;
  int cancels = 0;
};

/// One test's bridge, server and robot, in namespace /<name> with frames <name>_map, <name>_odom, ...
class Rig {
 public:
  explicit Rig(const std::string& name);
  ~Rig();

  std::string frame(const std::string& f) const { return name_ + "_" + f; }
  std::string topic(const std::string& t) const { return "/" + name_ + "/" + t; }
  const std::string& name() const { return name_; }
  fa_test::Server& server() { return *server_; }
  const std::filesystem::path& dir() const { return dir_; }

  /// Starts fa-server (maps in a temp folder) with `server_args`, then fa-bridge in the namespace with
  /// `params` as private parameters (_key:=value) and `flags`.
  void start(const std::map<std::string, std::string>& params, const std::vector<std::string>& flags = {},
             const std::vector<std::string>& server_args = {});
  /// Waits until the bridge is connected to the publishers / subscribers the test uses.
  void waitConnected(const std::vector<ros::Publisher*>& pubs);
  /// Calls `step` every 50 ms (the robot's 20 Hz) until `done` or the deadline; false on timeout.
  bool runUntil(const std::function<void()>& step, const std::function<bool(const Seen&)>& done,
                std::chrono::milliseconds timeout);
  /// The newest state text, "" if none yet.
  std::string state();
  Seen seen();
  std::string bridgeLog() const { return fa_test::readFile(dir_ / "bridge.err"); }
  bool bridgeRunning() { return launched_ ? launch_.running() : bridge_.running(); }
  /// A static transform from a real static_transform_publisher process (parent -> child, x y z yaw).
  void staticTransform(const std::string& parent, const std::string& child, double x, double y, double z,
                       double yaw);
  /// Publishes a transform on /tf now (the driver's tf2 broadcaster).
  void sendTransform(const std::string& parent, const std::string& child, const Pose2& p,
                     const ros::Time& stamp);
  void stopBridge();
  /// `roslaunch` in this rig's namespace (ROS_NAMESPACE) with the build tree's fa_bridge package; stopped
  /// with the rig.
  void launch(const std::vector<std::string>& args);
  ros::NodeHandle& nh() { return nh_; }

 private:
  std::string name_;
  std::filesystem::path dir_;
  std::unique_ptr<fa_test::Server> server_;
  fa_test::Child bridge_;
  std::vector<std::unique_ptr<fa_test::Child>> statics_;
  fa_test::Child launch_;
  bool launched_ = false;
  ros::NodeHandle nh_;
  tf2_ros::TransformBroadcaster broadcaster_;
  std::mutex mutex_;
  Seen seen_;
  std::vector<ros::Subscriber> subs_;
};

}  // namespace fa_ros_test
