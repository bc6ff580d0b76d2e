#include "followahead/human_predictor.hpp"

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>

#include <Eigen/Core>

#include <gtest/gtest.h>

namespace followahead {
namespace {

// Walk along (x0 + vx t, y0 + vy t) sampled at the given times.
std::vector<HumanSample> line(const std::vector<double>& times, double x0, double y0, double vx, double vy) {
  std::vector<HumanSample> h;
  for (double t : times) {
    h.push_back({t, x0 + vx * t, y0 + vy * t, std::nullopt});
  }
  return h;
}

std::vector<double> regularTimes(double t0, double t1, double dt) {
  std::vector<double> t;
  for (int i = 0; t0 + i * dt <= t1 + 1e-9; ++i) {
    t.push_back(t0 + i * dt);
  }
  return t;
}

TEST(ValidateHistory, RejectsUnusableInput) {
  EXPECT_NE(validateHistory({}), "");
  const std::vector<HumanSample> one{{0.0, 1.0, 1.0, std::nullopt}};
  EXPECT_NE(validateHistory(one), "");
  const std::vector<HumanSample> dup{{0.0, 0, 0, {}}, {1.0, 1, 0, {}}, {1.0, 2, 0, {}}};
  EXPECT_NE(validateHistory(dup).find("sample 2"), std::string::npos);
  const std::vector<HumanSample> back{{1.0, 0, 0, {}}, {0.5, 1, 0, {}}};
  EXPECT_NE(validateHistory(back), "");
  const std::vector<HumanSample> nan{{0.0, 0, 0, {}}, {1.0, std::nan(""), 0, {}}};
  EXPECT_NE(validateHistory(nan).find("non-finite"), std::string::npos);
  const std::vector<HumanSample> bad_theta{{0.0, 0, 0, {}},
                                           {1.0, 1, 0, std::numeric_limits<double>::infinity()}};
  EXPECT_NE(validateHistory(bad_theta), "");
  const std::vector<HumanSample> ok{{0.0, 0, 0, {}}, {1.0, 1, 0, {}}};
  EXPECT_EQ(validateHistory(ok), "");
  EXPECT_THROW(HumanPredictor().predict(one, 6), std::invalid_argument);
  EXPECT_THROW(HumanPredictor().predict(dup, 6), std::invalid_argument);
}

TEST(LinearPredictor, StraightWalkIsExact) {
  // 1 m/s along (0.8, -0.6); older samples (before the 3 s window) walk elsewhere and must be ignored.
  std::vector<HumanSample> h = line(regularTimes(-6.0, -0.1, 0.3), 10.0, 10.0, 0.0, 1.0);
  const std::vector<HumanSample> recent = line(regularTimes(0.0, 3.0, 0.1), 1.0, 2.0, 0.8, -0.6);
  h.insert(h.end(), recent.begin(), recent.end());
  for (PredictorKind kind : {PredictorKind::Linear, PredictorKind::Ctrv}) {
    const std::vector<TimedPose> p = HumanPredictor({.kind = kind}).predict(h, 6);
    ASSERT_EQ(p.size(), 7u);
    for (int k = 0; k <= 6; ++k) {
      const double t = 3.0 + 0.5 * k;
      EXPECT_NEAR(p[k].t, t, 1e-12);
      EXPECT_NEAR(p[k].x, 1.0 + 0.8 * t, 1e-8) << k;
      EXPECT_NEAR(p[k].y, 2.0 - 0.6 * t, 1e-8) << k;
      EXPECT_NEAR(p[k].theta, std::atan2(-0.6, 0.8), 1e-8) << k;
    }
  }
}

TEST(LinearPredictor, IrregularSamplingWithGapsIsExact) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> gap(0.01, 0.4);
  std::vector<double> times{0.0};
  while (times.back() < 2.5) {
    times.push_back(times.back() + gap(rng));
  }
  times.push_back(times.back() + 0.9);  // a gap of almost a second
  const std::vector<HumanSample> h = line(times, -2.0, 0.5, -0.4, 0.3);
  const std::vector<TimedPose> p = HumanPredictor().predict(h, 6);
  const double t_now = times.back();
  for (int k = 0; k <= 6; ++k) {
    const double t = t_now + 0.5 * k;
    EXPECT_NEAR(p[k].x, -2.0 - 0.4 * t, 1e-9);
    EXPECT_NEAR(p[k].y, 0.5 + 0.3 * t, 1e-9);
    EXPECT_NEAR(p[k].theta, std::atan2(0.3, -0.4), 1e-9);
  }
}

TEST(LinearPredictor, NoisyWalkAveragesTheNoise) {
  std::mt19937_64 rng(11);
  std::normal_distribution<double> noise(0.0, 0.03);
  std::vector<HumanSample> h = line(regularTimes(0.0, 3.0, 0.1), 0.0, 0.0, 0.6, 0.0);
  for (HumanSample& s : h) {
    s.x += noise(rng);
    s.y += noise(rng);
  }
  const std::vector<TimedPose> p = HumanPredictor().predict(h, 6);
  EXPECT_NEAR(p[6].x, 0.6 * 6.0, 0.15);
  EXPECT_NEAR(p[6].y, 0.0, 0.15);
  EXPECT_NEAR(p[6].theta, 0.0, 0.1);
}

TEST(LinearPredictor, StandingPersonKeepsHeadingAndPlace) {
  // Given headings: the newest one is kept.
  std::vector<HumanSample> h{{0.0, 1.0, 1.0, 0.2}, {1.0, 1.0, 1.0, 1.0}, {2.0, 1.0, 1.0, std::nullopt}};
  std::vector<TimedPose> p = HumanPredictor().predict(h, 6);
  for (const TimedPose& pose : p) {
    EXPECT_NEAR(pose.x, 1.0, 1e-12);
    EXPECT_NEAR(pose.y, 1.0, 1e-12);
    EXPECT_DOUBLE_EQ(pose.theta, 1.0);
  }
  // No heading given: the last displacement of at least 1 cm (here +y; the 5 mm one is skipped).
  h = {{0.0, 0.0, 0.0, std::nullopt}, {1.0, 0.0, 0.015, std::nullopt}, {2.0, 0.0, 0.02, std::nullopt}};
  p = HumanPredictor().predict(h, 2);
  EXPECT_NEAR(p[2].theta, std::numbers::pi / 2, 1e-12);
  EXPECT_NEAR(p[2].y, p[0].y, 1e-12);
  // Nothing moved at all: heading 0.
  h = {{0.0, 3.0, 3.0, std::nullopt}, {1.0, 3.0, 3.0, std::nullopt}};
  EXPECT_DOUBLE_EQ(HumanPredictor().predict(h, 1)[1].theta, 0.0);
}

TEST(CtrvPredictor, CircleBeatsTheLine) {
  // Radius 2 m, 0.5 rad/s (1 m/s), counter-clockwise, sampled at 10 Hz for 3 s.
  const double r = 2.0, w = 0.5;
  auto at = [&](double t) { return Eigen::Vector2d(r * std::cos(w * t), r * std::sin(w * t)); };
  std::vector<HumanSample> h;
  for (double t : regularTimes(0.0, 3.0, 0.1)) {
    h.push_back({t, at(t).x(), at(t).y(), std::nullopt});
  }
  const std::vector<TimedPose> lin = HumanPredictor({.kind = PredictorKind::Linear}).predict(h, 6);
  const std::vector<TimedPose> ctrv = HumanPredictor({.kind = PredictorKind::Ctrv}).predict(h, 6);
  const Eigen::Vector2d truth = at(6.0);
  const double lin_err = (Eigen::Vector2d(lin[6].x, lin[6].y) - truth).norm();
  const double ctrv_err = (Eigen::Vector2d(ctrv[6].x, ctrv[6].y) - truth).norm();
  EXPECT_GT(lin_err, 0.5);
  EXPECT_LT(ctrv_err, 1e-6);
  EXPECT_NEAR(wrapAngle(ctrv[6].theta - (w * 6.0 + std::numbers::pi / 2)), 0.0, 1e-6);
  for (int k = 0; k <= 6; ++k) {
    const Eigen::Vector2d tk = at(3.0 + 0.5 * k);
    EXPECT_NEAR(ctrv[k].x, tk.x(), 1e-6);
    EXPECT_NEAR(ctrv[k].y, tk.y(), 1e-6);
  }
}

TEST(CtrvPredictor, ClockwiseCircleAcrossPlusMinusPiWithIrregularTimes) {
  // Clockwise, the heading passes +-pi during the window; irregular times.
  const double r = 1.5, w = -0.6, phase = 2.0;
  auto at = [&](double t) {
    return Eigen::Vector2d(r * std::cos(phase + w * t), r * std::sin(phase + w * t));
  };
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> gap(0.05, 0.3);
  std::vector<HumanSample> h;
  for (double t = 0.0; t < 3.0; t += gap(rng)) {
    h.push_back({t, at(t).x(), at(t).y(), std::nullopt});
  }
  const double t_now = h.back().t;
  const std::vector<TimedPose> ctrv = HumanPredictor({.kind = PredictorKind::Ctrv}).predict(h, 6);
  const Eigen::Vector2d truth = at(t_now + 3.0);
  EXPECT_LT((Eigen::Vector2d(ctrv[6].x, ctrv[6].y) - truth).norm(), 1e-6);
}

TEST(CtrvPredictor, TwoSamplesFallBackToConstantVelocity) {
  const std::vector<HumanSample> h{{0.0, 0.0, 0.0, {}}, {0.5, 0.3, 0.1, {}}};
  const std::vector<TimedPose> a = HumanPredictor({.kind = PredictorKind::Ctrv}).predict(h, 6);
  const std::vector<TimedPose> b = HumanPredictor({.kind = PredictorKind::Cv}).predict(h, 6);
  for (int k = 0; k <= 6; ++k) {
    EXPECT_DOUBLE_EQ(a[k].x, b[k].x);
    EXPECT_DOUBLE_EQ(a[k].y, b[k].y);
    EXPECT_DOUBLE_EQ(a[k].theta, b[k].theta);
  }
}

// The error 3 s ahead of a straight 0.5 m/s walk observed at 10 Hz with Gaussian noise (sigma m), median of
// `runs` seeds.
double medianErrorAt3s(PredictorKind kind, double sigma, int runs) {
  std::vector<double> errors;
  for (int seed = 0; seed < runs; ++seed) {
    std::mt19937_64 rng(static_cast<std::uint64_t>(seed));
    std::normal_distribution<double> noise(0.0, sigma);
    std::vector<HumanSample> h;
    for (double t : regularTimes(0.0, 3.0, 0.1)) {
      h.push_back({t, 0.5 * t + noise(rng), noise(rng), std::nullopt});
    }
    const std::vector<TimedPose> p = HumanPredictor({.kind = kind}).predict(h, 6);
    errors.push_back(std::hypot(p[6].x - 0.5 * 6.0, p[6].y));
  }
  std::nth_element(errors.begin(), errors.begin() + runs / 2, errors.end());
  return errors[static_cast<std::size_t>(runs / 2)];
}

TEST(CvPredictor, StraightWalkWithoutNoiseIsFollowed) {
  const auto h = line(regularTimes(0.0, 3.0, 0.1), 1.0, -2.0, 0.4, 0.3);
  const std::vector<TimedPose> p = HumanPredictor({.kind = PredictorKind::Cv}).predict(h, 6);
  EXPECT_NEAR(p[0].x, 1.0 + 0.4 * 3.0, 0.01);
  EXPECT_NEAR(p[6].x, 1.0 + 0.4 * 6.0, 0.03);
  EXPECT_NEAR(p[6].y, -2.0 + 0.3 * 6.0, 0.03);
  EXPECT_NEAR(p[6].theta, std::atan2(0.3, 0.4), 0.01);
}

// The case (#14): at sigma 0.03 m the paper's line fit is 0.03 m off 3 s ahead, the former ctrv 2.01
// m.
TEST(CvPredictor, TrackerNoiseOnAStraightWalkIsSmoothed) {
  EXPECT_LT(medianErrorAt3s(PredictorKind::Cv, 0.03, 40), 0.15);
  EXPECT_LT(medianErrorAt3s(PredictorKind::Cv, 0.05, 40), 0.25);
}

TEST(CtrvPredictor, TrackerNoiseOnAStraightWalkInventsNoTurn) {
  EXPECT_LT(medianErrorAt3s(PredictorKind::Ctrv, 0.03, 40), 0.25);
  EXPECT_LT(medianErrorAt3s(PredictorKind::Ctrv, 0.05, 40), 0.35);
}

TEST(CvPredictor, StandingPersonWithNoiseStaysPut) {
  std::mt19937_64 rng(3);
  std::normal_distribution<double> noise(0.0, 0.05);
  std::vector<HumanSample> h;
  for (double t : regularTimes(0.0, 3.0, 0.1)) {
    h.push_back({t, 2.0 + noise(rng), 1.0 + noise(rng), 0.7});
  }
  for (PredictorKind kind : {PredictorKind::Cv, PredictorKind::Ctrv}) {
    const std::vector<TimedPose> p = HumanPredictor({.kind = kind}).predict(h, 6);
    EXPECT_NEAR(p[6].x, 2.0, 0.05);
    EXPECT_NEAR(p[6].y, 1.0, 0.05);
    EXPECT_DOUBLE_EQ(p[6].theta, 0.7);  // the given heading, not the noise's
  }
}

// A slow walker seen through the tracker's noise: the filter walks them on, with a heading it is unsure of.
// Above max_heading_std of uncertainty the person is predicted standing; a clear walk is never held.
TEST(CvPredictor, AHeadingTooUncertainIsHeldAsStanding) {
  std::mt19937_64 rng(5);
  std::normal_distribution<double> noise(0.0, 0.05);
  std::vector<HumanSample> h;
  for (double t : regularTimes(0.0, 3.0, 0.1))
    h.push_back({t, 1.0 + 0.25 * t + noise(rng), 2.0 + noise(rng), {}});
  for (PredictorKind kind : {PredictorKind::Cv, PredictorKind::Ctrv}) {
    PredictionInfo free_info;
    const std::vector<TimedPose> walked = HumanPredictor({.kind = kind}).predict(h, 6, 3.0, &free_info);
    ASSERT_FALSE(free_info.standing);
    ASSERT_GT(free_info.heading_std, 0.0);
    EXPECT_GT(walked[6].x - walked[0].x, 0.5);  // walked on at about 0.25 m/s
    const auto predictHeldAbove = [&](double max_std, PredictionInfo& info) {
      return HumanPredictor({.kind = kind, .max_heading_std = max_std}).predict(h, 6, 3.0, &info);
    };
    PredictionInfo held_info, kept_info;
    const std::vector<TimedPose> held = predictHeldAbove(0.9 * free_info.heading_std, held_info);
    EXPECT_TRUE(held_info.standing);
    EXPECT_DOUBLE_EQ(held[6].x, held[0].x);
    EXPECT_DOUBLE_EQ(held[6].y, held[0].y);
    const std::vector<TimedPose> kept = predictHeldAbove(1.1 * free_info.heading_std, kept_info);
    EXPECT_FALSE(kept_info.standing);
    EXPECT_DOUBLE_EQ(kept[6].x, walked[6].x);
  }
  const auto clear = line(regularTimes(0.0, 3.0, 0.1), 0.0, 0.0, 0.8, 0.0);
  PredictionInfo info;
  HumanPredictor({.kind = PredictorKind::Cv, .max_heading_std = 0.8}).predict(clear, 6, 3.0, &info);
  EXPECT_FALSE(info.standing);
}

TEST(Predictor, PredictsFromALaterTime) {
  const auto h = line(regularTimes(0.0, 3.0, 0.1), 0.0, 0.0, 0.5, 0.0);
  for (PredictorKind kind : {PredictorKind::Linear, PredictorKind::Cv, PredictorKind::Ctrv}) {
    const HumanPredictor predictor({.kind = kind});
    const std::vector<TimedPose> now = predictor.predict(h, 6);
    const std::vector<TimedPose> later = predictor.predict(h, 6, 4.0);  // the tracker lost the person 1 s ago
    EXPECT_DOUBLE_EQ(later[0].t, 4.0);
    EXPECT_NEAR(later[0].x, now[2].x, 1e-9);  // now[2] is t = 3 + 2 * 0.5 = 4 s
    EXPECT_NEAR(later[4].x, now[6].x, 1e-9);
    EXPECT_THROW(predictor.predict(h, 6, 2.9), std::invalid_argument);
  }
}

TEST(PredictorConfig, ValidateNamesTheField) {
  EXPECT_THROW(HumanPredictor({.window = 0.0}), std::invalid_argument);
  EXPECT_THROW(HumanPredictor({.time_step = -1.0}), std::invalid_argument);
  try {
    HumanPredictor({.still_speed = std::nan("")});
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("still_speed"), std::string::npos);
  }
  EXPECT_THROW(HumanPredictor({.acceleration_density = 0.0}), std::invalid_argument);
  EXPECT_THROW(HumanPredictor({.min_position_noise = -1.0}), std::invalid_argument);
  EXPECT_THROW(HumanPredictor({.max_heading_std = -0.1}), std::invalid_argument);
  EXPECT_THROW(HumanPredictor({.max_heading_std = 4.0}), std::invalid_argument);
}

}  // namespace
}  // namespace followahead
