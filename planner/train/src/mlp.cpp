#include "followahead/train/mlp.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "followahead/train/rng.hpp"

namespace followahead::train {

namespace {

void activate(Eigen::MatrixXf& z, Activation activation) {
  switch (activation) {
    case Activation::Identity:
      break;
    case Activation::Tanh:
      z = z.array().tanh().matrix();
      break;
    case Activation::Relu:
      z = z.array().max(0.0f).matrix();
      break;
  }
}

// d activation / d z expressed through the activation's output a, multiplied into `d` in place.
void multiplyDerivative(Eigen::MatrixXf& d, const Eigen::MatrixXf& a, Activation activation) {
  switch (activation) {
    case Activation::Identity:
      break;
    case Activation::Tanh:
      d.array() *= 1.0f - a.array().square();
      break;
    case Activation::Relu:
      d.array() *= (a.array() > 0.0f).cast<float>();
      break;
  }
}

}  // namespace

Mlp::Mlp(std::vector<DenseLayer> layers) : layers_(std::move(layers)) {
  if (layers_.empty()) throw std::invalid_argument("Mlp: no layers");
  for (std::size_t l = 0; l < layers_.size(); ++l) {
    const DenseLayer& layer = layers_[l];
    if (layer.bias.size() != layer.weight.rows())
      throw std::invalid_argument("Mlp: layer " + std::to_string(l) + ": bias size != weight rows");
    if (l > 0 && layer.weight.cols() != layers_[l - 1].weight.rows())
      throw std::invalid_argument("Mlp: layer " + std::to_string(l) + ": inputs != previous layer outputs");
  }
}

Mlp Mlp::glorot(int inputs, const std::vector<int>& hidden, int outputs, Activation hidden_activation,
                std::uint64_t seed) {
  if (inputs <= 0 || outputs <= 0) throw std::invalid_argument("Mlp::glorot: sizes must be positive");
  std::vector<int> sizes{inputs};
  for (int h : hidden) {
    if (h <= 0) throw std::invalid_argument("Mlp::glorot: hidden layer sizes must be positive");
    sizes.push_back(h);
  }
  sizes.push_back(outputs);
  Rng rng(seed);
  std::vector<DenseLayer> layers;
  for (std::size_t l = 0; l + 1 < sizes.size(); ++l) {
    DenseLayer layer;
    const int in = sizes[l], out = sizes[l + 1];
    const double limit = std::sqrt(6.0 / (in + out));
    layer.weight.resize(out, in);
    // Column-major fill order is part of the reproducibility contract.
    for (Eigen::Index j = 0; j < layer.weight.cols(); ++j)
      for (Eigen::Index i = 0; i < layer.weight.rows(); ++i)
        layer.weight(i, j) = static_cast<float>(rng.uniform(-limit, limit));
    layer.bias = Eigen::VectorXf::Zero(out);
    layer.activation = (l + 2 == sizes.size()) ? Activation::Identity : hidden_activation;
    layers.push_back(std::move(layer));
  }
  return Mlp(std::move(layers));
}

int Mlp::inputSize() const { return layers_.empty() ? 0 : static_cast<int>(layers_.front().weight.cols()); }
int Mlp::outputSize() const { return layers_.empty() ? 0 : static_cast<int>(layers_.back().weight.rows()); }

std::size_t Mlp::parameterCount() const {
  std::size_t n = 0;
  for (const DenseLayer& l : layers_) n += static_cast<std::size_t>(l.weight.size() + l.bias.size());
  return n;
}

const Eigen::MatrixXf& Mlp::forward(const Eigen::Ref<const Eigen::MatrixXf>& input,
                                    ForwardCache& cache) const {
  if (input.rows() != inputSize()) throw std::invalid_argument("Mlp::forward: input rows != input size");
  cache.activations.resize(layers_.size() + 1);
  cache.activations[0] = input;
  for (std::size_t l = 0; l < layers_.size(); ++l) {
    Eigen::MatrixXf& z = cache.activations[l + 1];
    // Product, bias and activation as separate statements: the fused form does not vectorise.
    z.noalias() = layers_[l].weight * cache.activations[l];
    z.colwise() += layers_[l].bias;
    activate(z, layers_[l].activation);
  }
  return cache.activations.back();
}

void Mlp::backward(ForwardCache& cache, const Eigen::Ref<const Eigen::MatrixXf>& d_output,
                   MlpGradients& grads) const {
  if (cache.activations.size() != layers_.size() + 1)
    throw std::invalid_argument("Mlp::backward: cache does not hold a forward pass of this network");
  grads.weight.resize(layers_.size());
  grads.bias.resize(layers_.size());
  Eigen::MatrixXf delta = d_output;  // d loss / d (output of layer l), outputs x batch
  Eigen::MatrixXf previous;
  for (std::size_t l = layers_.size(); l-- > 0;) {
    multiplyDerivative(delta, cache.activations[l + 1], layers_[l].activation);  // now d loss / d z
    grads.weight[l].noalias() = delta * cache.activations[l].transpose();
    grads.bias[l] = delta.rowwise().sum();
    if (l > 0) {
      previous.noalias() = layers_[l].weight.transpose() * delta;
      delta.swap(previous);
    }
  }
}

void AdamConfig::validate() const {
  if (!(learning_rate > 0.0) || !std::isfinite(learning_rate))
    throw std::invalid_argument("AdamConfig.learning_rate must be positive and finite");
  if (!(beta1 >= 0.0 && beta1 < 1.0)) throw std::invalid_argument("AdamConfig.beta1 must be in [0, 1)");
  if (!(beta2 >= 0.0 && beta2 < 1.0)) throw std::invalid_argument("AdamConfig.beta2 must be in [0, 1)");
  if (!(epsilon > 0.0)) throw std::invalid_argument("AdamConfig.epsilon must be positive");
}

Adam::Adam(const Mlp& shape, AdamConfig config) : config_(config) {
  config_.validate();
  for (const DenseLayer& l : shape.layers()) {
    m_.weight.push_back(Eigen::MatrixXf::Zero(l.weight.rows(), l.weight.cols()));
    v_.weight.push_back(Eigen::MatrixXf::Zero(l.weight.rows(), l.weight.cols()));
    m_.bias.push_back(Eigen::VectorXf::Zero(l.bias.size()));
    v_.bias.push_back(Eigen::VectorXf::Zero(l.bias.size()));
  }
}

void Adam::step(Mlp& mlp, const MlpGradients& grads) {
  ++t_;
  const float b1 = static_cast<float>(config_.beta1), b2 = static_cast<float>(config_.beta2);
  const float eps = static_cast<float>(config_.epsilon);
  // Bias corrections folded into the step size: lr * sqrt(1 - b2^t) / (1 - b1^t).
  const float step = static_cast<float>(config_.learning_rate * std::sqrt(1.0 - std::pow(config_.beta2, t_)) /
                                        (1.0 - std::pow(config_.beta1, t_)));
  auto update = [&](auto& param, const auto& grad, auto& m, auto& v) {
    m.array() = b1 * m.array() + (1.0f - b1) * grad.array();
    v.array() = b2 * v.array() + (1.0f - b2) * grad.array().square();
    param.array() -= step * m.array() / (v.array().sqrt() + eps);
  };
  std::vector<DenseLayer>& layers = mlp.layers();
  for (std::size_t l = 0; l < layers.size(); ++l) {
    update(layers[l].weight, grads.weight[l], m_.weight[l], v_.weight[l]);
    update(layers[l].bias, grads.bias[l], m_.bias[l], v_.bias[l]);
  }
}

double huberLoss(const Eigen::MatrixXf& q, const std::vector<std::uint8_t>& actions,
                 const Eigen::VectorXf& targets, Eigen::MatrixXf& d_q, double delta) {
  const Eigen::Index batch = q.cols();
  if (static_cast<Eigen::Index>(actions.size()) != batch || targets.size() != batch || batch == 0)
    throw std::invalid_argument("huberLoss: batch sizes differ or are zero");
  d_q.setZero(q.rows(), batch);
  double loss = 0.0;
  const double inv = 1.0 / static_cast<double>(batch);
  for (Eigen::Index j = 0; j < batch; ++j) {
    const int a = actions[static_cast<std::size_t>(j)];
    const double e = static_cast<double>(q(a, j)) - static_cast<double>(targets(j));
    const double abs_e = std::abs(e);
    loss += abs_e <= delta ? 0.5 * e * e : delta * (abs_e - 0.5 * delta);
    d_q(a, j) = static_cast<float>((abs_e <= delta ? e : (e > 0 ? delta : -delta)) * inv);
  }
  return loss * inv;
}

}  // namespace followahead::train
