#pragma once

#include <span>

#include "followahead/pose.hpp"

namespace followahead::sim {

/// The paper's robot bounds (Section IV-B): v in [0.5, 0.65] m/s while driving, |omega| <= 2 rad/s. The robot
/// may also stand (v = 0) once it has reached its goal, as a navigation stack does.
struct UnicycleLimits {
  double v_min = 0.5;             ///< m/s, the slowest driving speed
  double v_max = 0.65;            ///< m/s
  double omega_max = 2.0;         ///< rad/s
  double rate = 20.0;             ///< Hz of the control loop and of the integration
  double goal_tolerance = 0.15;   ///< m; closer than this to the path's end the robot stands
  double lookahead = 0.45;        ///< m; pure-pursuit carrot distance along the path
  double heading_gain = 3.0;      ///< omega = gain * heading error (then clamped)
  void validate() const;          ///< throws std::invalid_argument naming the field
};

struct UnicycleCommand {
  double v = 0.0;      ///< m/s, 0 or in [v_min, v_max]
  double omega = 0.0;  ///< rad/s in [-omega_max, omega_max]
};

/// Pure pursuit along `path` (robot poses, the first near the robot, the last the goal): steer towards the point
/// `lookahead` metres further along the path than the robot's projection on it; slow towards v_min when the carrot
/// is off to the side; stand once within goal_tolerance of the last pose. Stateless.
UnicycleCommand trackPath(const Pose2D& robot, std::span<const Pose2D> path, const UnicycleLimits& limits);

/// Exact unicycle motion for `dt` seconds at a constant command (arc when omega != 0).
Pose2D integrateUnicycle(const Pose2D& pose, const UnicycleCommand& cmd, double dt);

}  // namespace followahead::sim
