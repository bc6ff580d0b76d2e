// Double DQN training: targets, loss going down, bit-identical reruns, and a small run that learns.
#include <cmath>
#include <cstring>

#include <gtest/gtest.h>

#include "followahead/qnet.hpp"
#include "followahead/train/trainer.hpp"

namespace followahead::train {
namespace {

DatasetConfig data(std::size_t samples, std::uint64_t seed = 5, int threads = 2) {
  DatasetConfig c;
  c.samples = samples;
  c.seed = seed;
  c.threads = threads;
  return c;
}

TrainConfig quick(std::int64_t iterations, std::uint64_t seed = 5) {
  TrainConfig c;
  c.iterations = iterations;
  c.batch = 128;
  c.seed = seed;
  c.curve_period = 50;
  c.eval_points = 0;
  return c;
}

EvalConfig quickEval() {
  EvalConfig e;
  e.random_runs = 8;
  return e;
}

TEST(DoubleDqn, TargetUsesOnlineArgmaxAndTargetValue) {
  // One identity-like layer each: Q_online(o') = o'[0..2], Q_target(o') = 10 * o'[0..2] + (1, 2, 3).
  DenseLayer on, tg;
  on.weight = Eigen::MatrixXf::Zero(3, 4);
  on.weight.leftCols(3).setIdentity();
  on.bias = Eigen::VectorXf::Zero(3);
  tg.weight = 10 * on.weight;
  tg.bias.resize(3);
  tg.bias << 1, 2, 3;
  const Mlp online({on}), target({tg});
  Batch b;
  b.obs_end.resize(4, 2);
  b.obs_end.col(0) << 0.0f, 0.5f, 0.2f, 0.0f;  // online argmax 1 -> target value 10 * 0.5 + 2 = 7
  b.obs_end.col(1) << 0.9f, 0.1f, 0.3f,
      0.0f;  // online argmax 0 -> target value 9 + 1 = 10 (target's max is 0 too)
  b.ret.resize(2);
  b.ret << 1.0f, -2.0f;
  b.steps = {3, 1};
  Eigen::VectorXf y;
  ForwardCache s1, s2;
  doubleDqnTargets(online, target, b, 0.9, y, s1, s2);
  EXPECT_NEAR(y(0), 1.0 + std::pow(0.9, 3) * 7.0, 1e-5);
  EXPECT_NEAR(y(1), -2.0 + 0.9 * 10.0, 1e-5);
  // Where online and target disagree, the online net chooses: column 0's target max would be action 2 (5).
  b.obs_end.col(0) << 0.0f, 0.5f, 0.45f, 0.0f;  // online: 1 (0.5 > 0.45); target: 7 vs 7.5 -> not chosen
  doubleDqnTargets(online, target, b, 0.9, y, s1, s2);
  EXPECT_NEAR(y(0), 1.0 + std::pow(0.9, 3) * 7.0, 1e-5);
  // --values mean scales the returns only; the bootstrapped part is already on the net's scale.
  doubleDqnTargets(online, target, b, 0.9, y, s1, s2, 0.1);
  EXPECT_NEAR(y(0), 0.1 * 1.0 + std::pow(0.9, 3) * 7.0, 1e-5);
  EXPECT_NEAR(y(1), 0.1 * -2.0 + 0.9 * 10.0, 1e-5);
}

TEST(Trainer, LossDecreasesOnASmallDataset) {
  // With the target net frozen (period > iterations) the problem is plain regression onto fixed targets,
  // so the Huber loss must fall well below its start. It cannot reach 0: R depends on the person's walk and
  // on the episode length, which the observation does not show (measured: 2.60 -> 1.55).
  const DatasetConfig dc = data(20'000);
  const Dataset d = generateDataset(dc);
  TrainConfig tc = quick(1'500);
  tc.target_period = 1'000'000;
  const TrainResult r = trainQNet(d, dc, tc, quickEval());
  ASSERT_GE(r.curve.size(), 10u);
  const double first = r.curve.front().loss, last = r.curve.back().loss;
  EXPECT_LT(last, 0.75 * first) << "first " << first << " last " << last;
  EXPECT_DOUBLE_EQ(r.final_loss, last);
  // With refreshes (the real setting) the loss still ends below where it started.
  tc.target_period = 250;
  const TrainResult refreshed = trainQNet(d, dc, tc, quickEval());
  EXPECT_LT(refreshed.curve.back().loss, refreshed.curve.front().loss);
}

TEST(Trainer, SameSeedGivesBitIdenticalWeights) {
  const TrainConfig tc = quick(300);
  // Different thread counts for the dataset: the weights must not depend on them.
  const DatasetConfig d1 = data(30'000, 9, 1), d2 = data(30'000, 9, 2);
  const TrainResult a = trainQNet(generateDataset(d1), d1, tc, quickEval());
  const TrainResult b = trainQNet(generateDataset(d2), d2, tc, quickEval());
  ASSERT_EQ(a.weights.layers.size(), b.weights.layers.size());
  for (std::size_t l = 0; l < a.weights.layers.size(); ++l) {
    const auto& la = a.weights.layers[l].weight;
    const auto& lb = b.weights.layers[l].weight;
    ASSERT_EQ(la.size(), lb.size());
    EXPECT_EQ(0, std::memcmp(la.data(), lb.data(), sizeof(float) * static_cast<std::size_t>(la.size()))) << l;
    EXPECT_EQ(a.weights.layers[l].bias, b.weights.layers[l].bias);
  }
  EXPECT_EQ(a.weights.input_mean, b.weights.input_mean);
  EXPECT_EQ(a.final_loss, b.final_loss);
  const DatasetConfig d3 = data(30'000, 10, 2);
  const TrainResult c = trainQNet(generateDataset(d3), d3, quick(300, 10), quickEval());
  EXPECT_NE(a.weights.layers[0].weight, c.weights.layers[0].weight);
}

TEST(Trainer, SmallRunBeatsRandomOnTheCircleWalk) {
  // 200k tuples, 8000 updates of 128 (seconds on an idle 2-core machine). Measured (deterministic):
  // circle drl -39.3 vs random -43.3 (margin +4.0), S -3.0 vs -51.3, straight 60.0 vs -47.2. The circle is
  // the hard walk for a search-free greedy policy (the observation cannot show that the person keeps
  // turning); the paper's DRL-only baseline also loses the person there.
  DatasetConfig dc = data(200'000, 1, 2);
  TrainConfig tc = quick(8'000, 1);
  const TrainResult r = trainQNet(generateDataset(dc), dc, tc, EvalConfig{});
  EXPECT_GT(r.eval.drl[1].reward_sum, r.eval.random[1].reward_sum) << formatEval(r.eval);
  EXPECT_GT(r.eval.drl[2].reward_sum, r.eval.random[2].reward_sum + 20.0) << formatEval(r.eval);
  EXPECT_GT(r.eval.drl[0].reward_sum, r.eval.random[0].reward_sum + 20.0) << formatEval(r.eval);
}

TEST(Trainer, RejectsImpossibleConfigs) {
  const DatasetConfig dc = data(1'000);
  const Dataset d = generateDataset(dc);
  TrainConfig tc = quick(10);
  tc.hidden.clear();
  EXPECT_THROW(trainQNet(d, dc, tc, quickEval()), std::invalid_argument);
  tc = quick(10);
  tc.batch = 0;
  EXPECT_THROW(trainQNet(d, dc, tc, quickEval()), std::invalid_argument);
  tc = quick(10);
  tc.gamma = 0.9;  // differs from the dataset's discount
  EXPECT_THROW(trainQNet(d, dc, tc, quickEval()), std::invalid_argument);
}

}  // namespace
}  // namespace followahead::train
