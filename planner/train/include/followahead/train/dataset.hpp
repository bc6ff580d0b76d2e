#pragma once

#include <cstdint>
#include <functional>
#include <vector>

#include <Eigen/Core>

#include "followahead/config.hpp"
#include "followahead/qnet.hpp"

namespace followahead::train {

/// How the (o, a, R, o') tuples of Section III-C are drawn. Plain data; validate() throws
/// std::invalid_argument naming the field. Robot moves default to the planner's SearchConfig.
struct DatasetConfig {
  std::size_t samples = 10'000'000;
  std::uint64_t seed = 1;
  int threads = 2;  ///< worker threads; the dataset does not depend on it
  ObservationKind observation = ObservationKind::RobotFramePoseSinCos;
  std::vector<double> action_turns = SearchConfig{}.action_turns;  ///< radians, psi of eq. 6
  double step_length = SearchConfig{}.step_length;                 ///< metres per step
  std::vector<double> action_steps;  ///< metres of each action where they differ (empty: step_length)
  double time_step = SearchConfig{}.time_step;  ///< seconds per step
  double gamma = 0.99;                          ///< discount of eq. 7
  /// Each episode holds one action for a length drawn from [min, max]. Short on purpose: a tuple's target
  /// values "hold a for k steps, then act greedily", so long episodes teach that turning is bad (holding a
  /// 45 deg turn for 6-10 steps is a full loop); see planner/train/README.md for the measured effect.
  int min_episode_steps = 1;
  int max_episode_steps = 3;
  double min_person_speed = 0.3;    ///< m/s
  double max_person_speed = 0.6;    ///< m/s
  double max_turn_rate = 0.6;       ///< rad/s, bound of the constant turns and of the wave amplitude
  double min_start_distance = 0.2;  ///< metres between robot and person at the episode start
  double max_start_distance = 4.0;
  double front_bias = 0.5;  ///< probability that the robot starts within +-60 deg in front of the person
  std::size_t chunk_samples = 1 << 16;  ///< work unit; each chunk has its own generator seeded from `seed`

  void validate() const;
};

/// The tuples, stored column-wise: sample i is (obs.col(i), action[i], ret[i], obs_end.col(i), steps[i]):
/// ret[i] is the discounted reward sum from step t to the episode's end and obs_end the observation there,
/// steps[i] = k steps later. Observations are raw (not normalised).
struct Dataset {
  Eigen::MatrixXf obs;
  Eigen::MatrixXf obs_end;
  Eigen::VectorXf ret;
  std::vector<std::uint8_t> action;
  std::vector<std::uint8_t> steps;
  std::size_t size() const { return action.size(); }
};

/// Called with (samples done, samples total) as chunks finish, from one thread at a time.
using ProgressFn = std::function<void(std::size_t, std::size_t)>;

/// Generates `config.samples` tuples in free space with `config.threads` threads. Deterministic in
/// config.seed: chunk c always gets the generator deriveSeed(seed, c) and lands at offset c * chunk_samples.
Dataset generateDataset(const DatasetConfig& config, const ProgressFn& progress = {});

/// Per-input mean and 1 / standard deviation of a dataset's observations (both o and o'), for
/// QNetWeights::input_mean / input_scale. A constant input gets scale 1.
void observationStatistics(const Dataset& data, Eigen::VectorXf& mean, Eigen::VectorXf& scale);

}  // namespace followahead::train
