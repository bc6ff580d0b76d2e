#include "lead.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <random>

#include "followahead/reward.hpp"

namespace followahead::detail {
namespace {

constexpr double kNetGamma = 0.99;  // the discount the bundled Q-nets are trained with (fa-train's default)
constexpr int kRolloutWalks = 4;
constexpr int kRolloutSteps = 6;
constexpr double kSubstep = 0.05;  // s, the drive model's integration step
constexpr double kFar = 30.0;      // m: the cost-to-go of a robot no path joins to the person
constexpr double kTurnFree = 0.5;  // m: goals closer than this keep the robot's heading
// The person's body in the paths: the room left between the robot's footprint and it (more than a cell of
// the local field, whose start cell needs passable neighbours), and the smallest body worth planning round.
constexpr double kDiscStartGap = 0.25;  // m
constexpr double kMinDisc = 0.05;       // m
// A step on someone else is worth this much less than the floor: less than any step in sight or out of it
// at the default occlusion_penalty 0, so the search waits or goes round rather than through them.
constexpr double kBodyPenalty = 1.0;

// The formation tail counts where the space round the person is open: nothing (no obstacle, no one else)
// within the lead and this much more.
constexpr double kOpenBeyondLead = 1.0;  // m

constexpr std::size_t kMaxCandidates = 127;  // a node's action index is an int8_t
constexpr double kCarrotDepth = 2.0;         // steps ahead: the goal a pacing candidate hands over
constexpr double kNoPace = std::numeric_limits<double>::quiet_NaN();

Pose2D toPose(const TimedPose& p) { return {p.x, p.y, p.theta}; }

// Seconds a robot at `speed` needs to reach a point `offset` away that moves at `velocity` (in straight
// lines): the positive root of (speed^2 - |velocity|^2) t^2 - 2 (offset . velocity) t - |offset|^2 = 0, that
// is |offset + velocity t| = speed t. In the first term the point's speed is at most 0.8 of the robot's, so
// that a walker as fast as the robot gives a finite time that still grows with how far behind the robot is.
double interceptTime(const Eigen::Vector2d& offset, const Eigen::Vector2d& velocity, double speed) {
  const double vp = std::min(velocity.norm(), 0.8 * speed);
  const double a = speed * speed - vp * vp;
  const double b = offset.dot(velocity);
  return (b + std::sqrt(std::max(0.0, b * b + a * offset.squaredNorm()))) / a;
}

class Lead {
 public:
  Lead(const World& world, const SearchConfig& config, const std::vector<Hypothesis>& person,
       const std::vector<PersonDisc>& bodies, const QNet* qnet, QNet::Workspace& ws, LeadScratch& scratch,
       PlanResult& out)
      : world_(world),
        c_(config),
        person_(person),
        bodies_(bodies),
        qnet_(qnet),
        ws_(ws),
        s_(scratch),
        out_(out),
        tree_(out.tree),
        depth_(config.max_depth),
        radius_(config.robot_radius + config.safety_margin),
        rng_(config.seed) {}

