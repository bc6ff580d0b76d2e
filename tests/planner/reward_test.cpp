#include "followahead/reward.hpp"

#include <gtest/gtest.h>

namespace followahead {
namespace {

// Robot at `distance` from a person at the origin with heading `heading_deg`, in direction `bearing_deg`.
Pose2D robotAt(double distance, double bearing_deg) {
  return {distance * std::cos(degToRad(bearing_deg)), distance * std::sin(degToRad(bearing_deg)), 0.0};
}

TEST(DistanceReward, FollowsEquationOne) {
  EXPECT_DOUBLE_EQ(distanceReward(0.3), -1.0);
  EXPECT_DOUBLE_EQ(distanceReward(0.5), -1.0);  // open end
  EXPECT_DOUBLE_EQ(distanceReward(0.75), -0.25);
  EXPECT_DOUBLE_EQ(distanceReward(1.0), 0.0);
  EXPECT_DOUBLE_EQ(distanceReward(1.5), 0.0);
  EXPECT_DOUBLE_EQ(distanceReward(2.0), 0.0);
  EXPECT_DOUBLE_EQ(distanceReward(3.0), -0.5);
  EXPECT_DOUBLE_EQ(distanceReward(4.5), -0.875);
  EXPECT_DOUBLE_EQ(distanceReward(5.0), -1.0);
  EXPECT_DOUBLE_EQ(distanceReward(7.0), -1.0);
}

TEST(AngleReward, IsLinearInDegrees) {
  EXPECT_DOUBLE_EQ(angleReward(0.0), 1.0);
  EXPECT_DOUBLE_EQ(angleReward(45.0), 0.0);
  EXPECT_DOUBLE_EQ(angleReward(90.0), -1.0);
  EXPECT_DOUBLE_EQ(angleReward(180.0), -3.0);
}

TEST(AheadAngle, IsWrappedIntoZeroTo180) {
  const Pose2D person{0.0, 0.0, 0.0};
  EXPECT_NEAR(aheadAngleDeg(robotAt(1.5, 0), person), 0.0, 1e-12);
  EXPECT_NEAR(aheadAngleDeg(robotAt(1.5, 30), person), 30.0, 1e-12);
  EXPECT_NEAR(aheadAngleDeg(robotAt(1.5, -30), person), 30.0, 1e-12);
  EXPECT_NEAR(aheadAngleDeg(robotAt(1.5, 180), person), 180.0, 1e-12);
  EXPECT_DOUBLE_EQ(aheadAngleDeg(person, person), 0.0);
  // Person heading 175 deg, robot in direction -175 deg (= 185 deg): 10 deg apart across the wrap.
  EXPECT_NEAR(aheadAngleDeg(robotAt(1.5, -175), {0, 0, degToRad(175)}), 10.0, 1e-9);
  EXPECT_NEAR(aheadAngleDeg(robotAt(1.5, 175), {0, 0, degToRad(-175)}), 10.0, 1e-9);
}

TEST(FollowAheadReward, ChosenConfigurations) {
  const Pose2D person{0.0, 0.0, 0.0};
  EXPECT_DOUBLE_EQ(followAheadReward(robotAt(1.5, 0), person), 1.0);
  EXPECT_NEAR(followAheadReward(robotAt(0.75, 0), person), 0.75, 1e-12);
  EXPECT_NEAR(followAheadReward(robotAt(3.0, 0), person), 0.5, 1e-12);
  EXPECT_NEAR(followAheadReward(robotAt(6.0, 0), person), 0.0, 1e-12);
  EXPECT_NEAR(followAheadReward(robotAt(1.5, 30), person), 1.0 / 3.0, 1e-12);
  EXPECT_NEAR(followAheadReward(robotAt(1.5, 90), person), -1.0, 1e-12);
  EXPECT_DOUBLE_EQ(followAheadReward(robotAt(1.5, 180), person), -1.0);  // clamped from -3
  EXPECT_DOUBLE_EQ(followAheadReward(robotAt(0.2, 180), person), -1.0);  // clamped from -4
}

TEST(FollowAheadReward, AcrossPlusMinus180) {
  // The authors' code scores these -1; wrapped, alpha is 10 deg.
  const Pose2D person{0.0, 0.0, degToRad(175)};
  EXPECT_NEAR(followAheadReward(robotAt(1.5, -175), person), 35.0 / 45.0, 1e-9);
  // 2.55 m out: r_d = -0.25 * 1.55 = -0.3875, total 0.3903 (the README's +0.39).
  EXPECT_NEAR(followAheadReward(robotAt(2.55, -175), person), 35.0 / 45.0 - 0.3875, 1e-9);
  const RewardTerms t = followAheadRewardTerms(robotAt(2.55, -175), person);
  EXPECT_NEAR(t.distance, 2.55, 1e-12);
  EXPECT_NEAR(t.alpha_deg, 10.0, 1e-9);
  EXPECT_NEAR(t.r_distance, -0.3875, 1e-12);
  EXPECT_NEAR(t.r_angle, 35.0 / 45.0, 1e-9);
  // The robot's own heading does not enter eq. 1.
  Pose2D turned = robotAt(1.5, -175);
  turned.theta = 2.0;
  EXPECT_NEAR(followAheadReward(turned, person), 35.0 / 45.0, 1e-9);
}

}  // namespace
}  // namespace followahead
