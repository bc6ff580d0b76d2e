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

WorldBounds FreeSpace::bounds() const {
  constexpr double inf = std::numeric_limits<double>::infinity();
  return WorldBounds{-inf, -inf, inf, inf};
}

}  // namespace followahead
