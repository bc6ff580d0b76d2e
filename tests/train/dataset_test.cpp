// The Section III-C dataset: structure of the n-step tuples, determinism across thread counts, the returns.
#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "followahead/reward.hpp"
#include "followahead/train/dataset.hpp"
#include "followahead/train/simulation.hpp"

namespace followahead::train {
namespace {

DatasetConfig small(std::size_t samples, int threads, std::uint64_t seed = 3) {
  DatasetConfig c;
  c.samples = samples;
  c.threads = threads;
  c.seed = seed;
  c.chunk_samples = 1000;  // many chunks, so threads really interleave
  return c;
}

TEST(Dataset, SameSeedSameDataWhateverTheThreadCount) {
  const Dataset one = generateDataset(small(25'000, 1));
  const Dataset three = generateDataset(small(25'000, 3));
  EXPECT_EQ(one.obs, three.obs);
  EXPECT_EQ(one.obs_end, three.obs_end);
  EXPECT_EQ(one.ret, three.ret);
  EXPECT_EQ(one.action, three.action);
  EXPECT_EQ(one.steps, three.steps);
  const Dataset other = generateDataset(small(25'000, 2, 4));
  EXPECT_NE(one.obs, other.obs);
}

TEST(Dataset, TuplesAreEpisodesOfOneAction) {
  const DatasetConfig c = small(20'000, 2);
  const Dataset d = generateDataset(c);
  ASSERT_EQ(d.size(), c.samples);
  ASSERT_EQ(d.obs.rows(), 4);
  const double bound = 1.0 / (1.0 - c.gamma);
  std::size_t i = 0, episodes = 0;
  while (i < d.size()) {
    // An episode starts with k = n in [6, 10] and counts down to 1 with one action and one o_end; the last
    // episode of each chunk may be cut short.
    const int n = d.steps[i];
    ASSERT_GE(n, c.min_episode_steps);
    ASSERT_LE(n, c.max_episode_steps);
    for (int s = 0; s < n && i + static_cast<std::size_t>(s) < d.size(); ++s) {
      const std::size_t j = i + static_cast<std::size_t>(s);
      if (j % c.chunk_samples == 0 && s > 0) break;  // chunk boundary: a new episode
      EXPECT_EQ(d.steps[j], n - s);
      EXPECT_EQ(d.action[j], d.action[i]);
      EXPECT_EQ(d.obs_end.col(static_cast<Eigen::Index>(j)), d.obs_end.col(static_cast<Eigen::Index>(i)));
      const float r = d.ret(static_cast<Eigen::Index>(j));
      EXPECT_LE(std::abs(r), bound);
      // |R| <= sum of k discounted |r| <= k.
      EXPECT_LE(std::abs(r), static_cast<float>(n - s) + 1e-4f);
      // The observation is [x, y, cos, sin]: a unit vector in the last two.
      const auto o = d.obs.col(static_cast<Eigen::Index>(j));
      EXPECT_NEAR(o(2) * o(2) + o(3) * o(3), 1.0f, 1e-5f);
    }
    std::size_t len = 1;
    while (i + len < d.size() && d.steps[i + len] + len == static_cast<std::size_t>(n) &&
           (i + len) % c.chunk_samples != 0)
      ++len;
    i += len;
    ++episodes;
  }
  EXPECT_GT(episodes, d.size() / 11);
  // All three actions appear in similar shares.
  std::array<int, 3> count{};
  for (std::uint8_t a : d.action) ++count[a];
  for (int k : count) EXPECT_GT(k, static_cast<int>(d.size()) / 4);
}

TEST(Dataset, OneStepReturnIsTheRewardOfThatStep) {
  // For k = 1 the tuple's R is eq. 1 at o_end. With the robot frame observation, the reward depends on the
  // relative pose only, so it can be recomputed from o_end: robot at the origin facing +x.
  const Dataset d = generateDataset(small(5'000, 1));
  int checked = 0;
  for (std::size_t i = 0; i < d.size(); ++i) {
    if (d.steps[i] != 1) continue;
    const auto o = d.obs_end.col(static_cast<Eigen::Index>(i));
    const Pose2D robot{0, 0, 0}, person{o(0), o(1), std::atan2(o(3), o(2))};
    EXPECT_NEAR(d.ret(static_cast<Eigen::Index>(i)), followAheadReward(robot, person), 1e-5);
    ++checked;
  }
  EXPECT_GT(checked, 300);
}

TEST(Dataset, DiscountedReturnsChainBackwards) {
  // R_t = r_t + gamma R_{t+1} within an episode, and r_t is in [-1, 1].
  const DatasetConfig c = small(5'000, 1);
  const Dataset d = generateDataset(c);
  int checked = 0;
  for (std::size_t i = 0; i + 1 < d.size(); ++i) {
    if (d.steps[i] < 2 || d.steps[i + 1] + 1 != d.steps[i] || (i + 1) % c.chunk_samples == 0) continue;
    const double r = d.ret(static_cast<Eigen::Index>(i)) - c.gamma * d.ret(static_cast<Eigen::Index>(i + 1));
    EXPECT_GE(r, -1.0 - 1e-5);
    EXPECT_LE(r, 1.0 + 1e-5);
    ++checked;
  }
  EXPECT_GT(checked, 1500);  // about half the tuples of 1-3 step episodes have a successor
}

TEST(Dataset, StatisticsNormaliseTheInputs) {
  const Dataset d = generateDataset(small(20'000, 2));
  Eigen::VectorXf mean, scale;
  observationStatistics(d, mean, scale);
  ASSERT_EQ(mean.size(), 4);
  // The statistics pool o and o', so the pooled normalised inputs have mean 0 and variance 1.
  for (int r = 0; r < 4; ++r) {
    double m = 0, v = 0;
    for (const Eigen::MatrixXf* obs : {&d.obs, &d.obs_end}) {
      for (Eigen::Index j = 0; j < obs->cols(); ++j) {
        const double z = ((*obs)(r, j) - mean(r)) * scale(r);
        m += z;
        v += z * z;
      }
    }
    m /= 2.0 * static_cast<double>(d.obs.cols());
    v /= 2.0 * static_cast<double>(d.obs.cols());
    EXPECT_NEAR(m, 0.0, 1e-3) << r;
    EXPECT_NEAR(v, 1.0, 1e-3) << r;
  }
}

TEST(Dataset, RejectsImpossibleConfigs) {
  DatasetConfig c;
  c.samples = 0;
  EXPECT_THROW(generateDataset(c), std::invalid_argument);
  c = DatasetConfig{};
  c.threads = 0;
  EXPECT_THROW(c.validate(), std::invalid_argument);
  c = DatasetConfig{};
  c.min_episode_steps = 8;
  c.max_episode_steps = 6;
  EXPECT_THROW(c.validate(), std::invalid_argument);
}

TEST(PersonWalk, CircleAndSGeometry) {
  PersonWalk circle;
  circle.speed = 0.3;
  circle.turn_rate = 0.3;
  Pose2D p{0, 0, 0};
  const int steps = 200;
  const double dt = 2 * std::numbers::pi / 0.3 / steps;
  double max_y = 0;
  for (int s = 0; s < steps; ++s) {
    p = advancePerson(p, circle, s * dt, dt);
    max_y = std::max(max_y, p.y);
  }
  EXPECT_NEAR(p.x, 0.0, 1e-3);  // one full turn brings the person back
  EXPECT_NEAR(p.y, 0.0, 1e-3);
  EXPECT_NEAR(max_y, 2.0, 1e-3);  // radius v / omega = 1 m
  PersonWalk s_walk = circle;
  s_walk.switch_period = std::numbers::pi / 0.3;
  EXPECT_DOUBLE_EQ(s_walk.turnRateAt(1.0), 0.3);
  EXPECT_DOUBLE_EQ(s_walk.turnRateAt(11.0), -0.3);
  EXPECT_DOUBLE_EQ(s_walk.turnRateAt(22.0), 0.3);
}

}  // namespace
}  // namespace followahead::train
