#include "followahead/train/simulation.hpp"

#include <cmath>
#include <numbers>

namespace followahead::train {

double PersonWalk::turnRateAt(double t) const {
  double rate = turn_rate;
  if (switch_period > 0.0 && static_cast<long long>(std::floor(t / switch_period)) % 2 != 0) rate = -rate;
  if (wave_amplitude != 0.0 && wave_period > 0.0)
    rate += wave_amplitude * std::sin(2.0 * std::numbers::pi * t / wave_period + wave_phase);
  return rate;
}

Pose2D advancePerson(const Pose2D& pose, const PersonWalk& walk, double t, double dt) {
  const double omega = walk.turnRateAt(t + 0.5 * dt);
  const double mid_heading = pose.theta + 0.5 * omega * dt;
  return {pose.x + walk.speed * dt * std::cos(mid_heading), pose.y + walk.speed * dt * std::sin(mid_heading),
          wrapAngle(pose.theta + omega * dt)};
}

}  // namespace followahead::train
