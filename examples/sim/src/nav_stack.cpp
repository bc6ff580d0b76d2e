#include "followahead/sim/nav_stack.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>
#include <stdexcept>
#include <string>

namespace followahead::sim {

void NavStackConfig::validate() const {
  auto need = [](bool ok, const char* field) {
    if (!ok) throw std::invalid_argument(std::string("NavStackConfig.") + field + " is out of range");
  };
  need(std::isfinite(inflation) && inflation >= 0, "inflation");
  need(std::isfinite(inflated_cost) && inflated_cost >= 0, "inflated_cost");
  need(std::isfinite(cost_range) && cost_range > 0, "cost_range");
  need(std::isfinite(cost_weight) && cost_weight >= 0, "cost_weight");
  need(std::isfinite(resolution) && resolution >= 0.01, "resolution");
  need(std::isfinite(goal_search) && goal_search >= 0, "goal_search");
  need(max_expansions > 0, "max_expansions");
  need(std::isfinite(max_speed) && max_speed > 0, "max_speed");
  need(std::isfinite(max_turn_rate) && max_turn_rate > 0, "max_turn_rate");
  need(std::isfinite(accel) && accel > 0, "accel");
  need(std::isfinite(turn_accel) && turn_accel > 0, "turn_accel");
  need(std::isfinite(lookahead_time) && lookahead_time > 0, "lookahead_time");
  need(std::isfinite(min_lookahead) && min_lookahead > 0, "min_lookahead");
  need(std::isfinite(max_lookahead) && max_lookahead >= min_lookahead, "max_lookahead");
  need(std::isfinite(regulated_min_radius) && regulated_min_radius >= 0, "regulated_min_radius");
  need(std::isfinite(approach_distance) && approach_distance >= 0, "approach_distance");
  need(std::isfinite(approach_min_speed) && approach_min_speed > 0, "approach_min_speed");
  need(std::isfinite(xy_goal_tolerance) && xy_goal_tolerance > 0, "xy_goal_tolerance");
  need(std::isfinite(yaw_goal_tolerance) && yaw_goal_tolerance > 0, "yaw_goal_tolerance");
  need(std::isfinite(rotate_to_heading) && rotate_to_heading > 0, "rotate_to_heading");
  need(std::isfinite(rotate_speed) && rotate_speed > 0, "rotate_speed");
  need(std::isfinite(replan_period) && replan_period > 0, "replan_period");
}

NavCostmap::NavCostmap(const World& world, double robot_radius, const NavStackConfig& config)
    : config_(config), world_(&world), robot_radius_(robot_radius) {
  config_.validate();
  const WorldBounds b = world.bounds();
  if (!(std::isfinite(b.min_x) && std::isfinite(b.min_y) && std::isfinite(b.max_x) &&
        std::isfinite(b.max_y))) {
    return;  // obstacle-free: no grid, straight paths
  }
  const double res = config_.resolution;
  min_x_ = b.min_x;
  min_y_ = b.min_y;
  width_ = std::max(1, static_cast<int>(std::ceil((b.max_x - b.min_x) / res)));
  height_ = std::max(1, static_cast<int>(std::ceil((b.max_y - b.min_y) / res)));
  cost_.assign(static_cast<std::size_t>(width_) * static_cast<std::size_t>(height_), -1.0f);
  standable_.assign(cost_.size(), 0);

  const double lethal = robot_radius + config_.inflation;
  const double limit = lethal + config_.cost_range;
  for (int cy = 0; cy < height_; ++cy) {
    for (int cx = 0; cx < width_; ++cx) {
      const Eigen::Vector2d c = centre(cx, cy);
      const double d = world.exactClearance(c.x(), c.y(), limit);
      const std::size_t i =
          static_cast<std::size_t>(cy) * static_cast<std::size_t>(width_) + static_cast<std::size_t>(cx);
      if (!(d > 0.0) || d < robot_radius) {
        continue;  // contact: impassable
      }
      if (d < lethal) {
        cost_[i] = static_cast<float>(1.0 + config_.inflated_cost);
        continue;
      }
      cost_[i] = static_cast<float>(1.0 + config_.cost_weight *
                                              std::max(0.0, 1.0 - (d - lethal) / config_.cost_range));
      standable_[i] = 1;
    }
  }
}

bool NavCostmap::standable(int cx, int cy) const {
  return inside(cx, cy) && standable_[static_cast<std::size_t>(cy) * static_cast<std::size_t>(width_) +
                                      static_cast<std::size_t>(cx)];
}

bool NavCostmap::footprintClear(double x, double y) const {
  const double need = robot_radius_ + 0.02;
  return world_->exactClearance(x, y, need) >= need;
}

Eigen::Vector2i NavCostmap::cellOf(double x, double y) const {
  return {static_cast<int>(std::floor((x - min_x_) / config_.resolution)),
          static_cast<int>(std::floor((y - min_y_) / config_.resolution))};
}

Eigen::Vector2d NavCostmap::centre(int cx, int cy) const {
  return {min_x_ + (cx + 0.5) * config_.resolution, min_y_ + (cy + 0.5) * config_.resolution};
}

std::vector<Eigen::Vector2d> NavCostmap::plan(const Eigen::Vector2d& from, const Eigen::Vector2d& goal,
                                              const PersonObstacle* person) const {
  if (!from.allFinite() || !goal.allFinite()) return {};
  const double touch = person ? robot_radius_ + person->radius : 0.0, keep = touch + config_.inflation;
  if (!bounded()) {
    if (!person) return {from, goal};
    // Free space: the goal pushed out of the person's inflation, and a waypoint beside them, on the side the
    // straight line passes, where it would come closer than that.
    Eigen::Vector2d to = goal;
    const Eigen::Vector2d off = to - person->at;
    if (off.norm() < keep)
      to = person->at + keep * (off.norm() > 1e-9 ? off.normalized() : Eigen::Vector2d(1, 0));
    const Eigen::Vector2d d = to - from;
    const double f =
        d.squaredNorm() > 1e-12 ? std::clamp((person->at - from).dot(d) / d.squaredNorm(), 0.0, 1.0) : 0.0;
    const Eigen::Vector2d near = from + f * d;
    if ((near - person->at).norm() >= keep || f <= 0.0 || f >= 1.0) return {from, to};
    Eigen::Vector2d side = near - person->at;
    if (side.norm() < 1e-9) side = Eigen::Vector2d(-d.y(), d.x());
    return {from, person->at + 1.2 * keep * side.normalized(), to};
  }
  const auto clear_of_person = [&](int cx, int cy, double need) {
    return !person || (centre(cx, cy) - person->at).norm() >= need;
  };
  const Eigen::Vector2i s = cellOf(from.x(), from.y());
  Eigen::Vector2i g = cellOf(goal.x(), goal.y());
  if (!inside(s.x(), s.y())) return {};
  Eigen::Vector2d target = goal;
  if (!standable(g.x(), g.y()) || !clear_of_person(g.x(), g.y(), keep)) {
    // The nearest standable cell within goal_search, as a global planner's goal tolerance does.
    const int reach = static_cast<int>(std::ceil(config_.goal_search / config_.resolution));
    double best = std::numeric_limits<double>::infinity();
    Eigen::Vector2i pick(-1, -1);
    for (int dy = -reach; dy <= reach; ++dy) {
      for (int dx = -reach; dx <= reach; ++dx) {
        const int cx = g.x() + dx, cy = g.y() + dy;
        if (!standable(cx, cy) || !clear_of_person(cx, cy, keep)) continue;
        const double d = (centre(cx, cy) - goal).norm();
        if (d <= config_.goal_search && d < best) {
          best = d;
          pick = {cx, cy};
        }
      }
    }
    if (pick.x() < 0) return {};
    g = pick;
    target = centre(g.x(), g.y());
  }
  const auto index = [this](int cx, int cy) {
    return static_cast<std::size_t>(cy) * static_cast<std::size_t>(width_) + static_cast<std::size_t>(cx);
  };
  const std::size_t n = cost_.size();
  std::vector<float> dist(n, std::numeric_limits<float>::infinity());
  std::vector<std::int32_t> parent(n, -1);
  using Entry = std::pair<float, std::int32_t>;  // f = g + h, cell
  std::priority_queue<Entry, std::vector<Entry>, std::greater<>> open;
  const std::size_t si = index(s.x(), s.y()), gi = index(g.x(), g.y());
  const auto h = [&](int cx, int cy) { return static_cast<float>((centre(cx, cy) - target).norm()); };
  dist[si] = 0.0f;
  open.push({h(s.x(), s.y()), static_cast<std::int32_t>(si)});
  const double res = config_.resolution;
  static constexpr int kDx[8] = {1, -1, 0, 0, 1, 1, -1, -1};
  static constexpr int kDy[8] = {0, 0, 1, -1, 1, -1, 1, -1};
  int expansions = 0;
  bool found = false;
  while (!open.empty()) {
    const auto [f, ci] = open.top();
    open.pop();
    const auto c = static_cast<std::size_t>(ci);
    const int cx = static_cast<int>(c % static_cast<std::size_t>(width_)),
              cy = static_cast<int>(c / static_cast<std::size_t>(width_));
    if (f > dist[c] + h(cx, cy) + 1e-4f) continue;  // stale entry
    if (c == gi) {
      found = true;
      break;
    }
    if (++expansions > config_.max_expansions) break;
    // The start cell is always left, even when the robot stands inside the inflation or on a contact cell's
    // centre: its own body is out of contact (the simulator never lets it touch).
    const float own = c == si ? std::max(1.0f, cost_[c]) : cost_[c];
    for (int k = 0; k < 8; ++k) {
      const int nx = cx + kDx[k], ny = cy + kDy[k];
      if (!inside(nx, ny)) continue;
      const std::size_t ni = index(nx, ny);
      if (cost_[ni] < 0.0f) continue;
      float cost = cost_[ni];
      if (person && ni != si) {
        const double to_person = (centre(nx, ny) - person->at).norm();
        if (to_person < touch) continue;
        if (to_person < keep) cost += static_cast<float>(config_.inflated_cost);
      }
      if (k >= 4 && (cost_[index(cx + kDx[k], cy)] < 0.0f || cost_[index(cx, cy + kDy[k])] < 0.0f))
        continue;  // no corner cutting
      const float step = static_cast<float>(k < 4 ? res : res * std::sqrt(2.0));
      const float nd = dist[c] + step * 0.5f * (own + cost);
      if (nd < dist[ni]) {
        dist[ni] = nd;
        parent[ni] = ci;
        open.push({nd + h(nx, ny), static_cast<std::int32_t>(ni)});
      }
    }
  }
  if (!found) return {};
  std::vector<Eigen::Vector2d> path;
  for (std::int32_t c = static_cast<std::int32_t>(gi); c >= 0; c = parent[static_cast<std::size_t>(c)]) {
    const auto u = static_cast<std::size_t>(c);
    path.push_back(centre(static_cast<int>(u % static_cast<std::size_t>(width_)),
                          static_cast<int>(u / static_cast<std::size_t>(width_))));
  }
  std::reverse(path.begin(), path.end());
  path.front() = from;
  if (path.size() == 1)
    path.push_back(target);
  else
    path.back() = target;
  return path;
}

NavStack::NavStack(std::shared_ptr<const NavCostmap> costmap) : costmap_(std::move(costmap)) {
  if (!costmap_) throw std::invalid_argument("NavStack: no costmap");
}

bool NavStack::setGoal(const Pose2D& robot, const Pose2D& goal) {
  requested_ = goal;
  since_plan_ = 0.0;
  path_ = costmap_->plan({robot.x, robot.y}, {goal.x, goal.y}, person_ ? &*person_ : nullptr);
  progress_ = 0;
  at_goal_ = false;
  active_ = !path_.empty();
  goal_ = goal;
  if (active_) {
    goal_.x = path_.back().x();
    goal_.y = path_.back().y();
  }
  return active_;
}

void NavStack::seePerson(const PersonObstacle& person) {
  if (costmap_->config().sees_person) person_ = person;
}

void NavStack::seeOthers(const std::vector<PersonObstacle>& others) {
  if (costmap_->config().sees_person) others_ = others;
}

void NavStack::cancel() {
  active_ = false;
  path_.clear();
}

UnicycleCommand NavStack::command(const Pose2D& robot, const UnicycleCommand& current, double dt) {
  const NavStackConfig& cfg = costmap_->config();
  double v_des = 0.0, w_des = 0.0;
  since_plan_ += dt;
  if (active_ && !at_goal_ && person_ && since_plan_ >= cfg.replan_period - 1e-9) {
    // Replanned round where the person is now; where no path is left the old one stands (the check below
    // still stops short of the person).
    const Pose2D goal = requested_;
    std::vector<Eigen::Vector2d> path = costmap_->plan({robot.x, robot.y}, {goal.x, goal.y}, &*person_);
    since_plan_ = 0.0;
    if (!path.empty()) {
      path_ = std::move(path);
      progress_ = 0;
      goal_.x = path_.back().x();
      goal_.y = path_.back().y();
    }
  }
  if (active_) {
    const Eigen::Vector2d r(robot.x, robot.y);
    // Progress: the robot's projection onto the nearest of the next few segments (never backwards).
    double best = std::numeric_limits<double>::infinity();
    std::size_t seg = progress_;
    double along = 0.0;  // fraction of segment `seg` at the projection
    for (std::size_t i = progress_; i + 1 < path_.size() && i <= progress_ + 8; ++i) {
      const Eigen::Vector2d d = path_[i + 1] - path_[i];
      const double len2 = d.squaredNorm();
      const double f = len2 > 0 ? std::clamp((r - path_[i]).dot(d) / len2, 0.0, 1.0) : 0.0;
      const double dist = (path_[i] + f * d - r).norm();
      if (dist < best - 1e-12) {
        best = dist;
        seg = i;
        along = f;
      }
    }
    progress_ = seg;
    const Eigen::Vector2d foot = path_.size() > 1 && seg + 1 < path_.size()
                                     ? Eigen::Vector2d(path_[seg] + along * (path_[seg + 1] - path_[seg]))
                                     : path_.back();
    double remaining = (foot - r).norm();
    if (seg + 1 < path_.size()) {
      remaining += (1.0 - along) * (path_[seg + 1] - path_[seg]).norm();
      for (std::size_t i = seg + 2; i < path_.size(); ++i) remaining += (path_[i] - path_[i - 1]).norm();
    }
    const double to_goal = (path_.back() - r).norm();
    if (at_goal_ || to_goal < cfg.xy_goal_tolerance) {
      at_goal_ = true;
      const double e = wrapAngle(goal_.theta - robot.theta);
      if (std::abs(e) > cfg.yaw_goal_tolerance) w_des = std::copysign(cfg.rotate_speed, e);
    } else {
      // Lookahead point: the first point past the projection that is speed * lookahead_time from the robot
      // (the classic pure-pursuit circle), or the goal.
      const double lookahead =
          std::clamp(std::abs(current.v) * cfg.lookahead_time, cfg.min_lookahead, cfg.max_lookahead);
      Eigen::Vector2d look = path_.back();
      Eigen::Vector2d a = foot;
      for (std::size_t i = seg + 1; i < path_.size(); ++i) {
        const Eigen::Vector2d b = path_[i];
        if ((b - r).norm() >= lookahead) {
          // Where the segment a -> b leaves the circle of radius `lookahead` round the robot.
          const Eigen::Vector2d d = b - a;
          const double qa = d.squaredNorm(), qb = 2.0 * d.dot(a - r),
                       qc = (a - r).squaredNorm() - lookahead * lookahead;
          const double disc = std::max(0.0, qb * qb - 4.0 * qa * qc);
          const double f = qa > 0 ? std::clamp((-qb + std::sqrt(disc)) / (2.0 * qa), 0.0, 1.0) : 1.0;
          look = a + f * d;
          break;
        }
        a = b;
      }
      const Eigen::Vector2d d = look - r;
      const double alpha = wrapAngle(std::atan2(d.y(), d.x()) - robot.theta);
      if (std::abs(alpha) > cfg.rotate_to_heading) {
        w_des = std::copysign(cfg.rotate_speed, alpha);
      } else {
        const double ld = std::max(1e-3, d.norm());
        const double kappa = 2.0 * std::sin(alpha) / ld;
        v_des = cfg.max_speed;
        // Regulated: slower on tight curves and when approaching the goal (braking distance included).
        if (std::abs(kappa) > 1e-9 && 1.0 / std::abs(kappa) < cfg.regulated_min_radius)
          v_des *= (1.0 / std::abs(kappa)) / cfg.regulated_min_radius;
        if (remaining < cfg.approach_distance)
          v_des = std::max(cfg.approach_min_speed, v_des * remaining / cfg.approach_distance);
        v_des = std::min(v_des, std::sqrt(2.0 * cfg.accel * std::max(0.0, remaining)));
        w_des = v_des * kappa;
      }
    }
  }
  UnicycleCommand out;
  out.v = current.v + std::clamp(v_des - current.v, -cfg.accel * dt, cfg.accel * dt);
  out.omega = current.omega + std::clamp(w_des - current.omega, -cfg.turn_accel * dt, cfg.turn_accel * dt);
  out.v = std::clamp(out.v, 0.0, cfg.max_speed);
  out.omega = std::clamp(out.omega, -cfg.max_turn_rate, cfg.max_turn_rate);
  // Collision check: project the command ahead; where the footprint would touch, do not drive on (turning is
  // still allowed, so that the robot can face its path again). What the robot already touches does not stop
  // it (it may drive off it), each obstacle on its own: a person who walks into the robot must not switch
  // off the check against the walls (it did until stop 31, and the robot then drove into a pillar).
  const auto off = [&](double x, double y, const PersonObstacle& p) {
    return (Eigen::Vector2d(x, y) - p.at).norm() >= costmap_->robotRadius() + p.radius + 0.02;
  };
  const bool map_now = costmap_->footprintClear(robot.x, robot.y);
  const bool person_now = person_ && off(robot.x, robot.y, *person_);
  const auto clear = [&](double x, double y) {
    if ((map_now && !costmap_->footprintClear(x, y)) || (person_now && !off(x, y, *person_))) return false;
    for (const PersonObstacle& o : others_)
      if (off(robot.x, robot.y, o) && !off(x, y, o)) return false;
    return true;
  };
  if (out.v > 0.0) {
    Pose2D p = robot;
    for (double t = 0.0; t < cfg.collision_time - 1e-9; t += 0.1) {
      p = integrateUnicycle(p, out, 0.1);
      if (!clear(p.x, p.y)) {
        out.v = std::max(0.0, current.v - cfg.accel * dt);
        if (t < 0.3) out.v = 0.0;
        break;
      }
    }
  }
  return out;
}

}  // namespace followahead::sim
