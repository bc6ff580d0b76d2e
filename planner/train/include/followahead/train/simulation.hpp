#pragma once

#include "followahead/pose.hpp"

namespace followahead::train {

/// How a simulated person walks in free space: a unicycle at constant speed whose turn rate is a constant,
/// plus a sine (wave forms), optionally flipping sign every `switch_period` (S walks). Plain data.
struct PersonWalk {
  double speed = 0.3;           ///< m/s along the heading
  double turn_rate = 0.0;       ///< rad/s, counter-clockwise positive
  double wave_amplitude = 0.0;  ///< rad/s, amplitude of the sinusoidal turn-rate part
  double wave_period = 10.0;    ///< s, period of the sinusoidal part
  double wave_phase = 0.0;      ///< rad
  double switch_period = 0.0;   ///< s; > 0 flips the sign of `turn_rate` every switch_period seconds

  /// Turn rate (rad/s) at time t (s) since the walk started.
  double turnRateAt(double t) const;
};

/// The person's pose after walking from `pose` at time t for dt seconds (midpoint rule, heading wrapped).
Pose2D advancePerson(const Pose2D& pose, const PersonWalk& walk, double t, double dt);

}  // namespace followahead::train