  void run() {
    robot_ = tree_[0].robot;
    bounded_ = !world_.obstacleFree();
    if (c_.person_radius > 0.0) {
      // The person's body as the robot's costmap sees it, shrunk so that the robot (and the cell it starts
      // in) is outside it: a robot already touching the person plans over the map alone.
      const Pose2D p = humanAt(0);
      person_at_ = {p.x, p.y};
      const double gap = std::hypot(robot_.x - p.x, robot_.y - p.y) - c_.robot_radius - kDiscStartGap;
      disc_radius_ = std::min(c_.person_radius, gap);
      if (disc_radius_ < kMinDisc) disc_radius_ = 0.0;
    }
    makeCandidates();
    const std::size_t n = s_.goals.size(), K = static_cast<std::size_t>(depth_);
    s_.valid.assign(n, 0);
    s_.poses.resize(n * K);
    s_.rewards.resize(n * K);
    s_.values.resize(n * K);
    s_.seen.resize(n * K);
    double best = -std::numeric_limits<double>::infinity();
    std::size_t best_index = 0, valid_count = 0;
    bool best_seen = false;
    for (std::size_t i = 0; i < n; ++i) {
      const bool pacing = !std::isnan(s_.pace[i].x());
      if (pacing ? !keepPace(s_.pace[i], s_.goals[i]) : !pathTo(s_.goals[i])) {
        ++out_.stats.collisions;
        continue;
      }
      s_.valid[i] = 1;
      ++valid_count;
      ++out_.stats.expansions;
      if (!pacing) drive(s_.goals[i].theta);
      // Where the others will be does not hang on the way the person goes: checked once per candidate. The
      // goal counts too: the robot may not reach it within the horizon, but its navigation stack will go on
      // to it, so a goal on someone (where they will be by then) is a step on them.
      s_.on_someone.assign(K + 1, 0);
      if (!bodies_.empty()) {
        for (std::size_t k = 1; k <= K; ++k) {
          const double at = static_cast<double>(k) * c_.time_step;
          s_.on_someone[k] =
              touchesSomeone(s_.robot_at[k], at) || (k == K && touchesSomeone(s_.goals[i], at));
        }
      }
      // Every way the person may go, weighted; the tree shows the likeliest (hypothesis 0).
      double value = 0.0;
      bool ever_seen = false;
      for (std::size_t h = 0; h < person_.size(); ++h) {
        const double w = person_[h].weight;
        double discount = 1.0, sum = 0.0;
        for (std::size_t k = 1; k <= K; ++k) {
          discount *= c_.discount;
          const Pose2D person = humanAt(static_cast<int>(k), h);
          const Pose2D& r = s_.robot_at[k];
          const double at = static_cast<double>(k) * c_.time_step;
          const bool seen = world_.lineOfSight(r, person, c_.sight) &&
                            (bodies_.empty() || !bodiesBlock(bodies_, at, r, person, c_.sight));
          const double reward = s_.on_someone[k] ? c_.reward_floor - kBodyPenalty
                                : seen           ? expectedReward(r, person, k)
                                                 : c_.reward_floor - c_.occlusion_penalty;
          sum += discount * reward;
          if (k == K) sum += discount * tail(r, person, h);
          const std::size_t j = i * K + (k - 1);
          if (h == 0) {
            s_.poses[j] = r;
            s_.rewards[j] = 0.0;
            s_.values[j] = 0.0;
            s_.seen[j] = seen;
            ever_seen |= seen;
            out_.stats.occlusions += !seen;
          }
          s_.rewards[j] += w * reward;
          s_.values[j] += w * sum;
        }
        value += w * sum;
      }
      // Ties go to the earlier candidate (waiting first, then the nearest times): the calmer answer.
      if (value > best + 1e-9) {
        best = value;
        best_index = i;
        best_seen = ever_seen;
      }
    }
    writeTree(valid_count);
    finish(best_index, best, best_seen);
  }

  // The tree level by level, so that siblings are contiguous: the root's children are every candidate's first
  // step (a candidate without a path is a Collision child at its goal), and each step's one child is the same
  // candidate's next step.
  void writeTree(std::size_t valid_count) {
    const std::size_t n = s_.goals.size(), K = static_cast<std::size_t>(depth_);
    tree_.reserve(1 + n + (K - 1) * valid_count);
    Node& root = tree_[0];
    root.first_child = 1;
    root.child_count = static_cast<std::uint8_t>(n);
    root.expanded = true;
    root.visits = static_cast<std::uint32_t>(valid_count + 1);
    root_value_sum_ = 0.0;
    level_start_.assign(K + 1, 0);
    rank_.assign(n, 0);
    std::size_t rank = 0;
    for (std::size_t i = 0; i < n; ++i) rank_[i] = s_.valid[i] ? rank++ : 0;
    for (std::size_t k = 1; k <= K; ++k) {
      level_start_[k] = tree_.size();
      const std::size_t next_start = tree_.size() + (k == 1 ? n : valid_count);
      for (std::size_t i = 0; i < n; ++i) {
        if (k > 1 && !s_.valid[i]) continue;
        Node node;
        node.depth = static_cast<std::uint8_t>(k);
        node.action = static_cast<std::int8_t>(i);
        node.human = humanAt(static_cast<int>(k));
        node.parent = k == 1 ? 0 : static_cast<std::int32_t>(level_start_[k - 1] + (k == 2 ? i : rank_[i]));
        if (!s_.valid[i]) {
          node.robot = s_.goals[i];
          node.status = NodeStatus::Collision;
        } else {
          const std::size_t j = i * K + (k - 1);
          node.robot = s_.poses[j];
          node.status = s_.seen[j] ? NodeStatus::Ok : NodeStatus::Occluded;
          node.own_value = s_.rewards[j];
          node.value = s_.values[j];
          node.visits = 1;
          if (k < K) {
            node.expanded = true;
            node.first_child = static_cast<std::int32_t>(next_start + rank_[i]);
            node.child_count = 1;
          }
          if (k == 1) root_value_sum_ += s_.values[i * K + K - 1];
        }
        tree_.add(node);
      }
    }
    tree_[0].value = root_value_sum_;
  }

