#pragma once

#include <memory>

#include "followahead/occupancy_grid.hpp"
#include "followahead/world.hpp"

namespace octomap {
class OcTree;
}

namespace followahead {

struct OctoMapWorldOptions {
  double floor_z = 0.0;          ///< metres; height of the floor in the tree's frame
  double floor_clearance = 0.1;  ///< obstacles lower than floor_z + this are floor, not obstacles
  double robot_height = 1.2;     ///< obstacles higher than floor_z + this pass over the robot
  bool unknown_is_obstacle = false;
};

/// A 3D world from an OctoMap tree. Collision uses a 2D slice of the occupied voxels between floor clearance
/// and robot height (an OccupancyGrid with its clearance map); line of sight casts a 3D ray from the sensor
/// height to the person's torso with OcTree::castRay, so a low table blocks the robot but not its view.
/// Immutable and thread-safe after construction (castRay on a const tree).
class OctoMapWorld final : public World {
 public:
  OctoMapWorld(std::shared_ptr<const octomap::OcTree> tree, OctoMapWorldOptions options = {});
  ~OctoMapWorld() override;

  double clearance(double x, double y) const override;
  double exactClearance(double x, double y, double limit) const override;
  double checkStep() const override;
  double clearanceError() const override;
  bool lineOfSight(const Pose2D& robot, const Pose2D& person, const SightConfig& sight) const override;
  WorldBounds bounds() const override;

  const OccupancyGrid& slice() const { return *slice_; }
  const octomap::OcTree& tree() const { return *tree_; }
  const OctoMapWorldOptions& options() const { return options_; }
  std::size_t memoryBytes() const;

 private:
  std::shared_ptr<const octomap::OcTree> tree_;
  OctoMapWorldOptions options_;
  std::unique_ptr<OccupancyGrid> slice_;
};

}  // namespace followahead
