#include "followahead/qnet.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

namespace followahead {
namespace {

[[noreturn]] void fail(const std::string& what) { throw std::invalid_argument("QNet: " + what); }

template <typename Derived>
bool allFinite(const Eigen::DenseBase<Derived>& m) {
  return m.allFinite();
}

}  // namespace

int observationSize(ObservationKind kind) {
  switch (kind) {
    case ObservationKind::RobotFramePose:
      return 3;
    case ObservationKind::RobotFramePoseSinCos:
      return 4;
  }
  return 0;
}

void makeObservation(ObservationKind kind, const Pose2D& robot, const Pose2D& person, float* out) {
  const Pose2D rel = relativePose(robot, person);
  out[0] = static_cast<float>(rel.x);
  out[1] = static_cast<float>(rel.y);
  if (kind == ObservationKind::RobotFramePose) {
    out[2] = static_cast<float>(rel.theta);
  } else {
    out[2] = static_cast<float>(std::cos(rel.theta));
    out[3] = static_cast<float>(std::sin(rel.theta));
  }
}

QNet::QNet(QNetWeights weights) : weights_(std::move(weights)) {
  input_size_ = observationSize(weights_.observation);
  if (input_size_ == 0) {
    fail("unknown observation kind");
  }
  const Eigen::Index n_in = input_size_;
  // Empty normalisation means none: mean 0, scale 1.
  if (weights_.input_mean.size() == 0) {
    weights_.input_mean = Eigen::VectorXf::Zero(n_in);
  }
  if (weights_.input_scale.size() == 0) {
    weights_.input_scale = Eigen::VectorXf::Ones(n_in);
  }
  if (weights_.input_mean.size() != n_in || weights_.input_scale.size() != n_in) {
    fail("input_mean and input_scale need " + std::to_string(n_in) +
         " entries for this observation kind, got " + std::to_string(weights_.input_mean.size()) + " and " +
         std::to_string(weights_.input_scale.size()));
  }
  if (!allFinite(weights_.input_mean) || !allFinite(weights_.input_scale)) {
    fail("input_mean / input_scale hold a non-finite number");
  }
  if (weights_.action_turns.empty()) {
    fail("action_turns is empty");
  }
  for (double turn : weights_.action_turns) {
    if (!std::isfinite(turn)) {
      fail("action_turns holds a non-finite number");
    }
  }
  if (!weights_.action_steps.empty() && weights_.action_steps.size() != weights_.action_turns.size()) {
    fail("action_steps has " + std::to_string(weights_.action_steps.size()) + " entries for " +
         std::to_string(weights_.action_turns.size()) + " actions");
  }
  for (double step : weights_.action_steps) {
    if (!std::isfinite(step) || step < 0.0) {
      fail("action_steps must be finite and >= 0");
    }
  }
  if (!std::isfinite(weights_.step_length) || weights_.step_length <= 0.0 ||
      !std::isfinite(weights_.time_step) || weights_.time_step <= 0.0) {
    fail("step_length and time_step must be finite and > 0");
  }
  if (weights_.layers.empty()) {
    fail("no layers");
  }
  Eigen::Index inputs = n_in;
  for (std::size_t i = 0; i < weights_.layers.size(); ++i) {
    const DenseLayer& layer = weights_.layers[i];
    const std::string name = "layer " + std::to_string(i) + ": ";
    if (layer.weight.rows() == 0) {
      fail(name + "has no outputs");
    }
    if (layer.weight.cols() != inputs) {
      fail(name + "weight has " + std::to_string(layer.weight.cols()) + " columns, expected " +
           std::to_string(inputs) + (i == 0 ? " (the observation size)" : " (the previous layer's outputs)"));
    }
    if (layer.bias.size() != layer.weight.rows()) {
      fail(name + "bias has " + std::to_string(layer.bias.size()) + " entries, expected " +
           std::to_string(layer.weight.rows()));
    }
    if (!allFinite(layer.weight) || !allFinite(layer.bias)) {
      fail(name + "holds a non-finite number");
    }
    if (layer.activation != Activation::Identity && layer.activation != Activation::Tanh &&
        layer.activation != Activation::Relu) {
      fail(name + "unknown activation");
    }
    inputs = layer.weight.rows();
  }
  if (inputs != static_cast<Eigen::Index>(weights_.action_turns.size())) {
    fail("layer " + std::to_string(weights_.layers.size() - 1) + ": " + std::to_string(inputs) +
         " outputs, but there are " + std::to_string(weights_.action_turns.size()) + " actions");
  }
}

std::size_t QNet::parameterCount() const {
  std::size_t n = 0;
  for (const DenseLayer& layer : weights_.layers) {
    n += static_cast<std::size_t>(layer.weight.size() + layer.bias.size());
  }
  return n;
}

namespace {

using MatMap = Eigen::Map<Eigen::MatrixXf>;

// Runs the layers on `n` normalised-in-place columns held in `ws.a` and writes actions x n values to `q_out`
// (column-major). The workspace matrices are only grown, never shrunk, and used through maps, so alternating
// layer widths do not reallocate them.
void runLayers(const QNetWeights& w, Eigen::Index input_size, Eigen::Index n, float* q_out,
               QNet::Workspace& ws) {
  MatMap x(ws.a.data(), input_size, n);
  x.colwise() -= w.input_mean;
  x.array().colwise() *= w.input_scale.array();
  float* in = ws.a.data();
  float* out = ws.b.data();
  Eigen::Index rows = input_size;
  const std::size_t last = w.layers.size() - 1;
  for (std::size_t i = 0; i <= last; ++i) {
    const DenseLayer& layer = w.layers[i];
    MatMap dst(i == last ? q_out : out, layer.weight.rows(), n);
    dst.noalias() = layer.weight * MatMap(in, rows, n);
    // Bias add and activation as separate statements: the fused expression does not vectorise.
    dst.colwise() += layer.bias;
    switch (layer.activation) {
      case Activation::Identity:
        break;
      case Activation::Tanh:
        dst = dst.array().tanh().matrix();
        break;
      case Activation::Relu:
        dst = dst.cwiseMax(0.0f);
        break;
    }
    rows = layer.weight.rows();
    std::swap(in, out);
  }
}

void growWorkspace(const QNetWeights& w, Eigen::Index input_size, Eigen::Index n, QNet::Workspace& ws) {
  Eigen::Index width = input_size;
  for (const DenseLayer& layer : w.layers) {
    width = std::max(width, layer.weight.rows());
  }
  if (ws.a.size() < width * n) {
    ws.a.resize(width * n, 1);
  }
  if (ws.b.size() < width * n) {
    ws.b.resize(width * n, 1);
  }
}

}  // namespace

void QNet::evaluate(const Eigen::Ref<const Eigen::MatrixXf>& observations, Eigen::MatrixXf& q,
                    Workspace& ws) const {
  if (observations.rows() != input_size_) {
    throw std::invalid_argument("QNet::evaluate: observations need " + std::to_string(input_size_) + " rows");
  }
  const Eigen::Index n = observations.cols();
  growWorkspace(weights_, input_size_, n, ws);
  MatMap(ws.a.data(), input_size_, n) = observations;
  q.resize(actionCount(), n);
  if (n > 0) {
    runLayers(weights_, input_size_, n, q.data(), ws);
  }
}

void QNet::evaluateOne(const Pose2D& robot, const Pose2D& person, float* q_out, Workspace& ws) const {
  growWorkspace(weights_, input_size_, 1, ws);
  makeObservation(weights_.observation, robot, person, ws.a.data());
  runLayers(weights_, input_size_, 1, q_out, ws);
}

}  // namespace followahead