 private:
  // Whether the robot at `r`, with its safety margin, overlaps someone else, `at` seconds from now.
  bool touchesSomeone(const Pose2D& r, double at) const {
    return someoneWithin(r, at, radius_);  // with the safety margin: their way may bend
  }

  // Whether someone else's body, moved along their velocity for `at` seconds, comes within `gap` of `p`.
  bool someoneWithin(const Pose2D& p, double at, double gap) const {
    for (const PersonDisc& b : bodies_) {
      const double reach = gap + b.radius;
      const double dx = p.x - (b.x + at * b.vx), dy = p.y - (b.y + at * b.vy);
      if (dx * dx + dy * dy < reach * reach) return true;
    }
    return false;
  }

  Pose2D humanAt(int k, std::size_t h = 0) const {
    const std::vector<TimedPose>& p = person_[h].poses;
    return toPose(p[std::min(static_cast<std::size_t>(k), p.size() - 1)]);
  }

  // Eq. 1 as this search values it: clipped at reward_floor rather than at eq. 1's -1, so that a robot behind
  // or beside the person still sees which way is nearer the front.
  double planReward(const Pose2D& robot, const Pose2D& person) const {
    const RewardTerms t = followAheadRewardTerms(robot, person);
    return std::max(t.r_distance + t.r_angle, c_.reward_floor);
  }

  // That reward averaged over where the person may be at depth k: five sigma points of a round Gaussian whose
  // spread grows with the lead time, as the prediction's error does. Eq. 1 is flat inside [1, 2] m and falls
  // at the band's edges, so a plan for the predicted point alone sits at an edge as readily as in the middle,
  // and the person's true pose then falls out of the band.
  double expectedReward(const Pose2D& robot, const Pose2D& person, std::size_t k) const {
    const double sigma = c_.person_spread + c_.person_spread_rate * static_cast<double>(k) * c_.time_step;
    if (sigma <= 0.0) return planReward(robot, person);
    const double o = std::sqrt(3.0) * sigma, cx = std::cos(person.theta), cy = std::sin(person.theta);
    double sum = planReward(robot, person) / 3.0;
    for (const auto& [a, l] : {std::pair{1.0, 0.0}, {-1.0, 0.0}, {0.0, 1.0}, {0.0, -1.0}}) {
      sum += planReward(robot,
                        {person.x + o * (a * cx - l * cy), person.y + o * (a * cy + l * cx), person.theta}) /
             6.0;
    }
    return sum;
  }

