#include "map_spot.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>

#include "followahead/io/map_io.hpp"

namespace fa_test {

Spot spotNearAWall(const std::string& map_yaml) {
  const auto grid = followahead::io::loadMapServerMap(map_yaml);
  for (double y = -2.0; y <= 2.0; y += 0.25) {
    for (double x = -2.0; x <= 2.0; x += 0.25) {
      for (int h = 0; h < 8; ++h) {
        const double th = h * std::numbers::pi / 4;
        const double c = std::cos(th), s = std::sin(th);
        if (grid.clearance(x, y) < 0.4 || grid.clearance(x - 1.2 * c, y - 1.2 * s) < 0.35) continue;
        if (grid.clearance(x - 0.6 * c, y - 0.6 * s) < 0.35) continue;
        bool wall = false;
        for (double d = 0.9; d <= 1.8; d += 0.1) wall = wall || grid.clearance(x + d * c, y + d * s) < 0.2;
        if (wall) return {x, y, th};
      }
    }
  }
  throw std::runtime_error("no spot near a wall in " + map_yaml);
}

double clearanceAt(const std::string& map_yaml, double x, double y) {
  return followahead::io::loadMapServerMap(map_yaml).clearance(x, y);
}

}  // namespace fa_test
