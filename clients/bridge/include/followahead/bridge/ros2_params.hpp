#pragma once

#include <set>
#include <string>
#include <utility>
#include <vector>

#include "followahead/bridge/settings.hpp"

// The command line ROS 2 tools give a node after --ros-args, understood without rcl: what `ros2 run` and
// `ros2 launch` pass (remaps, the node's name and namespace, parameters, parameter files), so fa-bridge
// can be started like any ROS 2 node. ROS-free (yaml-cpp for the parameter files).
namespace followahead::bridge::ros2 {

struct RosArguments {
  std::string node_name;                                    ///< -r __node:=NAME ("" = unset)
  std::string ros_namespace;                                ///< -r __ns:=/NS ("" = unset)
  std::vector<std::pair<std::string, std::string>> remaps;  ///< -r FROM:=TO, topic names as given
  std::vector<std::pair<std::string, std::string>> params;  ///< -p NAME:=VALUE (VALUE as YAML)
  std::vector<std::string> params_files;                    ///< --params-file FILE, in order
};

/// Parses the words after --ros-args (up to a "--"). Throws std::invalid_argument for what it does not
/// know (enclaves, log levels and the like are accepted and ignored: see the .cpp).
RosArguments parseRosArguments(const std::vector<std::string>& words);

/// Fills the settings from the parameter files (the sections for this node: "/**", "NAME", "/NS/NAME",
/// "/**/NAME"; later files win) and then the -p values, skipping `explicit_keys` and the settings of the
/// other adapters; then the node name and namespace. Throws std::invalid_argument naming the parameter for
/// a value of the wrong type, or for a file that cannot be read. Returns warnings for the log: parameters
/// fa-bridge does not know (a misspelt one would otherwise go unnoticed; "/**" sections shared with other
/// nodes may hold such).
std::vector<std::string> applyRosArguments(const RosArguments& args, BridgeSettings& s,
                                           const std::set<std::string>& explicit_keys);

/// rcl's match of a parameter file's node key against a node's fully qualified name: tokens between '/',
/// "*" matches one token, "**" any number (none included); a key without a leading '/' is absolute too.
bool nodeKeyMatches(const std::string& key, const std::string& fully_qualified_node);

/// A topic name after the remaps (rcl matches the fully qualified names: both sides are expanded in the
/// node's namespace first).
std::string remapTopic(const std::string& fully_qualified, const RosArguments& args, const std::string& ns,
                       const std::string& node);

}  // namespace followahead::bridge::ros2
