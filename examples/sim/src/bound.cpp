#include "followahead/sim/bound.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "followahead/reward.hpp"

namespace followahead::sim {
namespace {

constexpr float kUnreachable = -1e30f;

/// out(x) = max(in(x - 1), in(x + 1)) along each row, for x in [lo, width - 1 - lo]: grows a row's running
/// maximum by one cell each side (in is already the maximum over 2k + 1 cells, out over 2k + 3).
void widen(const std::vector<float>& in, std::vector<float>& out, int width, int height, int lo) {
  std::fill(out.begin(), out.end(), kUnreachable);
  for (int y = 0; y < height; ++y) {
    const float* a = in.data() + static_cast<std::ptrdiff_t>(y) * width;
    float* o = out.data() + static_cast<std::ptrdiff_t>(y) * width;
    for (int x = lo; x < width - lo; ++x) o[x] = std::max(a[x - 1], a[x + 1]);
  }
}

}  // namespace

FollowBound followBound(const Scenario& sc, const World& world, const FollowBoundConfig& config) {
  const int reach = config.cells_per_step;
  if (!(config.max_speed > 0.0) || reach < 1 || reach > 12 || !(config.margin >= 0.0) || !(sc.dt > 0.0))
    throw std::invalid_argument("followBound: needs max_speed > 0, cells_per_step 1-12, margin >= 0, dt > 0");
  const double cell = config.max_speed * sc.dt / reach;
  const int n = static_cast<int>(std::floor(sc.duration / sc.dt + 1e-9));

  std::vector<TimedPose> person(static_cast<std::size_t>(n + 1));
  double x0 = sc.robot.start.x, x1 = x0, y0 = sc.robot.start.y, y1 = y0;
  for (int i = 0; i <= n; ++i) {
    const TimedPose& p = person[static_cast<std::size_t>(i)] = sc.person.poseAt(i * sc.dt);
    x0 = std::min(x0, p.x), x1 = std::max(x1, p.x), y0 = std::min(y0, p.y), y1 = std::max(y1, p.y);
  }
  // The grid, padded by one step's reach of unreachable cells so that the filters need no bounds checks.
  const double ox = x0 - config.margin, oy = y0 - config.margin;
  const int w = static_cast<int>(std::ceil((x1 - x0 + 2 * config.margin) / cell)) + 1 + 2 * reach;
  const int h = static_cast<int>(std::ceil((y1 - y0 + 2 * config.margin) / cell)) + 1 + 2 * reach;
  const std::size_t cells = static_cast<std::size_t>(w) * static_cast<std::size_t>(h);
  auto cx = [&](int x) { return ox + (x - reach) * cell; };
  auto cy = [&](int y) { return oy + (y - reach) * cell; };
  auto at = [&](int x, int y) { return static_cast<std::size_t>(y) * w + static_cast<std::size_t>(x); };

  // Cells whose centre keeps the footprint off every obstacle (the simulator's contact test).
  std::vector<char> free(cells, 0);
  const double radius = sc.robot.radius;
  for (int y = reach; y < h - reach; ++y)
    for (int x = reach; x < w - reach; ++x)
      free[at(x, y)] = world.exactClearance(cx(x), cy(y), radius) >= radius;

  // Half-widths of the disc of one step's reach, row by row: the cells within `reach` of the centre.
  std::vector<int> half(static_cast<std::size_t>(2 * reach + 1));
  for (int dy = -reach; dy <= reach; ++dy)
    half[static_cast<std::size_t>(dy + reach)] =
        static_cast<int>(std::floor(std::sqrt(static_cast<double>(reach * reach - dy * dy)) + 1e-9));

  const std::size_t weights = config.alpha_weights.size();
  std::vector<std::vector<float>> value(weights, std::vector<float>(cells, kUnreachable));
  const int sx = static_cast<int>(std::lround((sc.robot.start.x - ox) / cell)) + reach;
  const int sy = static_cast<int>(std::lround((sc.robot.start.y - oy) / cell)) + reach;
  for (auto& v : value) v[at(sx, sy)] = 0.0f;  // the robot is there, even if the grid puts it on a wall

  std::vector<float> band(cells), alpha(cells), reached(cells);
  std::vector<std::vector<float>> rows(static_cast<std::size_t>(reach + 1), std::vector<float>(cells));
  for (int i = 1; i <= n; ++i) {
    const TimedPose& p = person[static_cast<std::size_t>(i)];
    const Pose2D q{p.x, p.y, p.theta};
    for (int y = reach; y < h - reach; ++y)
      for (int x = reach; x < w - reach; ++x) {
        const Pose2D r{cx(x), cy(y), 0.0};
        const double d = std::hypot(r.x - q.x, r.y - q.y);
        band[at(x, y)] = d >= 1.0 && d <= 2.0 ? 1.0f : 0.0f;
        alpha[at(x, y)] = static_cast<float>(aheadAngleDeg(r, q) / 180.0);
      }
    for (std::size_t k = 0; k < weights; ++k) {
      std::vector<float>& v = value[k];
      // rows[j](x, y): the best of v over the row's cells x - j .. x + j.
      rows[0] = v;
      for (int j = 1; j <= reach; ++j) {
        widen(rows[static_cast<std::size_t>(j - 1)], rows[static_cast<std::size_t>(j)], w, h, j);
        if (j == 1)  // max(a[x-1], a[x+1]) skips a[x]: the first widening must keep the centre
          for (std::size_t c = 0; c < cells; ++c) rows[1][c] = std::max(rows[1][c], rows[0][c]);
      }
      std::fill(reached.begin(), reached.end(), kUnreachable);
      for (int dy = -reach; dy <= reach; ++dy) {
        const std::vector<float>& src =
            rows[static_cast<std::size_t>(half[static_cast<std::size_t>(dy + reach)])];
        for (int y = reach; y < h - reach; ++y) {
          const float* s = src.data() + at(0, y + dy);
          float* o = reached.data() + at(0, y);
          for (int x = reach; x < w - reach; ++x) o[x] = std::max(o[x], s[x]);
        }
      }
      const float weight = static_cast<float>(config.alpha_weights[k]);
      for (std::size_t c = 0; c < cells; ++c)
        v[c] = free[c] && reached[c] > 0.5f * kUnreachable ? reached[c] + band[c] - weight * alpha[c]
                                                           : kUnreachable;
    }
  }
  FollowBound out;
  out.steps = n;
  out.alpha_weights = config.alpha_weights;
  for (const auto& v : value) out.value.push_back(*std::max_element(v.begin(), v.end()));
  return out;
}

void FollowBoundTotals::add(const FollowBound& bound) {
  if (value.empty()) {
    alpha_weights = bound.alpha_weights;
    value.assign(bound.value.size(), 0.0);
  }
  if (bound.alpha_weights != alpha_weights) throw std::invalid_argument("FollowBoundTotals: other weights");
  steps += bound.steps;
  for (std::size_t k = 0; k < value.size(); ++k) value[k] += bound.value[k];
}

double FollowBoundTotals::maxShareInBand() const {
  return steps ? maxShareAtAlpha(std::numeric_limits<double>::infinity()) : 0.0;
}

double FollowBoundTotals::minAlphaAtShare(double share) const {
  if (steps == 0 || share > maxShareInBand() + 1e-12) return std::numeric_limits<double>::infinity();
  double best = 0.0;
  for (std::size_t k = 0; k < value.size(); ++k)
    if (alpha_weights[k] > 0.0)
      best = std::max(best, 180.0 / alpha_weights[k] * (share - value[k] / static_cast<double>(steps)));
  return best;
}

double FollowBoundTotals::maxShareAtAlpha(double alpha_deg) const {
  double best = 1.0;
  for (std::size_t k = 0; k < value.size(); ++k) {
    const double extra = alpha_weights[k] > 0.0 ? alpha_weights[k] * alpha_deg / 180.0 : 0.0;
    if (std::isfinite(extra)) best = std::min(best, value[k] / static_cast<double>(steps) + extra);
  }
  return std::clamp(best, 0.0, 1.0);
}

}  // namespace followahead::sim
