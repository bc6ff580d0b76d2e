// The ROS 2 mode's tf inputs without DDS: robot pose and person poses through a TfBuffer into BridgeCore,
// checked in the plan request the core builds (the service replaced by a recorder), and each refusal's
// reason in the state.
#include <gtest/gtest.h>

#include <cmath>

#include "followahead/bridge/tf_inputs.hpp"

namespace {

using namespace followahead;
using namespace followahead::bridge;

StampedTransform planar(const std::string& parent, const std::string& child, double t, double x, double y,
                        double yaw) {
  StampedTransform s;
  s.parent = parent;
  s.child = child;
  s.stamp_ns = static_cast<std::int64_t>(std::llround(t * 1e9));
  s.transform.translation = {x, y, 0.0};
  s.transform.rotation = Eigen::Quaterniond(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()));
  return s;
}

PersonMessage person(const std::string& frame, double t, double x, double y, double yaw) {
  PersonMessage m;
  m.frame = frame;
  m.stamp_ns = static_cast<std::int64_t>(std::llround(t * 1e9));
  m.poses.push_back({x, y, -0.3, 0, 0, std::sin(yaw / 2), std::cos(yaw / 2)});
  return m;
}

struct Rig {
  BridgeCore core{BridgeConfig{}};
  TfBuffer tf;
  std::vector<std::string> log;
  TfInputs inputs{core, tf, "base_link", 0.2, [this](const std::string& l) { log.push_back(l); }};
  std::optional<client::PlanRequest> request;

  // The robot: map -> odom -> base_link at t, a camera looking backwards on it.
  void robot(double t) {
    tf.add(planar("map", "odom", t, 1.0, 0.5, 0.3), false);
    tf.add(planar("odom", "base_link", t, 0.8, -0.2, 0.4), false);
    tf.add(planar("base_link", "camera", 0.0, -0.1, 0.0, M_PI), true);
  }
  TickOutput tick(double now) {
    inputs.retryWaiting(now);
    inputs.lookUpRobotPose(now);
    return core.tick(now, [&](const client::PlanRequest& r) -> client::Result<client::PlanAnswer> {
      request = r;
      client::PlanAnswer a;
      a.ok = true;
      a.goal = client::Pose{r.robot.x + 1, r.robot.y, 0};
      a.path = {r.robot, *a.goal};
      return a;
    });
  }
};

// The map-frame robot pose the chain gives, and the camera-frame person (1.3, 0.1, yaw pi) in the map frame.
const double kRobotYaw = 0.7;
double robotX() { return 1.0 + std::cos(0.3) * 0.8 - std::sin(0.3) * -0.2; }
double robotY() { return 0.5 + std::sin(0.3) * 0.8 + std::cos(0.3) * -0.2; }

TEST(TfInputs, TheRobotPoseAndACameraFramePersonReachThePlanRequestInTheMapFrame) {
  Rig r;
  r.robot(9.9);
  r.robot(10.0);
  // Two poses (the core wants a history), the first between two tf samples.
  r.inputs.addPerson(person("camera", 9.95, 1.3, 0.1, M_PI), 9.95);
  r.inputs.addPerson(person("camera", 10.0, 1.3, 0.1, M_PI), 10.0);
  r.tick(10.05);
  ASSERT_TRUE(r.request) << r.core.state().text();
  EXPECT_NEAR(r.request->robot.x, robotX(), 1e-12);
  EXPECT_NEAR(r.request->robot.y, robotY(), 1e-12);
  EXPECT_NEAR(r.request->robot.theta, kRobotYaw, 1e-12);
  // In the base frame the person is at (-0.1 - 1.3, -0.1), facing the robot's way (pi + pi).
  const double bx = -1.4, by = -0.1, c = std::cos(kRobotYaw), s = std::sin(kRobotYaw);
  ASSERT_FALSE(r.request->history.empty());
  const auto& p = r.request->history.back();
  EXPECT_NEAR(p.x, robotX() + c * bx - s * by, 1e-12);
  EXPECT_NEAR(p.y, robotY() + s * bx + c * by, 1e-12);
  ASSERT_TRUE(p.theta);
  EXPECT_NEAR(std::remainder(*p.theta - kRobotYaw, 2 * M_PI), 0.0, 1e-12);
  EXPECT_DOUBLE_EQ(p.t, 10.0);
}

