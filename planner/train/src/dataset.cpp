#include "followahead/train/dataset.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <exception>
#include <mutex>
#include <numbers>
#include <stdexcept>
#include <thread>

#include "followahead/pose.hpp"
#include "followahead/reward.hpp"
#include "followahead/train/rng.hpp"
#include "followahead/train/simulation.hpp"

namespace followahead::train {

void DatasetConfig::validate() const {
  auto fail = [](const char* what) { throw std::invalid_argument(std::string("DatasetConfig.") + what); };
  if (samples == 0) fail("samples must be at least 1");
  if (threads < 1) fail("threads must be at least 1");
  if (action_turns.empty() || action_turns.size() > 255) fail("action_turns must hold 1..255 turns");
  if (!(step_length > 0.0)) fail("step_length must be positive");
  if (!action_steps.empty() && action_steps.size() != action_turns.size())
    fail("action_steps must hold one step per action (or none)");
  for (double s : action_steps)
    if (!(s >= 0.0)) fail("action_steps must be >= 0");
  if (!(time_step > 0.0)) fail("time_step must be positive");
  if (!(gamma > 0.0 && gamma <= 1.0)) fail("gamma must be in (0, 1]");
  if (min_episode_steps < 1 || max_episode_steps < min_episode_steps || max_episode_steps > 255)
    fail("episode steps must satisfy 1 <= min_episode_steps <= max_episode_steps <= 255");
  if (!(min_person_speed >= 0.0 && max_person_speed >= min_person_speed))
    fail("person speeds are inconsistent");
  if (!(max_turn_rate >= 0.0)) fail("max_turn_rate must not be negative");
  if (!(min_start_distance >= 0.0 && max_start_distance >= min_start_distance))
    fail("start distances are inconsistent");
  if (!(front_bias >= 0.0 && front_bias <= 1.0)) fail("front_bias must be in [0, 1]");
  if (chunk_samples == 0) fail("chunk_samples must be at least 1");
}

namespace {

PersonWalk randomWalk(const DatasetConfig& c, Rng& rng) {
  PersonWalk w;
  w.speed = rng.uniform(c.min_person_speed, c.max_person_speed);
  switch (rng.below(3)) {
    case 0:  // straight
      break;
    case 1:  // a turn of either sign
      w.turn_rate = rng.uniform(-c.max_turn_rate, c.max_turn_rate);
      break;
    default:  // a wave form
      w.wave_amplitude = rng.uniform(0.1, std::max(0.1, c.max_turn_rate));
      w.wave_period = rng.uniform(4.0, 12.0);
      w.wave_phase = rng.uniform(0.0, 2.0 * std::numbers::pi);
      break;
  }
  return w;
}

// Fills samples [begin, end) of `data` with whole or (for the last one) truncated episodes.
void generateChunk(const DatasetConfig& c, Rng& rng, Dataset& data, std::size_t begin, std::size_t end) {
  const int obs_size = observationSize(c.observation);
  const int max_steps = c.max_episode_steps;
  std::vector<Pose2D> robots(static_cast<std::size_t>(max_steps) + 1), people(robots.size());
  std::vector<double> rewards(static_cast<std::size_t>(max_steps));
  std::size_t i = begin;
  while (i < end) {
    const int n = c.min_episode_steps + static_cast<int>(rng.below(static_cast<std::uint32_t>(
                                            c.max_episode_steps - c.min_episode_steps + 1)));
    const std::uint8_t a =
        static_cast<std::uint8_t>(rng.below(static_cast<std::uint32_t>(c.action_turns.size())));
    const PersonWalk walk = randomWalk(c, rng);
    // The observation is translation and rotation invariant; a random person heading costs nothing and
    // exercises wrapAngle everywhere.
    people[0] = {0.0, 0.0, rng.uniform(-std::numbers::pi, std::numbers::pi)};
    const double distance = rng.uniform(c.min_start_distance, c.max_start_distance);
    const bool in_front = rng.uniform() < c.front_bias;
    const double bearing =
        people[0].theta + (in_front ? rng.uniform(-std::numbers::pi / 3, std::numbers::pi / 3)
                                    : rng.uniform(-std::numbers::pi, std::numbers::pi));
    const bool aligned = rng.uniform() < 0.5;
    const double heading = aligned
                               ? people[0].theta + rng.uniform(-std::numbers::pi / 4, std::numbers::pi / 4)
                               : rng.uniform(-std::numbers::pi, std::numbers::pi);
    robots[0] = {distance * std::cos(bearing), distance * std::sin(bearing), wrapAngle(heading)};
    const double turn = c.action_turns[a];
    const double step = c.action_steps.empty() ? c.step_length : c.action_steps[a];
    for (int s = 0; s < n; ++s) {
      const std::size_t k = static_cast<std::size_t>(s);
      robots[k + 1] = applyStep(robots[k], turn, step);
      people[k + 1] = advancePerson(people[k], walk, s * c.time_step, c.time_step);
      rewards[k] = followAheadReward(robots[k + 1], people[k + 1]);  // eq. 1 after the move
    }
    float end_obs[8];
    makeObservation(c.observation, robots[static_cast<std::size_t>(n)], people[static_cast<std::size_t>(n)],
                    end_obs);
    double ret = 0.0;
    // Backwards so each R_t = r_t + gamma R_{t+1} comes in one pass.
    for (int s = n - 1; s >= 0; --s) {
      ret = rewards[static_cast<std::size_t>(s)] + c.gamma * ret;
      const std::size_t j = i + static_cast<std::size_t>(s);
      if (j >= end) continue;
      const Eigen::Index col = static_cast<Eigen::Index>(j);
      makeObservation(c.observation, robots[static_cast<std::size_t>(s)], people[static_cast<std::size_t>(s)],
                      data.obs.col(col).data());
      for (int r = 0; r < obs_size; ++r) data.obs_end(r, col) = end_obs[r];
      data.ret(col) = static_cast<float>(ret);
      data.action[j] = a;
      data.steps[j] = static_cast<std::uint8_t>(n - s);
    }
    i += static_cast<std::size_t>(n);
  }
}

}  // namespace

Dataset generateDataset(const DatasetConfig& c, const ProgressFn& progress) {
  c.validate();
  const int obs_size = observationSize(c.observation);
  if (obs_size > 8) throw std::invalid_argument("generateDataset: observation larger than 8 inputs");
  Dataset data;
  const Eigen::Index n = static_cast<Eigen::Index>(c.samples);
  data.obs.resize(obs_size, n);
  data.obs_end.resize(obs_size, n);
  data.ret.resize(n);
  data.action.resize(c.samples);
  data.steps.resize(c.samples);

  const std::size_t chunks = (c.samples + c.chunk_samples - 1) / c.chunk_samples;
  std::atomic<std::size_t> next_chunk{0};
  std::mutex progress_mutex;
  std::size_t done = 0;
  std::exception_ptr failure;
  auto worker = [&] {
    try {
      for (std::size_t chunk; (chunk = next_chunk.fetch_add(1)) < chunks;) {
        const std::size_t begin = chunk * c.chunk_samples;
        const std::size_t end = std::min(c.samples, begin + c.chunk_samples);
        Rng rng(deriveSeed(c.seed, chunk));
        generateChunk(c, rng, data, begin, end);
        std::lock_guard lock(progress_mutex);
        done += end - begin;
        if (progress) progress(done, c.samples);
      }
    } catch (...) {
      std::lock_guard lock(progress_mutex);
      if (!failure) failure = std::current_exception();
      next_chunk = chunks;
    }
  };
  const int threads = static_cast<int>(std::min<std::size_t>(static_cast<std::size_t>(c.threads), chunks));
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t) pool.emplace_back(worker);
  worker();
  for (std::thread& t : pool) t.join();
  if (failure) std::rethrow_exception(failure);
  return data;
}

void observationStatistics(const Dataset& data, Eigen::VectorXf& mean, Eigen::VectorXf& scale) {
  const Eigen::Index rows = data.obs.rows();
  const double count = 2.0 * static_cast<double>(data.obs.cols());
  if (data.obs.cols() == 0) throw std::invalid_argument("observationStatistics: empty dataset");
  Eigen::VectorXd sum = Eigen::VectorXd::Zero(rows), sq = Eigen::VectorXd::Zero(rows);
  for (const Eigen::MatrixXf* m : {&data.obs, &data.obs_end}) {
    for (Eigen::Index j = 0; j < m->cols(); ++j) {
      const Eigen::VectorXd v = m->col(j).cast<double>();
      sum += v;
      sq += v.cwiseProduct(v);
    }
  }
  mean.resize(rows);
  scale.resize(rows);
  for (Eigen::Index r = 0; r < rows; ++r) {
    const double mu = sum(r) / count;
    const double var = std::max(0.0, sq(r) / count - mu * mu);
    mean(r) = static_cast<float>(mu);
    scale(r) = var > 1e-12 ? static_cast<float>(1.0 / std::sqrt(var)) : 1.0f;
  }
}

}  // namespace followahead::train
