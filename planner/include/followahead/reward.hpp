#pragma once

#include "followahead/pose.hpp"

namespace followahead {

/// The parts of eq. 1 for one robot/person configuration.
struct RewardTerms {
  double distance = 0.0;   ///< d_h, metres between robot and person
  double alpha_deg = 0.0;  ///< angle between the person's heading and the person-to-robot vector, [0, 180]
  double r_distance = 0.0;
  double r_angle = 0.0;
  double total = 0.0;  ///< max(r_d + r_alpha, -1)
};

/// r_d of eq. 1. The paper's third case ("d < 5 or d > 2") means 2 < d < 5. Interval ends: 0.5 < d < 1,
/// 1 <= d <= 2, 2 < d < 5; anything else (too close or too far) is -1.
double distanceReward(double distance);

/// r_alpha of eq. 1: (45 - alpha) / 45, alpha in degrees in [0, 180].
double angleReward(double alpha_deg);

/// alpha of eq. 1, wrapped, in degrees in [0, 180]. 0 when robot and person coincide.
double aheadAngleDeg(const Pose2D& robot, const Pose2D& person);

RewardTerms followAheadRewardTerms(const Pose2D& robot, const Pose2D& person);

/// Eq. 1: max(r_d + r_alpha, -1), in [-1, 1].
double followAheadReward(const Pose2D& robot, const Pose2D& person);

}  // namespace followahead
