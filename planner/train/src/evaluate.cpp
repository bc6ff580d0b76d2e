#include "followahead/train/evaluate.hpp"

#include <cmath>
#include <cstdio>
#include <memory>
#include <numbers>
#include <stdexcept>

#include "followahead/reward.hpp"
#include "followahead/train/rng.hpp"

namespace followahead::train {

const char* toString(EvalWalk walk) {
  switch (walk) {
    case EvalWalk::Straight:
      return "straight";
    case EvalWalk::Circle:
      return "circle";
    case EvalWalk::S:
      return "s";
  }
  return "?";
}

PersonWalk evalPersonWalk(EvalWalk walk) {
  PersonWalk w;
  switch (walk) {
    case EvalWalk::Straight:
      w.speed = 0.6;
      break;
    case EvalWalk::Circle:
      w.speed = 0.3;
      w.turn_rate = 0.3;
      break;
    case EvalWalk::S:
      w.speed = 0.3;
      w.turn_rate = 0.3;
      w.switch_period = std::numbers::pi / 0.3;
      break;
  }
  return w;
}

void EvalConfig::validate() const {
  auto fail = [](const char* what) { throw std::invalid_argument(std::string("EvalConfig.") + what); };
  if (steps < 1) fail("steps must be at least 1");
  if (random_runs < 1) fail("random_runs must be at least 1");
  if (action_turns.empty()) fail("action_turns must not be empty");
  if (!(step_length > 0.0) || !(time_step > 0.0)) fail("step_length and time_step must be positive");
}

WalkScore runWalk(EvalWalk walk_kind, const Policy& policy, const EvalConfig& c) {
  const PersonWalk walk = evalPersonWalk(walk_kind);
  Pose2D person{0.0, 0.0, 0.0};
  Pose2D robot{c.start_ahead, 0.0, 0.0};
  WalkScore score;
  for (int s = 0; s < c.steps; ++s) {
    const int a = policy(robot, person);
    if (a < 0 || a >= static_cast<int>(c.action_turns.size())) throw std::logic_error("runWalk: bad action");
    const std::size_t ai = static_cast<std::size_t>(a);
    robot = applyStep(robot, c.action_turns[ai], c.action_steps.empty() ? c.step_length : c.action_steps[ai]);
    person = advancePerson(person, walk, s * c.time_step, c.time_step);
    score.reward_sum += followAheadReward(robot, person);
    score.mean_distance += std::hypot(robot.x - person.x, robot.y - person.y);
  }
  score.mean_distance /= c.steps;
  return score;
}

Policy greedyPolicy(const QNet& net) {
  auto ws = std::make_shared<QNet::Workspace>();
  auto q = std::make_shared<std::vector<float>>(static_cast<std::size_t>(net.actionCount()));
  return [&net, ws, q](const Pose2D& robot, const Pose2D& person) {
    net.evaluateOne(robot, person, q->data(), *ws);
    int best = 0;
    for (int a = 1; a < net.actionCount(); ++a)
      if ((*q)[static_cast<std::size_t>(a)] > (*q)[static_cast<std::size_t>(best)]) best = a;
    return best;
  };
}

std::array<WalkScore, 3> evaluateGreedy(const QNet& net, const EvalConfig& c) {
  c.validate();
  if (net.actionCount() != static_cast<int>(c.action_turns.size()))
    throw std::invalid_argument(
        "evaluateGreedy: the net's action count differs from EvalConfig.action_turns");
  std::array<WalkScore, 3> out;
  const Policy policy = greedyPolicy(net);
  for (std::size_t w = 0; w < kEvalWalks.size(); ++w) out[w] = runWalk(kEvalWalks[w], policy, c);
  return out;
}

std::array<WalkScore, 3> evaluateRandom(const EvalConfig& c) {
  c.validate();
  std::array<WalkScore, 3> out;
  for (std::size_t w = 0; w < kEvalWalks.size(); ++w) {
    for (int run = 0; run < c.random_runs; ++run) {
      Rng rng(deriveSeed(c.seed, static_cast<std::uint64_t>(w * 100000 + static_cast<std::size_t>(run))));
      const auto n = static_cast<std::uint32_t>(c.action_turns.size());
      const WalkScore s = runWalk(
          kEvalWalks[w], [&](const Pose2D&, const Pose2D&) { return static_cast<int>(rng.below(n)); }, c);
      out[w].reward_sum += s.reward_sum / c.random_runs;
      out[w].mean_distance += s.mean_distance / c.random_runs;
    }
  }
  return out;
}

EvalResult evaluate(const QNet& net, const EvalConfig& c) {
  return {evaluateGreedy(net, c), evaluateRandom(c)};
}

std::string formatEval(const EvalResult& r) {
  std::string out;
  char line[200];
  for (std::size_t w = 0; w < kEvalWalks.size(); ++w) {
    std::snprintf(line, sizeof line, "%-8s drl return %7.2f (mean distance %.2f m)   random %7.2f (%.2f m)\n",
                  toString(kEvalWalks[w]), r.drl[w].reward_sum, r.drl[w].mean_distance,
                  r.random[w].reward_sum, r.random[w].mean_distance);
    out += line;
  }
  return out;
}

}  // namespace followahead::train
