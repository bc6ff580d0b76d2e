// The one table of fa-bridge settings: names for the command line and the ROS parameters, the checks that
// turn settings into a run's configuration, and the token file.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <type_traits>

#include <yaml-cpp/yaml.h>

#include "followahead/bridge/ros2_params.hpp"
#include "followahead/bridge/settings.hpp"

namespace {

using namespace followahead::bridge;

TEST(Settings, EveryFlagHasAUniqueParameterName) {
  BridgeSettings s;
  std::set<std::string> keys;
  for (const auto& row : settingTable(s)) {
    const std::string key = row.key();
    EXPECT_TRUE(keys.insert(key).second) << "twice: " << key;
    EXPECT_EQ(key.find('-'), std::string::npos) << key;
    EXPECT_FALSE(row.help.empty()) << key;
  }
  // The old flags are kept as aliases; the parameters take the canonical names.
  EXPECT_TRUE(keys.count("robot_pose_timeout"));
  EXPECT_TRUE(keys.count("map_id"));
  EXPECT_TRUE(keys.count("person_heading"));
  EXPECT_TRUE(keys.count("tree_topic"));
  for (const char* k : {"period", "server", "map_frame", "base_frame", "robot_radius", "safety_margin",
                        "person_timeout", "call_deadline", "write_token_file", "upload_map"}) {
    EXPECT_TRUE(keys.count(k)) << k;
  }
}

TEST(Settings, TheRosAdapterUploadsTheMapAndDrawsTheWholeTreeByDefault) {
  BridgeSettings s;
  s.adapter = "ros";
  applyAdapterDefaults(s, {});
  EXPECT_TRUE(s.upload_map);
  EXPECT_EQ(s.tree, "full");
  BridgeSettings given;
  given.adapter = "ros";
  applyAdapterDefaults(given, {"upload_map"});
  EXPECT_FALSE(given.upload_map) << "--no-upload-map on the command line wins";
  BridgeSettings ndjson;
  applyAdapterDefaults(ndjson, {});
  EXPECT_FALSE(ndjson.upload_map);
  EXPECT_EQ(makeSetup(ndjson).core.options.tree, std::optional<std::string>("path"));
}

TEST(Settings, MakeSetupChecksAndDerives) {
  BridgeSettings s;
  s.goal_min_turn_deg = 90.0;
  s.track_id = "7";
  s.robot_radius = 0.25;
  auto setup = makeSetup(s);
  EXPECT_NEAR(setup.core.goal_min_turn, 1.5707963267948966, 1e-12);
  EXPECT_EQ(setup.core.track_id, std::optional<std::string>("7"));
  EXPECT_EQ(setup.core.options.robot_radius, std::optional<double>(0.25));
  EXPECT_FALSE(setup.core.options.safety_margin);
  EXPECT_TRUE(setup.client.bearer_token.empty());
  EXPECT_FALSE(setup.core.options.max_speed);  // unset: the service's default
  s.max_speed = 0.4;
  s.acceleration = 0.5;
  s.method = "lead";
  s.predictor = "cv";
  setup = makeSetup(s);
  EXPECT_EQ(setup.core.options.max_speed, std::optional<double>(0.4));
  EXPECT_EQ(setup.core.options.acceleration, std::optional<double>(0.5));

  auto bad = [](auto change) {
    BridgeSettings b;
    change(b);
    return [b] { makeSetup(b); };
  };
  EXPECT_THROW(bad([](BridgeSettings& b) { b.upload_map = true; })(), std::invalid_argument);
  EXPECT_THROW(bad([](BridgeSettings& b) { b.method = "astar"; })(), std::invalid_argument);
  EXPECT_THROW(bad([](BridgeSettings& b) { b.ros.robot_pose = "gps"; })(), std::invalid_argument);
  EXPECT_THROW(bad([](BridgeSettings& b) { b.max_speed = 0.0; })(), std::invalid_argument);
  EXPECT_THROW(bad([](BridgeSettings& b) { b.acceleration = 50.0; })(), std::invalid_argument);
  EXPECT_THROW(bad([](BridgeSettings& b) { b.person_tf = "1,2"; })(), std::invalid_argument);
  EXPECT_THROW(bad([](BridgeSettings& b) { b.core.period = 0; })(), std::invalid_argument);
  EXPECT_THROW(bad([](BridgeSettings& b) { b.server = "127.0.0.1:8080"; })(), std::invalid_argument);
  EXPECT_THROW(bad([](BridgeSettings& b) { b.write_token_file = "/nonexistent/token"; })(),
               std::invalid_argument);
}

TEST(Settings, TheTokenFileIsReadWithoutItsNewline) {
  const auto path = std::filesystem::temp_directory_path() / ("fa-token-" + std::to_string(::getpid()));
  std::ofstream(path) << "  abc.DEF-123\n";
  BridgeSettings s;
  s.write_token_file = path.string();
  EXPECT_EQ(makeSetup(s).client.bearer_token, "abc.DEF-123");
  std::ofstream(path) << "\n\n";
  EXPECT_THROW(readTokenFile(path.string()), std::invalid_argument) << "an empty token file is a mistake";
  std::ofstream(path) << "one\ntwo\n";
  EXPECT_THROW(readTokenFile(path.string()), std::invalid_argument);
  std::filesystem::remove(path);
}

// The shipped parameter file names only real parameters, with values of their type and the table's defaults
// (except where it says otherwise on purpose).
TEST(Settings, TheParameterFileMatchesTheTable) {
  const YAML::Node yaml =
      YAML::LoadFile(std::string(FA_SOURCE_DIR) + "/clients/bridge/ros/config/fa_bridge.yaml");
  BridgeSettings defaults;
  applyAdapterDefaults(defaults, {});
  defaults.adapter = "ros";
  applyAdapterDefaults(defaults, {});
  std::map<std::string, Setting::Value> table;
  for (const auto& row : settingTable(defaults)) {
    if (row.scope != Setting::Scope::Streams) table.emplace(row.key(), row.value);
  }
  // Set explicitly in the file, although the service would default to the same or to nothing.
  const std::set<std::string> on_purpose = {"robot_radius", "safety_margin", "goal_min_turn_deg"};
  int checked = 0;
  for (const auto& kv : yaml) {
    const std::string key = kv.first.as<std::string>();
    auto it = table.find(key);
    ASSERT_NE(it, table.end()) << "the parameter file names '" << key << "', which fa-bridge does not know";
    std::visit(
        [&](auto* field) {
          using T = std::remove_pointer_t<decltype(field)>;
          T value{};
          ASSERT_NO_THROW(value = kv.second.as<T>()) << key;
          if (!on_purpose.count(key)) {
            EXPECT_EQ(value, *field) << key << ": the file and the built-in default differ";
          }
        },
        it->second);
    ++checked;
  }
  EXPECT_GT(checked, 40);
}

// The ROS 2 parameter file: only parameters the ros2 mode reads, each with the ros2 mode's default, and it
// loads through the --ros-args path for a node in any namespace.
TEST(Settings, TheRos2ParameterFileMatchesTheTable) {
  const std::string path = std::string(FA_SOURCE_DIR) + "/clients/bridge/ros2/fa_bridge.yaml";
  const YAML::Node section = YAML::LoadFile(path)["/**/fa_bridge"]["ros__parameters"];
  ASSERT_TRUE(section.IsMap());
  BridgeSettings defaults;
  defaults.adapter = "ros2";
  applyAdapterDefaults(defaults, {});
  std::map<std::string, Setting::Value> table;
  for (const auto& row : settingTable(defaults)) {
    if (row.scope != Setting::Scope::Streams && row.scope != Setting::Scope::Ros1)
      table.emplace(row.key(), row.value);
  }
  const std::set<std::string> on_purpose = {"robot_radius", "safety_margin", "goal_min_turn_deg"};
  int checked = 0;
  for (const auto& kv : section) {
    const std::string key = kv.first.as<std::string>();
    auto it = table.find(key);
    ASSERT_NE(it, table.end()) << "the ROS 2 parameter file names '" << key
                               << "', which the ros2 mode does not read";
    std::visit(
        [&](auto* field) {
          using T = std::remove_pointer_t<decltype(field)>;
          T value{};
          ASSERT_NO_THROW(value = kv.second.as<T>()) << key;
          if (!on_purpose.count(key)) {
            EXPECT_EQ(value, *field) << key << ": the file and the built-in default differ";
          }
        },
        it->second);
    ++checked;
  }
  EXPECT_GT(checked, 40);
  for (const auto& row : settingTable(defaults)) {
    if (row.scope == Setting::Scope::Ros2 && row.key() != "node_name" && row.key() != "namespace") {
      EXPECT_TRUE(section[row.key()]) << "the ROS 2 parameter file does not show " << row.key();
    }
  }
  BridgeSettings loaded;
  loaded.adapter = "ros2";
  applyAdapterDefaults(loaded, {});
  const auto warnings = ros2::applyRosArguments(
      ros2::parseRosArguments({"-r", "__ns:=/robot1", "--params-file", path}), loaded, {});
  EXPECT_TRUE(warnings.empty()) << warnings.front();
  EXPECT_EQ(loaded.ros.goal_topic, "goal_pose");
  EXPECT_EQ(loaded.ros.state_topic, "~/state");
}

// The rviz view shows what the node publishes (node fa_bridge in the root namespace, the file's topics).
TEST(Settings, TheRvizViewShowsTheNodesTopics) {
  const YAML::Node rviz =
      YAML::LoadFile(std::string(FA_SOURCE_DIR) + "/clients/bridge/ros/rviz/fa_bridge.rviz");
  const auto vm = rviz["Visualization Manager"];
  EXPECT_EQ(vm["Global Options"]["Fixed Frame"].as<std::string>(), "map");
  std::map<std::string, std::string> shown;  // topic -> display class
  for (const auto& d : vm["Displays"]) {
    for (const char* key : {"Topic", "Marker Topic"}) {
      if (d[key]) shown[d[key].as<std::string>()] = d["Class"].as<std::string>();
    }
  }
  RosSettings r;
  auto resolve = [](const std::string& t) { return t[0] == '~' ? "/fa_bridge/" + t.substr(1) : "/" + t; };
  EXPECT_EQ(shown[resolve(r.tree_topic)], "rviz/MarkerArray");
  EXPECT_EQ(shown[resolve(r.people_markers_topic)], "rviz/MarkerArray");
  EXPECT_EQ(shown[resolve(r.goal_topic)], "rviz/Pose");
  EXPECT_EQ(shown[resolve(r.person_topic)], "rviz/Pose");
  EXPECT_EQ(shown[resolve(r.people_topic)], "rviz/PoseArray");
  EXPECT_EQ(shown[resolve(r.map_topic)], "rviz/Map");
  bool robot = false;
  for (const auto& d : vm["Displays"]) robot = robot || d["Class"].as<std::string>() == "rviz/RobotModel";
  EXPECT_TRUE(robot);
}

}  // namespace
