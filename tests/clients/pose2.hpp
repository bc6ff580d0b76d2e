#pragma once

// A planar pose for the ROS tests' robots (C++17: the ROS 1 rig includes it).
#include <cmath>

namespace fa_test {

/// A planar pose and composition: a * b is b expressed in a's parent frame.
struct Pose2 {
  double x = 0, y = 0, yaw = 0;
  Pose2 operator*(const Pose2& b) const {
    const double c = std::cos(yaw), s = std::sin(yaw);
    return {x + c * b.x - s * b.y, y + s * b.x + c * b.y, std::remainder(yaw + b.yaw, 2 * M_PI)};
  }
  Pose2 inverse() const {
    const double c = std::cos(yaw), s = std::sin(yaw);
    return {-(c * x + s * y), -(-s * x + c * y), -yaw};
  }
};

}  // namespace fa_test
