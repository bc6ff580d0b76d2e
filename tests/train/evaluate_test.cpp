// Closed-loop evaluation in free space: walks, policies, determinism.
#include <cmath>

#include <gtest/gtest.h>

#include "followahead/reward.hpp"
#include "followahead/train/evaluate.hpp"

namespace followahead::train {
namespace {

TEST(Evaluate, WalksFollowThePaper) {
  EXPECT_DOUBLE_EQ(evalPersonWalk(EvalWalk::Straight).speed, 0.6);
  EXPECT_DOUBLE_EQ(evalPersonWalk(EvalWalk::Circle).speed, 0.3);
  EXPECT_DOUBLE_EQ(evalPersonWalk(EvalWalk::Circle).turn_rate, 0.3);
  EXPECT_DOUBLE_EQ(evalPersonWalk(EvalWalk::S).turn_rate, 0.3);
  EXPECT_GT(evalPersonWalk(EvalWalk::S).switch_period, 0.0);
}

TEST(Evaluate, StraightAheadOnTheStraightWalkScoresEveryStep) {
  // The robot starts 1.5 m ahead and moves at 0.6 m/s like the person: distance 1.5 m, alpha 0 every step,
  // so each step scores eq. 1's maximum of 1.
  const EvalConfig c;
  const WalkScore s = runWalk(
      EvalWalk::Straight, [](const Pose2D&, const Pose2D&) { return 1; }, c);
  EXPECT_NEAR(s.reward_sum, c.steps, 1e-9);
  EXPECT_NEAR(s.mean_distance, 1.5, 1e-9);
  // Always turning left spins the robot on a 0.4 m circle while the person walks away.
  const WalkScore spin = runWalk(
      EvalWalk::Straight, [](const Pose2D&, const Pose2D&) { return 2; }, c);
  EXPECT_LT(spin.reward_sum, -20.0);
}

TEST(Evaluate, RandomPolicyIsSeededAndPoor) {
  EvalConfig c;
  c.random_runs = 8;
  const auto a = evaluateRandom(c), b = evaluateRandom(c);
  for (std::size_t w = 0; w < 3; ++w) {
    EXPECT_EQ(a[w].reward_sum, b[w].reward_sum);
    EXPECT_LT(a[w].reward_sum, 0.0) << toString(kEvalWalks[w]);
  }
  c.seed = 8;
  EXPECT_NE(evaluateRandom(c)[1].reward_sum, a[1].reward_sum);
}

TEST(Evaluate, GreedyPolicyTakesTheArgmax) {
  // A one-layer "Q-net" whose values are fixed by its bias: the greedy policy must pick action 2 always.
  QNetWeights w;
  w.input_mean = Eigen::VectorXf::Zero(4);
  w.input_scale = Eigen::VectorXf::Ones(4);
  w.action_turns = EvalConfig{}.action_turns;
  DenseLayer l;
  l.weight = Eigen::MatrixXf::Zero(3, 4);
  l.bias.resize(3);
  l.bias << 0.1f, 0.2f, 0.3f;
  w.layers = {l};
  const QNet net(w);
  const Policy p = greedyPolicy(net);
  EXPECT_EQ(p({0, 0, 0}, {1, 1, 0}), 2);
  const EvalConfig c;
  const auto scores = evaluateGreedy(net, c);
  const WalkScore spin = runWalk(
      EvalWalk::Circle, [](const Pose2D&, const Pose2D&) { return 2; }, c);
  EXPECT_EQ(scores[1].reward_sum, spin.reward_sum);
}

}  // namespace
}  // namespace followahead::train
