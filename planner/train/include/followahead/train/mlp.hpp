#pragma once

#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "followahead/qnet.hpp"

namespace followahead::train {

/// Activations of one batched forward pass, kept for the backward pass. `activations[0]` is the (already
/// normalised) input, `activations[l + 1]` the output of layer l; each is features x batch.
struct ForwardCache {
  std::vector<Eigen::MatrixXf> activations;
};

/// Parameter gradients, shaped like the layers they belong to.
struct MlpGradients {
  std::vector<Eigen::MatrixXf> weight;
  std::vector<Eigen::VectorXf> bias;
};

/// A trainable multi-layer perceptron on the planner's DenseLayer type, so the trained layers go into
/// QNetWeights unchanged. Batches are matrices with one column per sample. Single-threaded and
/// deterministic: the same calls on the same values give bit-identical results.
class Mlp {
 public:
  Mlp() = default;
  explicit Mlp(std::vector<DenseLayer> layers);

  /// Glorot-uniform weights, zero biases; hidden layers use `hidden_activation`, the output is Identity.
  /// `seed` fully determines the values (own bit-exact uniform draw, not std::uniform_real_distribution).
  static Mlp glorot(int inputs, const std::vector<int>& hidden, int outputs, Activation hidden_activation,
                    std::uint64_t seed);

  int inputSize() const;
  int outputSize() const;
  const std::vector<DenseLayer>& layers() const { return layers_; }
  std::vector<DenseLayer>& layers() { return layers_; }
  std::size_t parameterCount() const;

  /// Output (outputs x batch) of `input` (inputs x batch); keeps every activation in `cache`.
  const Eigen::MatrixXf& forward(const Eigen::Ref<const Eigen::MatrixXf>& input, ForwardCache& cache) const;

  /// Given d loss / d output (outputs x batch) for the pass stored in `cache`, writes the parameter
  /// gradients into `grads` (resized as needed). Overwrites the cache's activations as scratch.
  void backward(ForwardCache& cache, const Eigen::Ref<const Eigen::MatrixXf>& d_output,
                MlpGradients& grads) const;

 private:
  std::vector<DenseLayer> layers_;
};

/// Adam (Kingma & Ba) with bias correction. Keeps first and second moments per parameter.
struct AdamConfig {
  double learning_rate = 1e-3;
  double beta1 = 0.9;
  double beta2 = 0.999;
  double epsilon = 1e-8;
  void validate() const;
};

class Adam {
 public:
  Adam(const Mlp& shape, AdamConfig config);
  void step(Mlp& mlp, const MlpGradients& grads);
  std::int64_t steps() const { return t_; }

 private:
  AdamConfig config_;
  std::int64_t t_ = 0;
  MlpGradients m_, v_;
};

/// Huber loss (delta 1 by default) of the Q values of the taken actions against targets, averaged over the
/// batch. `q` is actions x batch, `actions` and `targets` have batch entries. Writes d loss / d q into
/// `d_q` (zero except at the taken actions) and returns the loss.
double huberLoss(const Eigen::MatrixXf& q, const std::vector<std::uint8_t>& actions,
                 const Eigen::VectorXf& targets, Eigen::MatrixXf& d_q, double delta = 1.0);

}  // namespace followahead::train
