#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

#include <Eigen/Core>

#include "followahead/pose.hpp"
#include "followahead/sim/unicycle.hpp"
#include "followahead/world.hpp"

namespace followahead::sim {

/// A model of the robot's own navigation stack (move_base or nav2 with a global planner and a path follower),
/// which is what drives a goal from the planner on a real robot: the bridge hands the goal over and the stack
/// plans a path to it over its costmap and follows it.
struct NavStackConfig {
  double inflation =
      0.15;  ///< m beyond the robot radius that the global planner keeps off (costmap inflation)
  /// Extra cost per metre of path through a cell inside the inflation that is not in contact: such cells are
  /// passable only at this price, so a robot left inside the inflation is planned out of it and a doorway
  /// narrower than radius + inflation on both sides is crossed only when there is no other way.
  double inflated_cost = 20.0;
  double cost_range = 0.5;   ///< m beyond the inflation over which a cell's cost falls to 1 (stays central)
  double cost_weight = 2.0;  ///< extra cost per metre of path at the inflation's edge, falling linearly to 0
  double resolution = 0.1;   ///< m, the global planner's grid
  double goal_search =
      1.0;  ///< m: a goal the global planner cannot stand on moves to the nearest cell within this
  int max_expansions =
      300000;  ///< the global planner gives up after this many cells (the goal is unreachable)
  // The follower: nav2's Regulated Pure Pursuit with its defaults where they apply.
  double max_speed = 0.65;      ///< m/s
  double max_turn_rate = 2.0;   ///< rad/s
  double accel = 1.0;           ///< m/s^2, speeding up and braking
  double turn_accel = 3.2;      ///< rad/s^2
  double lookahead_time = 1.5;  ///< s: the lookahead distance is the speed times this ...
  double min_lookahead = 0.3;   ///< m ... clamped to [min_lookahead, max_lookahead]
  double max_lookahead = 0.9;
  double regulated_min_radius = 0.9;  ///< m: on tighter curves the speed scales down with the radius
  /// m: closer to the goal than this the speed scales down (RPP's approach scaling; nav2's default is 0.6 m).
  /// Off by default: the stack then slows only to stop at the goal within its braking limit, as DWB and MPPI
  /// do, so that a goal handed over every 0.5 s close ahead of the robot does not make it crawl.
  double approach_distance = 0.0;
  double approach_min_speed = 0.05;  ///< m/s, the approach scaling's floor
  double xy_goal_tolerance = 0.15;
  double yaw_goal_tolerance = 0.25;  ///< rad
  double rotate_to_heading = 0.785;  ///< rad: heading error to the path above which it turns on the spot
  double rotate_speed = 1.8;         ///< rad/s when turning on the spot
  /// s: the follower projects its command this far ahead and does not drive on where the footprint would
  /// touch (RPP's collision check, max_allowed_time_to_collision_up_to_carrot); it may still turn.
  double collision_time = 1.0;
  /// The costmap sees the person, as a laser's obstacle layer does: the global planner keeps the footprint
  /// + inflation off them, replans every `replan_period` while they are seen (nav2's default behaviour tree
  /// replans at 1 Hz), and the collision check stops short of them. Off in the suite (`fa-sim closed-loop
  /// --nav-sees-person` is the what-if).
  bool sees_person = false;
  double replan_period = 1.0;  ///< s
  void validate() const;       ///< throws std::invalid_argument naming the field
};

/// A person the costmap sees: a disc at `at` (map frame).
struct PersonObstacle {
  Eigen::Vector2d at = Eigen::Vector2d::Zero();
  double radius = 0.25;
};

/// The global planner's costmap, built once per world and robot radius (a few hundred ms on the largest
/// bundled map); immutable and shareable between runs. Keeps a pointer to `world`, which must outlive it.
class NavCostmap {
 public:
  NavCostmap(const World& world, double robot_radius, const NavStackConfig& config);

  bool bounded() const { return width_ > 0; }  ///< false for obstacle-free worlds: paths are straight lines
  double robotRadius() const { return robot_radius_; }
  const NavStackConfig& config() const { return config_; }

  /// Cost per metre of cell (cx, cy): 1 in open space, more near obstacles, < 0 impassable (contact).
  float cost(int cx, int cy) const {
    return cost_[static_cast<std::size_t>(cy) * width_ + static_cast<std::size_t>(cx)];
  }
  /// True for cells the robot may stand on at the end of a path (outside the inflation).
  bool standable(int cx, int cy) const;
  /// True when the footprint at (x, y) keeps 2 cm off obstacles (the world's exact clearance).
  bool footprintClear(double x, double y) const;
  bool inside(int cx, int cy) const { return cx >= 0 && cy >= 0 && cx < width_ && cy < height_; }
  Eigen::Vector2i cellOf(double x, double y) const;
  Eigen::Vector2d centre(int cx, int cy) const;
  int width() const { return width_; }
  int height() const { return height_; }

  /// Shortest path (map frame) from `from` to `goal` over the costmap (A*, 8-connected); `goal` moved to the
  /// nearest standable cell within goal_search if it is not standable itself. Empty when there is none. With
  /// `person`, cells where the footprint would touch them are impassable and their inflation costs as the
  /// map's does (in free space: a waypoint beside them where the straight line would pass too close).
  std::vector<Eigen::Vector2d> plan(const Eigen::Vector2d& from, const Eigen::Vector2d& goal,
                                    const PersonObstacle* person = nullptr) const;

 private:
  NavStackConfig config_;
  const World* world_;
  double robot_radius_ = 0.0;
  double min_x_ = 0.0, min_y_ = 0.0;
  int width_ = 0, height_ = 0;
  std::vector<float> cost_;
  std::vector<std::uint8_t> standable_;
};

/// The local side of the stack: follows the global path with pure pursuit under speed, turn-rate and
/// acceleration limits, slows to stop at the goal, turns on the spot when the path leads behind, and turns to
/// the goal's heading once there. A new goal replans the path from the robot's pose. No goal: it brakes to a
/// stop.
class NavStack {
 public:
  explicit NavStack(std::shared_ptr<const NavCostmap> costmap);

  /// Plans to `goal` from `robot`; false (and no goal: the robot stops) when the goal is unreachable.
  bool setGoal(const Pose2D& robot, const Pose2D& goal);
  void cancel();
  bool active() const { return active_; }
  const std::vector<Eigen::Vector2d>& path() const { return path_; }
  const Pose2D& goal() const { return goal_; }

  /// The command for the next `dt` seconds, from the current one within the acceleration limits.
  UnicycleCommand command(const Pose2D& robot, const UnicycleCommand& current, double dt);

  /// Where the person is now (NavStackConfig::sees_person; ignored without it).
  void seePerson(const PersonObstacle& person);
  /// Where everyone else is now (NavStackConfig::sees_person; ignored without it). The stack stops short of
  /// them as it does of the person; its global path is not planned round them (they walk on).
  void seeOthers(const std::vector<PersonObstacle>& others);

 private:
  std::shared_ptr<const NavCostmap> costmap_;
  std::vector<Eigen::Vector2d> path_;
  std::size_t progress_ = 0;  ///< index of the path point nearest the robot, never decreasing
  Pose2D goal_;
  Pose2D requested_;  ///< the goal as handed over (goal_ is where the path ends)
  bool active_ = false;
  bool at_goal_ = false;
  std::optional<PersonObstacle> person_;
  std::vector<PersonObstacle> others_;
  double since_plan_ = 0.0;  ///< s since the path was planned
};

}  // namespace followahead::sim
