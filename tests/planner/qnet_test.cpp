#include "followahead/qnet.hpp"

#include <random>
#include <stdexcept>

#include <gtest/gtest.h>

namespace followahead {
namespace {

// 3 -> 2 (tanh) -> 3 (identity), with normalisation: small enough to compute by hand.
QNetWeights handWeights() {
  QNetWeights w;
  w.observation = ObservationKind::RobotFramePose;
  w.input_mean = Eigen::VectorXf::Zero(3);
  w.input_mean(0) = 1.0f;
  w.input_scale.resize(3);
  w.input_scale << 0.5f, 2.0f, 1.0f;
  w.action_turns = {-0.5, 0.0, 0.5};
  DenseLayer l0;
  l0.weight.resize(2, 3);
  l0.weight << 0.5f, -1.0f, 0.25f,  //
      1.5f, 0.0f, -0.75f;
  l0.bias.resize(2);
  l0.bias << 0.1f, -0.2f;
  l0.activation = Activation::Tanh;
  DenseLayer l1;
  l1.weight.resize(3, 2);
  l1.weight << 1.0f, 2.0f,  //
      -1.0f, 0.5f,          //
      0.0f, -3.0f;
  l1.bias.resize(3);
  l1.bias << 0.0f, 1.0f, -1.0f;
  w.layers = {l0, l1};
  return w;
}

TEST(Observation, RobotFrame) {
  float o[4];
  makeObservation(ObservationKind::RobotFramePose, {1, 1, std::numbers::pi / 2}, {1, 3, 0.0}, o);
  EXPECT_NEAR(o[0], 2.0f, 1e-6f);
  EXPECT_NEAR(o[1], 0.0f, 1e-6f);
  EXPECT_NEAR(o[2], -std::numbers::pi / 2, 1e-6f);
  makeObservation(ObservationKind::RobotFramePoseSinCos, {1, 1, std::numbers::pi / 2}, {1, 3, 0.0}, o);
  EXPECT_NEAR(o[2], 0.0f, 1e-6f);
  EXPECT_NEAR(o[3], -1.0f, 1e-6f);
  EXPECT_EQ(observationSize(ObservationKind::RobotFramePose), 3);
  EXPECT_EQ(observationSize(ObservationKind::RobotFramePoseSinCos), 4);
}

TEST(QNet, EvaluateMatchesHandComputation) {
  const QNet net(handWeights());
  EXPECT_EQ(net.inputSize(), 3);
  EXPECT_EQ(net.actionCount(), 3);
  EXPECT_EQ(net.parameterCount(), 2u * 3 + 2 + 3 * 2 + 3);
  Eigen::MatrixXf obs(3, 1);
  obs << 3.0f, 0.25f, -1.0f;
  // Normalised: (3-1)*0.5 = 1, 0.25*2 = 0.5, -1.
  const double h0 = std::tanh(0.5 * 1 - 1.0 * 0.5 + 0.25 * -1 + 0.1);  // tanh(-0.15)
  const double h1 = std::tanh(1.5 * 1 + 0.0 - 0.75 * -1 - 0.2);        // tanh(2.05)
  const double q0 = h0 + 2 * h1, q1 = -h0 + 0.5 * h1 + 1, q2 = -3 * h1 - 1;
  Eigen::MatrixXf q;
  QNet::Workspace ws;
  net.evaluate(obs, q, ws);
  ASSERT_EQ(q.rows(), 3);
  ASSERT_EQ(q.cols(), 1);
  EXPECT_NEAR(q(0, 0), q0, 1e-6);
  EXPECT_NEAR(q(1, 0), q1, 1e-6);
  EXPECT_NEAR(q(2, 0), q2, 1e-6);
}

TEST(QNet, ReluAndBatchEqualSingleEvaluations) {
  QNetWeights w = handWeights();
  w.layers[0].activation = Activation::Relu;
  const QNet net(w);
  std::mt19937 rng(1);
  std::uniform_real_distribution<float> u(-3.0f, 3.0f);
  Eigen::MatrixXf obs(3, 64);
  for (Eigen::Index i = 0; i < obs.size(); ++i) {
    obs.data()[i] = u(rng);
  }
  Eigen::MatrixXf q, q1;
  QNet::Workspace ws;
  net.evaluate(obs, q, ws);
  ASSERT_EQ(q.cols(), 64);
  for (Eigen::Index c = 0; c < obs.cols(); ++c) {
    net.evaluate(obs.col(c), q1, ws);
    for (int a = 0; a < 3; ++a) {
      EXPECT_NEAR(q(a, c), q1(a, 0), 1e-6);
    }
    // By hand: relu hidden layer.
    const Eigen::VectorXf x = (obs.col(c) - w.input_mean).cwiseProduct(w.input_scale);
    const Eigen::VectorXf h = (w.layers[0].weight * x + w.layers[0].bias).cwiseMax(0.0f);
    const Eigen::VectorXf ref = w.layers[1].weight * h + w.layers[1].bias;
    for (int a = 0; a < 3; ++a) {
      EXPECT_NEAR(q(a, c), ref(a), 1e-5);
    }
  }
}

TEST(QNet, EvaluateOneUsesTheObservation) {
  const QNet net(handWeights());
  const Pose2D robot{0.5, -0.2, 0.7}, person{2.0, 1.0, -2.5};
  float o[3];
  makeObservation(ObservationKind::RobotFramePose, robot, person, o);
  Eigen::MatrixXf obs(3, 1);
  obs << o[0], o[1], o[2];
  Eigen::MatrixXf q;
  QNet::Workspace ws;
  net.evaluate(obs, q, ws);
  float q1[3];
  net.evaluateOne(robot, person, q1, ws);
  for (int a = 0; a < 3; ++a) {
    EXPECT_FLOAT_EQ(q1[a], q(a, 0));
  }
}

std::string constructionError(const QNetWeights& w) {
  try {
    QNet net(w);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(QNet, LoadingErrorsNameTheLayer) {
  QNetWeights w = handWeights();
  w.layers[1].weight.resize(3, 5);
  w.layers[1].weight.setZero();
  EXPECT_NE(constructionError(w).find("layer 1:"), std::string::npos) << constructionError(w);

  w = handWeights();
  w.layers[0].bias.resize(3);
  w.layers[0].bias.setZero();
  EXPECT_NE(constructionError(w).find("layer 0: bias"), std::string::npos) << constructionError(w);

  w = handWeights();
  w.layers[1].weight(2, 1) = std::numeric_limits<float>::quiet_NaN();
  EXPECT_NE(constructionError(w).find("layer 1: holds a non-finite"), std::string::npos);

  w = handWeights();
  w.action_turns = {0.0, 1.0};
  EXPECT_NE(constructionError(w).find("layer 1: 3 outputs, but there are 2 actions"), std::string::npos)
      << constructionError(w);

  w = handWeights();
  w.observation = ObservationKind::RobotFramePoseSinCos;  // 4 inputs, layer 0 takes 3
  EXPECT_NE(constructionError(w).find("input_mean"), std::string::npos) << constructionError(w);
  w.input_mean.resize(0);
  w.input_scale.resize(0);
  EXPECT_NE(constructionError(w).find("layer 0:"), std::string::npos) << constructionError(w);

  w = handWeights();
  w.layers[0].activation = static_cast<Activation>(7);
  EXPECT_NE(constructionError(w).find("layer 0: unknown activation"), std::string::npos);

  w = handWeights();
  w.layers.clear();
  EXPECT_NE(constructionError(w).find("no layers"), std::string::npos);
  EXPECT_EQ(constructionError(handWeights()), "");
}

TEST(QNet, EvaluateRejectsWrongObservationSize) {
  const QNet net(handWeights());
  Eigen::MatrixXf obs(4, 2), q;
  obs.setZero();
  QNet::Workspace ws;
  EXPECT_THROW(net.evaluate(obs, q, ws), std::invalid_argument);
}

}  // namespace
}  // namespace followahead
