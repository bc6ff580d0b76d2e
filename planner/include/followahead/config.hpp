#pragma once

#include <cstdint>
#include <numbers>
#include <string>
#include <vector>

#include "followahead/human_predictor.hpp"
#include "followahead/world.hpp"

namespace followahead {

enum class SearchMethod {
  MctsDrl,  ///< the paper's method: tree search, children valued by the Q-net
  Mcts,     ///< the same search, children valued by a seeded random rollout
  Drl,      ///< no search: the greedy Q policy for `max_depth` steps (colliding actions masked)
};

/// All per-query settings of one plan, with the paper's values as defaults. Plain data; validate() throws
/// std::invalid_argument naming the field.
struct SearchConfig {
  SearchMethod method = SearchMethod::MctsDrl;
  int max_depth = 6;            ///< steps of time_step; 6 x 0.5 s = the paper's T = 3 s
  double exploration = 1.4;     ///< c of eq. 4
  double time_step = 0.5;       ///< seconds per robot step (delta t)
  double step_length = 0.3;     ///< metres per robot step (d = V * delta t, V = 0.6 m/s)
  std::vector<double> action_turns{-std::numbers::pi / 4, 0.0, std::numbers::pi / 4};  ///< psi, radians
  double robot_radius = 0.3;    ///< metres; the robot collides closer than this to an obstacle
  /// Metres added to robot_radius for planned moves (a costmap's inflation). A robot already inside it is
  /// planned out of it (World::moveClear); only closer than robot_radius is the root a collision.
  double safety_margin = 0.0;
  double rollout_discount = 0.99;  ///< gamma of the random rollouts of `Mcts`
  std::uint64_t seed = 0;          ///< seeds the rollouts of `Mcts`; the other methods are deterministic
  PredictorKind predictor = PredictorKind::Linear;
  SightConfig sight;

  void validate() const;

  /// The paper's settings (the defaults), named for tests and docs.
  static SearchConfig paper() { return {}; }
};

const char* toString(SearchMethod method);
/// Parses "mcts_drl" | "mcts" | "drl"; returns false on anything else.
bool parseSearchMethod(const std::string& text, SearchMethod& out);
const char* toString(PredictorKind kind);
bool parsePredictorKind(const std::string& text, PredictorKind& out);

}  // namespace followahead
