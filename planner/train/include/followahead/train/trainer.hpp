#pragma once

#include <cstdint>
#include <functional>
#include <limits>
#include <vector>

#include "followahead/qnet.hpp"
#include "followahead/train/dataset.hpp"
#include "followahead/train/evaluate.hpp"
#include "followahead/train/mlp.hpp"

namespace followahead::train {

/// Double DQN on a fixed dataset (Section III-C). Plain data; validate() throws std::invalid_argument.
struct TrainConfig {
  std::vector<int> hidden{64, 64};  ///< hidden layer widths
  Activation hidden_activation = Activation::Tanh;
  std::int64_t iterations = 100'000;  ///< mini-batch updates
  int batch = 256;
  double learning_rate = 1e-3;  ///< Adam
  int target_period = 500;      ///< iterations between copies of the online net into the target net
  double gamma = 0.99;          ///< must match the dataset's
  double huber_delta = 1.0;
  /// Multiplies the returns in the targets. 1 - gamma makes Q the discount-weighted mean reward, in [-1, 1]
  /// like eq. 1 and like the paper's node values ("values within the range of [-1, 1]", occlusion -1).
  double value_scale = 1.0;
  std::uint64_t seed = 1;           ///< initial weights and mini-batch draws
  std::int64_t curve_period = 500;  ///< iterations per training-curve point (mean loss over the period)
  int eval_points = 20;             ///< closed-loop evaluations along the curve (0: none)
  void validate() const;
};

struct CurvePoint {
  std::int64_t iteration = 0;
  double loss = 0.0;  ///< mean Huber loss over the preceding curve_period iterations
  double eval_return = std::numeric_limits<double>::quiet_NaN();  ///< circle-walk drl return, NaN if not run
};

struct TrainResult {
  QNetWeights weights;  ///< ready for QNet / io::writeWeightsFile; metadata left for the caller
  std::vector<CurvePoint> curve;
  double final_loss = 0.0;  ///< the last curve point's loss
  EvalResult eval;          ///< at the end of training
};

/// Called now and then with (iterations done, total, recent mean loss), on the calling thread.
using TrainProgressFn = std::function<void(std::int64_t, std::int64_t, double)>;

/// One mini-batch gathered from the dataset, inputs normalised.
struct Batch {
  Eigen::MatrixXf obs, obs_end;
  Eigen::VectorXf ret;
  std::vector<std::uint8_t> action, steps;
};

/// Double DQN targets: y = scale R + gamma^k Q_target(o', argmax_a' Q_online(o', a')).
void doubleDqnTargets(const Mlp& online, const Mlp& target, const Batch& batch, double gamma,
                      Eigen::VectorXf& targets, ForwardCache& scratch_a, ForwardCache& scratch_b,
                      double value_scale = 1.0);

/// Trains a Q-net on `data` (generated with `data_config`). Single-threaded and deterministic: the same
/// dataset and config give bit-identical weights.
TrainResult trainQNet(const Dataset& data, const DatasetConfig& data_config, const TrainConfig& config,
                      const EvalConfig& eval_config, const TrainProgressFn& progress = {});

/// The weights of `mlp` with the dataset's normalisation and robot moves, as the planner loads them.
QNetWeights toQNetWeights(const Mlp& mlp, const DatasetConfig& data_config, const Eigen::VectorXf& input_mean,
                          const Eigen::VectorXf& input_scale);

}  // namespace followahead::train
