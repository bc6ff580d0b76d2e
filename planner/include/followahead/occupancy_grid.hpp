#pragma once

#include <cstdint>
#include <vector>

#include <opencv2/core.hpp>

#include "followahead/world.hpp"

namespace followahead {

/// Geometry of a grid, as nav_msgs/MapMetaData and map_server's YAML give it.
struct GridInfo {
  double resolution = 0.05;  ///< metres per cell
  int width = 0;             ///< cells along x
  int height = 0;            ///< cells along y
  Pose2D origin;             ///< pose of the lower-left corner of cell (0, 0) in the map frame
};

enum class CellState : std::uint8_t { Free = 0, Occupied = 1, Unknown = 2 };

struct GridOptions {
  bool unknown_is_obstacle = true;  ///< unknown cells count as obstacles for collision (not for sight)
  bool unknown_occludes = false;    ///< unknown cells block line of sight
};

/// A 2D occupancy grid with ROS semantics: cells row-major from the origin (row 0 has the smallest y),
/// classified Free / Occupied / Unknown. A clearance map (metres to the nearest blocking cell) is computed
/// once at construction with cv::distanceTransform, so collision queries are O(1). Immutable and thread-safe
/// after construction.
class OccupancyGrid final : public World {
 public:
  /// `cells` has width * height entries. Throws std::invalid_argument on a size mismatch or bad geometry.
  OccupancyGrid(GridInfo info, std::vector<CellState> cells, GridOptions options = {});

  /// From nav_msgs/OccupancyGrid values: -1 unknown, 0..100 occupancy probability in percent;
  /// > occupied_thresh*100 is occupied, < free_thresh*100 is free, the rest unknown.
  static OccupancyGrid fromOccupancyValues(GridInfo info, const std::vector<std::int8_t>& data,
                                           double occupied_thresh = 0.65, double free_thresh = 0.196,
                                           GridOptions options = {});

  const GridInfo& info() const { return info_; }
  const GridOptions& options() const { return options_; }

  /// Cell of a map-frame point (floor of the continuous cell coordinate); may be outside the grid.
  Eigen::Vector2i worldToCell(double x, double y) const;
  /// Map-frame centre of cell (cx, cy).
  Eigen::Vector2d cellCenter(int cx, int cy) const;
  bool inside(int cx, int cy) const { return cx >= 0 && cy >= 0 && cx < info_.width && cy < info_.height; }
  /// Unknown outside the grid.
  CellState cell(int cx, int cy) const;

  double clearance(double x, double y) const override;
  /// Distance to the nearest blocking cell's square (cells are squares of `resolution`), searched over the
  /// cells that can be nearer than min(limit, clearance + clearanceError()).
  double exactClearance(double x, double y, double limit) const override;
  double checkStep() const override { return 0.5 * info_.resolution; }
  /// 1.5 sqrt(2) cells: a point lies within half a diagonal of its cell's centre, and the per-cell bound
  /// subtracts a whole diagonal (see the constructor).
  double clearanceError() const override;
  bool lineOfSight(const Pose2D& robot, const Pose2D& person, const SightConfig& sight) const override;
  WorldBounds bounds() const override;

  std::size_t memoryBytes() const;
  std::size_t count(CellState state) const;

 private:
  GridInfo info_;
  GridOptions options_;
  double cos_origin_ = 1.0, sin_origin_ = 0.0;
  std::vector<CellState> cells_;
  cv::Mat clearance_;  ///< CV_32F, metres, same row order as cells_
};

}  // namespace followahead
