#include "followahead/octomap_world.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include <octomap/OcTree.h>

namespace followahead {
namespace {

// Builds the collision slice: a cell is Occupied when an occupied leaf overlaps the band
// [floor_z + floor_clearance, floor_z + robot_height] above it, Free when any other known leaf reaches down
// to the band or below it (free air at robot height, or the floor itself), Unknown otherwise. Knowledge only
// above the band (a ceiling) says nothing about obstacles at robot height, so it does not make a cell Free.
// Grid resolution = tree resolution, aligned with the voxel grid, covering the x-y extent of all leaves.
std::unique_ptr<OccupancyGrid> buildSlice(const octomap::OcTree& tree, const OctoMapWorldOptions& o) {
  const double res = tree.getResolution();
  const double band_lo = o.floor_z + o.floor_clearance;
  const double band_hi = o.floor_z + o.robot_height;

  double min_x = std::numeric_limits<double>::infinity();
  double min_y = min_x;
  double max_x = -min_x;
  double max_y = -min_x;
  for (auto it = tree.begin_leafs(), end = tree.end_leafs(); it != end; ++it) {
    const double half = 0.5 * it.getSize();
    min_x = std::min(min_x, it.getX() - half);
    min_y = std::min(min_y, it.getY() - half);
    max_x = std::max(max_x, it.getX() + half);
    max_y = std::max(max_y, it.getY() + half);
  }
  if (!(min_x < max_x && min_y < max_y)) {
    throw std::invalid_argument("OctoMapWorld: the tree has no leaves");
  }
  // Leaf boundaries lie on multiples of the resolution; round to whole cells against floating error.
  const double ox = std::round(min_x / res) * res;
  const double oy = std::round(min_y / res) * res;
  GridInfo info;
  info.resolution = res;
  info.width = static_cast<int>(std::lround((max_x - ox) / res));
  info.height = static_cast<int>(std::lround((max_y - oy) / res));
  info.origin = Pose2D{ox, oy, 0.0};
  // At most 2^24 cells (4096 x 4096: 16 MB of cells + 64 MB of clearance, 205 m square at 5 cm). A leaf near
  // the root of a crafted 90-byte .bt covers kilometres: at the former 2^30 such an upload cost 5 GB, and at
  // 2^26 still over 10 s of slice and distance transform (both found by fuzzing).
  if (static_cast<long long>(info.width) * info.height > (1LL << 24)) {
    throw std::invalid_argument("OctoMapWorld: the tree's x-y extent is too large for a collision slice");
  }

  std::vector<CellState> cells(static_cast<std::size_t>(info.width) * static_cast<std::size_t>(info.height),
                               CellState::Unknown);
  for (auto it = tree.begin_leafs(), end = tree.end_leafs(); it != end; ++it) {
    const double size = it.getSize();
    const double z_lo = it.getZ() - 0.5 * size;
    const double z_hi = it.getZ() + 0.5 * size;
    if (z_lo >= band_hi) {
      continue;  // entirely above the robot
    }
    const bool occupied = tree.isNodeOccupied(*it) && z_hi > band_lo;
    const CellState mark = occupied ? CellState::Occupied : CellState::Free;
    // A leaf of depth < 16 covers n x n cells; index them by their centres, which sit mid-cell.
    const int n = std::max(1, static_cast<int>(std::lround(size / res)));
    const int cx0 = static_cast<int>(std::floor((it.getX() - 0.5 * size + 0.5 * res - ox) / res));
    const int cy0 = static_cast<int>(std::floor((it.getY() - 0.5 * size + 0.5 * res - oy) / res));
    for (int j = std::max(0, cy0); j < std::min(info.height, cy0 + n); ++j) {
      CellState* row = cells.data() + static_cast<std::size_t>(j) * static_cast<std::size_t>(info.width);
      for (int i = std::max(0, cx0); i < std::min(info.width, cx0 + n); ++i) {
        if (mark == CellState::Occupied || row[i] == CellState::Unknown) {
          row[i] = mark;
        }
      }
    }
  }
  GridOptions grid_options;
  grid_options.unknown_is_obstacle = o.unknown_is_obstacle;
  grid_options.unknown_occludes = false;  // sight uses the 3D tree, never the slice
  return std::make_unique<OccupancyGrid>(info, std::move(cells), grid_options);
}

}  // namespace

OctoMapWorld::OctoMapWorld(std::shared_ptr<const octomap::OcTree> tree, OctoMapWorldOptions options)
    : tree_(std::move(tree)), options_(options) {
  if (!tree_) {
    throw std::invalid_argument("OctoMapWorld: null tree");
  }
  if (!(std::isfinite(options_.floor_z) && std::isfinite(options_.floor_clearance) &&
        std::isfinite(options_.robot_height) && options_.floor_clearance >= 0.0 &&
        options_.robot_height > options_.floor_clearance)) {
    throw std::invalid_argument("OctoMapWorld: need finite options with 0 <= floor_clearance < robot_height");
  }
  slice_ = buildSlice(*tree_, options_);
}

OctoMapWorld::~OctoMapWorld() = default;

double OctoMapWorld::clearance(double x, double y) const { return slice_->clearance(x, y); }

double OctoMapWorld::checkStep() const { return slice_->checkStep(); }

double OctoMapWorld::clearanceError() const { return slice_->clearanceError(); }

bool OctoMapWorld::lineOfSight(const Pose2D& robot, const Pose2D& person, const SightConfig& sight) const {
  // A person off the mapped area is not visible, as in the 2D grid.
  const WorldBounds b = slice_->bounds();
  if (!(person.x >= b.min_x && person.x < b.max_x && person.y >= b.min_y && person.y < b.max_y) ||
      !std::isfinite(robot.x) || !std::isfinite(robot.y)) {
    return false;
  }
  const octomap::point3d from(static_cast<float>(robot.x), static_cast<float>(robot.y),
                              static_cast<float>(options_.floor_z + sight.sensor_height));
  const octomap::point3d to(static_cast<float>(person.x), static_cast<float>(person.y),
                            static_cast<float>(options_.floor_z + sight.person_height));
  const octomap::point3d direction = to - from;  // castRay wants a direction, not the target point
  const double range = direction.norm();
  if (range < 1e-9) {
    return true;
  }
  octomap::point3d hit;
  // Unknown voxels do not occlude (ignoreUnknownCells); the ray stops at the person.
  if (!tree_->castRay(from, direction, hit, /*ignoreUnknownCells=*/true, range)) {
    return true;
  }
  // A hit voxel (its centre) within person_radius of the person, measured on the floor plane, is the person.
  const double hx = hit.x() - person.x;
  const double hy = hit.y() - person.y;
  return std::hypot(hx, hy) <= sight.person_radius;
}

double OctoMapWorld::exactClearance(double x, double y, double limit) const {
  return slice_->exactClearance(x, y, limit);
}

WorldBounds OctoMapWorld::bounds() const { return slice_->bounds(); }

std::size_t OctoMapWorld::memoryBytes() const {
  return sizeof(*this) + tree_->memoryUsage() + slice_->memoryBytes();
}

}  // namespace followahead
