#pragma once

#include <vector>

#include <Eigen/Core>

#include "followahead/pose.hpp"

namespace followahead {

/// Axis-aligned bounds of the known world, map frame, metres.
struct WorldBounds {
  double min_x = 0.0, min_y = 0.0, max_x = 0.0, max_y = 0.0;
};

/// Heights used for line of sight; ignored by 2D worlds.
struct SightConfig {
  double sensor_height = 1.0;  ///< metres above the floor of the robot's camera
  double person_height = 1.2;  ///< metres above the floor of the person's torso (the target of the ray)
  double person_radius =
      0.3;  ///< metres; obstacles this close to the person belong to the person, not an occluder
};

/// What the planner asks of a world. Implementations are immutable after construction, so every const
/// member is safe to call from many threads at once.
class World {
 public:
  virtual ~World() = default;

  /// Distance in metres from (x, y) to the nearest obstacle the robot body can hit; 0 on an obstacle and
  /// outside the map. Free space returns +infinity.
  virtual double clearance(double x, double y) const = 0;

  /// The true distance in metres from (x, y) to the nearest obstacle when it is below `limit`, else any value
  /// >= `limit` (so a caller asks only as far as it needs); 0 on an obstacle and outside the map. Slower than
  /// `clearance`: it is for the decisions where the lower bound's error would matter (is the robot
  /// touching?). The default answers `clearance`, exact for worlds whose clearance is exact.
  virtual double exactClearance(double x, double y, double limit) const {
    (void)limit;
    return clearance(x, y);
  }

  /// Sampling step (metres) that `segmentClear` uses: half a cell, so no wall one cell thick is skipped.
  virtual double checkStep() const = 0;

  /// `clearance` never exceeds the true distance to the nearest obstacle and falls short of it by at most
  /// this many metres. So along a move that keeps its true distance, `clearance` may still dip by this much.
  virtual double clearanceError() const = 0;

  /// True when the person at `person` is visible from the robot's sensor at `robot`.
  virtual bool lineOfSight(const Pose2D& robot, const Pose2D& person, const SightConfig& sight) const = 0;

  virtual WorldBounds bounds() const = 0;

  /// True when nothing anywhere can block a move or a line of sight (the planner then skips its checks).
  virtual bool obstacleFree() const { return false; }

  /// True when a disc of `radius` at every point of the segment a -> b keeps off obstacles (and in the map).
  bool segmentClear(const Eigen::Vector2d& a, const Eigen::Vector2d& b, double radius) const;

  /// The planner's check of one robot move. Clear when a disc of `radius` (the robot plus its safety margin)
  /// keeps off obstacles along a -> b. Or, when a lies within clearanceError() of that margin or inside it:
  /// when the move ends farther from obstacles than it starts and a disc of
  /// max(min_radius, min(radius, clearance(a)) - clearanceError()) keeps off along it. That second case lets
  /// a robot that has drifted into its margin (or onto its edge) move out again: measured on a grid, even a
  /// move straight away from a wall can dip a few centimetres, and without it every move would be refused.
  bool moveClear(const Eigen::Vector2d& a, const Eigen::Vector2d& b, double radius, double min_radius) const;

  /// True when a disc of `radius` at (x, y) keeps off obstacles. Clearance 0 (on an obstacle, outside the
  /// map) is never clear, even for radius 0.
  bool poseClear(double x, double y, double radius) const {
    const double c = clearance(x, y);
    return c > 0.0 && c >= radius;
  }
};

/// No obstacles at all: the obstacle-free setting of the paper's training and Table II.
class FreeSpace final : public World {
 public:
  double clearance(double x, double y) const override;
  double checkStep() const override { return 1e9; }
  double clearanceError() const override { return 0.0; }
  bool lineOfSight(const Pose2D&, const Pose2D&, const SightConfig&) const override { return true; }
  WorldBounds bounds() const override;
  bool obstacleFree() const override { return true; }
};

/// A person other than the followed one, as the robot's sensors see them now (map frame, metres).
struct PersonDisc {
  double x = 0.0;
  double y = 0.0;
  double radius = 0.25;
  double vx = 0.0;  ///< m/s; Lead moves the person along it (PlanRequest::people), PeopleWorld ignores it
  double vy = 0.0;
};

/// True when the segment robot -> person passes through one of `people`'s discs, each at its position plus
/// `t` seconds of its velocity, outside the last sight.person_radius of the segment (the person's own body).
bool bodiesBlock(const std::vector<PersonDisc>& people, double t, const Pose2D& robot, const Pose2D& person,
                 const SightConfig& sight);

/// A world with people standing in it: `base` plus a disc per person, where they are now (as a costmap's
/// obstacle layer marks them; their motion is not predicted). The discs block moves like walls and block the
/// line of sight like a standing body, except within sight.person_radius of the followed person's centre
/// (their own body, or someone walking at their shoulder). Holds references: `base` and `people` must outlive
/// it. Cost: every clearance() adds a pass over the discs, so callers keep only the people that can matter.
class PeopleWorld final : public World {
 public:
  PeopleWorld(const World& base, const std::vector<PersonDisc>& people) : base_(base), people_(people) {}
  PeopleWorld(World&&, const std::vector<PersonDisc>&) = delete;  // it would outlive them
  PeopleWorld(const World&, std::vector<PersonDisc>&&) = delete;

  double clearance(double x, double y) const override;
  double exactClearance(double x, double y, double limit) const override;
  /// The base's step, at most 0.05 m: in free space the base has no step at all, and a disc must hold a
  /// sample.
  double checkStep() const override;
  double clearanceError() const override { return base_.clearanceError(); }
  bool lineOfSight(const Pose2D& robot, const Pose2D& person, const SightConfig& sight) const override;
  WorldBounds bounds() const override { return base_.bounds(); }
  bool obstacleFree() const override { return people_.empty() && base_.obstacleFree(); }

  /// Distance from (x, y) to the nearest disc's edge (negative inside one); +infinity without people.
  double toPeople(double x, double y) const;
  /// True when the segment robot -> person passes through a disc, outside the last sight.person_radius of it.
  bool peopleBlock(const Pose2D& robot, const Pose2D& person, const SightConfig& sight) const;

 private:
  const World& base_;
  const std::vector<PersonDisc>& people_;
};

}  // namespace followahead
