#pragma once

#include <cstdint>
#include <deque>
#include <random>
#include <vector>

#include "followahead/human_predictor.hpp"
#include "followahead/pose.hpp"
#include "followahead/sim/scenario.hpp"
#include "followahead/world.hpp"

namespace followahead::sim {

/// The person tracker of ObservationSpec: noisy position reports, dropped ones, none through walls or beyond
/// its range. Every report draws the same random numbers whether or not it is delivered, so that one seed
/// gives every method the same noise.
class Tracker {
 public:
  Tracker(const ObservationSpec& spec, std::uint64_t seed);

  /// The report due at time `t` (if any) of the person, seen from the robot at `robot`.
  void observe(double t, const Pose2D& robot, const PersonTrajectory& person, const World& world);
  /// Reports within the window before `now`, oldest first, into `out` (cleared first).
  void history(double now, std::vector<HumanSample>& out) const;
  /// Time of the newest report; -infinity before the first.
  double lastSeen() const;

 private:
  ObservationSpec spec_;
  std::mt19937_64 rng_;
  std::uniform_real_distribution<double> uniform_{0.0, 1.0};
  std::normal_distribution<double> normal_{0.0, 1.0};
  std::deque<HumanSample> reports_;
};

/// The `ahead` baseline: kAheadDistance in front of the newest report along the displacement of the last
/// second's reports, facing that way; the heading is kept while that displacement is shorter than 0.15 m (a
/// standing person, or noise).
class AheadBaseline {
 public:
  explicit AheadBaseline(double initial_heading) : heading_(initial_heading) {}
  /// `history` holds at least one report, oldest first.
  Pose2D goal(const std::vector<HumanSample>& history);

 private:
  double heading_;
};

}  // namespace followahead::sim
