// Trained weights through the planner's own file format and Q-net: reload, identical Q values, same hash.
#include <unistd.h>
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "followahead/io/weights_io.hpp"
#include "followahead/qnet.hpp"
#include "followahead/train/rng.hpp"
#include "followahead/train/run.hpp"
#include "followahead/train/trainer.hpp"

namespace followahead::train {
namespace {

std::filesystem::path tempDir(const std::string& name) {
  const auto dir =
      std::filesystem::temp_directory_path() / ("fa_train_" + name + "_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  return dir;
}

TrainResult smallRun() {
  DatasetConfig dc;
  dc.samples = 20'000;
  dc.seed = 21;
  TrainConfig tc;
  tc.iterations = 200;
  tc.batch = 64;
  tc.curve_period = 50;
  tc.eval_points = 0;
  EvalConfig ec;
  ec.random_runs = 2;
  return trainQNet(generateDataset(dc), dc, tc, ec);
}

TEST(Weights, ReloadGivesIdenticalQValues) {
  TrainResult r = smallRun();
  r.weights.metadata["weights_sha256"] = weightsSha256(r.weights);
  const auto dir = tempDir("reload");
  const auto path = dir / "w.json";
  io::writeWeightsFile(r.weights, path);
  const QNetWeights back = io::readWeightsFile(path);
  EXPECT_EQ(back.metadata, r.weights.metadata);
  EXPECT_EQ(weightsSha256(back), r.weights.metadata.at("weights_sha256"));
  EXPECT_EQ(back.observation, ObservationKind::RobotFramePoseSinCos);
  EXPECT_EQ(back.action_turns, r.weights.action_turns);

  const QNet before(r.weights), after(back);
  Rng rng(4);
  Eigen::MatrixXf obs(4, 500);
  for (Eigen::Index j = 0; j < obs.cols(); ++j) {
    const Pose2D robot{rng.uniform(-5, 5), rng.uniform(-5, 5), rng.uniform(-3.2, 3.2)};
    const Pose2D person{rng.uniform(-5, 5), rng.uniform(-5, 5), rng.uniform(-3.2, 3.2)};
    makeObservation(ObservationKind::RobotFramePoseSinCos, robot, person, obs.col(j).data());
  }
  Eigen::MatrixXf qa, qb;
  QNet::Workspace wa, wb;
  before.evaluate(obs, qa, wa);
  after.evaluate(obs, qb, wb);
  ASSERT_EQ(qa.rows(), 3);
  EXPECT_EQ(0, std::memcmp(qa.data(), qb.data(), sizeof(float) * static_cast<std::size_t>(qa.size())));
  std::filesystem::remove_all(dir);
}

TEST(Weights, PlannerQNetMatchesTheTrainersForwardPass) {
  // The planner normalises with input_mean / input_scale and runs the same layers: the trainer's network
  // on normalised inputs must give the same numbers (to float rounding), or training and search drift apart.
  const TrainResult r = smallRun();
  const QNet net(r.weights);
  const Mlp mlp(r.weights.layers);
  Rng rng(8);
  Eigen::MatrixXf obs(4, 64);
  for (Eigen::Index j = 0; j < obs.cols(); ++j) {
    const Pose2D robot{0, 0, 0}, person{rng.uniform(-4, 4), rng.uniform(-4, 4), rng.uniform(-3.2, 3.2)};
    makeObservation(ObservationKind::RobotFramePoseSinCos, robot, person, obs.col(j).data());
  }
  Eigen::MatrixXf q;
  QNet::Workspace ws;
  net.evaluate(obs, q, ws);
  const Eigen::MatrixXf normalised =
      (obs.colwise() - r.weights.input_mean).array().colwise() * r.weights.input_scale.array();
  ForwardCache cache;
  const Eigen::MatrixXf& q_mlp = mlp.forward(normalised, cache);
  EXPECT_LT((q - q_mlp).cwiseAbs().maxCoeff(), 1e-4f * std::max(1.0f, q.cwiseAbs().maxCoeff()));
}

TEST(Weights, HashCoversEveryNumber) {
  const TrainResult r = smallRun();
  const std::string h = weightsSha256(r.weights);
  EXPECT_EQ(h.size(), 64u);
  QNetWeights w = r.weights;
  w.layers[1].weight(3, 5) = std::nextafter(w.layers[1].weight(3, 5), 1e9f);
  EXPECT_NE(weightsSha256(w), h);
  w = r.weights;
  w.input_scale(2) *= 2;
  EXPECT_NE(weightsSha256(w), h);
  w = r.weights;
  w.metadata["x"] = "y";  // metadata is not part of the network's identity
  EXPECT_EQ(weightsSha256(w), h);
}

TEST(Weights, RunTrainingWritesWeightsCsvAndPlot) {
  const auto dir = tempDir("run");
  RunOptions o;
  o.out = dir / "w.json";
  o.curve_csv = dir / "w.curve.csv";
  o.curve_png = dir / "w.curve.png";
  o.data.samples = 20'000;
  o.train.iterations = 400;
  o.train.batch = 64;
  o.train.curve_period = 50;
  o.train.eval_points = 4;
  o.eval.random_runs = 2;
  o.quiet = true;
  o.command_line = "test";
  const TrainResult r = runTraining(o);
  const QNetWeights w = io::readWeightsFile(o.out);
  for (const char* key :
       {"command_line", "seed", "samples", "iterations", "final_loss", "created", "weights_sha256",
        "eval_circle_drl_return", "eval_circle_random_return", "eval_s_drl_mean_distance"})
    EXPECT_TRUE(w.metadata.count(key)) << key;
  EXPECT_EQ(w.metadata.at("weights_sha256"), weightsSha256(w));
  EXPECT_EQ(w.metadata.at("samples"), "20000");
  std::ifstream csv(o.curve_csv);
  std::string header, line;
  std::getline(csv, header);
  EXPECT_EQ(header, "iteration,loss,eval_return");
  int rows = 0, evals = 0;
  while (std::getline(csv, line)) {
    ++rows;
    if (line.back() != ',') ++evals;
  }
  EXPECT_EQ(rows, static_cast<int>(r.curve.size()));
  EXPECT_EQ(evals, 4);
  EXPECT_GT(std::filesystem::file_size(o.curve_png), 5000u);
  // No temporary files are left next to the outputs.
  int files = 0;
  for ([[maybe_unused]] const auto& e : std::filesystem::directory_iterator(dir)) ++files;
  EXPECT_EQ(files, 3);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace followahead::train
