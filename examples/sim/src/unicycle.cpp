#include "followahead/sim/unicycle.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace followahead::sim {

void UnicycleLimits::validate() const {
  auto need = [](bool ok, const char* field) {
    if (!ok) throw std::invalid_argument(std::string("UnicycleLimits.") + field + " is out of range");
  };
  need(v_min >= 0, "v_min");
  need(v_max >= v_min && v_max > 0, "v_max");
  need(omega_max > 0, "omega_max");
  need(rate >= 1, "rate");
  need(goal_tolerance >= 0, "goal_tolerance");
  need(lookahead > 0, "lookahead");
  need(heading_gain > 0, "heading_gain");
}

UnicycleCommand trackPath(const Pose2D& robot, std::span<const Pose2D> path, const UnicycleLimits& lim) {
  if (path.empty()) return {};
  const Pose2D& goal = path.back();
  if (std::hypot(goal.x - robot.x, goal.y - robot.y) < lim.goal_tolerance) return {};

  // Projection of the robot on the polyline (closest point), then the carrot `lookahead` metres further on.
  std::size_t best_seg = 0;
  double best_f = 0.0, best_d = 1e18;
  for (std::size_t i = 0; i + 1 < path.size(); ++i) {
    const double ax = path[i].x, ay = path[i].y, bx = path[i + 1].x, by = path[i + 1].y;
    const double vx = bx - ax, vy = by - ay, len2 = vx * vx + vy * vy;
    double f = len2 > 0 ? ((robot.x - ax) * vx + (robot.y - ay) * vy) / len2 : 0.0;
    f = std::clamp(f, 0.0, 1.0);
    const double d = std::hypot(ax + f * vx - robot.x, ay + f * vy - robot.y);
    if (d < best_d) best_d = d, best_seg = i, best_f = f;
  }
  double cx = goal.x, cy = goal.y;
  if (path.size() >= 2) {
    double remaining = lim.lookahead;
    std::size_t i = best_seg;
    double f = best_f;
    while (i + 1 < path.size()) {
      const double vx = path[i + 1].x - path[i].x, vy = path[i + 1].y - path[i].y;
      const double len = std::hypot(vx, vy);
      const double left = (1.0 - f) * len;
      if (left >= remaining && len > 0) {
        const double g = f + remaining / len;
        cx = path[i].x + g * vx;
        cy = path[i].y + g * vy;
        break;
      }
      remaining -= left;
      ++i;
      f = 0.0;
    }
  }
  const double err = wrapAngle(std::atan2(cy - robot.y, cx - robot.x) - robot.theta);
  UnicycleCommand cmd;
  cmd.omega = std::clamp(lim.heading_gain * err, -lim.omega_max, lim.omega_max);
  // Full speed when facing the carrot, v_min when it is beside or behind (turn on the spot is not allowed).
  const double facing = std::max(0.0, std::cos(err));
  cmd.v = lim.v_min + (lim.v_max - lim.v_min) * facing * facing;
  return cmd;
}

Pose2D integrateUnicycle(const Pose2D& p, const UnicycleCommand& cmd, double dt) {
  if (std::abs(cmd.omega) < 1e-9)
    return Pose2D{p.x + cmd.v * dt * std::cos(p.theta), p.y + cmd.v * dt * std::sin(p.theta), p.theta};
  const double th2 = p.theta + cmd.omega * dt;
  const double r = cmd.v / cmd.omega;
  return Pose2D{p.x + r * (std::sin(th2) - std::sin(p.theta)), p.y - r * (std::cos(th2) - std::cos(p.theta)),
                wrapAngle(th2)};
}

}  // namespace followahead::sim
