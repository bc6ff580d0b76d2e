#include "followahead/reward.hpp"

#include <algorithm>
#include <cmath>

namespace followahead {

double distanceReward(double distance) {
  if (distance > 0.5 && distance < 1.0) {
    return -(1.0 - distance);
  }
  if (distance >= 1.0 && distance <= 2.0) {
    return 0.0;
  }
  if (distance > 2.0 && distance < 5.0) {
    return -0.25 * (distance - 1.0);
  }
  return -1.0;
}

double angleReward(double alpha_deg) { return (45.0 - alpha_deg) / 45.0; }

double aheadAngleDeg(const Pose2D& robot, const Pose2D& person) {
  const double dx = robot.x - person.x;
  const double dy = robot.y - person.y;
  if (dx == 0.0 && dy == 0.0) {
    return 0.0;
  }
  // The wrap is the point: 170 deg and -170 deg headings are 20 deg apart, not 340.
  return std::abs(radToDeg(wrapAngle(std::atan2(dy, dx) - person.theta)));
}

RewardTerms followAheadRewardTerms(const Pose2D& robot, const Pose2D& person) {
  RewardTerms terms;
  terms.distance = std::hypot(robot.x - person.x, robot.y - person.y);
  terms.alpha_deg = aheadAngleDeg(robot, person);
  terms.r_distance = distanceReward(terms.distance);
  terms.r_angle = angleReward(terms.alpha_deg);
  terms.total = std::max(terms.r_distance + terms.r_angle, -1.0);
  return terms;
}

double followAheadReward(const Pose2D& robot, const Pose2D& person) {
  return followAheadRewardTerms(robot, person).total;
}

}  // namespace followahead
