#pragma once

#include <optional>
#include <span>
#include <string>
#include <vector>

#include "followahead/pose.hpp"

namespace followahead {

/// One observation of the person: map frame, seconds. `theta` is optional (many trackers give none).
struct HumanSample {
  double t = 0.0;
  double x = 0.0;
  double y = 0.0;
  std::optional<double> theta;
};

enum class PredictorKind {
  Linear,  ///< least-squares line through x(t), y(t) (the paper's predictor)
  Ctrv,  ///< constant turn rate and velocity on the Cv filter's state; the turn only where it is significant
  Cv,    ///< constant velocity from a Kalman filter whose measurement noise is estimated from the samples
};

struct PredictorConfig {
  PredictorKind kind = PredictorKind::Linear;
  double window = 3.0;        ///< seconds of history fitted, counted back from the newest sample
  double time_step = 0.5;     ///< seconds between predicted poses
  double still_speed = 0.05;  ///< m/s; slower than this the person is standing and keeps its heading
  /// Cv / Ctrv: spectral density of the person's acceleration in the filter's motion model, m^2/s^3. Larger
  /// follows changes of speed and direction sooner, smaller smooths tracker noise more. 0.02 is the best of
  /// 0.003-30 on the ETH/UCY benchmark both as annotated and with 0.05 m of noise (`fa-sim predictors`).
  double acceleration_density = 0.02;
  /// Cv / Ctrv: the smallest position noise the filter assumes (metres, standard deviation); the noise is
  /// otherwise estimated from the samples' second differences.
  double min_position_noise = 0.01;
  /// Cv / Ctrv: a walking person whose heading is this uncertain (rad: the filter's atan2(velocity std,
  /// speed)) is predicted standing, with the heading a standing person gets: a planner then waits rather
  /// than chasing a heading the noise may have made. 0: never.
  double max_heading_std = 0.0;
  void validate() const;  ///< throws std::invalid_argument
};

/// Seconds from the clock's origin beyond which a time is refused: Unix time in 2026 is 1.8e9 s, and a sample
/// at 1e308 s makes the line fit's column norms overflow (found by fuzzing).
constexpr double kMaxTime = 1e12;

/// Returns an empty string when `history` is usable by the predictor, else what is wrong with it
/// (fewer than 2 samples, non-finite numbers, a time beyond kMaxTime, time not strictly increasing).
/// Thread-safe.
std::string validateHistory(std::span<const HumanSample> history);

/// What a prediction knows beyond its poses.
struct PredictionInfo {
  bool standing = false;  ///< the person stands (the predicted poses do not move)
  /// The predicted heading rests on something: the person walks, or a given theta, or (standing) a clear
  /// displacement in the history. False for a standing person seen only through noisy positions: the heading
  /// is then a guess, and a planner should not chase it.
  bool heading_known = true;
  /// Cv / Ctrv: standard deviation (rad) of the walking heading from the filter's velocity uncertainty; 0
  /// when the predictor gives none.
  double heading_std = 0.0;
};

/// Predicts the person's future poses from its recent history. Stateless and thread-safe.
class HumanPredictor {
 public:
  explicit HumanPredictor(PredictorConfig config = {});

  /// Returns steps + 1 poses: index 0 is the person now (at the newest sample's time, position from the fit),
  /// index k is the prediction at t_now + k * time_step. Headings come from the fitted velocity; below
  /// still_speed the last given heading is kept, or else the direction of the last displacement.
  /// Throws std::invalid_argument when validateHistory() rejects `history` (a caller error).
  std::vector<TimedPose> predict(std::span<const HumanSample> history, int steps) const;

  /// Same, with index 0 at `t_from` (>= the newest sample's time): the person extrapolated to that time. A
  /// caller whose tracker has lost the person for a moment plans from the time of its robot pose.
  std::vector<TimedPose> predict(std::span<const HumanSample> history, int steps, double t_from,
                                 PredictionInfo* info = nullptr) const;

  const PredictorConfig& config() const { return config_; }

 private:
  PredictorConfig config_;
};

/// A standing person whose heading is only noise (info.standing and not info.heading_known) faces `robot`: a
/// planner then takes the robot's own side as the person's front (so where it stands counts as ahead) instead
/// of chasing the guess. Other predictions are left as they are.
void faceRobotIfHeadingUnknown(const PredictionInfo& info, const Pose2D& robot,
                               std::vector<TimedPose>& poses);

}  // namespace followahead
