#pragma once

#include <map>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "followahead/pose.hpp"

namespace followahead {

enum class Activation { Identity, Tanh, Relu };

/// How an observation vector is built from the robot and person poses.
enum class ObservationKind {
  /// [x, y, theta] of relativePose(robot, person): 3 inputs.
  RobotFramePose,
  /// [x, y, cos theta, sin theta] of relativePose(robot, person): 4 inputs, no jump at +-pi.
  RobotFramePoseSinCos,
};

/// Number of inputs an observation kind produces.
int observationSize(ObservationKind kind);
/// Writes the observation of (robot, person) into `out` (observationSize(kind) floats).
void makeObservation(ObservationKind kind, const Pose2D& robot, const Pose2D& person, float* out);

struct DenseLayer {
  Eigen::MatrixXf weight;  ///< outputs x inputs
  Eigen::VectorXf bias;    ///< outputs
  Activation activation = Activation::Identity;
};

/// Everything a weights file holds. Plain data: the trainer fills it, weights_io reads and writes it.
struct QNetWeights {
  ObservationKind observation = ObservationKind::RobotFramePoseSinCos;
  Eigen::VectorXf input_mean;        ///< subtracted from each observation (inputs)
  Eigen::VectorXf input_scale;       ///< then multiplied by this (inputs), i.e. 1 / std
  std::vector<double> action_turns;  ///< radians, one per output, in output order (eq. 6's psi)
  double step_length = 0.3;          ///< metres per action the net was trained with
  /// Metres of each action, in output order, where they differ (a robot that can slow down, wait or turn on
  /// the spot); empty: every action moves step_length.
  std::vector<double> action_steps;
  double time_step = 0.5;  ///< seconds per action the net was trained with
  std::vector<DenseLayer> layers;
  std::map<std::string, std::string> metadata;  ///< training metadata, free-form strings (numbers as text)
};

/// A multi-layer perceptron Q(o, .) -> one value per action, evaluated with Eigen. Immutable after
/// construction; evaluate() is const and allocates only inside the caller-provided workspace, so one QNet is
/// shared by all threads, each with its own workspace.
class QNet {
 public:
  /// Checks shapes chain from the observation size to the action count, finite numbers, a non-empty layer
  /// list. Throws std::invalid_argument naming the offending layer ("layer 2: ...").
  explicit QNet(QNetWeights weights);

  struct Workspace {
    Eigen::MatrixXf a, b;
  };

  int inputSize() const { return input_size_; }
  int actionCount() const { return static_cast<int>(weights_.action_turns.size()); }
  const QNetWeights& weights() const { return weights_; }
  std::size_t parameterCount() const;

  /// `observations` is inputSize() x N (one column per sample, not yet normalised); `q` becomes
  /// actionCount() x N. Reuses `ws` and `q` storage across calls.
  void evaluate(const Eigen::Ref<const Eigen::MatrixXf>& observations, Eigen::MatrixXf& q,
                Workspace& ws) const;

  /// Q values of one (robot, person) configuration into q_out[actionCount()].
  void evaluateOne(const Pose2D& robot, const Pose2D& person, float* q_out, Workspace& ws) const;

 private:
  QNetWeights weights_;
  int input_size_ = 0;
};

}  // namespace followahead
