#include "followahead/pose.hpp"

namespace followahead {

double wrapAngle(double angle) {
  constexpr double kPi = std::numbers::pi;
  if (angle > -kPi && angle <= kPi) {
    return angle;
  }
  // std::remainder is exact and lands in [-pi, pi]; only -pi itself needs moving to the closed end.
  double r = std::remainder(angle, 2.0 * kPi);
  if (r <= -kPi) {
    r += 2.0 * kPi;
  }
  return r;
}

Pose2D applyStep(const Pose2D& pose, double turn, double step_length) {
  const double theta = wrapAngle(pose.theta + turn);
  return {pose.x + step_length * std::cos(theta), pose.y + step_length * std::sin(theta), theta};
}

Pose2D relativePose(const Pose2D& robot, const Pose2D& person) {
  const double dx = person.x - robot.x;
  const double dy = person.y - robot.y;
  const double c = std::cos(robot.theta);
  const double s = std::sin(robot.theta);
  return {c * dx + s * dy, -s * dx + c * dy, wrapAngle(person.theta - robot.theta)};
}

}  // namespace followahead
