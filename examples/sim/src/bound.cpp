#include "followahead/sim/bound.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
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

/// A grid of robot positions over a box, padded by one step's reach of unreachable cells so that the
/// filters need no bounds checks, and the one operation both optima need: the best value within a step.
class ReachGrid {
 public:
  /// The box around `points` (+ margin); cells one `reach`-th of a step's move; `free` decides which cell
  /// centres the robot may stand on.
  ReachGrid(const std::vector<Eigen::Vector2d>& points, double step_move, int reach, double margin,
            const std::function<bool(double, double)>& free)
      : reach_(reach), cell_(step_move / reach) {
    double x0 = points.front().x(), x1 = x0, y0 = points.front().y(), y1 = y0;
    for (const Eigen::Vector2d& p : points)
      x0 = std::min(x0, p.x()), x1 = std::max(x1, p.x()), y0 = std::min(y0, p.y()), y1 = std::max(y1, p.y());
    ox_ = x0 - margin, oy_ = y0 - margin;
    w_ = static_cast<int>(std::ceil((x1 - x0 + 2 * margin) / cell_)) + 1 + 2 * reach;
    h_ = static_cast<int>(std::ceil((y1 - y0 + 2 * margin) / cell_)) + 1 + 2 * reach;
    cells_ = static_cast<std::size_t>(w_) * static_cast<std::size_t>(h_);
    free_.assign(cells_, 0);
    for (int y = reach; y < h_ - reach; ++y)
      for (int x = reach; x < w_ - reach; ++x) free_[at(x, y)] = free(cx(x), cy(y));
    // Half-widths of the disc of one step's reach, row by row: the cells within `reach` of the centre.
    half_.resize(static_cast<std::size_t>(2 * reach + 1));
    for (int dy = -reach; dy <= reach; ++dy)
      half_[static_cast<std::size_t>(dy + reach)] =
          static_cast<int>(std::floor(std::sqrt(static_cast<double>(reach * reach - dy * dy)) + 1e-9));
    rows_.assign(static_cast<std::size_t>(reach + 1), std::vector<float>(cells_));
  }

  std::size_t cells() const { return cells_; }
  int width() const { return w_; }
  int height() const { return h_; }
  int reach() const { return reach_; }
  double cx(int x) const { return ox_ + (x - reach_) * cell_; }
  double cy(int y) const { return oy_ + (y - reach_) * cell_; }
  std::size_t at(int x, int y) const {
    return static_cast<std::size_t>(y) * w_ + static_cast<std::size_t>(x);
  }
  bool free(std::size_t c) const { return free_[c] != 0; }
  /// The interior cell nearest to (x, y).
  std::pair<int, int> cellOf(double x, double y) const {
    return {std::clamp(static_cast<int>(std::lround((x - ox_) / cell_)) + reach_, reach_, w_ - 1 - reach_),
            std::clamp(static_cast<int>(std::lround((y - oy_) / cell_)) + reach_, reach_, h_ - 1 - reach_)};
  }

  /// out(c) = the best of v over the cells within one step's reach of c (the disc is symmetric, so this is
  /// both "the best cell to come from" and "the best cell to go to").
  void spread(const std::vector<float>& v, std::vector<float>& out) {
    // rows_[j](x, y): the best of v over the row's cells x - j .. x + j.
    rows_[0] = v;
    for (int j = 1; j <= reach_; ++j) {
      widen(rows_[static_cast<std::size_t>(j - 1)], rows_[static_cast<std::size_t>(j)], w_, h_, j);
      if (j == 1)  // max(a[x-1], a[x+1]) skips a[x]: the first widening must keep the centre
        for (std::size_t c = 0; c < cells_; ++c) rows_[1][c] = std::max(rows_[1][c], rows_[0][c]);
    }
    out.assign(cells_, kUnreachable);
    for (int dy = -reach_; dy <= reach_; ++dy) {
      const std::vector<float>& src =
          rows_[static_cast<std::size_t>(half_[static_cast<std::size_t>(dy + reach_)])];
      for (int y = reach_; y < h_ - reach_; ++y) {
        const float* s = src.data() + at(0, y + dy);
        float* o = out.data() + at(0, y);
        for (int x = reach_; x < w_ - reach_; ++x) o[x] = std::max(o[x], s[x]);
      }
    }
  }

  /// band(c) = 1 at 1-2 m from the person, alpha(c) = |alpha| / 180 deg.
  void score(const TimedPose& p, std::vector<float>& band, std::vector<float>& alpha) const {
    band.assign(cells_, 0.0f);
    alpha.assign(cells_, 0.0f);
    const Pose2D q{p.x, p.y, p.theta};
    for (int y = reach_; y < h_ - reach_; ++y)
      for (int x = reach_; x < w_ - reach_; ++x) {
        const Pose2D r{cx(x), cy(y), 0.0};
        const double d = std::hypot(r.x - q.x, r.y - q.y);
        band[at(x, y)] = d >= 1.0 && d <= 2.0 ? 1.0f : 0.0f;
        alpha[at(x, y)] = static_cast<float>(aheadAngleDeg(r, q) / 180.0);
      }
  }

 private:
  int reach_;
  double cell_;
  double ox_ = 0.0, oy_ = 0.0;
  int w_ = 0, h_ = 0;
  std::size_t cells_ = 0;
  std::vector<char> free_;
  std::vector<int> half_;
  std::vector<std::vector<float>> rows_;
};

}  // namespace

