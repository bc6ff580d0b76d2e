#include <filesystem>

#include "followahead/io/weights_io.hpp"
#include "process.hpp"

namespace fa_test {

std::filesystem::path testWeights(const std::filesystem::path& dir) {
  const std::filesystem::path bundled = std::filesystem::path(FA_SOURCE_DIR) / "models" / "qnet-default.json";
  if (std::filesystem::exists(bundled)) return bundled;
  followahead::QNetWeights w;
  w.observation = followahead::ObservationKind::RobotFramePoseSinCos;
  w.input_mean = Eigen::VectorXf::Zero(4);
  w.input_scale = Eigen::VectorXf::Ones(4);
  w.action_turns = {-0.7853981633974483, 0.0, 0.7853981633974483};
  followahead::DenseLayer hidden{Eigen::MatrixXf::Zero(8, 4), Eigen::VectorXf::Zero(8),
                                 followahead::Activation::Tanh};
  followahead::DenseLayer out{Eigen::MatrixXf::Zero(3, 8), Eigen::VectorXf::Zero(3),
                              followahead::Activation::Identity};
  w.layers = {hidden, out};
  const auto path = dir / "qnet-test.json";
  followahead::io::writeWeightsFile(w, path);
  return path;
}

}  // namespace fa_test
