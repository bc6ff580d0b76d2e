#pragma once

#include <cstdint>
#include <set>
#include <string>
#include <type_traits>
#include <variant>
#include <vector>

#include "followahead/bridge/bridge_core.hpp"
#include "followahead/client/client.hpp"

// Every fa-bridge setting in one table, so the command line (CLI11, with environment variables), the ROS
// node's private parameters and the documentation cannot drift apart. ROS-free: the ROS adapter reads the
// parameters named here.
namespace followahead::bridge {

/// The ROS nodes' own settings (names and numbers only; no ROS types). Shared by the ROS 1 node and the
/// ROS 2 mode; the ROS 2 defaults that differ are set by applyAdapterDefaults.
struct RosSettings {
  std::string node_name = "fa_bridge";
  std::string ros_namespace;                   ///< ROS 2: the node's namespace ("" = "/"); ROS 1 uses __ns:=
  int domain_id = 0;                           ///< ROS 2: the DDS domain (ROS_DOMAIN_ID)
  std::string tf_topic = "/tf";                ///< ROS 2: tf2_msgs/TFMessage in
  std::string tf_static_topic = "/tf_static";  ///< ROS 2: tf2_msgs/TFMessage in, latched
  bool use_sim_time = false;           ///< ROS 2: the clock is /clock (rosgraph_msgs/Clock), not the system's
  std::string clock_topic = "/clock";  ///< ROS 2: rosgraph_msgs/Clock in (use_sim_time)
  bool sensor_qos = false;             ///< ROS 2: person/people readers best effort (match any tracker)
  std::string start_goal_topic;        ///< ROS 2: the first goal of a run also goes here ("" = none)
  std::string base_frame = "base_link";  ///< the robot's frame (REP-105): robot pose = tf map_frame -> this
  std::string robot_pose = "tf";         ///< "tf" (map_frame -> base_frame) | "odom" (odometry in map_frame)
  double transform_wait = 0.2;           ///< s a person pose may wait for the transform at its stamp
  double marker_lifetime = 1.5;          ///< s; markers not renewed vanish in rviz (a hold clears the tree)
  std::string odom_topic = "odom";       ///< nav_msgs/Odometry in (robot_pose "odom" only)
  std::string person_topic = "person_pose";  ///< geometry_msgs/PoseStamped in; "" = none
  std::string people_topic = "people";       ///< geometry_msgs/PoseArray in; "" = none
  std::string map_topic = "map";  ///< nav_msgs/OccupancyGrid in (latched), uploaded when upload_map
  std::string goal_topic = "move_base_simple/goal";  ///< geometry_msgs/PoseStamped out
  std::string cancel_topic = "move_base/cancel";     ///< actionlib_msgs/GoalID out on hold; "" = none
  std::string tree_topic = "~tree";                  ///< visualization_msgs/MarkerArray out: the search tree
  std::string people_markers_topic = "~people";      ///< visualization_msgs/MarkerArray out: who is followed
  std::string state_topic = "~state";                ///< std_msgs/String out (latched)
  std::string select_target_topic = "~select_target";  ///< std_msgs/String in: a track id; "" = nearest
  std::string select_target_point_topic = "~select_target_point";  ///< geometry_msgs/PointStamped in
};

/// What the command line, the environment and the ROS parameters fill. Defaults are the fields' own.
struct BridgeSettings {
  std::string adapter = "ndjson";
  std::string server = "http://127.0.0.1:8080";
  std::string write_token_file;  ///< a file holding the bearer token for map writes
  std::string clock = "stamps";
  std::string udp_listen = "127.0.0.1:47800";
  std::string udp_send;
  std::string track_id;
  std::string map_id;
  std::string person_tf;  ///< "x,y,yaw"
  std::string method, tree, predictor;
  int expansions = 0;
  std::int64_t seed = -1;
  double robot_radius = -1.0;
  double safety_margin = -1.0;
  double max_speed = -1.0;         ///< m/s; < 0: the service's default
  double acceleration = -1.0;      ///< m/s^2; < 0: the service's default
  double goal_min_turn_deg = 0.0;  ///< set from core.goal_min_turn by the constructor
  bool person_heading = true;
  bool upload_map = false;
  double map_upload_timeout = 5.0;  ///< s per map upload call, retries included
  BridgeConfig core;
  client::ClientConfig client;
  RosSettings ros;
  BridgeSettings();
};

/// One row of the table.
struct Setting {
  /// Ros: both ROS adapters; Ros1 / Ros2: only that one; Streams: NDJSON / UDP only.
  enum class Scope { All, Ros, Ros1, Ros2, Streams };
  using Value = std::variant<double*, int*, std::int64_t*, std::string*, bool*>;
  Setting(std::string names_, Value value_, std::string help_, std::string env_ = {},
          Scope scope_ = Scope::All)
      : names(std::move(names_)),
        value(value_),
        help(std::move(help_)),
        env(std::move(env_)),
        scope(scope_) {}
  std::string names;  ///< CLI11 names, canonical first: "--map-id,--map"
  Value value;
  std::string help;
  std::string env;  ///< environment variable, or ""
  Scope scope = Scope::All;
  /// The canonical name with underscores: "map_id", the ROS parameter ~map_id.
  std::string key() const;
};

/// "a number", "a string", ... for a setting's field type T (in the messages about a parameter of the wrong
/// type).
template <class T>
const char* settingTypeName() {
  if constexpr (std::is_same_v<T, bool>)
    return "a boolean";
  else if constexpr (std::is_same_v<T, std::string>)
    return "a string";
  else if constexpr (std::is_same_v<T, double>)
    return "a number";
  else
    return "an integer";
}

/// The table, pointing into `s`.
std::vector<Setting> settingTable(BridgeSettings& s);

/// Per-adapter defaults, applied to the settings not given on the command line: the ROS nodes upload the
/// robot's map and plan with the full tree (for rviz); ROS 2 sends goals to nav2's goal_pose.
void applyAdapterDefaults(BridgeSettings& s, const std::set<std::string>& explicit_keys);

/// The checked configuration of a run.
struct BridgeSetup {
  BridgeConfig core;
  client::ClientConfig client;
  double map_upload_timeout = 5.0;
};

/// Turns settings into a setup: derived fields (degrees, optional ids, options), the token file read, every
/// value checked. Throws std::invalid_argument with a message naming the setting.
BridgeSetup makeSetup(const BridgeSettings& s);

/// The default map id of a ROS node: its full name, e.g. /robot1/fa_bridge -> robot1.fa_bridge (one per
/// robot, so robots sharing a server do not overwrite each other's maps).
std::string mapIdFromNodeName(const std::string& node);

/// The token in a token file: its content without surrounding whitespace. Throws std::invalid_argument when
/// the file cannot be read or holds no token.
std::string readTokenFile(const std::string& path);

}  // namespace followahead::bridge
