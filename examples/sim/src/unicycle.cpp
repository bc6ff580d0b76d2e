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
  need(lookahead_time > 0, "lookahead_time");
  need(heading_gain > 0, "heading_gain");
}

UnicycleCommand trackPath(const Pose2D& robot, std::span<const Pose2D> path, double elapsed, double step_time,
                          const UnicycleLimits& lim) {
  if (path.empty()) return {};
  const Pose2D& goal = path.back();
  if (std::hypot(goal.x - robot.x, goal.y - robot.y) < lim.goal_tolerance) return {};
  // Reference: the path at time elapsed + lookahead_time (path[k] at k * step_time), clamped to the goal.
  const double k = std::max(0.0, (elapsed + lim.lookahead_time) / step_time);
  double rx = goal.x, ry = goal.y;
  if (k < static_cast<double>(path.size() - 1)) {
    const auto i = static_cast<std::size_t>(std::floor(k));
    const double f = k - static_cast<double>(i);
    rx = path[i].x + f * (path[i + 1].x - path[i].x);
    ry = path[i].y + f * (path[i + 1].y - path[i].y);
  }
  const double err = wrapAngle(std::atan2(ry - robot.y, rx - robot.x) - robot.theta);
  UnicycleCommand cmd;
  cmd.omega = std::clamp(lim.heading_gain * err, -lim.omega_max, lim.omega_max);
  const double wanted = std::hypot(rx - robot.x, ry - robot.y) / lim.lookahead_time;
  const double facing = std::max(0.0, std::cos(err));
  cmd.v = std::clamp(lim.v_min + (wanted - lim.v_min) * facing, lim.v_min, lim.v_max);
  return cmd;
}

UnicycleCommand turnTowards(const Pose2D& robot, double x, double y, const UnicycleLimits& lim) {
  const double err = wrapAngle(std::atan2(y - robot.y, x - robot.x) - robot.theta);
  return UnicycleCommand{0.0, std::clamp(lim.heading_gain * err, -lim.omega_max, lim.omega_max)};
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
