#pragma once

#include <span>

#include "followahead/pose.hpp"

namespace followahead::sim {

/// The paper's robot bounds (Section IV-B): v in [0.5, 0.65] m/s while driving, |omega| <= 2 rad/s. The robot
/// may also stand (v = 0) once it has reached its goal, as a navigation stack does.
struct UnicycleLimits {
  double v_min = 0.5;            ///< m/s, the slowest driving speed
  double v_max = 0.65;           ///< m/s
  double omega_max = 2.0;        ///< rad/s
  double rate = 20.0;            ///< Hz of the control loop and of the integration
  double goal_tolerance = 0.15;  ///< m; closer than this to the path's end the robot stands
  double lookahead_time = 0.75;  ///< s; the reference point is this far ahead in the path's time
  double heading_gain = 3.0;     ///< omega = gain * heading error (then clamped)
  void validate() const;         ///< throws std::invalid_argument naming the field
};

struct UnicycleCommand {
  double v = 0.0;      ///< m/s, 0 or in [v_min, v_max]
  double omega = 0.0;  ///< rad/s in [-omega_max, omega_max]
};

/// Tracks a timed path: `path[k]` is where the plan puts the robot k * step_time seconds after the plan
/// (path[0] is the robot at plan time), `elapsed` seconds have passed since. The reference is the path point
/// `lookahead_time` seconds ahead of now (interpolated, clamped to the goal); the robot steers towards it
/// (omega = heading_gain * heading error, clamped) at the speed that reaches it in lookahead_time, clamped to
/// [v_min, v_max] and lowered towards v_min when it points away. It stands once within goal_tolerance of the
/// last pose. Stateless.
UnicycleCommand trackPath(const Pose2D& robot, std::span<const Pose2D> path, double elapsed, double step_time,
                          const UnicycleLimits& limits);

/// Turns in place towards (x, y) (v = 0, omega = heading_gain * heading error, clamped): what a navigation
/// stack's rotate recovery does when the planner has no goal, e.g. when the robot faces a wall and every move
/// of the paper's action set (all of them forward) would hit it.
UnicycleCommand turnTowards(const Pose2D& robot, double x, double y, const UnicycleLimits& limits);

/// Exact unicycle motion for `dt` seconds at a constant command (arc when omega != 0).
Pose2D integrateUnicycle(const Pose2D& pose, const UnicycleCommand& cmd, double dt);

}  // namespace followahead::sim