  // The goals worth trying: where the robot is (wait), the formation in front of the person's predicted poses
  // (nearer and farther, left and right), the formation further along the person's predicted path, and a ring
  // round the person a second ahead (for sight lines when the formation is blocked).
  void makeCandidates() {
    s_.goals.clear();
    s_.pace.clear();
    const Pose2D now = humanAt(0);
    s_.goals.push_back({robot_.x, robot_.y, now.theta});
    s_.pace.emplace_back(kNoPace, kNoPace);
    const double lead = c_.lead_distance;
    for (std::size_t h = 0; h < person_.size(); ++h) {
      // The likeliest way gets the full set; the others the formation itself, every other depth.
      const bool main = h == 0;
      for (int k = main ? 1 : 2; k <= depth_; k += main ? 1 : 2) {
        const Pose2D p = humanAt(k, h);
        const double cx = std::cos(p.theta), cy = std::sin(p.theta);
        for (double d : {lead, lead - 0.5, lead + 0.5}) {
          for (double l : {0.0, -0.3, 0.3, -0.6, 0.6}) {
            if (!main && (d != lead || std::abs(l) > 0.35)) continue;
            add({p.x + d * cx - l * cy, p.y + d * cy + l * cx, p.theta});
          }
        }
      }
      // Ahead along the predicted path: where the person will be lead / speed seconds after each depth.
      const Pose2D p0 = humanAt(0, h), p1 = humanAt(1, h);
      const double speed = std::hypot(p1.x - p0.x, p1.y - p0.y) / c_.time_step;
      if (speed > 0.2) {
        const int ahead = static_cast<int>(std::lround(lead / speed / c_.time_step));
        for (int k = main ? 1 : 2; k <= depth_; k += main ? 1 : 2) {
          const Pose2D f = humanAt(k + ahead, h);
          const double cx = std::cos(f.theta), cy = std::sin(f.theta);
          for (double l : {0.0, -0.3, 0.3}) add({f.x - l * cy, f.y + l * cx, f.theta});
        }
      }
    }
    const Pose2D q = humanAt(std::min(depth_, static_cast<int>(std::lround(1.0 / c_.time_step))));
    for (int i = 0; i < 12; ++i) {
      const double a = q.theta + i * std::numbers::pi / 6.0;
      add({q.x + lead * std::cos(a), q.y + lead * std::sin(a), q.theta});
    }
    // Behind the person, where walls may keep the robot from the front (a corridor the person fills): the
    // likeliest way's poses lead_distance back, and keeping pace with that point. In free space the robot
    // can always go round, and following there only trades the front for the back.
    if (c_.follow_behind && bounded_) {
      for (int k = 1; k <= depth_; ++k) add(formation(k, -lead, 0.0));
      if (s_.goals.size() < kMaxCandidates) {
        s_.goals.push_back(formation(kCarrotDepth, -lead, 0.0));
        s_.pace.emplace_back(-lead, 0.0);
      }
    }
    // Keeping pace with the formation of the likeliest way (the goal handed over is its point a carrot's
    // time ahead, re-planned every step as the bridge does), where a goal driven to once would overshoot
    // and wait.
    if (!c_.keep_pace) return;
    for (double d : {lead, lead - 0.3, lead + 0.3}) {
      for (double l : {0.0, -0.3, 0.3}) {
        if (s_.goals.size() >= kMaxCandidates) return;
        s_.goals.push_back(formation(kCarrotDepth, d, l));
        s_.pace.emplace_back(d, l);
      }
    }
  }

  Pose2D formation(double depth, double ahead, double left) const {
    const std::vector<TimedPose>& p = person_[0].poses;
    const double k = std::clamp(depth, 0.0, static_cast<double>(p.size() - 1));
    const std::size_t a = static_cast<std::size_t>(k), b = std::min(a + 1, p.size() - 1);
    const double f = k - static_cast<double>(a);
    const double x = p[a].x + f * (p[b].x - p[a].x), y = p[a].y + f * (p[b].y - p[a].y);
    const double th = p[a].theta + f * wrapAngle(p[b].theta - p[a].theta);
    const double c = std::cos(th), s = std::sin(th);
    return {x + ahead * c - left * s, y + ahead * s + left * c, th};
  }

