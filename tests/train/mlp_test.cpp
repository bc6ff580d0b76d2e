// The MLP's batched backward pass against central finite differences, Adam and the Huber loss.
#include <cmath>
#include <cstdint>
#include <vector>

#include <gtest/gtest.h>

#include "followahead/train/mlp.hpp"
#include "followahead/train/rng.hpp"

namespace followahead::train {
namespace {

// Loss of the training objective (Huber on the taken action) for a given network, in double.
double lossOf(const Mlp& mlp, const Eigen::MatrixXf& x, const std::vector<std::uint8_t>& a,
              const Eigen::VectorXf& y, double delta) {
  ForwardCache cache;
  Eigen::MatrixXf d_q;
  return huberLoss(mlp.forward(x, cache), a, y, d_q, delta);
}

struct Problem {
  Eigen::MatrixXf x;
  std::vector<std::uint8_t> a;
  Eigen::VectorXf y;
};

Problem randomProblem(int inputs, int outputs, int batch, std::uint64_t seed, double target_scale) {
  Rng rng(seed);
  Problem p;
  p.x.resize(inputs, batch);
  for (Eigen::Index i = 0; i < p.x.size(); ++i) p.x.data()[i] = static_cast<float>(rng.uniform(-1.5, 1.5));
  p.y.resize(batch);
  for (int j = 0; j < batch; ++j) {
    p.a.push_back(static_cast<std::uint8_t>(rng.below(static_cast<std::uint32_t>(outputs))));
    p.y(j) = static_cast<float>(rng.uniform(-target_scale, target_scale));
  }
  return p;
}

// Checks every parameter's analytic gradient against (L(p + h) - L(p - h)) / 2h.
void gradientCheck(Activation hidden_activation, double target_scale, double delta, float h = 1e-2f) {
  const Mlp mlp = Mlp::glorot(4, {7, 5}, 3, hidden_activation, 11);
  const Problem p = randomProblem(4, 3, 9, 5, target_scale);
  ForwardCache cache;
  Eigen::MatrixXf d_q;
  huberLoss(mlp.forward(p.x, cache), p.a, p.y, d_q, delta);
  MlpGradients grads;
  mlp.backward(cache, d_q, grads);

  int checked = 0;
  double worst = 0.0;
  for (std::size_t l = 0; l < mlp.layers().size(); ++l) {
    auto check = [&](float analytic, auto&& param_ref) {
      Mlp plus = mlp, minus = mlp;
      param_ref(plus) += h;
      param_ref(minus) -= h;
      const double numeric =
          (lossOf(plus, p.x, p.a, p.y, delta) - lossOf(minus, p.x, p.a, p.y, delta)) / (2.0 * h);
      const double err =
          std::abs(numeric - analytic) / std::max(1e-2, std::abs(numeric) + std::abs(analytic));
      worst = std::max(worst, err);
      EXPECT_LT(err, 2e-2) << "layer " << l << " analytic " << analytic << " numeric " << numeric;
      ++checked;
    };
    const DenseLayer& layer = mlp.layers()[l];
    for (Eigen::Index i = 0; i < layer.weight.rows(); ++i)
      for (Eigen::Index j = 0; j < layer.weight.cols(); ++j)
        check(grads.weight[l](i, j), [&](Mlp& m) -> float& { return m.layers()[l].weight(i, j); });
    for (Eigen::Index i = 0; i < layer.bias.size(); ++i)
      check(grads.bias[l](i), [&](Mlp& m) -> float& { return m.layers()[l].bias(i); });
  }
  EXPECT_EQ(checked, static_cast<int>(mlp.parameterCount()));
  ::testing::Test::RecordProperty("worst_relative_error", std::to_string(worst));
}

TEST(MlpGradient, TanhMatchesFiniteDifferencesInTheQuadraticRegion) {
  gradientCheck(Activation::Tanh, 0.3, 10.0);
}

TEST(MlpGradient, TanhMatchesFiniteDifferencesInTheLinearHuberRegion) {
  // Targets far away: every error is beyond delta, so the clipped branch of the Huber gradient is checked.
  gradientCheck(Activation::Tanh, 50.0, 1.0);
}

TEST(MlpGradient, ReluMatchesFiniteDifferences) {
  // A smaller step so that few perturbations cross a ReLU kink (where no derivative exists).
  gradientCheck(Activation::Relu, 0.5, 10.0, 1e-3f);
}

TEST(MlpGradient, WrongGradientWouldBeCaught) {
  // The check itself must be able to fail: a doubled gradient is far outside its tolerance.
  const Mlp mlp = Mlp::glorot(4, {6}, 3, Activation::Tanh, 3);
  const Problem p = randomProblem(4, 3, 5, 9, 0.3);
  ForwardCache cache;
  Eigen::MatrixXf d_q;
  huberLoss(mlp.forward(p.x, cache), p.a, p.y, d_q, 10.0);
  MlpGradients grads;
  mlp.backward(cache, d_q, grads);
  Mlp plus = mlp, minus = mlp;
  plus.layers()[0].weight(0, 0) += 1e-2f;
  minus.layers()[0].weight(0, 0) -= 1e-2f;
  const double numeric = (lossOf(plus, p.x, p.a, p.y, 10.0) - lossOf(minus, p.x, p.a, p.y, 10.0)) / 2e-2;
  ASSERT_GT(std::abs(numeric), 1e-4);
  EXPECT_GT(std::abs(2.0 * grads.weight[0](0, 0) - numeric) / std::abs(numeric), 0.5);
}

TEST(HuberLoss, ValuesAndGradients) {
  Eigen::MatrixXf q(3, 2);
  q << 0.0f, 1.0f, 2.0f, -1.0f, 5.0f, 0.0f;
  Eigen::VectorXf y(2);
  y << 1.5f, 4.0f;
  Eigen::MatrixXf d;
  // Sample 0 takes action 1: q = 2, e = 0.5 -> 0.125. Sample 1 takes action 2: q = 0, e = -4 -> 4 - 0.5
  // = 3.5.
  const double loss = huberLoss(q, {1, 2}, y, d, 1.0);
  EXPECT_DOUBLE_EQ(loss, (0.125 + 3.5) / 2);
  EXPECT_FLOAT_EQ(d(1, 0), 0.25f);
  EXPECT_FLOAT_EQ(d(2, 1), -0.5f);
  EXPECT_EQ(d.cwiseAbs().sum(), 0.75f);
}

TEST(Adam, FitsASmoothFunction) {
  // Regression of a single output to sin(x0) * cos(x1): the loss must fall by more than 10x.
  Mlp mlp = Mlp::glorot(2, {32, 32}, 1, Activation::Tanh, 1);
  Adam adam(mlp, AdamConfig{3e-3});
  Rng rng(2);
  Eigen::MatrixXf x(2, 128);
  Eigen::VectorXf y(128);
  const std::vector<std::uint8_t> a(128, 0);
  ForwardCache cache;
  MlpGradients grads;
  Eigen::MatrixXf d_q;
  double first = 0.0, last = 0.0;
  for (int it = 0; it < 1500; ++it) {
    for (int j = 0; j < 128; ++j) {
      x(0, j) = static_cast<float>(rng.uniform(-2, 2));
      x(1, j) = static_cast<float>(rng.uniform(-2, 2));
      y(j) = std::sin(x(0, j)) * std::cos(x(1, j));
    }
    const double loss = huberLoss(mlp.forward(x, cache), a, y, d_q, 1.0);
    if (it < 20) first += loss / 20;
    if (it >= 1480) last += loss / 20;
    mlp.backward(cache, d_q, grads);
    adam.step(mlp, grads);
  }
  EXPECT_LT(last, first / 10) << "first " << first << " last " << last;
}

TEST(Mlp, GlorotIsSeededAndShaped) {
  const Mlp a = Mlp::glorot(4, {64, 64}, 3, Activation::Tanh, 42),
            b = Mlp::glorot(4, {64, 64}, 3, Activation::Tanh, 42);
  const Mlp c = Mlp::glorot(4, {64, 64}, 3, Activation::Tanh, 43);
  EXPECT_EQ(a.parameterCount(), 4u * 64 + 64 + 64 * 64 + 64 + 64 * 3 + 3);
  EXPECT_EQ(a.layers()[1].weight, b.layers()[1].weight);
  EXPECT_NE(a.layers()[1].weight, c.layers()[1].weight);
  EXPECT_EQ(a.layers().back().activation, Activation::Identity);
  EXPECT_EQ(a.layers().front().activation, Activation::Tanh);
  EXPECT_THROW(Mlp::glorot(4, {0}, 3, Activation::Tanh, 1), std::invalid_argument);
}

}  // namespace
}  // namespace followahead::train
