#include "followahead/human_predictor.hpp"

#include <algorithm>
#include <cmath>
#include <iterator>
#include <stdexcept>
#include <string>

#include <Eigen/Dense>

namespace followahead {
namespace {

constexpr double kMinDisplacement = 0.01;  // metres; shorter displacements give no usable heading

struct LinearFit {
  Eigen::Vector2d position;  // at t_now
  Eigen::Vector2d velocity;  // m/s
};

// Index of the oldest sample inside the window, keeping at least two samples.
std::size_t windowStart(std::span<const HumanSample> history, double window) {
  const double t_now = history.back().t;
  std::size_t first = history.size() - 1;
  while (first > 0 && history[first - 1].t >= t_now - window) {
    --first;
  }
  return std::min(first, history.size() - 2);
}

// Least squares of x(t) and y(t) against tau = t - t_now (centred on the newest sample, so the intercept is
// the fitted position now). Needs two samples with distinct times, which validateHistory guarantees.
LinearFit fitLine(std::span<const HumanSample> samples) {
  const double t_now = samples.back().t;
  const auto n = static_cast<Eigen::Index>(samples.size());
  Eigen::MatrixXd design(n, 2);
  Eigen::MatrixXd rhs(n, 2);
  for (Eigen::Index i = 0; i < n; ++i) {
    const HumanSample& s = samples[static_cast<std::size_t>(i)];
    design(i, 0) = 1.0;
    design(i, 1) = s.t - t_now;
    rhs(i, 0) = s.x;
    rhs(i, 1) = s.y;
  }
  const Eigen::MatrixXd coef = design.colPivHouseholderQr().solve(rhs);
  return {{coef(0, 0), coef(0, 1)}, {coef(1, 0), coef(1, 1)}};
}

// Heading of a standing person: the newest given theta, else the direction of the last displacement of at
// least 1 cm, else 0.
double standingHeading(std::span<const HumanSample> history) {
  for (auto it = history.rbegin(); it != history.rend(); ++it) {
    if (it->theta) {
      return wrapAngle(*it->theta);
    }
  }
  const HumanSample& last = history.back();
  for (auto it = history.rbegin() + 1; it != history.rend(); ++it) {
    const double dx = last.x - it->x;
    const double dy = last.y - it->y;
    if (std::hypot(dx, dy) >= kMinDisplacement) {
      return std::atan2(dy, dx);
    }
  }
  return 0.0;
}

std::vector<TimedPose> predictLinear(std::span<const HumanSample> history, int steps, double t_from,
                                     const PredictorConfig& config) {
  const std::span<const HumanSample> samples = history.subspan(windowStart(history, config.window));
  const LinearFit fit = fitLine(samples);
  const double t_now = history.back().t;
  const bool still = fit.velocity.norm() < config.still_speed;
  // A standing person stays where the fit puts it now; its small residual velocity is noise.
  const Eigen::Vector2d velocity = still ? Eigen::Vector2d::Zero() : fit.velocity;
  const double theta = still ? standingHeading(history) : std::atan2(fit.velocity.y(), fit.velocity.x());
  std::vector<TimedPose> out;
  out.reserve(static_cast<std::size_t>(steps) + 1);
  for (int k = 0; k <= steps; ++k) {
    const double t = t_from + k * config.time_step;
    const Eigen::Vector2d p = fit.position + velocity * (t - t_now);
    out.push_back({t, p.x(), p.y(), theta});
  }
  return out;
}

// Standard deviation of the position noise, from the residuals of each sample against the line through its
// two neighbours (for smooth motion sampled densely these are noise, with variance sigma^2 (1 + w0^2 +
// w2^2)). The median of their magnitudes makes it robust to a turn or a bad detection; pooled over x and y.
double estimatePositionNoise(std::span<const HumanSample> s, double floor) {
  if (s.size() < 3) {
    return floor;
  }
  double scaled[2 * 64];
  std::size_t n = 0;
  const std::size_t first = s.size() > 65 ? s.size() - 65 : 0;
  for (std::size_t i = first + 1; i + 1 < s.size() && n + 2 <= std::size(scaled); ++i) {
    const double t0 = s[i - 1].t, t1 = s[i].t, t2 = s[i + 1].t;
    const double w0 = (t2 - t1) / (t2 - t0), w2 = (t1 - t0) / (t2 - t0);
    const double gain = std::sqrt(1.0 + w0 * w0 + w2 * w2);
    scaled[n++] = std::abs(s[i].x - (w0 * s[i - 1].x + w2 * s[i + 1].x)) / gain;
    scaled[n++] = std::abs(s[i].y - (w0 * s[i - 1].y + w2 * s[i + 1].y)) / gain;
  }
  if (n == 0) {
    return floor;
  }
  std::nth_element(scaled, scaled + n / 2, scaled + n);
  return std::max(floor, scaled[n / 2] / 0.6745);  // median of |N(0, s)| is 0.6745 s
}

struct CvState {
  Eigen::Vector2d position;   // at the newest sample's time
  Eigen::Vector2d velocity;   // m/s
  double velocity_std = 0.0;  // m/s, per axis, from the filter's covariance
  double position_noise = 0.0;
};

// Constant-velocity Kalman filter over the window, x and y independent (white-noise acceleration of spectral
// density q, measurement noise r estimated from the samples). It starts at the oldest sample with an
// uninformative velocity, so the window alone decides; cost O(samples).
CvState filterCv(std::span<const HumanSample> samples, const PredictorConfig& config) {
  const double sigma = estimatePositionNoise(samples, config.min_position_noise);
  const double r = sigma * sigma;
  const double q = config.acceleration_density;
  double px[2] = {samples.front().x, samples.front().y};
  double vx[2] = {0.0, 0.0};
  // Covariance [[a, b], [b, c]], the same for both axes (same measurements times and noise).
  double a = r, b = 0.0, c = 4.0;  // velocity prior: 2 m/s standard deviation
  for (std::size_t i = 1; i < samples.size(); ++i) {
    const double dt = samples[i].t - samples[i - 1].t;
    // Predict.
    for (int k = 0; k < 2; ++k) {
      px[k] += vx[k] * dt;
    }
    const double a1 = a + 2.0 * dt * b + dt * dt * c + q * dt * dt * dt / 3.0;
    const double b1 = b + dt * c + q * dt * dt / 2.0;
    const double c1 = c + q * dt;
    // Update with the measured position.
    const double s = a1 + r;
    const double k0 = a1 / s, k1 = b1 / s;
    const double z[2] = {samples[i].x, samples[i].y};
    for (int k = 0; k < 2; ++k) {
      const double innovation = z[k] - px[k];
      px[k] += k0 * innovation;
      vx[k] += k1 * innovation;
    }
    a = (1.0 - k0) * a1;
    b = (1.0 - k0) * b1;
    c = c1 - k1 * b1;
  }
  return {{px[0], px[1]}, {vx[0], vx[1]}, std::sqrt(std::max(0.0, c)), sigma};
}

// Whether the samples show a walk rather than a standing person's noise: the window's least-squares velocity
// is faster than still_speed and than twice its standard error under the estimated position noise.
bool walking(std::span<const HumanSample> samples, const CvState& cv, const PredictorConfig& config) {
  const LinearFit fit = fitLine(samples);
  double mean_t = 0.0;
  for (const HumanSample& s : samples) mean_t += s.t;
  mean_t /= static_cast<double>(samples.size());
  double spread = 0.0;
  for (const HumanSample& s : samples) spread += (s.t - mean_t) * (s.t - mean_t);
  const double se = spread > 0.0 ? cv.position_noise / std::sqrt(spread) : 0.0;
  return fit.velocity.norm() >= std::max(config.still_speed, 2.0 * se);
}

// Standard deviation (rad) of the filter's walking heading.
double headingStd(const CvState& cv) { return std::atan2(cv.velocity_std, cv.velocity.norm()); }

// Whether the filter's walking heading is more uncertain than config.max_heading_std allows (never at 0).
bool headingTooUncertain(const CvState& cv, const PredictorConfig& config) {
  return config.max_heading_std > 0.0 && headingStd(cv) > config.max_heading_std;
}

// Heading of a standing person seen through noisy positions: the newest given theta, else the direction of
// the newest displacement (from the newest sample back through the whole history) clearly longer than the
// noise (4 sigma sqrt 2, at least 0.15 m). `known` is false when there is neither: the heading is then a
// guess.
double standingHeadingOverNoise(std::span<const HumanSample> history, double sigma, bool& known) {
  known = true;
  for (auto it = history.rbegin(); it != history.rend(); ++it) {
    if (it->theta) return wrapAngle(*it->theta);
  }
  const double clear = std::max(0.15, 4.0 * std::sqrt(2.0) * sigma);
  const HumanSample& last = history.back();
  for (auto it = history.rbegin() + 1; it != history.rend(); ++it) {
    const double dx = last.x - it->x, dy = last.y - it->y;
    if (std::hypot(dx, dy) >= clear) return std::atan2(dy, dx);
  }
  known = false;
  return standingHeading(history);
}

std::vector<TimedPose> predictCv(std::span<const HumanSample> history, int steps, double t_from,
                                 const PredictorConfig& config, PredictionInfo* info) {
  const std::span<const HumanSample> samples = history.subspan(windowStart(history, config.window));
  const CvState cv = filterCv(samples, config);
  const double t_now = history.back().t;
  const bool moving = walking(samples, cv, config) && !headingTooUncertain(cv, config);
  const Eigen::Vector2d velocity = moving ? cv.velocity : Eigen::Vector2d::Zero();
  bool known = true;
  const double theta = moving ? std::atan2(cv.velocity.y(), cv.velocity.x())
                              : standingHeadingOverNoise(history, cv.position_noise, known);
  if (info) *info = {!moving, known, moving ? headingStd(cv) : 0.0};
  std::vector<TimedPose> out;
  out.reserve(static_cast<std::size_t>(steps) + 1);
  for (int k = 0; k <= steps; ++k) {
    const double t = t_from + k * config.time_step;
    const Eigen::Vector2d p = cv.position + velocity * (t - t_now);
    out.push_back({t, p.x(), p.y(), theta});
  }
  return out;
}

// Displacement from the pose at t_now to the pose at t_now + tau along a constant-turn-rate arc.
Eigen::Vector2d arcOffset(double heading_now, double omega, double speed, double tau) {
  if (std::abs(omega * tau) < 1e-9) {
    return speed * tau * Eigen::Vector2d(std::cos(heading_now), std::sin(heading_now));
  }
  const double h = heading_now + omega * tau;
  const double r = speed / omega;
  return {r * (std::sin(h) - std::sin(heading_now)), -r * (std::cos(h) - std::cos(heading_now))};
}

// Constant turn rate and velocity. Chord headings of the samples, placed at the chords' mid-times (exact for
// a uniform circular walk), are fitted by a line whose slope is the turn rate; the speed is the arc length
// (chords corrected for the turn) over the time; the current position is the least-squares translation of the
// fitted arc onto the samples. Against tracker noise the chords are taken between samples far enough apart
// that a chord is at least 4 noise standard deviations long, and the turn is kept only where it is
// significant (more than 2.5 standard errors of the fitted slope); otherwise, and wherever the fit has too
// little to go on, the Cv prediction answers.
std::vector<TimedPose> predictCtrv(std::span<const HumanSample> history, int steps, double t_from,
                                   const PredictorConfig& config, PredictionInfo* info) {
  const std::span<const HumanSample> samples = history.subspan(windowStart(history, config.window));
  if (samples.size() < 3) {
    return predictCv(history, steps, t_from, config, info);
  }
  const CvState cv = filterCv(samples, config);
  if (!walking(samples, cv, config) || headingTooUncertain(cv, config)) {
    return predictCv(history, steps, t_from, config, info);
  }
  if (info) *info = {false, true, headingStd(cv)};
  const double t_now = history.back().t;
  const double min_chord = std::max(kMinDisplacement, 4.0 * cv.position_noise);
  std::vector<std::size_t> knots;  // sample indices, newest last, consecutive ones >= min_chord apart
  knots.reserve(samples.size());
  knots.push_back(samples.size() - 1);
  for (std::size_t i = samples.size() - 1; i-- > 0;) {
    const HumanSample& last = samples[knots.back()];
    if (std::hypot(samples[i].x - last.x, samples[i].y - last.y) >= min_chord) {
      knots.push_back(i);
    }
  }
  std::reverse(knots.begin(), knots.end());
  if (knots.size() < 4) {
    return predictCv(history, steps, t_from, config, info);
  }
  std::vector<double> seg_t, seg_h;
  seg_t.reserve(knots.size());
  seg_h.reserve(knots.size());
  double unwrapped = 0.0;
  for (std::size_t j = 1; j < knots.size(); ++j) {
    const HumanSample& p0 = samples[knots[j - 1]];
    const HumanSample& p1 = samples[knots[j]];
    const double h = std::atan2(p1.y - p0.y, p1.x - p0.x);
    unwrapped = seg_h.empty() ? h : unwrapped + wrapAngle(h - unwrapped);
    seg_h.push_back(unwrapped);
    seg_t.push_back(0.5 * (p0.t + p1.t) - t_now);
  }
  const auto m = static_cast<Eigen::Index>(seg_h.size());
  Eigen::MatrixXd design(m, 2);
  Eigen::VectorXd rhs(m);
  for (Eigen::Index i = 0; i < m; ++i) {
    design(i, 0) = 1.0;
    design(i, 1) = seg_t[static_cast<std::size_t>(i)];
    rhs(i) = seg_h[static_cast<std::size_t>(i)];
  }
  const Eigen::Vector2d coef = design.colPivHouseholderQr().solve(rhs);
  // Standard error of the slope from the residuals (m - 2 degrees of freedom; a perfect fit gives 0).
  const Eigen::VectorXd residual = rhs - design * coef;
  const double mean_t = design.col(1).mean();
  const double spread = (design.col(1).array() - mean_t).square().sum();
  const double slope_se =
      m > 2 && spread > 0.0 ? std::sqrt(residual.squaredNorm() / static_cast<double>(m - 2) / spread) : 0.0;
  const double heading_now = coef(0);
  const double omega = coef(1);
  if (!(std::abs(omega) > 2.5 * slope_se) || std::abs(omega) > 2.0) {
    return predictCv(history, steps, t_from, config, info);
  }

  double arc = 0.0;
  for (std::size_t j = 1; j < knots.size(); ++j) {
    const HumanSample& p0 = samples[knots[j - 1]];
    const HumanSample& p1 = samples[knots[j]];
    const double chord = std::hypot(p1.x - p0.x, p1.y - p0.y);
    const double half_turn = 0.5 * omega * (p1.t - p0.t);
    arc += std::abs(half_turn) < 1e-9 ? chord : chord * half_turn / std::sin(half_turn);
  }
  const double speed = arc / (samples[knots.back()].t - samples[knots.front()].t);

  Eigen::Vector2d position = Eigen::Vector2d::Zero();
  for (const HumanSample& s : samples) {
    position += Eigen::Vector2d(s.x, s.y) - arcOffset(heading_now, omega, speed, s.t - t_now);
  }
  position /= static_cast<double>(samples.size());

  std::vector<TimedPose> out;
  out.reserve(static_cast<std::size_t>(steps) + 1);
  for (int k = 0; k <= steps; ++k) {
    const double t = t_from + k * config.time_step;
    const Eigen::Vector2d p = position + arcOffset(heading_now, omega, speed, t - t_now);
    out.push_back({t, p.x(), p.y(), wrapAngle(heading_now + omega * (t - t_now))});
  }
  return out;
}

}  // namespace

void PredictorConfig::validate() const {
  if (kind != PredictorKind::Linear && kind != PredictorKind::Ctrv && kind != PredictorKind::Cv) {
    throw std::invalid_argument("PredictorConfig.kind: unknown kind");
  }
  if (!std::isfinite(max_heading_std) || max_heading_std < 0.0 || max_heading_std > 3.15) {
    throw std::invalid_argument("PredictorConfig.max_heading_std: must be in [0, 3.15] rad");
  }
  if (!std::isfinite(acceleration_density) || acceleration_density <= 0.0) {
    throw std::invalid_argument("PredictorConfig.acceleration_density: must be finite and > 0");
  }
  if (!std::isfinite(min_position_noise) || min_position_noise <= 0.0) {
    throw std::invalid_argument("PredictorConfig.min_position_noise: must be finite and > 0");
  }
  if (!std::isfinite(window) || window <= 0.0) {
    throw std::invalid_argument("PredictorConfig.window: must be finite and > 0");
  }
  if (!std::isfinite(time_step) || time_step <= 0.0) {
    throw std::invalid_argument("PredictorConfig.time_step: must be finite and > 0");
  }
  if (!std::isfinite(still_speed) || still_speed < 0.0) {
    throw std::invalid_argument("PredictorConfig.still_speed: must be finite and >= 0");
  }
}

std::string validateHistory(std::span<const HumanSample> history) {
  if (history.size() < 2) {
    return "needs at least 2 samples, got " + std::to_string(history.size());
  }
  for (std::size_t i = 0; i < history.size(); ++i) {
    const HumanSample& s = history[i];
    if (!std::isfinite(s.t) || !std::isfinite(s.x) || !std::isfinite(s.y) ||
        (s.theta && !std::isfinite(*s.theta))) {
      return "sample " + std::to_string(i) + " has a non-finite number";
    }
    if (std::fabs(s.t) > kMaxTime) {
      return "sample " + std::to_string(i) + ": time beyond 1e12 s";
    }
    if (i > 0 && !(s.t > history[i - 1].t)) {
      return "sample " + std::to_string(i) + ": time must be strictly increasing";
    }
  }
  return {};
}

HumanPredictor::HumanPredictor(PredictorConfig config) : config_(config) { config_.validate(); }

std::vector<TimedPose> HumanPredictor::predict(std::span<const HumanSample> history, int steps) const {
  if (std::string error = validateHistory(history); !error.empty()) {
    throw std::invalid_argument("history: " + error);
  }
  return predict(history, steps, history.back().t);
}

std::vector<TimedPose> HumanPredictor::predict(std::span<const HumanSample> history, int steps, double t_from,
                                               PredictionInfo* info) const {
  if (std::string error = validateHistory(history); !error.empty()) {
    throw std::invalid_argument("history: " + error);
  }
  if (steps < 0) {
    throw std::invalid_argument("steps must be >= 0");
  }
  if (!std::isfinite(t_from) || t_from < history.back().t) {
    throw std::invalid_argument("t_from must be finite and not before the newest sample");
  }
  switch (config_.kind) {
    case PredictorKind::Ctrv:
      return predictCtrv(history, steps, t_from, config_, info);
    case PredictorKind::Cv:
      return predictCv(history, steps, t_from, config_, info);
    case PredictorKind::Linear:
      break;
  }
  std::vector<TimedPose> out = predictLinear(history, steps, t_from, config_);
  if (info) *info = {out.size() > 1 && out[1].x == out[0].x && out[1].y == out[0].y, true, 0.0};
  return out;
}

void faceRobotIfHeadingUnknown(const PredictionInfo& info, const Pose2D& robot,
                               std::vector<TimedPose>& poses) {
  if (!info.standing || info.heading_known || poses.empty()) return;
  const double bearing = std::atan2(robot.y - poses[0].y, robot.x - poses[0].x);
  for (TimedPose& p : poses) p.theta = bearing;
}

}  // namespace followahead