  // The robot's poses per depth into s_.robot_at while it keeps pace with the formation point (ahead, left):
  // every substep it heads for where that point is now, turning on the spot while it is more than 45 deg off,
  // at up to max_speed with `acceleration`, braking so as to stop on it. False when a step's straight line
  // breaks the margin or the point, or the goal handed over, is not standable (then the goals driven to once
  // cover it). The goal is checked on its own as well: with max_depth 1 the horizon ends before it.
  bool keepPace(const Eigen::Vector2d& offset, const Pose2D& goal) {
    if (bounded_ && world_.exactClearance(goal.x, goal.y, radius_) < radius_) return false;
    // Through the person's body the stack would go round them, which this drive does not model: the goals
    // driven to once, with their paths round the person, cover it.
    if (!personClear({robot_.x, robot_.y}, {goal.x, goal.y})) return false;
    std::vector<Pose2D>& at = s_.robot_at;
    at.assign(static_cast<std::size_t>(depth_) + 1, robot_);
    Pose2D r = robot_;
    double v = 0.0, t = 0.0;
    for (int k = 1; k <= depth_; ++k) {
      const Pose2D target = formation(k, offset.x(), offset.y());
      if (bounded_ && world_.exactClearance(target.x, target.y, radius_) < radius_) return false;
      const Eigen::Vector2d from(r.x, r.y);
      const double until = k * c_.time_step;
      while (t < until - 1e-9) {
        const double h = std::min(kSubstep, until - t);
        t += h;
        const Pose2D p = formation(t / c_.time_step, offset.x(), offset.y());
        const double dx = p.x - r.x, dy = p.y - r.y, dist = std::hypot(dx, dy);
        if (dist < 0.05) {
          v = 0.0;
          r.theta = wrapAngle(r.theta + std::clamp(wrapAngle(p.theta - r.theta), -c_.max_turn_rate * h,
                                                   c_.max_turn_rate * h));
          continue;
        }
        const double e = wrapAngle(std::atan2(dy, dx) - r.theta);
        if (std::abs(e) > std::numbers::pi / 4) {
          v = 0.0;
          r.theta = wrapAngle(r.theta + std::copysign(std::min(std::abs(e), c_.max_turn_rate * h), e));
          continue;
        }
        r.theta = wrapAngle(r.theta + std::clamp(e, -c_.max_turn_rate * h, c_.max_turn_rate * h));
        v = std::min({c_.max_speed, v + c_.acceleration * h, std::sqrt(2.0 * c_.acceleration * dist)});
        const double step = std::min(dist, v * h);
        r.x += step * dx / dist;
        r.y += step * dy / dist;
      }
      if (!world_.segmentClear(from, {r.x, r.y}, radius_)) return false;
      at[static_cast<std::size_t>(k)] = r;
    }
    return true;
  }

  // Keeps a goal the robot can stand on with its margin (exact distance, only where the lower bound is
  // short).
  void add(const Pose2D& goal) {
    if (!(std::isfinite(goal.x) && std::isfinite(goal.y)) || s_.goals.size() >= kMaxCandidates) return;
    for (const Pose2D& g : s_.goals) {
      if (std::abs(g.x - goal.x) < 0.1 && std::abs(g.y - goal.y) < 0.1) return;  // one is enough
    }
    if (bounded_) {
      const double lower = world_.clearance(goal.x, goal.y);
      if (lower < radius_ && world_.exactClearance(goal.x, goal.y, radius_) < radius_) return;
    }
    s_.goals.push_back(goal);
    s_.pace.emplace_back(kNoPace, kNoPace);
  }

  // The path the navigation stack would drive to `goal` into s_.path: the straight line where it keeps the
  // margin, else the local field's shortest path. False when there is none.
  bool pathTo(const Pose2D& goal) {
    s_.path.clear();
    const Eigen::Vector2d a(robot_.x, robot_.y), b(goal.x, goal.y);
    if ((b - a).norm() < 1e-6 || (world_.segmentClear(a, b, radius_) && personClear(a, b))) {
      s_.path.push_back(a);
      s_.path.push_back(b);
      return true;
    }
    if (!bounded_ && disc_radius_ <= 0.0) return false;
    if (!field_ready_) {
      computeField();
      field_ready_ = true;
    }
    s_.field.path(goal.x, goal.y, s_.path);
    return s_.path.size() >= 2;
  }

  // The window both fields cover: the robot and the person's whole prediction, with room round them.
  WorldBounds window() const {
    WorldBounds w{robot_.x, robot_.y, robot_.x, robot_.y};
    for (const Hypothesis& h : person_) {
      for (const TimedPose& p : h.poses) {
        w.min_x = std::min(w.min_x, p.x), w.max_x = std::max(w.max_x, p.x);
        w.min_y = std::min(w.min_y, p.y), w.max_y = std::max(w.max_y, p.y);
      }
    }
    const double pad = c_.lead_distance + 1.5;
    w.min_x -= pad, w.min_y -= pad, w.max_x += pad, w.max_y += pad;
    return w;
  }

