#pragma once

// Shared by the harnesses: a small, seeded Q-net (the bundled weights need not exist for fuzzing) and
// an input-to-string helper. Header-only so each harness stays one translation unit.

#include <cstddef>
#include <cstdint>
#include <random>
#include <string>

#include "followahead/qnet.hpp"

namespace fuzz {

inline std::string bytes(const std::uint8_t* data, std::size_t size) {
  return std::string(reinterpret_cast<const char*>(data), size);
}

/// A 4 -> 16 (tanh) -> 3 network with weights from a fixed seed: shaped like the real one, values arbitrary.
inline followahead::QNetWeights smallWeights() {
  using namespace followahead;
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> u(-0.5f, 0.5f);
  QNetWeights w;
  w.observation = ObservationKind::RobotFramePoseSinCos;
  w.input_mean = Eigen::VectorXf::Zero(4);
  w.input_scale = Eigen::VectorXf::Ones(4);
  w.action_turns = {-0.7853981633974483, 0.0, 0.7853981633974483};
  auto layer = [&](int out, int in, Activation a) {
    DenseLayer l;
    l.weight.resize(out, in);
    l.bias.resize(out);
    for (int r = 0; r < out; ++r) {
      l.bias(r) = u(rng);
      for (int c = 0; c < in; ++c) l.weight(r, c) = u(rng);
    }
    l.activation = a;
    return l;
  };
  w.layers.push_back(layer(16, 4, Activation::Tanh));
  w.layers.push_back(layer(3, 16, Activation::Identity));
  return w;
}

}  // namespace fuzz
