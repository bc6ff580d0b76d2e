#pragma once

#include <cstdint>
#include <vector>

#include <opencv2/core.hpp>

#include "followahead/occupancy_grid.hpp"
#include "followahead/plan.hpp"
#include "followahead/world.hpp"

namespace followahead::io {

/// Colours of the plan picture, RGB (the PNG is RGB; OpenCV draws BGR internally). Tests look for them.
struct Rgb {
  std::uint8_t r = 0, g = 0, b = 0;
};
inline constexpr Rgb kGoalColor{0, 200, 0};          ///< the goal star
inline constexpr Rgb kCollisionColor{220, 30, 30};   ///< edges into collision nodes
inline constexpr Rgb kOcclusionColor{30, 90, 230};   ///< edges into occluded nodes
inline constexpr Rgb kPredictionColor{230, 0, 200};  ///< the predicted person path
inline constexpr Rgb kRobotColor{0, 170, 200};       ///< the robot at the root

/// Maps map-frame metres to image pixels (x right, y down). For a grid the image is in the grid's own frame
/// (rotated by origin.theta); for free space it is axis-aligned. Plain data, cheap to copy.
struct PixelTransform {
  double origin_x = 0.0, origin_y = 0.0;  ///< map-frame point drawn at the image's bottom-left corner
  double cos_t = 1.0, sin_t = 0.0;        ///< rotation of the image frame in the map frame
  double pixels_per_metre = 1.0;
  int width = 0, height = 0;  ///< image size, pixels

  /// Continuous pixel coordinates (the pixel (i, j) covers [i, i+1) x [j, j+1)).
  cv::Point2d toPixel(double x, double y) const;
};

/// How renderPlanImage draws. validate() throws std::invalid_argument naming the field.
struct RenderOptions {
  int max_size = 1400;  ///< pixels of the image's longer side at most (big maps are shrunk); <= 4096
  int min_size = 700;   ///< pixels of the longer side at least (small maps are enlarged)
  double free_space_margin = 1.0;  ///< metres of white canvas around everything drawn, free space only
  bool legend = true;
  bool scale_bar = true;
  void validate() const;
};

/// The grid as an 8-bit grey PNG, one pixel per cell, top row = highest y (as map_server writes it):
/// free 254, occupied 0, unknown 205. For the viewer page, which scales it itself.
std::vector<std::uint8_t> renderGridPng(const OccupancyGrid& grid);

/// The 2D grid a world draws as: the grid itself, an OctoMap's collision slice, or null (free space, or any
/// other world).
const OccupancyGrid* drawableGrid(const World& world);

/// The transform renderPlanImage uses for this grid (grid != null) or for free space around the plan.
PixelTransform planPixelTransform(const OccupancyGrid* grid, const PlanRequest& request,
                                  const PlanResult& result, const RenderOptions& options);

/// The plan drawn as the paper's Fig. 1, as an 8-bit BGR image: the map (or a white canvas for free space),
/// tree edges (ok edges shaded by the node's mean value, collision red, occlusion blue), the person's history
/// and predicted path, the robot, the best path and the goal as a green star; a legend and a scale bar.
/// A grid image keeps the grid's aspect ratio exactly. `grid` may be null (free space). Thread-safe.
cv::Mat renderPlanImage(const OccupancyGrid* grid, const PlanRequest& request, const PlanResult& result,
                        const RenderOptions& options = {}, PixelTransform* transform_out = nullptr);

/// renderPlanImage of drawableGrid(world), PNG-encoded (RGB).
std::vector<std::uint8_t> renderPlanPng(const World& world, const PlanRequest& request,
                                        const PlanResult& result, const RenderOptions& options = {});

}  // namespace followahead::io
