#pragma once

#include <atomic>
#include <ostream>
#include <string>

#include "followahead/bridge/bridge_core.hpp"
#include "followahead/client/client.hpp"

namespace followahead::bridge {

/// Topic names; each can be overridden by the private parameter of the same name (~odom_topic, ...) and by
/// ordinary ROS remapping.
struct RosOptions {
  std::string node_name = "fa_bridge";
  std::string odom_topic = "/odom";                   ///< nav_msgs/Odometry in
  std::string person_topic = "/person_pose";          ///< geometry_msgs/PoseStamped in
  std::string goal_topic = "/move_base_simple/goal";  ///< geometry_msgs/PoseStamped out
  std::string cancel_topic = "/move_base/cancel";     ///< actionlib_msgs/GoalID out on hold; "" = none
  std::string markers_topic = "/fa_bridge/tree";      ///< visualization_msgs/MarkerArray out
  std::string state_topic = "/fa_bridge/state";       ///< std_msgs/String out (latched)
};

/// Runs the ROS 1 node until ROS shuts down or `stop` becomes true. The clock is ROS time; message stamps are
/// checked against it (a zero stamp is refused: stamps must be explicit). `argc`/`argv` go to ros::init,
/// which takes the remapping arguments (name:=value) out. Returns the process exit code.
int runRos(BridgeCore& core, client::Client& client, RosOptions options, int argc, char** argv,
           std::ostream& log, const std::atomic<bool>& stop);

}  // namespace followahead::bridge