TEST(TfInputs, APoseAheadOfTfWaitsForItThenIsInterpolated) {
  Rig r;
  r.robot(10.0);
  r.inputs.addPerson(person("camera", 10.0, 1.3, 0.1, M_PI), 10.0);
  EXPECT_EQ(r.inputs.waiting(), 0u);
  // The tracker's stamp is 50 ms newer than tf's newest: kept, then used once tf has 10.1.
  r.inputs.addPerson(person("camera", 10.05, 1.3, 0.1, M_PI), 10.05);
  EXPECT_EQ(r.inputs.waiting(), 1u);
  r.robot(10.1);
  r.inputs.retryWaiting(10.1);
  EXPECT_EQ(r.inputs.waiting(), 0u);
  r.tick(10.1);
  ASSERT_TRUE(r.request) << r.core.state().text();
  EXPECT_DOUBLE_EQ(r.request->history.back().t, 10.05);
  // An all-zero quaternion is no heading.
  Rig z;
  z.robot(9.9);
  z.robot(10.0);
  for (double t : {9.9, 10.0}) {
    auto m = person("camera", t, 1.3, 0.1, 0.0);
    m.poses[0].qz = m.poses[0].qw = 0.0;
    z.inputs.addPerson(m, t);
  }
  z.tick(10.05);
  ASSERT_TRUE(z.request);
  EXPECT_FALSE(z.request->history.back().theta);
}

TEST(TfInputs, EachUnusablePoseIsRefusedWithItsReason) {
  auto state_after = [](const std::function<void(Rig&)>& feed) {
    Rig r;
    r.robot(10.0);
    feed(r);
    r.tick(10.5);
    EXPECT_FALSE(r.request) << "planned on an unusable pose";
    EXPECT_FALSE(r.log.empty());
    return r.core.state().text();
  };
  EXPECT_EQ(state_after([](Rig& r) { r.inputs.addPerson(person("nowhere", 10.0, 1, 0, 0), 10.0); }),
            "waiting: no transform nowhere -> map");
  // tf never catches up: given up after transform_wait with the reason its last try gave.
  EXPECT_EQ(state_after([](Rig& r) { r.inputs.addPerson(person("camera", 10.2, 1, 0, 0), 10.2); }),
            "waiting: transform camera -> map stale");
  EXPECT_EQ(state_after([](Rig& r) {
              r.robot(10.5);
              r.inputs.addPerson(person("odom", 9.0, 1, 0, 0), 10.0);  // before tf's oldest sample
            }),
            "waiting: person pose stale");
  EXPECT_EQ(state_after([](Rig& r) { r.inputs.addPerson(person("camera", 10.0, NAN, 0, 0), 10.0); }),
            "waiting: person pose not finite");
  EXPECT_EQ(state_after([](Rig& r) { r.inputs.addPerson(person("camera", 0.0, 1, 0, 0), 10.0); }),
            "waiting: person pose without a stamp");
  EXPECT_EQ(state_after([](Rig& r) { r.inputs.addPerson(person("", 10.0, 1, 0, 0), 10.0); }),
            "waiting: person pose without a frame_id");
  // The robot's chain stops: its newest time ages past robot_pose_timeout.
  Rig stale;
  stale.robot(10.0);
  stale.inputs.addPerson(person("map", 10.3, 0.5, 0, 0), 10.3);
  stale.inputs.addPerson(person("map", 10.4, 0.5, 0, 0), 10.4);
  stale.tick(10.6);
  EXPECT_EQ(stale.core.state().text(), "waiting: odometry stale (1 in view)");
  EXPECT_FALSE(stale.request);
}

TEST(TfInputs, ATargetPointInAnotherFrameIsMapped) {
  Rig r;
  r.robot(10.0);
  // Two people in the map frame: 1 m from the robot, and 3 m to its left (its own y axis).
  const double c = std::cos(kRobotYaw), s = std::sin(kRobotYaw);
  PersonMessage people;
  people.frame = "map";
  people.array = true;
  people.stamp_ns = 10'000'000'000;
  people.poses = {{robotX() - 1.0, robotY(), 0, 0, 0, 0, 0},
                  {robotX() - 3.0 * s, robotY() + 3.0 * c, 0, 0, 0, 0, 0}};
  r.inputs.addPerson(people, 10.0);
  r.tick(10.0);
  // rviz's Publish Point clicked in base_link at (0, 3): the second person's track.
  const auto res = r.inputs.selectTargetNear("base_link", 0.0, 3.0, 0.0, 10.1);
  ASSERT_EQ(res.status, InputStatus::Accepted) << res.why;
  EXPECT_NE(res.why.find("p2"), std::string::npos) << res.why;
  EXPECT_EQ(r.inputs.selectTargetNear("nowhere", 0, 0, 0, 10.1).status, InputStatus::Refused);
}

}  // namespace
