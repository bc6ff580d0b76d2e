#include "followahead/world.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace followahead {

bool World::segmentClear(const Eigen::Vector2d& a, const Eigen::Vector2d& b, double radius) const {
  if (!a.allFinite() || !b.allFinite()) {
    return false;
  }
  const Eigen::Vector2d d = b - a;
  const double length = d.norm();
  const double step = checkStep();
  // Samples at both ends and at most `step` apart in between. A grid's step is half a cell, so a wall one
  // cell thick (whose clearance is 0 on it and on its neighbours) always holds a sample. The loop leaves
  // early at the first blocked sample, so a long segment that leaves the map costs at most map-size / step
  // samples.
  const double intervals = std::ceil(length / step);
  const long n = intervals > 1.0 ? static_cast<long>(intervals) : 1;
  for (long i = 0; i <= n; ++i) {
    const Eigen::Vector2d p = a + d * (static_cast<double>(i) / static_cast<double>(n));
    if (!poseClear(p.x(), p.y(), radius)) {
      return false;
    }
  }
  return true;
}

bool World::moveClear(const Eigen::Vector2d& a, const Eigen::Vector2d& b, double radius,
                      double min_radius) const {
  if (segmentClear(a, b, radius)) {
    return true;
  }
  const double start = clearance(a.x(), a.y());
  const double error = clearanceError();
  if (!(start < radius + error) || !(clearance(b.x(), b.y()) > start)) {
    return false;
  }
  return segmentClear(a, b, std::max(min_radius, std::min(radius, start) - error));
}

double FreeSpace::clearance(double, double) const { return std::numeric_limits<double>::infinity(); }

double PeopleWorld::toPeople(double x, double y) const {
  double best = std::numeric_limits<double>::infinity();
  for (const PersonDisc& p : people_) {
    const double dx = x - p.x, dy = y - p.y, d2 = dx * dx + dy * dy;
    // The square root only for a disc that may be nearer than the best so far.
    const double reach = best + p.radius;
    if (d2 < reach * reach) best = std::min(best, std::sqrt(d2) - p.radius);
  }
  return best;
}

double PeopleWorld::clearance(double x, double y) const {
  const double c = base_.clearance(x, y);
  if (!(c > 0.0)) return c;
  return std::max(0.0, std::min(c, toPeople(x, y)));
}

double PeopleWorld::exactClearance(double x, double y, double limit) const {
  const double people = std::max(0.0, toPeople(x, y));
  const double c = base_.exactClearance(x, y, std::min(limit, people));
  return std::min(c, people);
}

double PeopleWorld::checkStep() const { return std::min(base_.checkStep(), 0.05); }

bool PeopleWorld::peopleBlock(const Pose2D& robot, const Pose2D& person, const SightConfig& sight) const {
  return bodiesBlock(people_, 0.0, robot, person, sight);
}

bool bodiesBlock(const std::vector<PersonDisc>& people, double t, const Pose2D& robot, const Pose2D& person,
                 const SightConfig& sight) {
  const Eigen::Vector2d a(robot.x, robot.y), b(person.x, person.y);
  const Eigen::Vector2d ab = b - a;
  const double length = ab.norm();
  const double own = std::max(0.0, sight.person_radius);
  if (!(length > own)) return false;  // the robot is at the person's body: nothing between
  // The ray up to where the person's own body begins.
  const Eigen::Vector2d end = a + ab * ((length - own) / length);
  const Eigen::Vector2d d = end - a;
  const double ll = d.squaredNorm();
  for (const PersonDisc& p : people) {
    const Eigen::Vector2d c(p.x + t * p.vx, p.y + t * p.vy);
    const double f = std::clamp((c - a).dot(d) / ll, 0.0, 1.0);
    if ((a + f * d - c).squaredNorm() < p.radius * p.radius) return true;
  }
  return false;
}

bool PeopleWorld::lineOfSight(const Pose2D& robot, const Pose2D& person, const SightConfig& sight) const {
  return base_.lineOfSight(robot, person, sight) && !peopleBlock(robot, person, sight);
}

WorldBounds FreeSpace::bounds() const {
  constexpr double inf = std::numeric_limits<double>::infinity();
  return WorldBounds{-inf, -inf, inf, inf};
}

}  // namespace followahead
