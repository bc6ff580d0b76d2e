#include "followahead/local_field.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>

namespace followahead {

void LocalField::compute(const World& world, const Eigen::Vector2d& from, const WorldBounds& window,
                         const Config& config) {
  config_ = config;
  from_ = from;
  const double res = config.resolution;
  WorldBounds w = window;
  // Keep the window within max_cells, centred on the start where it has to shrink.
  const double side = std::sqrt(static_cast<double>(config.max_cells)) * res;
  if (w.max_x - w.min_x > side) {
    w.min_x = std::max(w.min_x, from.x() - side / 2);
    w.max_x = w.min_x + side;
  }
  if (w.max_y - w.min_y > side) {
    w.min_y = std::max(w.min_y, from.y() - side / 2);
    w.max_y = w.min_y + side;
  }
  min_x_ = w.min_x;
  min_y_ = w.min_y;
  width_ = std::max(1, static_cast<int>(std::ceil((w.max_x - w.min_x) / res)));
  height_ = std::max(1, static_cast<int>(std::ceil((w.max_y - w.min_y) / res)));
  const std::size_t n = static_cast<std::size_t>(width_) * static_cast<std::size_t>(height_);
  cost_.resize(n);
  dist_.assign(n, std::numeric_limits<float>::infinity());
  length_.assign(n, std::numeric_limits<float>::infinity());
  parent_.assign(n, -1);
  const double outer = config.body_radius + config.margin;
  for (int cy = 0; cy < height_; ++cy) {
    const double y = min_y_ + (cy + 0.5) * res;
    for (int cx = 0; cx < width_; ++cx) {
      const double x = min_x_ + (cx + 0.5) * res;
      // As a costmap's inflation: a cell inside several obstacles' margins costs the dearest of them, so a
      // squeeze between a wall and the person pays the person's price even where the wall is nearer.
      const double to_map = world.clearance(x, y);
      double c = to_map;
      double margin_cost = 1.0;
      if (to_map < outer) margin_cost = config.inside_margin_cost;
      if (config.disc_radius > 0.0) {
        const double to_disc =
            std::hypot(x - config.disc_centre.x(), y - config.disc_centre.y()) - config.disc_radius;
        c = std::min(c, to_disc);
        if (to_disc < outer)
          margin_cost = std::max(margin_cost, config.disc_margin_cost > 0.0 ? config.disc_margin_cost
                                                                            : config.inside_margin_cost);
      }
      float cost = -1.0f;
      if (c > 0.0 && c >= config.body_radius) cost = static_cast<float>(margin_cost);
      cost_[static_cast<std::size_t>(cy) * static_cast<std::size_t>(width_) + static_cast<std::size_t>(cx)] =
          cost;
    }
  }
  const int start = index(from.x(), from.y());
  if (start < 0) return;
  const auto s = static_cast<std::size_t>(start);
  if (cost_[s] < 0.0f) cost_[s] = static_cast<float>(config.inside_margin_cost);
  dist_[s] = 0.0f;
  length_[s] = 0.0f;
  heap_.clear();
  heap_.push_back({0.0f, start});
  const auto cmp = std::greater<>{};
  static constexpr int kDx[8] = {1, -1, 0, 0, 1, 1, -1, -1};
  static constexpr int kDy[8] = {0, 0, 1, -1, 1, -1, 1, -1};
  const float straight = static_cast<float>(res), diagonal = static_cast<float>(res * std::sqrt(2.0));
  while (!heap_.empty()) {
    std::pop_heap(heap_.begin(), heap_.end(), cmp);
    const auto [d, ci] = heap_.back();
    heap_.pop_back();
    const auto c = static_cast<std::size_t>(ci);
    if (d > dist_[c]) continue;
    const int cx = ci % width_, cy = ci / width_;
    for (int k = 0; k < 8; ++k) {
      const int nx = cx + kDx[k], ny = cy + kDy[k];
      if (nx < 0 || ny < 0 || nx >= width_ || ny >= height_) continue;
      const std::size_t ni =
          static_cast<std::size_t>(ny) * static_cast<std::size_t>(width_) + static_cast<std::size_t>(nx);
      if (cost_[ni] < 0.0f) continue;
      if (k >= 4 && (cost_[static_cast<std::size_t>(cy) * static_cast<std::size_t>(width_) +
                           static_cast<std::size_t>(nx)] < 0.0f ||
                     cost_[static_cast<std::size_t>(ny) * static_cast<std::size_t>(width_) +
                           static_cast<std::size_t>(cx)] < 0.0f))
        continue;  // no corner cutting
      const float step = k < 4 ? straight : diagonal;
      const float nd = d + step * 0.5f * (cost_[c] + cost_[ni]);
      if (nd < dist_[ni]) {
        dist_[ni] = nd;
        length_[ni] = length_[c] + step;
        parent_[ni] = ci;
        heap_.push_back({nd, static_cast<std::int32_t>(ni)});
        std::push_heap(heap_.begin(), heap_.end(), cmp);
      }
    }
  }
}

int LocalField::index(double x, double y) const {
  const double u = std::floor((x - min_x_) / config_.resolution),
               v = std::floor((y - min_y_) / config_.resolution);
  if (!(u >= 0 && v >= 0 && u < width_ && v < height_)) return -1;
  return static_cast<int>(v) * width_ + static_cast<int>(u);
}

bool LocalField::reachable(double x, double y) const {
  const int i = index(x, y);
  return i >= 0 && std::isfinite(dist_[static_cast<std::size_t>(i)]);
}

double LocalField::length(double x, double y) const {
  const int i = index(x, y);
  if (i < 0 || !std::isfinite(dist_[static_cast<std::size_t>(i)]))
    return std::numeric_limits<double>::infinity();
  const double cx = min_x_ + (i % width_ + 0.5) * config_.resolution;
  const double cy = min_y_ + (i / width_ + 0.5) * config_.resolution;
  return length_[static_cast<std::size_t>(i)] + std::hypot(x - cx, y - cy);
}

void LocalField::path(double x, double y, std::vector<Eigen::Vector2d>& out) const {
  out.clear();
  int i = index(x, y);
  if (i < 0 || !std::isfinite(dist_[static_cast<std::size_t>(i)])) return;
  out.emplace_back(x, y);
  for (i = parent_[static_cast<std::size_t>(i)]; i >= 0; i = parent_[static_cast<std::size_t>(i)]) {
    if (parent_[static_cast<std::size_t>(i)] < 0) break;  // the start cell: `from` itself goes in below
    out.emplace_back(min_x_ + (i % width_ + 0.5) * config_.resolution,
                     min_y_ + (i / width_ + 0.5) * config_.resolution);
  }
  out.push_back(from_);
  std::reverse(out.begin(), out.end());
}

}  // namespace followahead
