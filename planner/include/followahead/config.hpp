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
  /// Ours: a search over navigation goals, each valued by the robot's predicted drive to it (the shortest
  /// path at `max_speed`, as a navigation stack drives it) against the person's map-aware prediction, eq. 1
  /// at every step (-1 out of sight) plus a leaf value beyond the horizon. See planner/README.md.
  Lead,
};

/// What `Lead` adds beyond its horizon (the ablation of the report).
enum class LeafValue {
  Net,      ///< max over actions of the Q-net at the last predicted state
  Zero,     ///< nothing: the horizon's rewards alone
  Rollout,  ///< the discounted eq.-1 rewards of seeded random walks (the paper's action set) from that state
};

/// All per-query settings of one plan, with the paper's values as defaults. Plain data; validate() throws
/// std::invalid_argument naming the field.
struct SearchConfig {
  SearchMethod method = SearchMethod::MctsDrl;
  int max_depth = 6;         ///< steps of time_step; 6 x 0.5 s = the paper's T = 3 s
  double exploration = 1.4;  ///< c of eq. 4
  double time_step = 0.5;    ///< seconds per robot step (delta t)
  double step_length = 0.3;  ///< metres per robot step (d = V * delta t, V = 0.6 m/s)
  std::vector<double> action_turns{-std::numbers::pi / 4, 0.0, std::numbers::pi / 4};  ///< psi, radians
  double robot_radius = 0.3;  ///< metres; the robot collides closer than this to an obstacle
  /// Metres added to robot_radius for planned moves (a costmap's inflation). A robot already inside it is
  /// planned out of it (World::moveClear); only closer than robot_radius is the root a collision.
  double safety_margin = 0.0;
  double rollout_discount = 0.99;  ///< gamma of the random rollouts of `Mcts`
  std::uint64_t seed = 0;          ///< seeds the rollouts of `Mcts`; the other methods are deterministic
  PredictorKind predictor = PredictorKind::Linear;
  SightConfig sight;

  // Lead only.
  double max_speed = 0.65;     ///< m/s, the robot's top speed (its navigation stack's limit)
  double max_turn_rate = 1.8;  ///< rad/s when it turns on the spot
  double acceleration = 1.0;   ///< m/s^2 of its speed-up and braking
  double lead_distance = 1.5;  ///< m in front of the person: the middle of eq. 1's [1, 2] m band
  double discount = 0.95;      ///< per time_step, of the horizon's rewards and the leaf value
  LeafValue leaf = LeafValue::Net;
  /// Lead: the share of the leaf value that counts where an obstacle of the map is within lead_distance + 1 m
  /// of the person at the horizon (in full elsewhere; other people do not count). The net was trained in free
  /// space, and near shelves and walls its value, larger than the whole horizon's, outweighed the horizon's
  /// sight terms: the robot ran on past junctions and lost the person there more often (REPORT.md's
  /// `lead_stop34`, the default until stop 34, counts it in full everywhere). 0.35 since stop 35.
  double leaf_near_obstacles = 0.35;
  bool map_aware_prediction =
      true;  ///< the person walks along free space (turns with corridors, round obstacles)
  double person_clearance = 0.3;  ///< m the map-aware prediction keeps the person from obstacles
  /// m: the spread (std) of the person's position now that each predicted step's reward is averaged over ...
  double person_spread = 0.1;
  double person_spread_rate = 0.05;  ///< m/s: ... growing with the lead time (0 and 0: the predicted point)
  /// The floor of the search's eq. 1 (eq. 1 itself: -1). Below -1, a robot beside the person is valued by
  /// how far round it is; a step out of sight is worth occlusion_penalty less than the floor.
  double reward_floor = -2.0;
  /// Also try keeping pace with the formation (handing over its point a second ahead, re-planned every step)
  /// besides goals driven to once, which a robot faster than the person overshoots and then waits at.
  bool keep_pace = true;
  /// Where the map can block (not in free space), also try following lead_distance behind the person: the
  /// goal behind each predicted pose, and keeping pace with that point. In a corridor the person fills, the
  /// front has no path but a long detour or none, and without these the robot waits while the person walks
  /// away (REPORT.md's `lead_no_follow`, the default until stop 30). In free space it can always go round.
  bool follow_behind = true;
  /// Where the space round the person is open (no obstacle and no one else within lead_distance + 1 m), value
  /// beyond the horizon by the time to reach the formation point ahead of the walking person, not only by the
  /// distance to the person (lead.cpp's tail says how): a robot behind or beside a walker in the open then
  /// heads for the front. On since stop 33 (REPORT.md's `lead_no_formation` is without it).
  bool formation_tail = true;
  /// m: the person's body. Above 0, the candidates' paths go round it (where the person is now) as the
  /// robot's navigation stack plans them when its costmap sees the person: behind a person in a corridor
  /// too narrow to pass, the front has no path (planner/README.md). 0: paths over the map alone, through
  /// the person (REPORT.md's `lead_blind`, the default until stop 23).
  double person_radius = 0.25;
  /// How much less than reward_floor a step with the person out of sight is worth. At the floor itself (0) a
  /// step behind the person in sight (alpha above 135 deg) and a step out of sight are worth the same, so the
  /// search cannot tell following from losing the person; above 0, every step out of sight is worth less than
  /// any step in sight. 0: 1 did not meet the rule for a new default (REPORT.md, `lead_occlusion_penalty`).
  double occlusion_penalty = 0.0;
  /// Cost per metre of the candidates' paths inside the safety margin round the person's body (outside it
  /// and off the map's obstacles, 1; where it overlaps a wall's margin, the dearer). A costmap's inflation
  /// round a person is crossed only where there is no other way; at 4, as next to a wall (the default until
  /// stop 26, row `lead_wall_margin`), a path squeezing past the person looks cheap to the search while the
  /// robot's own stack takes the long way round, or turns on the spot as its way flips side (REPORT.md).
  double person_margin_cost = 20.0;
  /// rad: predict a walking person whose heading is this uncertain (the Cv filter's atan2(velocity std,
  /// speed)) as standing (PredictorConfig::max_heading_std), so that the robot waits rather than chasing a
  /// noisy heading when someone slows down. 0: off. 0.8 since stop 33 (REPORT.md's `lead_no_heading_hold` is
  /// without it).
  double heading_hold = 0.8;

  void validate() const;

  /// The paper's settings (the defaults), named for tests and docs.
  static SearchConfig paper() { return {}; }
  /// The service's default: Lead with the Cv predictor, map-aware.
  static SearchConfig lead() {
    SearchConfig c;
    c.method = SearchMethod::Lead;
    c.predictor = PredictorKind::Cv;
    return c;
  }
};

const char* toString(SearchMethod method);
/// Parses "mcts_drl" | "mcts" | "drl" | "lead"; returns false on anything else.
bool parseSearchMethod(const std::string& text, SearchMethod& out);
const char* toString(PredictorKind kind);
const char* toString(LeafValue leaf);
/// Parses "net" | "zero" | "rollout".
bool parseLeafValue(const std::string& text, LeafValue& out);
bool parsePredictorKind(const std::string& text, PredictorKind& out);

}  // namespace followahead
