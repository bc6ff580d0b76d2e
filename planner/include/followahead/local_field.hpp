#pragma once

#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "followahead/world.hpp"

namespace followahead {

/// Shortest paths from one point over a window of a World, on a grid of its own: the path a navigation
/// stack's global planner would take to a goal, and how long it is. Cells closer than `body_radius` to an
/// obstacle are impassable; cells inside `body_radius + margin` cost `inside_margin_cost` times more per
/// metre, so that a robot left inside its margin is planned out of it and no path runs along a wall when
/// there is room. The start cell is always passable. Buffers are kept between compute() calls (no allocation
/// once grown); one LocalField serves one thread at a time.
class LocalField {
 public:
  struct Config {
    double resolution = 0.15;         ///< m per cell
    double body_radius = 0.3;         ///< m; closer is contact
    double margin = 0.0;              ///< m beyond the body where paths cost more
    double inside_margin_cost = 4.0;  ///< cost per metre inside the margin
    int max_cells = 160 * 160;        ///< the window is shrunk round `from` to at most this many cells
    /// A round obstacle that is not on the map (a person the robot's costmap sees): the distance to it,
    /// less disc_radius, counts as clearance where it is the smaller. disc_radius 0: none.
    Eigen::Vector2d disc_centre{0.0, 0.0};
    double disc_radius = 0.0;
    /// Cost per metre inside the margin round the disc (0: inside_margin_cost): a costmap's inflation round a
    /// person, crossed only when there is no other way. Where the margins of the disc and of the map overlap
    /// the dearer applies, as a costmap takes the largest inflation of any obstacle.
    double disc_margin_cost = 0.0;
  };

  /// Dijkstra (8-connected, no corner cutting) from `from` over `window` (map frame) of `world`.
  void compute(const World& world, const Eigen::Vector2d& from, const WorldBounds& window,
               const Config& config);

  /// True when (x, y) lies in the window and a path reaches its cell.
  bool reachable(double x, double y) const;
  /// Length in metres of the path to (x, y) (cell centres, plus the last step to the point); +inf when not
  /// reachable.
  double length(double x, double y) const;
  /// The path from `from` to (x, y): cell centres from the start to the point's cell, then the point itself.
  /// Empty when not reachable.
  void path(double x, double y, std::vector<Eigen::Vector2d>& out) const;

  int cells() const { return width_ * height_; }
  /// Path length to cell `i` (row-major over the window), +inf when not reached.
  double cellLength(int i) const { return length_[static_cast<std::size_t>(i)]; }
  Eigen::Vector2d cellCentre(int i) const {
    return {min_x_ + (i % width_ + 0.5) * config_.resolution,
            min_y_ + (i / width_ + 0.5) * config_.resolution};
  }

 private:
  int index(double x, double y) const;

  Config config_;
  Eigen::Vector2d from_{0.0, 0.0};
  double min_x_ = 0.0, min_y_ = 0.0;
  int width_ = 0, height_ = 0;
  std::vector<float> cost_;    ///< per metre through the cell; < 0: impassable
  std::vector<float> dist_;    ///< path cost from the start
  std::vector<float> length_;  ///< path length from the start
  std::vector<std::int32_t> parent_;
  std::vector<std::pair<float, std::int32_t>> heap_;
};

}  // namespace followahead
