// fa-bridge's ROS node with the real parts: a real rosmaster, real tf (this driver's tf2 broadcaster for the
// amcl-style map -> odom and odometry's odom -> base_link, static_transform_publisher processes for the
// sensors), a latched /map, the real fa-server on a loopback port. Goals are checked in the map frame against
// numbers computed here from the transforms, and against the service asked directly.
#include <fstream>

#include <geometry_msgs/PointStamped.h>
#include <geometry_msgs/PoseArray.h>
#include <nav_msgs/Odometry.h>
#include <nlohmann/json.hpp>

#include "../expected_goal.hpp"
#include "followahead/client/client.hpp"
#include "map_spot.hpp"
#include "ros_rig.hpp"

namespace {

using namespace fa_ros_test;
namespace fc = followahead::client;

const auto* const g_env = ::testing::AddGlobalTestEnvironment(new RosEnvironment);

// The robot's frames: amcl's map -> odom, odometry's odom -> base_link (the base stands still), a camera
// on a mast looking backwards (yaw pi) and a laser turned by 90 degrees.
const Pose2 kMapToOdom{1.0, 0.5, 0.3};
const Pose2 kOdomToBase{0.8, -0.2, 0.4};
const Pose2 kBaseToCamera{-0.1, 0.0, M_PI};
const Pose2 kBaseToLaser{0.2, 0.0, M_PI / 2};
const Pose2 kRobot = kMapToOdom * kOdomToBase;  // the map-frame robot pose the bridge must plan from

// Publishes what a running robot publishes every 50 ms: tf (map -> odom future-dated by amcl's
// transform_tolerance of 0.1 s, odom -> base_link now) and odometry in the odom frame.
struct Robot {
  Rig& rig;
  ros::Publisher odom = rig.nh().advertise<nav_msgs::Odometry>("odom", 10);
  bool base_tf = true;
  void step() {
    const ros::Time now = ros::Time::now();
    rig.sendTransform(rig.frame("map"), rig.frame("odom"), kMapToOdom, now + ros::Duration(0.1));
    if (!base_tf) return;
    rig.sendTransform(rig.frame("odom"), rig.frame("base_link"), kOdomToBase, now);
    nav_msgs::Odometry o;
    o.header.stamp = now;
    o.header.frame_id = rig.frame("odom");
    o.child_frame_id = rig.frame("base_link");
    o.pose.pose.position.x = kOdomToBase.x;
    o.pose.pose.position.y = kOdomToBase.y;
    o.pose.pose.orientation = yawQuat(kOdomToBase.yaw);
    odom.publish(o);
  }
};

geometry_msgs::Pose poseOf(const Pose2& p, double z = 0.0) {
  geometry_msgs::Pose g;
  g.position.x = p.x;
  g.position.y = p.y;
  g.position.z = z;
  g.orientation = yawQuat(p.yaw);
  return g;
}

fc::Pose expectedGoal(Rig& rig, const std::optional<std::string>& map_id, const Pose2& person,
                      int expansions) {
  return fa_test::expectedGoal(rig.server().url(), map_id, kRobot, person, expansions);
}

TEST(BridgeRos, TfRobotPoseAndACameraFramePersonGiveTheExpectedGoalOnTheRobotsMap) {
  Rig rig("t1");
  rig.staticTransform(rig.frame("base_link"), rig.frame("camera"), kBaseToCamera.x, kBaseToCamera.y, 1.2,
                      kBaseToCamera.yaw);
  ros::Publisher map_pub = rig.nh().advertise<nav_msgs::OccupancyGrid>("map", 1, /*latch=*/true);
  map_pub.publish(roomMap(rig.frame("map")));
  ros::Publisher person_pub = rig.nh().advertise<geometry_msgs::PoseStamped>("person_pose", 10);
  rig.start({{"map_id", "t1_robot_map"}, {"expansions", "300"}});
  Robot robot{rig};
  rig.waitConnected({&person_pub, &map_pub});

  // The person stands 1.3 m behind the robot (in front of the backward camera), facing the robot's way.
  const Pose2 in_camera{1.3, 0.1, M_PI};
  const Pose2 person = kRobot * kBaseToCamera * in_camera;
  ASSERT_TRUE(rig.runUntil(
      [&] {
        robot.step();
        geometry_msgs::PoseStamped p;
        p.header.stamp = ros::Time::now();
        p.header.frame_id = rig.frame("camera");
        p.pose = poseOf(in_camera, -0.3);
        person_pub.publish(p);
      },
      [](const Seen& s) { return !s.goals.empty() && !s.trees.empty(); }, 20s))
      << "no goal; state '" << rig.state() << "'\n"
      << rig.bridgeLog();

  const Seen seen = rig.seen();
  const auto& g = seen.goals.front();
  EXPECT_EQ(g.header.frame_id, "t1_map");
  const fc::Pose want = expectedGoal(rig, "t1_robot_map", person, 300);
  EXPECT_NEAR(g.pose.position.x, want.x, 1e-5);
  EXPECT_NEAR(g.pose.position.y, want.y, 1e-5);
  EXPECT_NEAR(yawOf(g.pose.orientation), want.theta, 1e-5);
  EXPECT_LT(std::hypot(g.pose.position.x - kRobot.x, g.pose.position.y - kRobot.y), 6 * 0.3 + 1e-6);
  EXPECT_EQ(rig.state(), "following");

  // The tree is rooted at the map-frame robot pose composed from tf, and the prediction starts at the person.
  bool root = false, prediction = false;
  for (const auto& m : seen.trees.front().markers) {
    if (m.action == visualization_msgs::Marker::DELETEALL) continue;
    EXPECT_EQ(m.header.frame_id, "t1_map");
    EXPECT_GT(m.lifetime.toSec(), 0.0) << m.ns << ": a marker without a lifetime never clears";
    if (m.ns == "robot") {
      root = true;
      EXPECT_NEAR(m.pose.position.x, kRobot.x, 1e-6);
      EXPECT_NEAR(m.pose.position.y, kRobot.y, 1e-6);
    }
    if (m.ns == "human_prediction") {
      prediction = true;
      EXPECT_NEAR(m.points.front().x, person.x, 1e-5);
      EXPECT_NEAR(m.points.front().y, person.y, 1e-5);
    }
  }
  EXPECT_TRUE(root && prediction);

  // The robot's map is on the service, uploaded once.
  fc::ClientConfig c;
  c.base_url = rig.server().url();
  fc::Client client(c);
  auto info = client.getMap("t1_robot_map");
  ASSERT_TRUE(info) << info.error().message();
  EXPECT_EQ(info->width, 240);
  EXPECT_EQ(info->version, 1);
  EXPECT_NE(rig.bridgeLog().find("uploaded: version 1"), std::string::npos) << rig.bridgeLog();

  // The map re-sent unchanged (a latched topic seen again) is not uploaded again; a changed one is.
  map_pub.publish(roomMap(rig.frame("map")));
  auto changed = roomMap(rig.frame("map"));
  changed.data[120 * 240 + 120] = 100;  // a cell in the middle of the room
  rig.runUntil([&] { robot.step(); }, [](const Seen&) { return false; }, 500ms);
  EXPECT_EQ(client.getMap("t1_robot_map")->version, 1);
  map_pub.publish(changed);
  EXPECT_TRUE(rig.runUntil([&] { robot.step(); },
                           [&](const Seen&) { return client.getMap("t1_robot_map")->version == 2; }, 5s));
}

TEST(BridgeRos, APoseArrayOfTwoPeopleFollowsTheNearestAndATargetCanBePicked) {
  Rig rig("t2");
  rig.staticTransform(rig.frame("base_link"), rig.frame("laser"), kBaseToLaser.x, kBaseToLaser.y, 0.3,
                      kBaseToLaser.yaw);
  ros::Publisher people_pub = rig.nh().advertise<geometry_msgs::PoseArray>("people", 10);
  ros::Publisher pick_pub = rig.nh().advertise<std_msgs::String>("fa_bridge/select_target", 1);
  ros::Publisher point_pub =
      rig.nh().advertise<geometry_msgs::PointStamped>("fa_bridge/select_target_point", 1);
  rig.start({{"upload_map", "false"}, {"expansions", "100"}});
  Robot robot{rig};
  rig.waitConnected({&people_pub, &pick_pub, &point_pub});

  // Near: 1.2 m behind the robot; far: 3 m to its left. The array is in the laser's frame, its order
  // alternates.
  const Pose2 near_map = kRobot * Pose2{-1.2, 0.0, 0.0};
  const Pose2 far_map = kRobot * Pose2{0.0, 3.0, 0.0};
  const Pose2 laser = kRobot * kBaseToLaser;
  int n = 0;
  auto step = [&] {
    robot.step();
    geometry_msgs::PoseArray a;
    a.header.stamp = ros::Time::now();
    a.header.frame_id = rig.frame("laser");
    geometry_msgs::Pose pn = poseOf(laser.inverse() * near_map), pf = poseOf(laser.inverse() * far_map);
    pn.orientation = pf.orientation = geometry_msgs::Quaternion{};  // a laser tracker gives no heading
    a.poses = ++n % 2 ? std::vector<geometry_msgs::Pose>{pn, pf} : std::vector<geometry_msgs::Pose>{pf, pn};
    people_pub.publish(a);
  };
  auto state_has = [](const std::string& text) {
    return [text](const Seen& s) {
      return !s.states.empty() && s.states.back().find(text) != std::string::npos;
    };
  };
  ASSERT_TRUE(rig.runUntil(
      step, [](const Seen& s) { return !s.goals.empty(); }, 20s))
      << "state '" << rig.state() << "'\n"
      << rig.bridgeLog();
  const std::string st = rig.state();
  ASSERT_EQ(st.rfind("following (track p", 0), 0u) << st;
  EXPECT_NE(st.find(", 1 other in view)"), std::string::npos) << st;
  const std::string near_id = st.substr(std::string("following (track ").size(), 2);

  // The people markers say who is followed, at the near person's map-frame position.
  ASSERT_TRUE(rig.runUntil(
      step, [](const Seen& s) { return s.people.size() >= 2; }, 5s));
  bool labelled = false;
  const Seen with_people = rig.seen();  // a copy: a range-for over a temporary's member would dangle
  for (const auto& m : with_people.people.back().markers) {
    if (m.ns == "labels" && m.text == "followed (" + near_id + ")") {
      labelled = true;
      EXPECT_NEAR(m.pose.position.x, near_map.x, 1e-5);
      EXPECT_NEAR(m.pose.position.y, near_map.y, 1e-5);
    }
  }
  EXPECT_TRUE(labelled);

  // rviz's Publish Point near the far person: that one is the target now, too far to start (waiting), and
  // move_base is told to stop.
  const int cancels = rig.seen().cancels;
  geometry_msgs::PointStamped click;
  click.header.frame_id = rig.frame("map");
  click.point.x = far_map.x + 0.2;
  click.point.y = far_map.y;
  point_pub.publish(click);
  ASSERT_TRUE(rig.runUntil(step, state_has("waiting: person too far (track p"), 5s)) << rig.state();
  EXPECT_EQ(rig.state().find(near_id), std::string::npos) << rig.state();
  EXPECT_GT(rig.seen().cancels, cancels);
  // An empty id releases the pick: the nearest is followed again.
  std_msgs::String release;
  pick_pub.publish(release);
  ASSERT_TRUE(rig.runUntil(step, state_has("following (track " + near_id), 5s)) << rig.state();
  // Picking by id works too.
  std_msgs::String pick;
  pick.data = near_id;
  pick_pub.publish(pick);
  EXPECT_TRUE(rig.runUntil(step, state_has("following (track " + near_id), 5s)) << rig.state();
  EXPECT_TRUE(rig.bridgeRunning());
}

TEST(BridgeRos, BadInputIsRefusedOnTheStateTopicAndNeverGivesAGoal) {
  Rig rig("t3");
  rig.staticTransform(rig.frame("base_link"), rig.frame("camera"), kBaseToCamera.x, kBaseToCamera.y, 1.2,
                      kBaseToCamera.yaw);
  ros::Publisher map_pub = rig.nh().advertise<nav_msgs::OccupancyGrid>("map", 1, true);
  ros::Publisher person_pub = rig.nh().advertise<geometry_msgs::PoseStamped>("person_pose", 10);
  // A service that takes request bodies of 64 KB at most: a 200 x 200 map (about 80 KB of JSON) is too large.
  rig.start({{"map_id", "t3_map"}, {"expansions", "100"}}, {}, {"--max-body-kb", "64"});
  Robot robot{rig};
  rig.waitConnected({&person_pub, &map_pub});
  auto state_is = [](const std::string& text) {
    return [text](const Seen& s) { return !s.states.empty() && s.states.back() == text; };
  };
  std::string person_frame = rig.frame("camera");
  double person_x = 1.3;
  auto person = [&] {
    geometry_msgs::PoseStamped p;
    p.header.stamp = ros::Time::now();
    p.header.frame_id = person_frame;
    p.pose = poseOf({person_x, 0.1, M_PI});
    person_pub.publish(p);
  };

  // No tf at all.
  ASSERT_TRUE(rig.runUntil(person, state_is("waiting: no transform t3_map -> t3_base_link"), 5s))
      << rig.state();
  // tf, but no map yet; then a map too large for the service.
  ASSERT_TRUE(rig.runUntil(
      [&] {
        robot.step();
        person();
      },
      state_is("waiting: no map (1 in view)"), 5s))
      << rig.state();
  map_pub.publish(roomMap(rig.frame("map"), 200));
  ASSERT_TRUE(rig.runUntil(
      [&] {
        robot.step();
        person();
      },
      state_is("waiting: map too large for the service (1 in view)"), 5s))
      << rig.state() << "\n"
      << rig.bridgeLog();
  // Person poses that cannot be used (NaN, then an unknown frame), and a map that fits. The good poses seen
  // so far age out first (person_timeout 1 s), so nothing is left to plan on.
  person_x = std::nan("");
  rig.runUntil(
      [&] {
        robot.step();
        person();
      },
      [](const Seen&) { return false; }, 1200ms);
  map_pub.publish(roomMap(rig.frame("map"), 100, 0.1));
  ASSERT_TRUE(rig.runUntil(
      [&] {
        robot.step();
        person();
      },
      state_is("waiting: person pose not finite"), 5s))
      << rig.state();
  person_x = 1.3;
  person_frame = "nowhere";
  ASSERT_TRUE(rig.runUntil(
      [&] {
        robot.step();
        person();
      },
      state_is("waiting: no transform nowhere -> t3_map"), 5s))
      << rig.state();
  // The odometry stops: the newest map -> base_link transform ages past its limit.
  robot.base_tf = false;
  ASSERT_TRUE(rig.runUntil(
      [&] {
        robot.step();
        person();
      },
      state_is("waiting: transform t3_map -> t3_base_link stale"), 5s))
      << rig.state();
  EXPECT_TRUE(rig.seen().goals.empty()) << "a goal from bad input";
  // Everything right again: the node is alive and follows.
  robot.base_tf = true;
  person_frame = rig.frame("camera");
  ASSERT_TRUE(rig.runUntil(
      [&] {
        robot.step();
        person();
      },
      [](const Seen& s) { return !s.goals.empty(); }, 10s))
      << rig.state() << "\n"
      << rig.bridgeLog();
  EXPECT_TRUE(rig.bridgeRunning());
}

TEST(BridgeRos, MapFrameOdometryStillWorksAndDrawsTheTree) {
  // robot_pose:=odom (odometry already in the map frame, e.g. a global EKF) and a map kept on the service.
  Rig rig("t4");
  const std::string map_yaml = std::string(FA_SOURCE_DIR) + "/examples/maps/turtlebot3_world.yaml";
  const fa_test::Spot spot = fa_test::spotNearAWall(map_yaml);
  ros::Publisher odom_pub = rig.nh().advertise<nav_msgs::Odometry>("odom", 10);
  ros::Publisher person_pub = rig.nh().advertise<geometry_msgs::PoseStamped>("person_pose", 10);
  rig.start({{"robot_pose", "odom"}, {"upload_map", "false"}, {"map_frame", "map"}},
            {"--map", "turtlebot3_world", "--expansions", "300"});
  std::filesystem::copy(std::string(FA_SOURCE_DIR) + "/examples/maps/turtlebot3_world.yaml",
                        rig.dir() / "maps");
  std::filesystem::copy(std::string(FA_SOURCE_DIR) + "/examples/maps/turtlebot3_world.pgm",
                        rig.dir() / "maps");
  rig.waitConnected({&odom_pub, &person_pub});
  const double c = std::cos(spot.theta), s = std::sin(spot.theta);
  auto step = [&] {
    const ros::Time now = ros::Time::now();
    nav_msgs::Odometry o;
    o.header.stamp = now;
    o.header.frame_id = "map";
    o.pose.pose = poseOf({spot.x, spot.y, spot.theta});
    odom_pub.publish(o);
    geometry_msgs::PoseStamped p;
    p.header.stamp = now;
    p.header.frame_id = "map";
    p.pose = poseOf({spot.x - 1.1 * c, spot.y - 1.1 * s, spot.theta});
    person_pub.publish(p);
  };
  ASSERT_TRUE(rig.runUntil(
      step, [](const Seen& seen) { return !seen.goals.empty() && !seen.trees.empty(); }, 20s))
      << rig.state() << "\n"
      << rig.bridgeLog();
  const Seen seen = rig.seen();
  EXPECT_EQ(seen.goals.front().header.frame_id, "map");
  EXPECT_GT(
      fa_test::clearanceAt(map_yaml, seen.goals.front().pose.position.x, seen.goals.front().pose.position.y),
      0.25);
  bool red = false, green = false;
  for (const auto& m : seen.trees.front().markers) {
    if (m.ns == "edges_collision") red = m.color.r == 1 && m.color.g == 0 && !m.points.empty();
    if (m.ns == "goal") green = m.color.g == 1 && m.color.r == 0;
  }
  EXPECT_TRUE(red) << "collision edges in red (the robot faces a wall)";
  EXPECT_TRUE(green);
  // A hold clears the tree: the service goes away (the robot and the person stay), and a DELETEALL follows.
  const std::size_t trees = seen.trees.size();
  rig.server().kill();
  ASSERT_TRUE(rig.runUntil(
      step,
      [](const Seen& s) { return !s.states.empty() && s.states.back() == "holding: service unreachable"; },
      5s))
      << rig.state();
  ASSERT_TRUE(rig.runUntil(
      step, [&](const Seen& s) { return s.trees.size() > trees; }, 2s));
  const auto last = rig.seen().trees.back();
  ASSERT_EQ(last.markers.size(), 1u);
  EXPECT_EQ(last.markers[0].action, visualization_msgs::Marker::DELETEALL);
}

// Same robot as the bag below: tf for the robot, a person behind it in the camera's frame, the latched map.
void publishRobotWithAPerson(Rig& rig, Robot& robot, ros::Publisher& person_pub) {
  robot.step();
  geometry_msgs::PoseStamped p;
  p.header.stamp = ros::Time::now();
  p.header.frame_id = rig.frame("camera");
  p.pose = poseOf({1.3, 0.1, M_PI}, -0.3);
  person_pub.publish(p);
}

TEST(BridgeRos, TheLaunchFileStartsTheNodeWithTheParameterFile) {
  // The shipped launch file and parameter YAML (frames map / base_link, the map from "map"), the node's map
  // id and the tracker's topic given as launch arguments.
  Rig rig("t5");
  Robot robot{rig};
  ros::Publisher map_pub = rig.nh().advertise<nav_msgs::OccupancyGrid>("map", 1, true);
  auto map = roomMap("map");
  map_pub.publish(map);
  ros::Publisher person_pub = rig.nh().advertise<geometry_msgs::PoseStamped>("tracker/person", 10);
  rig.launch({"fa_bridge", "fa_bridge.launch", "server:=$SERVER", "write_token_file:=$TOKEN",
              "map_id:=t5_launched", "person_pose:=tracker/person"});
  rig.waitConnected({&person_pub, &map_pub});
  // The file's frames are map and base_link; this test's robot publishes t5_* frames, so first: no transform.
  ASSERT_TRUE(rig.runUntil([&] { publishRobotWithAPerson(rig, robot, person_pub); },
                           [](const Seen& s) {
                             return !s.states.empty() &&
                                    s.states.back() == "waiting: no transform map -> base_link";
                           },
                           10s))
      << rig.state() << "\n"
      << rig.bridgeLog();
  // The same transforms under the file's frame names.
  ros::Time last;
  ASSERT_TRUE(rig.runUntil(
      [&] {
        const ros::Time now = ros::Time::now();
        rig.sendTransform("map", "odom", kMapToOdom, now + ros::Duration(0.1));
        rig.sendTransform("odom", "base_link", kOdomToBase, now);
        rig.sendTransform("base_link", "t5_camera", kBaseToCamera, now);
        geometry_msgs::PoseStamped p;
        p.header.stamp = now;
        p.header.frame_id = "t5_camera";
        p.pose = poseOf({1.3, 0.1, M_PI});
        person_pub.publish(p);
      },
      [](const Seen& s) { return !s.goals.empty(); }, 15s))
      << rig.state() << "\n"
      << rig.bridgeLog();
  EXPECT_EQ(rig.seen().goals.front().header.frame_id, "map");
  fc::ClientConfig c;
  c.base_url = rig.server().url();
  EXPECT_TRUE(fc::Client(c).getMap("t5_launched")) << "the map id launch argument reached the node";
}

TEST(BridgeRos, ABagReplaysThroughTheToolWithoutRosAndThroughRosbagPlay) {
  Rig rig("t6");
  const auto bag = rig.dir() / "robot.bag";
  fa_test::Child make;
  make.start({"/usr/bin/python3", std::string(FA_SOURCE_DIR) + "/tests/clients/ros/make_bag.py", bag.string(),
              "t6", "6"},
             rig.dir() / "make_bag.err");
  auto status = make.stop(SIGCONT, 30s);
  ASSERT_TRUE(status && WIFEXITED(*status) && WEXITSTATUS(*status) == 0)
      << fa_test::readFile(rig.dir() / "make_bag.err");

  // 1. The bag as NDJSON, no ROS: the tool resolves tf offline.
  const auto ndjson = rig.dir() / "robot.ndjson";
  fa_test::Child tool;
  tool.start(
      {std::string(FA_SOURCE_DIR) + "/clients/bridge/tools/fa-bag-to-ndjson", bag.string(), "--namespace",
       "/t6", "--map-frame", "t6_map", "--base-frame", "t6_base_link", "-o", ndjson.string()},
      rig.dir() / "tool.err");
  status = tool.stop(SIGCONT, 30s);
  const std::string tool_log = fa_test::readFile(rig.dir() / "tool.err");
  ASSERT_TRUE(status && WIFEXITED(*status) && WEXITSTATUS(*status) == 0) << tool_log;
  EXPECT_NE(tool_log.find("1 map"), std::string::npos) << tool_log;
  std::vector<nlohmann::json> lines;
  {
    std::ifstream in(ndjson);
    for (std::string l; std::getline(in, l);) lines.push_back(nlohmann::json::parse(l));
  }
  ASSERT_GT(lines.size(), 300u);
  const Pose2 person = kRobot * kBaseToCamera * Pose2{1.3, 0.1, M_PI};
  for (const auto& j : lines) {
    if (j["type"] == "odom") {
      EXPECT_NEAR(j["x"].get<double>(), kRobot.x, 1e-9);
      EXPECT_NEAR(j["y"].get<double>(), kRobot.y, 1e-9);
      EXPECT_NEAR(j["theta"].get<double>(), kRobot.yaw, 1e-9);
    } else if (j["type"] == "person") {
      EXPECT_NEAR(j["x"].get<double>(), person.x, 1e-9);
      EXPECT_NEAR(j["y"].get<double>(), person.y, 1e-9);
    }
  }
  rig.start({{"map_id", "t6_played"}, {"expansions", "300"}});  // the server, and the ROS node for step 2
  fa_test::Child replay;
  replay.start({std::string(FA_BINARY_DIR) + "/clients/fa-bridge", "--adapter", "ndjson", "--server",
                rig.server().url(), "--write-token-file", rig.server().tokenFile(), "--map-frame", "t6_map",
                "--upload-map", "--map-id", "t6_replayed", "--expansions", "300", "--tree", "full"},
               rig.dir() / "replay.err", /*pipes=*/true);
  for (const auto& j : lines) replay.writeLine(j.dump());
  replay.writeLine(R"({"type":"sync","id":"end"})");
  std::vector<nlohmann::json> replayed_goals;
  std::string last_state;
  for (;;) {
    auto l = replay.readLine(20s);
    ASSERT_TRUE(l) << "no sync from the NDJSON bridge: " << fa_test::readFile(rig.dir() / "replay.err");
    auto j = nlohmann::json::parse(*l);
    if (j["type"] == "goal") replayed_goals.push_back(j);
    if (j["type"] == "state") last_state = j["text"];
    if (j["type"] == "sync") break;
  }
  ASSERT_FALSE(replayed_goals.empty()) << last_state << "\n" << fa_test::readFile(rig.dir() / "replay.err");
  EXPECT_EQ(last_state, "following (1 other in view)");
  const fc::Pose want = expectedGoal(rig, "t6_replayed", person, 300);
  EXPECT_NEAR(replayed_goals[0]["x"].get<double>(), want.x, 1e-5);
  EXPECT_NEAR(replayed_goals[0]["y"].get<double>(), want.y, 1e-5);

  // 2. The same bag through rosbag play, the node on ROS time (/use_sim_time, /clock from the bag).
  rig.stopBridge();
  ros::param::set("/use_sim_time", true);
  rig.start({{"map_id", "t6_played"}, {"expansions", "300"}});
  ros::Duration(1.0).sleep();  // wall time here: this driver started without sim time
  fa_test::Child play;
  play.start({"/usr/bin/rosbag", "play", "--clock", "-q", bag.string()}, rig.dir() / "play.err");
  const bool goal = rig.runUntil(
      {}, [](const Seen& s) { return !s.goals.empty(); }, 15s);
  play.stop(SIGINT);
  ros::param::del("/use_sim_time");
  ASSERT_TRUE(goal) << rig.state() << "\n" << rig.bridgeLog() << fa_test::readFile(rig.dir() / "play.err");
  const auto g = rig.seen().goals.front();
  EXPECT_NEAR(g.pose.position.x, want.x, 1e-5);
  EXPECT_NEAR(g.pose.position.y, want.y, 1e-5);
  EXPECT_GE(g.header.stamp.toSec(), 1000.0) << "stamped in the bag's time";
  EXPECT_LE(g.header.stamp.toSec(), 1006.1);
  EXPECT_NE(rig.bridgeLog().find("(sim time)"), std::string::npos);
}

}  // namespace
