#include "followahead/sim/simulator.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <numeric>
#include <random>

#include "followahead/reward.hpp"

namespace followahead::sim {

namespace {

struct MethodRow {
  const char* name;
  SearchMethod search;
  PredictorKind predictor;
  bool stand;
  bool random;
  bool oracle;
  bool blind;
};

// The paper's three first; every variant after them has its own name. The paper's DRL baseline was trained in
// free space and knows no obstacles (Sections III and IV-A), so `drl` plans without the map; `drl_masked` is
// the service's greedy policy with the map (colliding moves masked, visible ones preferred).
constexpr MethodRow kMethods[] = {
    {"drl", SearchMethod::Drl, PredictorKind::Linear, false, false, false, true},
    {"mcts", SearchMethod::Mcts, PredictorKind::Linear, false, true, false, false},
    {"mcts_drl", SearchMethod::MctsDrl, PredictorKind::Linear, false, false, false, false},
    {"drl_masked", SearchMethod::Drl, PredictorKind::Linear, false, false, false, false},
    {"mcts_drl_ctrv", SearchMethod::MctsDrl, PredictorKind::Ctrv, false, false, false, false},
    {"mcts_drl_oracle", SearchMethod::MctsDrl, PredictorKind::Linear, false, false, true, false},
    {"stand", SearchMethod::MctsDrl, PredictorKind::Linear, true, false, false, false},
};

}  // namespace

bool findMethod(const std::string& name, MethodSpec& out) {
  for (const MethodRow& m : kMethods) {
    if (name == m.name) {
      out = MethodSpec{m.name, m.search, m.predictor, m.stand, m.random, m.oracle, m.blind};
      return true;
    }
  }
  return false;
}

std::vector<std::string> methodNames() {
  std::vector<std::string> out;
  for (const MethodRow& m : kMethods) out.emplace_back(m.name);
  return out;
}

LocalBackend::LocalBackend(std::shared_ptr<const QNet> qnet, std::shared_ptr<const World> world)
    : planner_(std::move(qnet)), world_(std::move(world)) {}

void LocalBackend::plan(const PlanRequest& request, const SearchConfig& config, int expansions, bool use_map,
                        PlanResult& out) {
  static const FreeSpace kFreeSpace;
  StopCondition stop;
  stop.max_expansions = expansions;
  planner_.plan(request, use_map ? *world_ : kFreeSpace, config, stop, out);
}

double formationReachTime(const Scenario& scenario, double v_max, double lead) {
  const Pose2D& r0 = scenario.robot.start;
  for (int i = 0;; ++i) {
    const double t = 0.05 * i;
    if (t > scenario.duration + 1e-9) return std::numeric_limits<double>::infinity();
    const TimedPose p = scenario.person.poseAt(t);
    const double fx = p.x + lead * std::cos(p.theta), fy = p.y + lead * std::sin(p.theta);
    if (std::hypot(fx - r0.x, fy - r0.y) <= v_max * t + 1e-9) return t;
  }
}

double signedAheadAngleDeg(const Pose2D& robot, const Pose2D& person) {
  const double dx = robot.x - person.x, dy = robot.y - person.y;
  if (std::hypot(dx, dy) < 1e-12) return 0.0;
  return radToDeg(wrapAngle(std::atan2(dy, dx) - person.theta));
}

RunMetrics computeMetrics(const std::vector<StepRecord>& steps, int collisions, double collision_time) {
  RunMetrics m;
  m.collisions = collisions;
  m.collision_time = collision_time;
  std::vector<double> d, a, as, plan;
  int band = 0, occ = 0;
  for (std::size_t i = 1; i < steps.size(); ++i) {
    const StepRecord& s = steps[i];
    m.reward_sum += s.reward;
    d.push_back(s.distance);
    a.push_back(s.alpha_deg);
    as.push_back(s.alpha_signed_deg);
    band += (s.distance >= 1.0 && s.distance <= 2.0);
    occ += s.occluded;
  }
  for (std::size_t i = 0; i + 1 < steps.size(); ++i) {  // plans are made at steps 0 .. n-1
    if (steps[i].plan_ms > 0 || steps[i].has_goal) plan.push_back(steps[i].plan_ms);
  }
  for (std::size_t i = 0; i + 1 < steps.size(); ++i) m.no_goal += !steps[i].has_goal;
  m.steps = static_cast<int>(d.size());
  auto meanStd = [](const std::vector<double>& v, double& mean, double& sd) {
    if (v.empty()) return;
    mean = std::accumulate(v.begin(), v.end(), 0.0) / static_cast<double>(v.size());
    double ss = 0;
    for (double x : v) ss += (x - mean) * (x - mean);
    sd = std::sqrt(ss / static_cast<double>(v.size()));
  };
  meanStd(d, m.distance_mean, m.distance_std);
  meanStd(a, m.alpha_mean, m.alpha_std);
  meanStd(as, m.alpha_signed_mean, m.alpha_signed_std);
  if (m.steps > 0) {
    m.share_in_band = static_cast<double>(band) / m.steps;
    m.share_occluded = static_cast<double>(occ) / m.steps;
  }
  if (!plan.empty()) {
    double sd = 0;
    meanStd(plan, m.plan_ms_mean, sd);
    std::sort(plan.begin(), plan.end());
    auto q = [&](double f) { return plan[std::min(plan.size() - 1, static_cast<std::size_t>(f * plan.size()))]; };
    m.plan_ms_p50 = q(0.5);
    m.plan_ms_p95 = q(0.95);
    m.plan_ms_max = plan.back();
  }
  return m;
}

namespace {

Pose2D toPose(const TimedPose& p) { return Pose2D{p.x, p.y, p.theta}; }

void score(StepRecord& s, const World& world) {
  const RewardTerms r = followAheadRewardTerms(s.robot, s.person);
  s.distance = r.distance;
  s.alpha_deg = r.alpha_deg;
  s.reward = r.total;
  s.alpha_signed_deg = signedAheadAngleDeg(s.robot, s.person);
  s.occluded = !world.lineOfSight(s.robot, s.person, SightConfig{});
}

}  // namespace

RunResult simulate(const Scenario& sc, const World& world, PlanBackend* backend, const MethodSpec& method,
                   const SimOptions& opt) {
  opt.limits.validate();
  if (!method.stand && backend == nullptr) throw std::invalid_argument("simulate: method needs a plan backend");
  RunResult run;
  run.scenario = sc.name;
  run.method = method.name;
  run.seed = opt.seed;
  run.backend = method.stand ? "none" : backend->describe();

  std::mt19937_64 noise_rng(opt.seed * 0x9E3779B97F4A7C15ull + 17);
  std::normal_distribution<double> noise(0.0, 1.0);
  const int n = static_cast<int>(std::floor(sc.duration / sc.dt + 1e-9));
  const int ticks = std::max(1, static_cast<int>(std::round(sc.dt * opt.limits.rate)));
  const double h = sc.dt / ticks;
  const int history_n = static_cast<int>(std::floor(sc.observation.window * sc.observation.rate + 1e-9));

  SearchConfig config = SearchConfig::paper();
  config.method = method.search;
  config.predictor = method.predictor;
  config.robot_radius = sc.robot.radius;  // the contact check below uses the radius alone
  config.safety_margin = sc.robot.plan_margin;
  const double plan_radius = config.robot_radius + config.safety_margin;

  Pose2D robot = sc.robot.start;
  std::vector<Pose2D> path;
  double path_step = config.time_step;  // seconds between consecutive poses of `path`
  PlanRequest request;
  PlanResult result;
  int collisions = 0;
  double collision_time = 0.0;
  bool touching = false;

  run.steps.resize(static_cast<std::size_t>(n) + 1);
  run.steps[0].t = 0.0;
  run.steps[0].robot = robot;
  run.steps[0].person = toPose(sc.person.poseAt(0.0));
  score(run.steps[0], world);
  run.robot_trace.push_back({0.0, robot.x, robot.y, robot.theta});

  for (int k = 0; k < n; ++k) {
    const double t = k * sc.dt;
    StepRecord& step = run.steps[static_cast<std::size_t>(k)];
    if (!method.stand) {
      request.robot = robot;
      request.history.clear();
      request.prediction.clear();
      for (int j = history_n; j >= 0; --j) {
        const double ts = t - j / sc.observation.rate;
        const TimedPose p = sc.person.poseAt(ts);
        HumanSample hs;
        hs.t = ts;
        hs.x = p.x + sc.observation.noise_std * noise(noise_rng);
        hs.y = p.y + sc.observation.noise_std * noise(noise_rng);
        if (sc.observation.heading) hs.theta = wrapAngle(p.theta + sc.observation.noise_std * noise(noise_rng));
        request.history.push_back(hs);
      }
      if (method.oracle) {
        for (int j = 0; j <= config.max_depth; ++j)
          request.prediction.push_back(sc.person.poseAt(t + j * config.time_step));
      }
      config.seed = opt.seed * 1000003ull + static_cast<std::uint64_t>(k);
      const auto t0 = std::chrono::steady_clock::now();
      backend->plan(request, config, sc.expansions, !method.blind, result);
      step.plan_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
      step.expansions = result.stats.expansions;
      step.nodes = result.stats.nodes;
      if (result.status == PlanStatus::Ok) {
        step.has_goal = true;
        step.goal = result.goal;
        // As the paper's robot does (a navigation stack driving to the goal 3 s ahead), drive straight at the
        // goal on the plan's clock; where that line is blocked, follow the tree's collision-free path instead.
        const bool direct =
            opt.track == TrackMode::Goal &&
            world.segmentClear({robot.x, robot.y}, {result.goal.x, result.goal.y}, plan_radius);
        if (direct || result.path.size() < 2) {
          path = {robot, result.goal};
          path_step = config.time_step * std::max<std::size_t>(1, result.path.size() > 1 ? result.path.size() - 1 : config.max_depth);
        } else {
          path = result.path;
          path.front() = robot;
          path_step = config.time_step;
        }
      } else {
        path.clear();  // no goal: turn in place towards the person, as a rotate recovery would
      }
    }
    bool hit = false;
    for (int i = 0; i < ticks; ++i) {
      UnicycleCommand cmd;
      if (!method.stand) {
        cmd = !path.empty()
                  ? trackPath(robot, path, i * h, path_step, opt.limits)
                  : turnTowards(robot, request.history.back().x, request.history.back().y, opt.limits);
      }
      const Pose2D next = integrateUnicycle(robot, cmd, h);
      const bool blocked = world.clearance(next.x, next.y) < sc.robot.radius;
      if (blocked) {
        // A bumper: the robot cannot move into the obstacle; it may still turn.
        robot.theta = next.theta;
        if (!touching) ++collisions;
        collision_time += h;
        hit = true;
      } else {
        robot = next;
      }
      touching = blocked;
      run.robot_trace.push_back({t + (i + 1) * h, robot.x, robot.y, robot.theta});
    }
    StepRecord& next_step = run.steps[static_cast<std::size_t>(k) + 1];
    next_step.t = (k + 1) * sc.dt;
    next_step.robot = robot;
    next_step.person = toPose(sc.person.poseAt(next_step.t));
    next_step.in_collision = hit;
    score(next_step, world);
  }
  run.metrics = computeMetrics(run.steps, collisions, collision_time);
  if (method.stand) run.metrics.no_goal = 0;
  return run;
}

}  // namespace followahead::sim
