#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "followahead/occupancy_grid.hpp"
#include "followahead/sim/simulator.hpp"
#include "followahead/world.hpp"

namespace followahead::sim {

struct FigureOptions {
  double pixels_per_metre = 50.0;
  double margin = 1.0;            ///< m around the trajectories
  int max_side = 900;             ///< px; the scale shrinks so the plot fits
  std::vector<double> arrows_at;  ///< s; green pose arrows of robot and person at these times
  std::string title;
  int robot_every = 2;  ///< draw every n-th 20 Hz robot sample (points); 0 = plan steps only
};

/// Colour of time fraction f in [0, 1] on the paper's rainbow: purple (f = 0) to red (f = 1). BGR.
cv::Scalar rainbow(double f);

/// Draws one run in the paper's style: the map (free white, obstacles black, unknown grey), the person's path
/// as a rainbow line, the robot's positions as rainbow points, green arrows at `arrows_at`, a time colour
/// bar, a metre scale and the title. `world` may be free space (a white field with a 1 m grid).
cv::Mat drawRun(const RunResult& run, const World& world, const FigureOptions& options);

/// The grid (or `area` of it) with a 1 m grid, labelled in metres every 5 m (every metre from 30 px/m): for
/// choosing scenario waypoints.
cv::Mat drawMap(const OccupancyGrid& grid, double pixels_per_metre = 20.0, const WorldBounds* area = nullptr);

/// Puts images side by side (same height, padded white).
cv::Mat sideBySide(const std::vector<cv::Mat>& images);

/// Writes a PNG; throws std::runtime_error on failure.
void writePng(const cv::Mat& image, const std::filesystem::path& path);

}  // namespace followahead::sim
