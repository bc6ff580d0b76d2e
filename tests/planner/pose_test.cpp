#include "followahead/pose.hpp"

#include <gtest/gtest.h>

namespace followahead {
namespace {

constexpr double kPi = std::numbers::pi;

TEST(WrapAngle, MapsIntoHalfOpenInterval) {
  EXPECT_DOUBLE_EQ(wrapAngle(0.0), 0.0);
  EXPECT_DOUBLE_EQ(wrapAngle(kPi), kPi);
  EXPECT_DOUBLE_EQ(wrapAngle(-kPi), kPi);  // -pi is outside (-pi, pi]
  EXPECT_DOUBLE_EQ(wrapAngle(3 * kPi), kPi);
  EXPECT_DOUBLE_EQ(wrapAngle(-3 * kPi / 2), kPi / 2);
  EXPECT_NEAR(wrapAngle(2 * kPi + 0.1), 0.1, 1e-15);
  EXPECT_NEAR(wrapAngle(-2 * kPi - 0.1), -0.1, 1e-15);
  EXPECT_NEAR(wrapAngle(101 * kPi + 0.25), -kPi + 0.25, 1e-12);
  for (double a = -50.0; a < 50.0; a += 0.37) {
    const double w = wrapAngle(a);
    EXPECT_GT(w, -kPi);
    EXPECT_LE(w, kPi);
    EXPECT_NEAR(std::cos(w), std::cos(a), 1e-12);
    EXPECT_NEAR(std::sin(w), std::sin(a), 1e-12);
  }
}

TEST(ApplyStep, TurnsThenMoves) {
  const Pose2D left = applyStep({1.0, 2.0, 0.0}, kPi / 4, 0.3);
  EXPECT_NEAR(left.x, 1.0 + 0.3 * std::sqrt(0.5), 1e-15);
  EXPECT_NEAR(left.y, 2.0 + 0.3 * std::sqrt(0.5), 1e-15);
  EXPECT_DOUBLE_EQ(left.theta, kPi / 4);

  const Pose2D straight = applyStep({0.0, 0.0, kPi / 2}, 0.0, 0.3);
  EXPECT_NEAR(straight.x, 0.0, 1e-15);
  EXPECT_NEAR(straight.y, 0.3, 1e-15);

  // Across +-pi the heading wraps: 170 deg + 45 deg = -145 deg.
  const Pose2D wrapped = applyStep({0.0, 0.0, degToRad(170)}, degToRad(45), 0.3);
  EXPECT_NEAR(wrapped.theta, degToRad(-145), 1e-12);
  EXPECT_NEAR(wrapped.x, 0.3 * std::cos(degToRad(215)), 1e-15);
  EXPECT_NEAR(wrapped.y, 0.3 * std::sin(degToRad(215)), 1e-15);
}

TEST(RelativePose, IsInTheRobotFrame) {
  const Pose2D ahead = relativePose({1.0, 1.0, kPi / 2}, {1.0, 3.0, kPi / 2});
  EXPECT_NEAR(ahead.x, 2.0, 1e-15);
  EXPECT_NEAR(ahead.y, 0.0, 1e-15);
  EXPECT_NEAR(ahead.theta, 0.0, 1e-15);

  const Pose2D left = relativePose({1.0, 1.0, kPi / 2}, {0.0, 1.0, kPi});
  EXPECT_NEAR(left.x, 0.0, 1e-15);
  EXPECT_NEAR(left.y, 1.0, 1e-15);
  EXPECT_NEAR(left.theta, kPi / 2, 1e-15);

  // Heading difference wraps: robot at 170 deg, person at -170 deg is 20 deg to the left.
  EXPECT_NEAR(relativePose({0, 0, degToRad(170)}, {1, 0, degToRad(-170)}).theta, degToRad(20), 1e-12);
}

TEST(RelativePose, IsRotationInvariant) {
  const Pose2D robot{0.5, -1.0, 0.3}, person{2.0, 1.0, -2.0};
  const Pose2D ref = relativePose(robot, person);
  for (double rot = -3.0; rot < 3.0; rot += 0.5) {
    const double c = std::cos(rot), s = std::sin(rot);
    const Pose2D r2{c * robot.x - s * robot.y, s * robot.x + c * robot.y, wrapAngle(robot.theta + rot)};
    const Pose2D p2{c * person.x - s * person.y, s * person.x + c * person.y, wrapAngle(person.theta + rot)};
    const Pose2D rel = relativePose(r2, p2);
    EXPECT_NEAR(rel.x, ref.x, 1e-12);
    EXPECT_NEAR(rel.y, ref.y, 1e-12);
    EXPECT_NEAR(wrapAngle(rel.theta - ref.theta), 0.0, 1e-12);
  }
}

}  // namespace
}  // namespace followahead
