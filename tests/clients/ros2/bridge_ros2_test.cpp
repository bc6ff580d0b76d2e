// fa-bridge's ROS 2 mode against a ROS 2 robot played by a DDS peer of another vendor (this executable's:
// Fast DDS or Cyclone DDS), with the real fa-server behind the bridge. The peer publishes what a ROS 2 robot
// with nav2 publishes (tf2_ros's /tf and /tf_static, map_server's latched /map, a tracker's poses) with their
// QoS, and checks what nav2 and rviz2 would get: the goal's frame, stamp and numbers (against the service
// asked directly), the markers, the state. Each test process runs in its own loopback-only network namespace.
#include <algorithm>
#include <fstream>

#include "../expected_goal.hpp"
#include "followahead/client/client.hpp"
#include "ros2_rig.hpp"

namespace {

using namespace fa_ros2_test;
namespace fc = followahead::client;

// The robot's frames (REP-105): amcl's map -> odom, odometry's odom -> base_link (the base stands still), a
// camera on a mast looking backwards and a laser turned by 90 degrees.
const Pose2 kMapToOdom{1.0, 0.5, 0.3};
const Pose2 kOdomToBase{0.8, -0.2, 0.4};
const Pose2 kBaseToCamera{-0.1, 0.0, M_PI};
const Pose2 kBaseToLaser{0.2, 0.0, M_PI / 2};
const Pose2 kRobot = kMapToOdom * kOdomToBase;  // the map-frame robot pose the bridge must plan from

Transform transform(const std::string& parent, const std::string& child, const Pose2& p, const Stamp& s,
                    double z = 0.0) {
  return {parent, child, s, pose3(p, z)};
}

// What a running ROS 2 robot sends every 50 ms on /tf: amcl's map -> odom future-dated by its
// transform_tolerance (0.1 s), odometry's odom -> base_link now.
struct Robot {
  Peer& peer;
  bool base_tf = true;
  void step() {
    std::vector<Transform> t = {transform("map", "odom", kMapToOdom, stampNow(0.1))};
    if (base_tf) t.push_back(transform("odom", "base_link", kOdomToBase, stampNow()));
    peer.sendTf(t);
  }
  void statics() {
    peer.sendTfStatic({transform("base_link", "camera", kBaseToCamera, stampNow(), 1.2),
                       transform("base_link", "laser", kBaseToLaser, stampNow(), 0.3)});
  }
};

fc::Pose expectedGoal(Rig& rig, const std::optional<std::string>& map_id, const Pose2& person,
                      int expansions) {
  return fa_test::expectedGoal(rig.server().url(), map_id, kRobot, person, expansions);
}

std::function<bool()> stateIs(Peer& peer, const std::string& text) {
  return [&peer, text] {
    const auto s = peer.seen().states;
    return !s.empty() && s.back() == text;
  };
}

std::string lastState(Peer& peer) {
  const auto s = peer.seen().states;
  return s.empty() ? "(no state)" : s.back();
}

TEST(BridgeRos2, TfAndACameraFramePersonGiveTheServicesGoalOnTheLatchedMap) {
  Rig rig("t1");
  auto peer = makePeer(rig.domain(), {});
  Robot robot{*peer, true};
  // Latched before the bridge exists: it must get both from the writers' history (transient local).
  robot.statics();
  peer->sendMap(roomGrid());
  rig.start({"--map-id", "t1_robot_map", "--expansions", "300"});
  rig.waitMatched(*peer, {"/tf", "/tf_static", "/map", "/person_pose", "/goal_pose", "/fa_bridge/tree",
                          "/fa_bridge/state"});

  // The person stands 1.3 m behind the robot (in front of the backward camera), facing the robot's way.
  const Pose2 in_camera{1.3, 0.1, M_PI};
  const Pose2 person = kRobot * kBaseToCamera * in_camera;
  const Stamp first = stampNow();
  auto step = [&] {
    robot.step();
    peer->sendPerson(stampNow(), "camera", pose3(in_camera, -0.3));
  };
  ASSERT_TRUE(Rig::runUntil(
      step, [&] { return !peer->seen().goals.empty() && !peer->seen().trees.empty(); }, 20s))
      << peer->vendor() << " peer: no goal; state '" << lastState(*peer) << "'\n"
      << rig.bridgeLog();
  EXPECT_EQ(lastState(*peer), "following");

  // A subscriber that comes late (`ros2 topic echo` on the latched state) gets the current state, not the
  // history (keep last 1). The robot keeps publishing: without tf the state would change under it.
  PeerTopics late_topics;
  late_topics.tf = late_topics.tf_static = late_topics.person = late_topics.people = late_topics.map = "";
  late_topics.goal = late_topics.tree = late_topics.people_markers = "";
  late_topics.select_target = late_topics.select_point = "";
  auto late = makePeer(rig.domain(), late_topics);
  ASSERT_TRUE(Rig::runUntil(
      step, [&] { return !late->seen().states.empty(); }, 10s))
      << "no latched state";
  EXPECT_EQ(late->seen().states.front(), "following") << "the newest state only, not the history";

  // A goal reader that comes late (nav2 started after the bridge) gets the current goal although the person
  // stands still, so that no new goal would be sent.
  PeerTopics goal_only = late_topics;
  goal_only.state = "";
  goal_only.goal = "/goal_pose";
  auto late_goal = makePeer(rig.domain(), goal_only);
  ASSERT_TRUE(Rig::runUntil(
      step, [&] { return !late_goal->seen().goals.empty(); }, 10s))
      << "a late goal reader got no goal";

  const Seen seen = peer->seen();
  const GoalSeen& g = seen.goals.front();
  EXPECT_EQ(g.frame, "map");
  // Stamped with the time it was planned for: after the first input, before it arrived, a valid Time.
  EXPECT_LT(g.stamp.nanosec, 1000000000u);
  EXPECT_GE(g.stamp.seconds(), first.seconds());
  EXPECT_LE(g.stamp.seconds(), g.received + 1e-3);
  const fc::Pose want = expectedGoal(rig, "t1_robot_map", person, 300);
  EXPECT_NEAR(g.pose.x, want.x, 1e-5);
  EXPECT_NEAR(g.pose.y, want.y, 1e-5);
  EXPECT_NEAR(g.pose.z, 0.0, 1e-12);
  EXPECT_NEAR(g.pose.yaw(), want.theta, 1e-5);
  EXPECT_NEAR(g.pose.qx * g.pose.qx + g.pose.qy * g.pose.qy + g.pose.qz * g.pose.qz + g.pose.qw * g.pose.qw,
              1.0, 1e-12);

  // The tree (Humble/Jazzy Marker layout, decoded by the other vendor): a DELETEALL first, then markers in
  // the map frame that expire, rooted at the robot pose composed from tf, the prediction starting at the
  // person.
  const auto& tree = seen.trees.front();
  ASSERT_FALSE(tree.empty());
  EXPECT_EQ(tree.front().action, 3);
  bool root = false, prediction = false, goal_arrow = false;
  for (const auto& m : tree) {
    if (m.action == 3) continue;
    EXPECT_EQ(m.frame, "map");
    EXPECT_GT(m.lifetime, 0.0) << m.ns << ": a marker without a lifetime never clears";
    if (m.ns == "robot") {
      root = true;
      EXPECT_NEAR(m.pose.x, kRobot.x, 1e-6);
      EXPECT_NEAR(m.pose.y, kRobot.y, 1e-6);
    }
    if (m.ns == "human_prediction") {
      prediction = true;
      ASSERT_FALSE(m.points.empty());
      EXPECT_NEAR(m.points.front().first, person.x, 1e-5);
      EXPECT_NEAR(m.points.front().second, person.y, 1e-5);
    }
    if (m.ns == "goal") {
      goal_arrow = m.type == 0 && m.g == 1.0f;
      EXPECT_NEAR(m.pose.x, want.x, 1e-5);
    }
  }
  EXPECT_TRUE(root && prediction && goal_arrow);

  // The robot's map is on the service, uploaded once.
  fc::ClientConfig c;
  c.base_url = rig.server().url();
  fc::Client client(c);
  auto info = client.getMap("t1_robot_map");
  ASSERT_TRUE(info) << info.error().message();
  EXPECT_EQ(info->width, 240);
  EXPECT_EQ(info->version, 1);

  // SIGTERM: a clean exit.
  const auto status = rig.bridgeExit();
  ASSERT_TRUE(status && WIFEXITED(*status)) << rig.bridgeLog();
  EXPECT_EQ(WEXITSTATUS(*status), 0) << rig.bridgeLog();
}

TEST(BridgeRos2, APoseArrayFollowsTheNearestAndAPointOrAnIdPicksTheTarget) {
  Rig rig("t2");
  auto peer = makePeer(rig.domain(), {});
  Robot robot{*peer, true};
  robot.statics();
  rig.start({"--no-upload-map", "--expansions", "100"});
  rig.waitMatched(*peer, {"/tf", "/people", "/fa_bridge/select_target", "/fa_bridge/select_target_point",
                          "/goal_pose", "/fa_bridge/people", "/fa_bridge/state"});

  // Near: 1.2 m behind the robot; far: 3 m to its left. In the laser's frame, without headings (a laser
  // tracker), in alternating order.
  const Pose2 near_map = kRobot * Pose2{-1.2, 0.0, 0.0};
  const Pose2 far_map = kRobot * Pose2{0.0, 3.0, 0.0};
  const Pose2 laser = kRobot * kBaseToLaser;
  int n = 0;
  auto step = [&] {
    robot.step();
    Pose3 pn = pose3(laser.inverse() * near_map), pf = pose3(laser.inverse() * far_map);
    pn.qw = pf.qw = pn.qz = pf.qz = 0.0;
    peer->sendPeople(stampNow(), "laser", ++n % 2 ? std::vector<Pose3>{pn, pf} : std::vector<Pose3>{pf, pn});
  };
  auto stateHas = [&](const std::string& text) {
    return [&peer, text] { return lastState(*peer).find(text) != std::string::npos; };
  };
  ASSERT_TRUE(Rig::runUntil(
      step, [&] { return !peer->seen().goals.empty(); }, 20s))
      << lastState(*peer) << "\n"
      << rig.bridgeLog();
  const std::string st = lastState(*peer);
  ASSERT_EQ(st.rfind("following (track p", 0), 0u) << st;
  EXPECT_NE(st.find(", 1 other in view)"), std::string::npos) << st;
  const std::string near_id = st.substr(std::string("following (track ").size(), 2);

  // The people markers say who is followed, at the near person's map-frame position.
  ASSERT_TRUE(Rig::runUntil(
      step, [&] { return peer->seen().people.size() >= 2; }, 5s));
  bool labelled = false;
  const Seen with_people = peer->seen();
  for (const auto& m : with_people.people.back()) {
    if (m.ns == "labels" && m.text == "followed (" + near_id + ")") {
      labelled = true;
      EXPECT_NEAR(m.pose.x, near_map.x, 1e-5);
      EXPECT_NEAR(m.pose.y, near_map.y, 1e-5);
    }
  }
  EXPECT_TRUE(labelled);

  // rviz2's Publish Point near the far person (in the map frame): that one is the target now, too far to
  // start.
  peer->sendSelectPoint(stampNow(), "map", far_map.x + 0.2, far_map.y);
  ASSERT_TRUE(Rig::runUntil(step, stateHas("waiting: person too far (track p"), 5s)) << lastState(*peer);
  EXPECT_EQ(lastState(*peer).find(near_id), std::string::npos) << lastState(*peer);
  // An empty id releases the pick: the nearest again; then the near one by its id.
  peer->sendSelectTarget("");
  ASSERT_TRUE(Rig::runUntil(step, stateHas("following (track " + near_id), 5s)) << lastState(*peer);
  peer->sendSelectTarget(near_id);
  EXPECT_TRUE(Rig::runUntil(step, stateHas("following (track " + near_id), 5s)) << lastState(*peer);
  EXPECT_TRUE(rig.bridgeRunning());
}

TEST(BridgeRos2, BadInputIsRefusedOnTheStateTopicAndNeverGivesAGoal) {
  Rig rig("t3");
  auto peer = makePeer(rig.domain(), {});
  Robot robot{*peer, true};
  robot.statics();
  // A service that takes request bodies of 64 KB at most: the 1000 x 1000 map below is too large for it.
  rig.start({"--map-id", "t3_map", "--expansions", "100"}, {"--max-body-kb", "64"});
  rig.waitMatched(*peer, {"/tf", "/map", "/person_pose", "/goal_pose", "/fa_bridge/state"});
  std::string person_frame = "camera";
  double person_x = 1.3;
  bool with_tf = false;
  auto step = [&] {
    if (with_tf) robot.step();
    peer->sendPerson(stampNow(), person_frame, pose3({person_x, 0.1, M_PI}));
  };
  auto until = [&](const std::string& state, std::chrono::milliseconds timeout = 5s) {
    return Rig::runUntil(step, stateIs(*peer, state), timeout);
  };

  // No tf for the robot yet (only the static sensor frames).
  ASSERT_TRUE(until("waiting: no transform map -> base_link")) << lastState(*peer) << "\n" << rig.bridgeLog();
  with_tf = true;
  ASSERT_TRUE(until("waiting: no map (1 in view)")) << lastState(*peer);
  // A huge map: 1000 x 1000 cells (1 MB on the wire, fragmented), more than the service takes.
  Grid huge = roomGrid(1000, 0.05);
  peer->sendMap(huge);
  ASSERT_TRUE(until("waiting: map too large for the service (1 in view)", 10s)) << lastState(*peer) << "\n"
                                                                                << rig.bridgeLog();
  // A map whose size does not match its cells (a 100000 x 100000 header on 10 cells).
  Grid lying = roomGrid(10, 0.05);
  lying.width = lying.height = 100000;
  peer->sendMap(lying);
  ASSERT_TRUE(until("waiting: map malformed (1 in view)")) << lastState(*peer);
  // Person poses that cannot be used (NaN, then an unknown frame), and a map that fits. The good poses seen
  // so far age out first (person_timeout 1 s), so nothing is left to plan on.
  person_x = std::nan("");
  Rig::runUntil(
      step, [] { return false; }, 1200ms);
  peer->sendMap(roomGrid(100, 0.1));
  ASSERT_TRUE(until("waiting: person pose not finite")) << lastState(*peer);
  person_x = 1.3;
  person_frame = "nowhere";
  ASSERT_TRUE(until("waiting: no transform nowhere -> map")) << lastState(*peer);
  // The odometry stops: the newest map -> base_link transform ages past its limit.
  robot.base_tf = false;
  ASSERT_TRUE(until("waiting: transform map -> base_link stale")) << lastState(*peer);
  EXPECT_TRUE(peer->seen().goals.empty()) << "a goal from bad input";
  // Everything right again: the bridge is alive and follows.
  robot.base_tf = true;
  person_frame = "camera";
  ASSERT_TRUE(Rig::runUntil(
      step, [&] { return !peer->seen().goals.empty(); }, 10s))
      << lastState(*peer) << "\n"
      << rig.bridgeLog();
  EXPECT_TRUE(rig.bridgeRunning());
  fc::ClientConfig c;
  c.base_url = rig.server().url();
  auto info = fc::Client(c).getMap("t3_map");
  ASSERT_TRUE(info) << info.error().message();
  EXPECT_EQ(info->width, 100) << "the map that fits, not the huge one";
}

TEST(BridgeRos2, ANamespacedRobotOnItsDomainWithTheShippedParameterFileAndNav2sFollowPointTopics) {
  Rig rig("t4");
  // Launched as ros2 launch starts a node: the shipped parameter file, a namespace, tf remapped into it (a
  // namespaced nav2 robot), nav2's follow-point tree: the run starts on goal_pose, updates go to goal_update.
  PeerTopics t;
  t.tf = "/robot1/tf";
  t.tf_static = "/robot1/tf_static";
  t.person = "/robot1/person_pose";
  t.people = t.map = t.select_target = t.select_point = "";
  t.goal = "/robot1/goal_update";
  t.start_goal = "/robot1/goal_pose";
  t.tree = "/robot1/fa_bridge/tree";
  t.people_markers = "";
  t.state = "/robot1/fa_bridge/state";
  auto peer = makePeer(rig.domain(), t);
  // The same robot on another domain: it must see nothing of this one.
  auto stranger = makePeer(rig.strangerDomain(), t);
  Robot robot{*peer, true};
  robot.statics();
  rig.start({"--ros-args", "--params-file",
             std::string(FA_SOURCE_DIR) + "/clients/bridge/ros2/fa_bridge.yaml", "-r", "__ns:=/robot1", "-r",
             "/tf:=tf", "-r", "/tf_static:=tf_static", "-p", "goal_topic:=goal_update", "-p",
             "start_goal_topic:=goal_pose", "-p", "upload_map:=false", "-p", "expansions:=100"});
  rig.waitMatched(*peer, {t.tf, t.tf_static, t.person, t.goal, t.start_goal, t.state, t.tree});

  // The person walks past the robot's back at 0.4 m/s: the goal moves, so more goals follow the first.
  const auto t0 = Clock::now();
  auto step = [&] {
    robot.step();
    const double walked = 0.4 * std::chrono::duration<double>(Clock::now() - t0).count();
    peer->sendPerson(stampNow(), "camera", pose3({1.3, 0.6 - walked, M_PI}));
  };
  ASSERT_TRUE(Rig::runUntil(
      step, [&] { return peer->seen().goals.size() >= 3; }, 20s))
      << lastState(*peer) << "\n"
      << rig.bridgeLog();
  const Seen seen = peer->seen();
  ASSERT_EQ(seen.start_goals.size(), 1u) << "only one goal of the run starts nav2's NavigateToPose";
  // The first goal out, or (when the bridge's start-goal writer learnt of this reader only after it, as DDS
  // discovery allows) the goal out when it did.
  auto isGoalSeen = [&](const GoalSeen& s) {
    return std::any_of(seen.goals.begin(), seen.goals.end(), [&](const GoalSeen& g) {
      return g.stamp.seconds() == s.stamp.seconds() && g.pose.x == s.pose.x && g.pose.y == s.pose.y;
    });
  };
  EXPECT_TRUE(isGoalSeen(seen.start_goals[0])) << "a start goal that no update carried";
  for (std::size_t i = 1; i < seen.goals.size(); ++i) {
    // nav2's GoalUpdater takes an update only when it is newer than the goal it runs.
    EXPECT_LT(seen.goals[i - 1].stamp, seen.goals[i].stamp);
    EXPECT_EQ(seen.goals[i].frame, "map");
  }
  EXPECT_EQ(lastState(*peer), "following");
  const std::string log = rig.bridgeLog();
  EXPECT_NE(log.find("ROS 2 node /robot1/fa_bridge on DDS domain " + std::to_string(rig.domain())),
            std::string::npos)
      << log;
  EXPECT_EQ(log.find("unknown parameter"), std::string::npos)
      << "the shipped file names only real ones: " << log;
  EXPECT_EQ(stranger->matched(t.goal), 0);
  EXPECT_TRUE(stranger->seen().goals.empty() && stranger->seen().states.empty());

  // nav2 started after the run's start goal went out: its goal_pose reader alone gets a start, the current
  // goal, and the run goes on.
  PeerTopics start_only;
  start_only.tf = start_only.tf_static = start_only.person = start_only.people = start_only.map = "";
  start_only.goal = start_only.tree = start_only.people_markers = start_only.state = "";
  start_only.select_target = start_only.select_point = "";
  start_only.start_goal = t.start_goal;
  auto late_nav2 = makePeer(rig.domain(), start_only);
  ASSERT_TRUE(Rig::runUntil(
      step, [&] { return !late_nav2->seen().start_goals.empty(); }, 10s))
      << "a late nav2 never got a start goal\n"
      << rig.bridgeLog();
  const GoalSeen late_start = late_nav2->seen().start_goals.front();
  auto updateCarries = [&](const GoalSeen& s) {
    const Seen now = peer->seen();
    return std::any_of(now.goals.begin(), now.goals.end(), [&](const GoalSeen& g) {
      return g.stamp.seconds() == s.stamp.seconds() && g.pose.x == s.pose.x && g.pose.y == s.pose.y;
    });
  };
  EXPECT_TRUE(Rig::runUntil(
      step, [&] { return updateCarries(late_start); }, 5s))
      << "the late start is not a goal the run sent";
  EXPECT_LE(peer->seen().start_goals.size(), 2u) << "the run restarted more than once for one new reader";
}

TEST(BridgeRos2, SimulationTimeAndMapFrameOdometry) {
  // A simulator's robot: /clock from 1000 s (best effort, ClockQoS), odometry already in the map frame (a
  // global EKF: robot_pose odom), everything stamped in simulation time.
  Rig rig("t5");
  PeerTopics t;
  t.odom = "/odom";
  t.clock = "/clock";
  t.tf = t.tf_static = t.people = t.map = t.select_target = t.select_point = "";
  auto peer = makePeer(rig.domain(), t);
  rig.start({"--use-sim-time", "--robot-pose", "odom", "--no-upload-map", "--expansions", "100"});
  rig.waitMatched(*peer, {"/clock", "/odom", "/person_pose", "/goal_pose", "/fa_bridge/state"});
  const auto t0 = Clock::now();
  double sim = 0.0;
  auto step = [&] {
    sim = 1000.0 + std::chrono::duration<double>(Clock::now() - t0).count();
    const Stamp now{static_cast<std::int32_t>(sim),
                    static_cast<std::uint32_t>((sim - std::floor(sim)) * 1e9)};
    peer->sendClock(now);
    peer->sendOdom(now, "map", pose3(kRobot));
    peer->sendPerson(now, "map", pose3(kRobot * Pose2{-1.2, 0.0, 0.0}));
  };
  ASSERT_TRUE(Rig::runUntil(
      step, [&] { return !peer->seen().goals.empty(); }, 20s))
      << lastState(*peer) << "\n"
      << rig.bridgeLog();
  const GoalSeen g = peer->seen().goals.front();
  EXPECT_EQ(g.frame, "map");
  EXPECT_GE(g.stamp.seconds(), 1000.0) << "stamped in simulation time";
  EXPECT_LE(g.stamp.seconds(), sim + 1e-6);
  const fc::Pose want = expectedGoal(rig, std::nullopt, kRobot * Pose2{-1.2, 0.0, 0.0}, 100);
  EXPECT_NEAR(g.pose.x, want.x, 1e-5);
  EXPECT_NEAR(g.pose.y, want.y, 1e-5);
  EXPECT_NE(rig.bridgeLog().find("(sim time on /clock)"), std::string::npos) << rig.bridgeLog();
}

}  // namespace
