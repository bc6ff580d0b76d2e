#pragma once

#include <functional>
#include <limits>
#include <vector>

#include "followahead/sim/scenario.hpp"
#include "followahead/world.hpp"

namespace followahead::sim {

/// What no planner could beat on a walk: the best a robot could score if it knew the person's whole walk in
/// advance and moved anywhere at its top speed (no heading, no acceleration limit, no navigation stack),
/// keeping its footprint off the obstacles. An offline optimum found by dynamic programming over a grid of
/// robot positions, scored at the suite's 0.5 s steps as the simulator scores a run. It tells how much of the
/// gap between a planner and a target is the planner's and how much is the walk's (a person who turns back is
/// out of reach for a robot barely faster than they walk).
struct FollowBoundConfig {
  double max_speed = 0.65;  ///< m/s: the navigation stack's top speed
  /// Grid cells per step's reach (cell = max_speed * dt / this): the optimum's moves are between cell
  /// centres at most one step's reach apart, so the grid neither speeds the robot up nor slows it down along
  /// the axes and the diagonals; the finer, the closer to the continuous optimum.
  int cells_per_step = 5;
  double margin = 3.0;  ///< m around the person's walk (and the robot's start) that the robot may use
  /// The weights w of the objectives: steps at 1-2 m minus w * |alpha| / 180 deg, one optimum each. w = 0 is
  /// the most time at 1-2 m; the others trade it against alpha (a Lagrangian dual: see FollowBoundTotals).
  std::vector<double> alpha_weights{0.0, 0.5, 1.0, 2.0, 4.0, 8.0};
};

struct FollowBound {
  int steps = 0;  ///< scored steps (1 .. n, as RunMetrics)
  std::vector<double> alpha_weights;
  /// Per weight: the most any robot path scores, sum over steps of [1 <= d <= 2] - w * |alpha| / 180.
  std::vector<double> value;
};

/// The walk's bound. Throws std::invalid_argument on a bad config.
FollowBound followBound(const Scenario& scenario, const World& world, const FollowBoundConfig& config = {});

/// A diagnostic planner with foresight (`fa-sim`'s `dp_oracle`): from the robot's pose, the same optimum over
/// the person's true next `horizon` steps (steps at 1-2 m minus `alpha_weight` |alpha| / 180 deg), on the
/// cells a navigation stack accepts as goals; the goal is that path's cell `carrot` steps ahead, facing the
/// person's heading then. What a perfect prediction buys a robot driven by a goal every 0.5 s, for comparison
/// with the bound (no drive) and with `lead_oracle` (lead's search given the truth).
struct ForesightConfig {
  double max_speed = 0.65;  ///< m/s
  int cells_per_step = 3;
  int horizon = 16;  ///< steps of the true future (8 s)
  int carrot = 3;    ///< steps ahead on the optimum: the goal handed over
  double alpha_weight = 1.0;
  double margin = 3.0;
};

/// The goal at time `t` for a robot at `robot`; `standable(x, y)` says where the robot may be. Throws
/// std::invalid_argument on a bad config.
Pose2D foresightGoal(const Scenario& scenario, const Pose2D& robot, double t,
                     const std::function<bool(double, double)>& standable,
                     const ForesightConfig& config = {});
/// The same over given person poses (horizon + 1 of them, `dt` apart, index 0 now).
Pose2D foresightGoal(const std::vector<TimedPose>& person, double dt, const Pose2D& robot,
                     const std::function<bool(double, double)>& standable,
                     const ForesightConfig& config = {});

/// Bounds pooled over walks (each walk's optimum is its own; a planner scores at most their sum).
struct FollowBoundTotals {
  long steps = 0;
  std::vector<double> alpha_weights;
  std::vector<double> value;

  void add(const FollowBound& bound);
  /// The most time at 1-2 m any planner could have.
  double maxShareInBand() const;
  /// The least mean |alpha| (deg) of a planner that is at 1-2 m at least `share` of the time: for every
  /// weight w, share - w * alpha / 180 <= value / steps. +infinity when no planner reaches `share`.
  double minAlphaAtShare(double share) const;
  /// The most time at 1-2 m of a planner whose mean |alpha| is at most `alpha_deg`.
  double maxShareAtAlpha(double alpha_deg) const;
};

}  // namespace followahead::sim
