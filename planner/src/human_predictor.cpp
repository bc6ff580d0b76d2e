#include "followahead/human_predictor.hpp"

#include <algorithm>
#include <cmath>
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

// Least squares of x(t) and y(t) against tau = t - t_now (centred on the newest sample, so the intercept is the
// fitted position now). Needs two samples with distinct times, which validateHistory guarantees.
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

std::vector<TimedPose> predictLinear(std::span<const HumanSample> history, int steps,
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
    const double dt = k * config.time_step;
    const Eigen::Vector2d p = fit.position + velocity * dt;
    out.push_back({t_now + dt, p.x(), p.y(), theta});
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

// Constant turn rate and velocity: chord headings of consecutive samples, placed at the segment mid-times
// (exact for a uniform circular walk), are fitted by a line whose slope is the turn rate; the speed is the
// arc length (chord corrected for the turn) over the time; the current position is the least-squares
// translation of the fitted arc onto the samples.
std::vector<TimedPose> predictCtrv(std::span<const HumanSample> history, int steps,
                                   const PredictorConfig& config) {
  const std::span<const HumanSample> samples = history.subspan(windowStart(history, config.window));
  if (samples.size() < 3) {
    return predictLinear(history, steps, config);
  }
  const double t_now = history.back().t;
  std::vector<double> seg_t, seg_h;
  seg_t.reserve(samples.size());
  seg_h.reserve(samples.size());
  double unwrapped = 0.0;
  for (std::size_t i = 1; i < samples.size(); ++i) {
    const double dx = samples[i].x - samples[i - 1].x;
    const double dy = samples[i].y - samples[i - 1].y;
    if (std::hypot(dx, dy) < kMinDisplacement) {
      continue;
    }
    const double h = std::atan2(dy, dx);
    unwrapped = seg_h.empty() ? h : unwrapped + wrapAngle(h - unwrapped);
    seg_h.push_back(unwrapped);
    seg_t.push_back(0.5 * (samples[i].t + samples[i - 1].t) - t_now);
  }
  if (seg_h.size() < 2) {
    return predictLinear(history, steps, config);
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
  const double heading_now = coef(0);
  const double omega = coef(1);

  double arc = 0.0;
  for (std::size_t i = 1; i < samples.size(); ++i) {
    const double chord = std::hypot(samples[i].x - samples[i - 1].x, samples[i].y - samples[i - 1].y);
    const double half_turn = 0.5 * omega * (samples[i].t - samples[i - 1].t);
    arc += std::abs(half_turn) < 1e-9 ? chord : chord * half_turn / std::sin(half_turn);
  }
  const double speed = arc / (samples.back().t - samples.front().t);
  if (speed < config.still_speed) {
    return predictLinear(history, steps, config);
  }

  Eigen::Vector2d position = Eigen::Vector2d::Zero();
  for (const HumanSample& s : samples) {
    position += Eigen::Vector2d(s.x, s.y) - arcOffset(heading_now, omega, speed, s.t - t_now);
  }
  position /= static_cast<double>(samples.size());

  std::vector<TimedPose> out;
  out.reserve(static_cast<std::size_t>(steps) + 1);
  for (int k = 0; k <= steps; ++k) {
    const double tau = k * config.time_step;
    const Eigen::Vector2d p = position + arcOffset(heading_now, omega, speed, tau);
    out.push_back({t_now + tau, p.x(), p.y(), wrapAngle(heading_now + omega * tau)});
  }
  return out;
}

}  // namespace

void PredictorConfig::validate() const {
  if (kind != PredictorKind::Linear && kind != PredictorKind::Ctrv) {
    throw std::invalid_argument("PredictorConfig.kind: unknown kind");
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
  if (steps < 0) {
    throw std::invalid_argument("steps must be >= 0");
  }
  return config_.kind == PredictorKind::Ctrv ? predictCtrv(history, steps, config_)
                                             : predictLinear(history, steps, config_);
}

}  // namespace followahead
