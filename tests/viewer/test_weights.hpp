#pragma once

// A small Q-net with seeded random weights, so the viewer tests start a real fa-server without depending on a
// trained model (the plans are real searches; only their quality is arbitrary).
#include <numbers>
#include <random>

#include "followahead/qnet.hpp"

namespace followahead::testing {

inline QNetWeights randomTestWeights(unsigned seed = 7) {
  std::mt19937 gen(seed);
  std::normal_distribution<float> normal(0.0f, 0.5f);
  QNetWeights w;
  w.observation = ObservationKind::RobotFramePoseSinCos;
  w.input_mean = Eigen::VectorXf::Zero(4);
  w.input_scale = Eigen::VectorXf::Ones(4);
  w.action_turns = {-std::numbers::pi / 4, 0.0, std::numbers::pi / 4};
  auto layer = [&](int in, int out, Activation a) {
    DenseLayer l;
    l.weight = Eigen::MatrixXf(out, in);
    for (int i = 0; i < l.weight.size(); ++i) l.weight.data()[i] = normal(gen);
    l.bias = Eigen::VectorXf::Zero(out);
    l.activation = a;
    return l;
  };
  w.layers = {layer(4, 16, Activation::Tanh), layer(16, 3, Activation::Identity)};
  w.metadata["purpose"] = "viewer tests: random weights";
  return w;
}

}  // namespace followahead::testing