FollowBound followBound(const Scenario& sc, const World& world, const FollowBoundConfig& config) {
  const int reach = config.cells_per_step;
  if (!(config.max_speed > 0.0) || reach < 1 || reach > 12 || !(config.margin >= 0.0) || !(sc.dt > 0.0))
    throw std::invalid_argument("followBound: needs max_speed > 0, cells_per_step 1-12, margin >= 0, dt > 0");
  const int n = static_cast<int>(std::floor(sc.duration / sc.dt + 1e-9));

  std::vector<TimedPose> person(static_cast<std::size_t>(n + 1));
  std::vector<Eigen::Vector2d> points{{sc.robot.start.x, sc.robot.start.y}};
  for (int i = 0; i <= n; ++i) {
    const TimedPose& p = person[static_cast<std::size_t>(i)] = sc.person.poseAt(i * sc.dt);
    points.emplace_back(p.x, p.y);
  }
  // Cells whose centre keeps the footprint off every obstacle (the simulator's contact test).
  const double radius = sc.robot.radius;
  ReachGrid grid(points, config.max_speed * sc.dt, reach, config.margin,
                 [&](double x, double y) { return world.exactClearance(x, y, radius) >= radius; });

  const std::size_t weights = config.alpha_weights.size(), cells = grid.cells();
  std::vector<std::vector<float>> value(weights, std::vector<float>(cells, kUnreachable));
  const auto [sx, sy] = grid.cellOf(sc.robot.start.x, sc.robot.start.y);
  for (auto& v : value) v[grid.at(sx, sy)] = 0.0f;  // the robot is there, even if the grid puts it on a wall

  std::vector<float> band, alpha, reached;
  for (int i = 1; i <= n; ++i) {
    grid.score(person[static_cast<std::size_t>(i)], band, alpha);
    for (std::size_t k = 0; k < weights; ++k) {
      std::vector<float>& v = value[k];
      grid.spread(v, reached);
      const float weight = static_cast<float>(config.alpha_weights[k]);
      for (std::size_t c = 0; c < cells; ++c)
        v[c] = grid.free(c) && reached[c] > 0.5f * kUnreachable ? reached[c] + band[c] - weight * alpha[c]
                                                                : kUnreachable;
    }
  }
  FollowBound out;
  out.steps = n;
  out.alpha_weights = config.alpha_weights;
  for (const auto& v : value) out.value.push_back(*std::max_element(v.begin(), v.end()));
  return out;
}

Pose2D foresightGoal(const Scenario& sc, const Pose2D& robot, double t,
                     const std::function<bool(double, double)>& standable, const ForesightConfig& config) {
  if (config.horizon < 1 || !(sc.dt > 0.0)) throw std::invalid_argument("foresightGoal: needs horizon >= 1");
  std::vector<TimedPose> person(static_cast<std::size_t>(config.horizon + 1));
  for (int k = 0; k <= config.horizon; ++k)
    person[static_cast<std::size_t>(k)] = sc.person.poseAt(t + k * sc.dt);
  return foresightGoal(person, sc.dt, robot, standable, config);
}

Pose2D foresightGoal(const std::vector<TimedPose>& person, double dt, const Pose2D& robot,
                     const std::function<bool(double, double)>& standable, const ForesightConfig& config) {
  const int reach = config.cells_per_step, horizon = config.horizon;
  if (!(config.max_speed > 0.0) || reach < 1 || reach > 12 || horizon < 1 || config.carrot < 1 ||
      config.carrot > horizon || !(config.margin >= 0.0) || !(dt > 0.0) ||
      person.size() < static_cast<std::size_t>(horizon + 1))
    throw std::invalid_argument(
        "foresightGoal: needs max_speed > 0, cells_per_step 1-12, 1 <= carrot <= horizon, margin >= 0, "
        "horizon + 1 poses");
  std::vector<Eigen::Vector2d> points{{robot.x, robot.y}};
  for (int k = 0; k <= horizon; ++k)
    points.emplace_back(person[static_cast<std::size_t>(k)].x, person[static_cast<std::size_t>(k)].y);
  ReachGrid grid(points, config.max_speed * dt, reach, config.margin, standable);
  const std::size_t cells = grid.cells();
  // Backwards: togo[k](c) = the best sum of steps k .. horizon for a robot at c at step k.
  std::vector<std::vector<float>> togo(static_cast<std::size_t>(horizon + 1));
  std::vector<float> band, alpha, next;
  const float weight = static_cast<float>(config.alpha_weight);
  for (int k = horizon; k >= 1; --k) {
    grid.score(person[static_cast<std::size_t>(k)], band, alpha);
    std::vector<float>& v = togo[static_cast<std::size_t>(k)];
    if (k == horizon)
      next.assign(cells, 0.0f);
    else
      grid.spread(togo[static_cast<std::size_t>(k + 1)], next);
    v.assign(cells, kUnreachable);
    for (std::size_t c = 0; c < cells; ++c)
      if (grid.free(c) && next[c] > 0.5f * kUnreachable) v[c] = next[c] + band[c] - weight * alpha[c];
  }
  // Forwards from the robot: each step to the best cell within reach.
  auto [x, y] = grid.cellOf(robot.x, robot.y);
  for (int k = 1; k <= config.carrot; ++k) {
    const std::vector<float>& v = togo[static_cast<std::size_t>(k)];
    float best = kUnreachable;
    int bx = x, by = y;
    for (int dy = -reach; dy <= reach; ++dy)
      for (int dx = -reach; dx <= reach; ++dx) {
        if (dx * dx + dy * dy > reach * reach) continue;
        const float c = v[grid.at(x + dx, y + dy)];
        if (c > best) best = c, bx = x + dx, by = y + dy;
      }
    x = bx, y = by;
  }
  return Pose2D{grid.cx(x), grid.cy(y), person[static_cast<std::size_t>(config.carrot)].theta};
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