  LocalField::Config fieldConfig() const {
    LocalField::Config fc;
    fc.body_radius = c_.robot_radius;
    fc.margin = c_.safety_margin;
    return fc;
  }

  void computeField() {
    LocalField::Config fc = fieldConfig();
    fc.disc_centre = person_at_;
    fc.disc_radius = disc_radius_;
    fc.disc_margin_cost = c_.person_margin_cost;
    s_.field.compute(world_, {robot_.x, robot_.y}, window(), fc);
  }

  // Whether the straight line a -> b keeps the robot's footprint off the person's body (always, without
  // one).
  bool personClear(const Eigen::Vector2d& a, const Eigen::Vector2d& b) const {
    if (disc_radius_ <= 0.0) return true;
    const Eigen::Vector2d ab = b - a;
    const double ll = ab.squaredNorm();
    const double f = ll > 1e-12 ? std::clamp((person_at_ - a).dot(ab) / ll, 0.0, 1.0) : 0.0;
    const double reach = c_.robot_radius + disc_radius_;
    return (a + f * ab - person_at_).squaredNorm() >= reach * reach;
  }

  // The robot's poses at each depth while its navigation stack drives s_.path: it turns on the spot while the
  // path leads more than 45 deg off its heading, then drives at up to max_speed, accelerating and braking at
  // `acceleration` so as to stop at the goal, and there turns to the goal's heading.
  void drive(double goal_theta) {
    const std::vector<Eigen::Vector2d>& path = s_.path;
    std::vector<Pose2D>& at = s_.robot_at;
    at.assign(static_cast<std::size_t>(depth_) + 1, robot_);
    double total = 0.0;
    for (std::size_t i = 1; i < path.size(); ++i) total += (path[i] - path[i - 1]).norm();
    // Heading of the path's first 0.3 m.
    const auto pointAt = [&](double s, double& heading) {
      double acc = 0.0;
      for (std::size_t i = 1; i < path.size(); ++i) {
        const double seg = (path[i] - path[i - 1]).norm();
        if (seg > 1e-9) heading = std::atan2(path[i].y() - path[i - 1].y(), path[i].x() - path[i - 1].x());
        if (acc + seg >= s || i + 1 == path.size()) {
          const double f = seg > 1e-9 ? std::clamp((s - acc) / seg, 0.0, 1.0) : 1.0;
          return Eigen::Vector2d(path[i - 1] + f * (path[i] - path[i - 1]));
        }
        acc += seg;
      }
      return path.back();
    };
    double theta = robot_.theta;
    double start_heading = theta;
    if (total > 0.05) pointAt(std::min(total, 0.3), start_heading);
    const double off = std::abs(wrapAngle(start_heading - robot_.theta));
    double turn_left = total > 0.05 ? std::max(0.0, off - std::numbers::pi / 4) : 0.0;
    double v = off > std::numbers::pi / 4 ? 0.0 : c_.max_speed * std::cos(off);
    double s = 0.0, t = 0.0;
    for (int k = 1; k <= depth_; ++k) {
      const double until = k * c_.time_step;
      while (t < until - 1e-9) {
        const double h = std::min(kSubstep, until - t);
        t += h;
        if (turn_left > 0.0) {
          turn_left -= c_.max_turn_rate * h;
          continue;
        }
        if (s < total) {
          const double brake = std::sqrt(2.0 * c_.acceleration * std::max(0.0, total - s));
          v = std::min({c_.max_speed, v + c_.acceleration * h, brake});
          s = std::min(total, s + v * h);
        }
      }
      double heading = start_heading;
      const Eigen::Vector2d p = total > 0.05 ? pointAt(s, heading) : path.back();
      if (s >= total - 1e-6) {
        // Arrived (or never left): turning to the goal's heading at max_turn_rate since arriving.
        const double e = wrapAngle(goal_theta - theta);
        theta = wrapAngle(theta +
                          std::clamp(e, -c_.max_turn_rate * c_.time_step, c_.max_turn_rate * c_.time_step));
      } else {
        theta = turn_left > 0.0 ? robot_.theta : heading;
      }
      at[static_cast<std::size_t>(k)] = {p.x(), p.y(), theta};
    }
  }

