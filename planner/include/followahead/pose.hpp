#pragma once

#include <cmath>
#include <numbers>

namespace followahead {

/// A planar pose in the map frame (REP-103): metres, radians counter-clockwise from +x.
struct Pose2D {
  double x = 0.0;
  double y = 0.0;
  double theta = 0.0;
};

/// A pose at a time stamp (seconds, any monotonic clock shared by one request).
struct TimedPose {
  double t = 0.0;
  double x = 0.0;
  double y = 0.0;
  double theta = 0.0;
};

/// Wraps an angle to (-pi, pi]. Every angle the library returns has gone through this.
double wrapAngle(double angle);

/// Eq. 6 of the paper: turn by `turn` (rad), then move `step_length` metres along the new heading.
Pose2D applyStep(const Pose2D& pose, double turn, double step_length);

/// The person's pose expressed in the robot's frame: (x, y) rotated into the robot's heading, theta the
/// wrapped heading difference. This replaces the paper's eq. 5 (raw global differences): it is rotation
/// invariant, so a Q-net trained facing +x works facing any direction.
Pose2D relativePose(const Pose2D& robot, const Pose2D& person);

constexpr double degToRad(double deg) { return deg * std::numbers::pi / 180.0; }
constexpr double radToDeg(double rad) { return rad * 180.0 / std::numbers::pi; }

}  // namespace followahead
