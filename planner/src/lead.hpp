#pragma once

// The Lead method (SearchMethod::Lead): internal to the planner library, called by Planner::plan.

#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "followahead/config.hpp"
#include "followahead/local_field.hpp"
#include "followahead/map_prediction.hpp"
#include "followahead/plan.hpp"
#include "followahead/qnet.hpp"
#include "followahead/world.hpp"

namespace followahead::detail {

/// Buffers Lead keeps between plans (owned by the Planner).
struct LeadScratch {
  LocalField field;         ///< shortest paths from the robot: the candidates' drives
  LocalField to_person[4];  ///< shortest paths from the person at the horizon, per hypothesis: the cost-to-go
  std::vector<Eigen::Vector2d> path;
  std::vector<Pose2D> robot_at;          ///< the robot's predicted pose per depth for one candidate
  std::vector<std::uint8_t> on_someone;  ///< per depth 1..K of that candidate: a step on someone else
  std::vector<Pose2D> goals;             ///< the candidates' goals
  /// per candidate: the formation offset (ahead, left) it keeps pace with, or NaN for a goal driven to once
  std::vector<Eigen::Vector2d> pace;
  std::vector<std::uint8_t> valid;  ///< per candidate: a path reaches its goal
  std::vector<Pose2D> poses;        ///< per candidate and depth 1..K: the robot
  std::vector<double> rewards;      ///< per candidate and depth: the step's reward
  std::vector<double> values;       ///< per candidate and depth: the discounted sum up to it (leaf at K)
  std::vector<std::uint8_t> seen;   ///< per candidate and depth: the person in sight
};

/// Plans with Lead into `out`, whose root node and human_prediction (depths 0..max_depth) are set. `person`
/// holds the ways the person may go (at most 3, weights summing to 1), each at time_step intervals from now
/// and longer than max_depth (the formation "ahead along the path" looks beyond the horizon). `bodies`:
/// the other people, moving at their velocity (0: standing) and not in `world`; a step where the robot would
/// touch one is worth the floor less one, and one between the robot and the person hides them. `qnet` may be
/// null unless config.leaf is Net.
void planLead(const World& world, const SearchConfig& config, const std::vector<Hypothesis>& person,
              const std::vector<PersonDisc>& bodies, const QNet* qnet, QNet::Workspace& ws,
              LeadScratch& scratch, PlanResult& out);

}  // namespace followahead::detail
