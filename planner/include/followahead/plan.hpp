#pragma once

#include <atomic>
#include <chrono>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "followahead/human_predictor.hpp"
#include "followahead/pose.hpp"
#include "followahead/search_tree.hpp"
#include "followahead/world.hpp"

namespace followahead {

/// The inputs of one plan, in the map frame.
struct PlanRequest {
  Pose2D robot;
  std::vector<HumanSample> history;   ///< time-ascending; at least 2 samples unless `prediction` is given
  std::vector<TimedPose> prediction;  ///< optional: used as is in place of the predictor. prediction[0] is
                                      ///< the person now, prediction[k] at depth k (the last one repeats)
  /// Time of `robot` on the history's clock. When the person has been out of the tracker's view for a while,
  /// the newest sample is older than this and the person is predicted forward to it (at most
  /// kMaxHistoryAge seconds). Unset, or earlier than the newest sample: the newest sample's time.
  std::optional<double> now;
  /// Other people the robot's sensors see now, with their velocity if known: planned round, and blocking
  /// the line of sight to the followed person. Lead moves them along their velocity and prices a step on
  /// them; the tree methods plan in a PeopleWorld, where they are walls where they are now. The planner keeps
  /// those within kPeopleRange of the robot, drops any within sight.person_radius of the followed person (the
  /// same person seen twice), and shrinks a PeopleWorld disc the robot already touches so that it can move
  /// away.
  std::vector<PersonDisc> people;
};

/// Metres from the robot beyond which PlanRequest::people are ignored: farther than a 3 s horizon reaches
/// and than the tracker sees.
constexpr double kPeopleRange = 10.0;

/// Seconds the newest history sample may lie before PlanRequest::now.
constexpr double kMaxHistoryAge = 30.0;

/// When to stop searching: whichever comes first. The search is anytime: stopping early answers with the best
/// goal found so far.
struct StopCondition {
  int max_expansions = 300;
  std::optional<std::chrono::steady_clock::time_point> deadline;
  const std::atomic<bool>* cancel = nullptr;  ///< not owned; checked between expansions
};

enum class PlanStatus {
  Ok,              ///< a goal was found
  NoGoal,          ///< every move from the root collides (or the root itself is in collision): no goal
  InvalidRequest,  ///< the request cannot be planned (reason says why); the tree is empty
};

const char* toString(PlanStatus status);

struct SearchStats {
  int expansions = 0;
  int nodes = 0;
  int collisions = 0;
  int occlusions = 0;
  std::int64_t elapsed_us = 0;
  bool stopped_by_deadline = false;
  bool cancelled = false;
};

/// The answer of one plan. Reusable: Planner::plan() clears it and keeps the capacity of its vectors.
struct PlanResult {
  PlanStatus status = PlanStatus::InvalidRequest;
  std::string reason;
  Pose2D goal;  ///< meaningful only with status Ok
  std::int32_t goal_node = -1;
  double value = 0.0;  ///< UCB at c = 0 (mean value) of the goal node
  /// Robot poses from the root towards the goal: the tree's branch to it (the tree methods), or for Lead the
  /// poses its navigation stack is expected to reach at each time_step (the goal may lie beyond them).
  std::vector<Pose2D> path;
  std::vector<TimedPose> human_prediction;
  SearchTree tree;
  SearchStats stats;
};

}  // namespace followahead