  // Beyond the horizon: the robot still has to close the distance to the person round the obstacles (the
  // cost-to-go: the shortest path to the person at the horizon, less the lead and half a metre, at max_speed,
  // every step of it worth reward_floor), then the leaf value (near obstacles, leaf_near_obstacles of it:
  // the net was trained in free space). In the units of the horizon's discounted
  // rewards. With formation_tail, where the space round the person is open, the steps are instead those to
  // reach the formation point lead ahead of the walking person, less half a metre: a robot behind or beside
  // the person, or too close in front of them, has further to go than its distance says, at the speed the
  // walker leaves it. Near obstacles the horizon's sight terms must decide (with the tail counted there the
  // robot lost the person at junctions, REPORT.md's `lead_formation` until stop 33), and near other people
  // the way to the front may run through them (the crowd lost the person more often with it).
  double tail(const Pose2D& robot, const Pose2D& person, std::size_t h) {
    double distance = std::hypot(person.x - robot.x, person.y - robot.y);
    if (bounded_ && !world_.segmentClear({robot.x, robot.y}, {person.x, person.y}, c_.robot_radius)) {
      if (!to_person_ready_[h]) {
        s_.to_person[h].compute(world_, {person.x, person.y}, window(), fieldConfig());
        to_person_ready_[h] = true;
      }
      distance = std::min(s_.to_person[h].length(robot.x, robot.y), kFar);
    }
    double steps = std::max(0.0, distance - c_.lead_distance - 0.5) / (c_.max_speed * c_.time_step);
    if (c_.formation_tail && openAround(person, h)) {
      const Eigen::Vector2d heading(std::cos(person.theta), std::sin(person.theta));
      const Eigen::Vector2d at(person.x, person.y), front = at + c_.lead_distance * heading;
      const Pose2D before = humanAt(depth_ - 1, h);
      const Eigen::Vector2d velocity = (at - Eigen::Vector2d(before.x, before.y)) / c_.time_step;
      const double straight = std::hypot(person.x - robot.x, person.y - robot.y);
      const double v = c_.max_speed;
      const double t = interceptTime(front - Eigen::Vector2d(robot.x, robot.y), velocity, v) +
                       std::max(0.0, distance - straight) / v;  // the detour round obstacles
      steps = std::max(steps, std::max(0.0, t - 0.5 / v) / c_.time_step);
    }
    const double g = c_.discount, gn = std::pow(g, steps);
    const double floor = c_.reward_floor;
    const double closing = g < 1.0 ? floor * g * (1.0 - gn) / (1.0 - g) : floor * steps;
    const double weight = nearObstacle(person, h) ? c_.leaf_near_obstacles : 1.0;
    return closing + gn * weight * leaf(robot, person);
  }

  // Whether an obstacle of the map is within lead_distance + kOpenBeyondLead of the person at the horizon
  // (hypothesis h): there the leaf value counts leaf_near_obstacles of itself. Once per hypothesis.
  bool nearObstacle(const Pose2D& person, std::size_t h) {
    if (!bounded_) return false;
    if (near_obstacle_[h] < 0) {
      const double open = c_.lead_distance + kOpenBeyondLead;
      near_obstacle_[h] = world_.exactClearance(person.x, person.y, open) < open ? 1 : 0;
    }
    return near_obstacle_[h] == 1;
  }

  // Whether nothing is within lead_distance + kOpenBeyondLead of the person at the horizon (hypothesis h):
  // no obstacle, and no one else where their velocity takes them by then. Once per hypothesis: it is the
  // same for every candidate.
  bool openAround(const Pose2D& person, std::size_t h) {
    if (open_[h] < 0) {
      const bool clear = !nearObstacle(person, h) &&
                         !someoneWithin(person, depth_ * c_.time_step, c_.lead_distance + kOpenBeyondLead);
      open_[h] = clear ? 1 : 0;
    }
    return open_[h] == 1;
  }

