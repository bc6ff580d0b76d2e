#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "followahead/config.hpp"
#include "followahead/pose.hpp"
#include "followahead/qnet.hpp"
#include "followahead/train/simulation.hpp"

namespace followahead::train {

/// The free-space walks of the paper's Section IV-B: straight at 0.6 m/s; circle and S at 0.3 m/s turning at
/// 0.3 rad/s (the S flips direction every half circle, pi / 0.3 s).
enum class EvalWalk { Straight, Circle, S };
inline constexpr std::array<EvalWalk, 3> kEvalWalks{EvalWalk::Straight, EvalWalk::Circle, EvalWalk::S};
const char* toString(EvalWalk walk);
PersonWalk evalPersonWalk(EvalWalk walk);

/// Closed-loop evaluation settings. Plain data; validate() throws std::invalid_argument naming the field.
struct EvalConfig {
  int steps = 60;            ///< robot steps of time_step (60 x 0.5 s = 30 s)
  int random_runs = 32;      ///< the random policy's figures are the mean over this many seeds
  std::uint64_t seed = 7;    ///< seeds the random policy
  double start_ahead = 1.5;  ///< metres: the robot starts this far ahead of the person, facing the same way
  std::vector<double> action_turns = SearchConfig{}.action_turns;
  double step_length = SearchConfig{}.step_length;
  std::vector<double> action_steps;  ///< metres of each action where they differ (empty: step_length)
  double time_step = SearchConfig{}.time_step;
  void validate() const;
};

struct WalkScore {
  double reward_sum = 0.0;     ///< sum over the steps of eq. 1 after each move
  double mean_distance = 0.0;  ///< metres, mean robot-person distance after each move
};

/// Picks an action index for the current robot and person poses.
using Policy = std::function<int(const Pose2D& robot, const Pose2D& person)>;

/// Runs one walk in free space: each step the policy picks from the current poses, the robot turns and
/// moves (eq. 6) while the person walks time_step seconds, then eq. 1 is scored.
WalkScore runWalk(EvalWalk walk, const Policy& policy, const EvalConfig& config);

struct EvalResult {
  std::array<WalkScore, 3> drl;     ///< greedy Q policy, in kEvalWalks order
  std::array<WalkScore, 3> random;  ///< uniform random policy, mean of random_runs runs
};

/// Greedy policy of `net`: argmax_a Q(o(robot, person), a) (first maximum on ties).
Policy greedyPolicy(const QNet& net);
std::array<WalkScore, 3> evaluateGreedy(const QNet& net, const EvalConfig& config);
std::array<WalkScore, 3> evaluateRandom(const EvalConfig& config);
EvalResult evaluate(const QNet& net, const EvalConfig& config);

/// One line per walk: "circle: drl return 41.20 (mean distance 1.52 m), random -20.11 (3.10 m)".
std::string formatEval(const EvalResult& result);

}  // namespace followahead::train
