#include "followahead/map_prediction.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>

namespace followahead {
namespace {

constexpr double kStillSpeed = 0.05;                        // m/s
constexpr double kCone = 100.0 * std::numbers::pi / 180.0;  // places further off the heading are not a way on
constexpr double kSpread = 45.0 * std::numbers::pi / 180.0;  // of the weights' fall-off
constexpr int kSectors = 36;                                 // 10 deg each
constexpr double kBand = 0.25;  // m: a place is reached this close to the distance

// The point `s` metres along a polyline (clamped to its ends).
Eigen::Vector2d pointAt(const std::vector<Eigen::Vector2d>& path, double s) {
  double done = 0.0;
  for (std::size_t i = 1; i < path.size(); ++i) {
    const double len = (path[i] - path[i - 1]).norm();
    if (done + len >= s) {
      const double f = len > 1e-9 ? std::clamp((s - done) / len, 0.0, 1.0) : 1.0;
      return path[i - 1] + f * (path[i] - path[i - 1]);
    }
    done += len;
  }
  return path.back();
}

}  // namespace

void predictAlongFreeSpace(const World& world, double clearance, const std::vector<TimedPose>& base,
                           LocalField& field, std::vector<Hypothesis>& hypotheses) {
  hypotheses.assign(1, Hypothesis{base, 1.0});
  if (base.size() < 2) return;
  const double dt = base[1].t - base[0].t;
  const double speed = dt > 0.0 ? std::hypot(base[1].x - base[0].x, base[1].y - base[0].y) / dt : 0.0;
  if (speed < kStillSpeed || !std::isfinite(world.bounds().max_x)) return;
  const double heading = std::atan2(base[1].y - base[0].y, base[1].x - base[0].x);
  const double reach = speed * (base.back().t - base.front().t);  // where the prediction ends
  if (reach < 0.5) return;
  const double look = reach;
  const Eigen::Vector2d from(base[0].x, base[0].y);
  LocalField::Config fc;
  fc.resolution = 0.15;
  fc.body_radius = std::min(clearance, 0.9 * world.clearance(from.x(), from.y()));  // a person in a doorway
  fc.margin = 0.2;
  fc.inside_margin_cost = 3.0;
  const double pad = look + 1.0;
  field.compute(world, from, {from.x() - pad, from.y() - pad, from.x() + pad, from.y() + pad}, fc);

  // The places reached at the prediction's end, by sector of bearing relative to the heading: per sector, the
  // one best aligned with the heading.
  std::array<int, kSectors> best_cell;
  std::array<double, kSectors> best_off;
  best_cell.fill(-1);
  best_off.fill(std::numeric_limits<double>::infinity());
  for (int i = 0; i < field.cells(); ++i) {
    const double len = field.cellLength(i);
    if (!(std::abs(len - look) <= kBand)) continue;
    const Eigen::Vector2d c = field.cellCentre(i);
    const double off = wrapAngle(std::atan2(c.y() - from.y(), c.x() - from.x()) - heading);
    if (std::abs(off) > kCone) continue;
    const int sector =
        std::clamp(static_cast<int>(std::floor((off + std::numbers::pi) / (2 * std::numbers::pi) * kSectors)),
                   0, kSectors - 1);
    if (std::abs(off) < std::abs(best_off[static_cast<std::size_t>(sector)])) {
      best_off[static_cast<std::size_t>(sector)] = off;
      best_cell[static_cast<std::size_t>(sector)] = i;
    }
  }
  // Neighbouring sectors are one way; its place is the best aligned of them.
  struct Way {
    int cell;
    double off;
  };
  std::vector<Way> ways;
  for (int s = 0; s < kSectors;) {
    if (best_cell[static_cast<std::size_t>(s)] < 0) {
      ++s;
      continue;
    }
    Way w{best_cell[static_cast<std::size_t>(s)], best_off[static_cast<std::size_t>(s)]};
    for (++s; s < kSectors && best_cell[static_cast<std::size_t>(s)] >= 0; ++s) {
      if (std::abs(best_off[static_cast<std::size_t>(s)]) < std::abs(w.off))
        w = {best_cell[static_cast<std::size_t>(s)], best_off[static_cast<std::size_t>(s)]};
    }
    ways.push_back(w);
  }
  if (ways.empty()) return;
  std::sort(ways.begin(), ways.end(),
            [](const Way& a, const Way& b) { return std::abs(a.off) < std::abs(b.off); });
  if (ways.size() > 3) ways.resize(3);
  double total = 0.0;
  for (const Way& w : ways) total += std::exp(-(w.off / kSpread) * (w.off / kSpread));

  hypotheses.clear();
  std::vector<Eigen::Vector2d> path;
  for (const Way& w : ways) {
    const Eigen::Vector2d end = field.cellCentre(w.cell);
    field.path(end.x(), end.y(), path);
    if (path.size() < 2) continue;
    Hypothesis h;
    h.weight = std::exp(-(w.off / kSpread) * (w.off / kSpread)) / total;
    h.poses.reserve(base.size());
    h.poses.push_back(base[0]);
    // Walk the path at the person's speed.
    for (std::size_t k = 1; k < base.size(); ++k) {
      const double s = speed * (base[k].t - base[0].t);
      const Eigen::Vector2d p = pointAt(path, s);
      // The heading: the path's direction over the 0.6 m round the point (the cells' centres zigzag).
      const Eigen::Vector2d d = pointAt(path, s + 0.3) - pointAt(path, std::max(0.0, s - 0.3));
      const double theta = d.norm() > 1e-6 ? std::atan2(d.y(), d.x()) : h.poses.back().theta;
      h.poses.push_back({base[k].t, p.x(), p.y(), theta});
    }
    hypotheses.push_back(std::move(h));
  }
  if (hypotheses.empty()) hypotheses.assign(1, Hypothesis{base, 1.0});
  double sum = 0.0;
  for (const Hypothesis& h : hypotheses) sum += h.weight;
  for (Hypothesis& h : hypotheses) h.weight /= sum;
}

}  // namespace followahead