  // What the search adds beyond its horizon, in the units of its own discounted rewards.
  double leaf(const Pose2D& robot, const Pose2D& person) {
    switch (c_.leaf) {
      case LeafValue::Zero:
        return 0.0;
      case LeafValue::Net: {
        if (qnet_ == nullptr) return 0.0;
        float q[128];
        qnet_->evaluateOne(robot, person, q, ws_);
        const double v = *std::max_element(q, q + qnet_->actionCount());
        // The net's value is a 0.99-discounted sum: (1 - 0.99) v is the reward it expects per step, continued
        // at this search's discount.
        return (1.0 - kNetGamma) * v * c_.discount / (1.0 - c_.discount);
      }
      case LeafValue::Rollout: {
        double sum = 0.0;
        const std::size_t actions = c_.action_turns.size();
        for (int w = 0; w < kRolloutWalks; ++w) {
          Pose2D r = robot;
          double disc = 1.0;
          for (int j = 1; j <= kRolloutSteps; ++j) {
            disc *= c_.discount;
            const Pose2D next = applyStep(r, c_.action_turns[rng_() % actions], c_.step_length);
            if (!world_.moveClear({r.x, r.y}, {next.x, next.y}, radius_, c_.robot_radius)) {
              sum -= disc;
              break;
            }
            r = next;
            sum += disc * followAheadReward(r, humanAt(depth_ + j));
          }
        }
        return sum / kRolloutWalks;
      }
    }
    return 0.0;
  }

  void finish(std::size_t index, double value, bool seen) {
    const std::size_t K = static_cast<std::size_t>(depth_);
    out_.status = PlanStatus::Ok;
    out_.reason = seen ? std::string() : std::string("person out of sight on every candidate");
    out_.goal = s_.goals[index];
    // Eq. 1 does not look at the robot's heading: a goal close by (waiting) keeps the robot's own, so that
    // its navigation stack does not turn it on the spot for nothing; a goal further off faces the person's
    // way.
    if (std::hypot(out_.goal.x - robot_.x, out_.goal.y - robot_.y) < kTurnFree)
      out_.goal.theta = robot_.theta;
    out_.goal_node =
        static_cast<std::int32_t>(K == 1 ? level_start_[1] + index : level_start_[K] + rank_[index]);
    out_.value = value;
    out_.path.clear();
    out_.path.push_back(robot_);
    for (std::size_t k = 1; k <= K; ++k) out_.path.push_back(s_.poses[index * K + (k - 1)]);
  }

  const World& world_;
  const SearchConfig& c_;
  const std::vector<Hypothesis>& person_;
  const std::vector<PersonDisc>& bodies_;
  const QNet* qnet_;
  QNet::Workspace& ws_;
  LeadScratch& s_;
  PlanResult& out_;
  SearchTree& tree_;
  int depth_;
  double radius_;
  std::mt19937_64 rng_;
  Pose2D robot_;
  bool bounded_ = false;  ///< something may block: the checks are worth making
  bool field_ready_ = false;
  Eigen::Vector2d person_at_{0.0, 0.0};  ///< the person's body now (person_radius > 0)
  double disc_radius_ = 0.0;             ///< its radius in the paths; 0: not planned round
  bool to_person_ready_[4] = {false, false, false, false};
  int open_[4] = {-1, -1, -1, -1};  ///< per hypothesis: openAround's answer, 1 or 0; < 0: not yet known
  int near_obstacle_[4] = {-1, -1, -1, -1};  ///< per hypothesis: nearObstacle's answer, the same way
  double root_value_sum_ = 0.0;
  std::vector<std::size_t> level_start_;
  std::vector<std::size_t> rank_;
};

}  // namespace

void planLead(const World& world, const SearchConfig& config, const std::vector<Hypothesis>& person,
              const std::vector<PersonDisc>& bodies, const QNet* qnet, QNet::Workspace& ws,
              LeadScratch& scratch, PlanResult& out) {
  Lead(world, config, person, bodies, qnet, ws, scratch, out).run();
}

}  // namespace followahead::detail
