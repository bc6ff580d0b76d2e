// What ros2 run / ros2 launch pass after --ros-args, read without rcl: names, remaps, parameters and
// parameter files for this node only.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "followahead/bridge/ros2_params.hpp"

namespace {

using namespace followahead::bridge;
using namespace followahead::bridge::ros2;

TEST(Ros2Params, ParsesWhatLaunchPasses) {
  const auto a = parseRosArguments({"-r", "__node:=follow", "-r", "__ns:=/robot1", "-r", "/tf:=tf",
                                    "--params-file", "/tmp/x.yaml", "-p", "period:=0.25", "--log-level",
                                    "debug", "--disable-rosout-logs"});
  EXPECT_EQ(a.node_name, "follow");
  EXPECT_EQ(a.ros_namespace, "/robot1");
  ASSERT_EQ(a.remaps.size(), 1u);
  EXPECT_EQ(a.remaps[0].first, "/tf");
  EXPECT_EQ(a.params_files, std::vector<std::string>{"/tmp/x.yaml"});
  ASSERT_EQ(a.params.size(), 1u);
  EXPECT_THROW(parseRosArguments({"-r"}), std::invalid_argument);
  EXPECT_THROW(parseRosArguments({"-p", "nodelimiter"}), std::invalid_argument);
  EXPECT_THROW(parseRosArguments({"--what"}), std::invalid_argument);
  // Namespaced robots remap tf to relative names: /tf -> /robot1/tf.
  EXPECT_EQ(remapTopic("/tf", a, "/robot1", "follow"), "/robot1/tf");
  EXPECT_EQ(remapTopic("/tf_static", a, "/robot1", "follow"), "/tf_static");
}

TEST(Ros2Params, NodeKeysMatchWithRclsWildcards) {
  EXPECT_TRUE(nodeKeyMatches("/**", "/robot1/fa_bridge"));
  EXPECT_TRUE(nodeKeyMatches("/**/fa_bridge", "/robot1/fa_bridge"));
  EXPECT_TRUE(nodeKeyMatches("/**/fa_bridge", "/fa_bridge"));
  EXPECT_TRUE(nodeKeyMatches("fa_bridge", "/fa_bridge"));
  EXPECT_FALSE(nodeKeyMatches("fa_bridge", "/robot1/fa_bridge"));
  EXPECT_TRUE(nodeKeyMatches("/robot1/fa_bridge", "/robot1/fa_bridge"));
  EXPECT_TRUE(nodeKeyMatches("/*/fa_bridge", "/robot1/fa_bridge"));
  EXPECT_FALSE(nodeKeyMatches("/*/fa_bridge", "/fa_bridge"));
  EXPECT_FALSE(nodeKeyMatches("/robot2/fa_bridge", "/robot1/fa_bridge"));
}

TEST(Ros2Params, TheFilesSectionsForThisNodeThenMinusPFillTheSettings) {
  const auto path =
      std::filesystem::temp_directory_path() / ("fa-params-" + std::to_string(::getpid()) + ".yaml");
  std::ofstream(path) << R"(/**:
  ros__parameters:
    use_sim_time: true
    some_other_nodes_parameter: 3
/robot1:
  fa_bridge:
    ros__parameters:
      period: 0.25
      track_id: 7
      goal_topic: goal_update
      expansions: 300
other_node:
  ros__parameters:
    period: 9.0
)";
  BridgeSettings s;
  s.adapter = "ros2";
  applyAdapterDefaults(s, {});
  const auto args = parseRosArguments({"-r", "__ns:=/robot1", "--params-file", path.string(), "-p",
                                       "expansions:=500", "-p", "other_node:period:=8.0"});
  const auto warnings = applyRosArguments(args, s, {"server"});
  EXPECT_TRUE(s.ros.use_sim_time);
  EXPECT_DOUBLE_EQ(s.core.period, 0.25);
  EXPECT_EQ(s.track_id, "7");
  EXPECT_EQ(s.ros.goal_topic, "goal_update");
  EXPECT_EQ(s.expansions, 500) << "-p comes after the files";
  EXPECT_EQ(s.ros.ros_namespace, "/robot1");
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_NE(warnings[0].find("some_other_nodes_parameter"), std::string::npos);
  // Given on the command line: not overridden.
  BridgeSettings t;
  t.core.period = 1.0;
  applyRosArguments(args, t, {"period"});
  EXPECT_DOUBLE_EQ(t.core.period, 1.0);
  // A wrong type names the parameter.
  std::ofstream(path) << "/**:\n  ros__parameters:\n    expansions: lots\n";
  BridgeSettings u;
  try {
    applyRosArguments(parseRosArguments({"--params-file", path.string()}), u, {});
    ADD_FAILURE() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("expansions"), std::string::npos) << e.what();
  }
  std::filesystem::remove(path);
  EXPECT_THROW(applyRosArguments(parseRosArguments({"--params-file", path.string()}), u, {}),
               std::invalid_argument);
}

}  // namespace
