#include "followahead/sim/simulator.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <deque>
#include <functional>
#include <limits>
#include <numbers>
#include <numeric>
#include <random>
#include <string>

#include "followahead/reward.hpp"
#include "followahead/sim/bound.hpp"
#include "followahead/sim/predictor_bench.hpp"
#include "followahead/sim/tracker.hpp"

namespace followahead::sim {

namespace {

// The paper's three first; every variant after them has its own name. The paper's DRL baseline was trained in
// free space and knows no obstacles (Sections III and IV-A), so `drl` plans without the map; `drl_masked` is
// the service's greedy policy with the map (colliding moves masked, visible ones preferred).
MethodSpec row(const char* name, SearchMethod search, PredictorKind predictor) {
  MethodSpec m;
  m.name = name;
  m.search = search;
  m.predictor = predictor;
  m.random = search == SearchMethod::Mcts;
  return m;
}

std::vector<MethodSpec> methodTable() {
  std::vector<MethodSpec> t;
  MethodSpec drl = row("drl", SearchMethod::Drl, PredictorKind::Linear);
  drl.blind = true;
  t.push_back(drl);
  t.push_back(row("mcts", SearchMethod::Mcts, PredictorKind::Linear));
  t.push_back(row("mcts_drl", SearchMethod::MctsDrl, PredictorKind::Linear));
  MethodSpec ahead = row("ahead", SearchMethod::MctsDrl, PredictorKind::Linear);
  ahead.ahead = true;
  t.push_back(ahead);
  // Lead (ours) and its ablations: the leaf value, the predictor, the map-aware prediction, the bridge's
  // seeking. Every Lead row seeks a lost person as fa-bridge does by default (BridgeConfig::seek_time);
  // `lead_hold` holds at once, as the bridge did before and as it still does for the other rows. Every Lead
  // row is also sent the other people in view with their velocities, as fa-bridge does by default since stop
  // 29 (BridgeConfig::people_max_age); `lead_no_people` is sent no one (the default until stop 28) and
  // `lead_people_still` no velocities (everyone as if standing).
  auto lead = [](const char* name, PredictorKind predictor) {
    MethodSpec m = row(name, SearchMethod::Lead, predictor);
    m.seek = true;
    m.people = m.people_velocity = true;
    return m;
  };
  t.push_back(lead("lead", PredictorKind::Cv));
  MethodSpec zero = lead("lead_zero", PredictorKind::Cv);
  zero.leaf = LeafValue::Zero;
  t.push_back(zero);
  MethodSpec rollout = lead("lead_rollout", PredictorKind::Cv);
  rollout.leaf = LeafValue::Rollout;
  rollout.random = true;
  t.push_back(rollout);
  t.push_back(lead("lead_linear", PredictorKind::Linear));
  MethodSpec nomap = lead("lead_no_map_prediction", PredictorKind::Cv);
  nomap.map_aware = false;
  t.push_back(nomap);
  // What the search tries and values: `lead_eq1` is the default before stop 19 (goals driven to once, eq. 1
  // itself at the predicted pose, paths over the map alone); `lead_blind` the default before stop 23 (paths
  // over the map alone, through the person's body); `lead_occlusion_penalty` values a step out of sight one
  // below the floor (a candidate that did not become the default); `lead_wall_margin` the default before stop
  // 26 (a path inside the person's margin at a wall's price, 4); `lead_no_pace` has no pacing candidates,
  // `lead_point` no spread of the person, `lead_clipped` eq. 1's own floor of -1; `lead_no_follow` does not
  // try following behind the person (the default until stop 30). Since stop 33 the default holds a walker
  // whose heading is too uncertain as standing and, in the open, values the tail by the time to reach the
  // formation point: `lead_no_heading_hold` and `lead_no_formation` are without one of them, `lead_stop32`
  // (the default until stop 32) without both. Since stop 35 the leaf value counts 0.35 of itself near the
  // map's obstacles: `lead_stop34` (the default until stop 34) counts it in full, as `lead_stop32` does.
  MethodSpec eq1 = lead("lead_eq1", PredictorKind::Cv);
  eq1.spread = false;
  eq1.reward_floor = -1.0;
  eq1.keep_pace = false;
  eq1.follow_behind = false;
  eq1.person_radius = 0.0;
  t.push_back(eq1);
  MethodSpec no_pace = lead("lead_no_pace", PredictorKind::Cv);
  no_pace.keep_pace = false;
  t.push_back(no_pace);
  MethodSpec no_formation = lead("lead_no_formation", PredictorKind::Cv);
  no_formation.formation_tail = false;
  t.push_back(no_formation);
  MethodSpec no_heading_hold = lead("lead_no_heading_hold", PredictorKind::Cv);
  no_heading_hold.heading_hold = 0.0;
  t.push_back(no_heading_hold);
  MethodSpec stop32 = lead("lead_stop32", PredictorKind::Cv);
  stop32.formation_tail = false;
  stop32.heading_hold = 0.0;
  stop32.leaf_near_obstacles = 1.0;
  t.push_back(stop32);
  MethodSpec stop34 = lead("lead_stop34", PredictorKind::Cv);
  stop34.leaf_near_obstacles = 1.0;
  t.push_back(stop34);
  MethodSpec blind_paths = lead("lead_blind", PredictorKind::Cv);
  blind_paths.person_radius = 0.0;
  t.push_back(blind_paths);
  MethodSpec occlusion = lead("lead_occlusion_penalty", PredictorKind::Cv);
  occlusion.occlusion_penalty = 1.0;
  t.push_back(occlusion);
  MethodSpec wall_margin = lead("lead_wall_margin", PredictorKind::Cv);
  wall_margin.person_margin_cost = 4.0;
  t.push_back(wall_margin);
  MethodSpec point = lead("lead_point", PredictorKind::Cv);
  point.spread = false;
  t.push_back(point);
  MethodSpec clipped = lead("lead_clipped", PredictorKind::Cv);
  clipped.reward_floor = -1.0;
  t.push_back(clipped);
  MethodSpec no_follow = lead("lead_no_follow", PredictorKind::Cv);
  no_follow.follow_behind = false;
  t.push_back(no_follow);
  MethodSpec reacquire = lead("lead_reacquire", PredictorKind::Cv);
  reacquire.reacquire = true;
  t.push_back(reacquire);
  MethodSpec no_people = lead("lead_no_people", PredictorKind::Cv);
  no_people.people = no_people.people_velocity = false;
  t.push_back(no_people);
  MethodSpec still = lead("lead_people_still", PredictorKind::Cv);
  still.people_velocity = false;
  t.push_back(still);
  MethodSpec hold = lead("lead_hold", PredictorKind::Cv);
  hold.seek = false;
  t.push_back(hold);
  MethodSpec lead_oracle = lead("lead_oracle", PredictorKind::Cv);
  lead_oracle.oracle = true;
  t.push_back(lead_oracle);
  t.push_back(row("drl_masked", SearchMethod::Drl, PredictorKind::Linear));
  t.push_back(row("mcts_drl_ctrv", SearchMethod::MctsDrl, PredictorKind::Ctrv));
  MethodSpec oracle = row("mcts_drl_oracle", SearchMethod::MctsDrl, PredictorKind::Linear);
  oracle.oracle = true;
  t.push_back(oracle);
  MethodSpec foresight = row("dp_oracle", SearchMethod::MctsDrl, PredictorKind::Linear);
  foresight.foresight = true;
  t.push_back(foresight);
  MethodSpec predicted = row("dp_predicted", SearchMethod::MctsDrl, PredictorKind::Cv);
  predicted.foresight = predicted.foresight_predicted = true;
  predicted.seek = true;
  t.push_back(predicted);
  MethodSpec stand = row("stand", SearchMethod::MctsDrl, PredictorKind::Linear);
  stand.stand = true;
  t.push_back(stand);
  return t;
}

}  // namespace

bool findMethod(const std::string& name, MethodSpec& out) {
  for (const MethodSpec& m : methodTable()) {
    if (name == m.name) {
      out = m;
      return true;
    }
  }
  return false;
}

std::vector<std::string> methodNames() {
  std::vector<std::string> out;
  for (const MethodSpec& m : methodTable()) out.push_back(m.name);
  return out;
}

LocalBackend::LocalBackend(std::shared_ptr<const QNet> qnet, std::shared_ptr<const World> world,
                           std::shared_ptr<const QNet> lead_qnet)
    : planner_(std::move(qnet), std::move(lead_qnet)), world_(std::move(world)) {}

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
    m.reward_mean = m.reward_sum / m.steps;
    m.share_in_band = static_cast<double>(band) / m.steps;
    m.share_occluded = static_cast<double>(occ) / m.steps;
  }
  if (!plan.empty()) {
    double sd = 0;
    meanStd(plan, m.plan_ms_mean, sd);
    std::sort(plan.begin(), plan.end());
    auto q = [&](double f) {
      return plan[std::min(plan.size() - 1, static_cast<std::size_t>(f * plan.size()))];
    };
    m.plan_ms_p50 = q(0.5);
    m.plan_ms_p95 = q(0.95);
    m.plan_ms_max = plan.back();
  }
  return m;
}

namespace {

Pose2D toPose(const TimedPose& p) { return Pose2D{p.x, p.y, p.theta}; }

// A stranding: this many plan steps in a row (8 s of 0.5 s steps) with the person lost and the robot moving
// less than this far a step.
constexpr int kStrandedSteps = 16;
constexpr double kStrandedMove = 0.05;  // m
// Dithering: over the last second (two plan steps) the robot moved less than kDitherStand while the person
// walked more than kDitherWalk, and one of the two goals it drove to over that second was handed over at
// least kDitherJump from the goal before it.
constexpr double kDitherStand = 0.1;  // m
constexpr double kDitherWalk = 0.25;  // m
constexpr double kDitherJump = 0.8;   // m
// m/s: a touch of someone else counts as driven into when the robot closed on them faster than this.
constexpr double kDrivenIntoSpeed = 0.1;
// s: the tracker estimates someone's velocity from their displacement over this long.
constexpr double kVelocityWindow = 0.5;

void score(StepRecord& s, const World& world) {
  const RewardTerms r = followAheadRewardTerms(s.robot, s.person);
  s.distance = r.distance;
  s.alpha_deg = r.alpha_deg;
  s.reward = r.total;
  s.alpha_signed_deg = signedAheadAngleDeg(s.robot, s.person);
  s.occluded = !world.lineOfSight(s.robot, s.person, SightConfig{});
}

}  // namespace

void finishMetrics(RunResult& run, const Scenario& sc, double top_speed, double tick) {
  RunMetrics& m = run.metrics;
  // Lost: farther than 4 m, or out of sight for more than 2 s.
  double last_seen = 0.0;
  bool lost = false;
  for (std::size_t k = 1; k < run.steps.size(); ++k) {
    const StepRecord& s = run.steps[k];
    if (!s.occluded) last_seen = s.t;
    const bool now_lost = s.distance > 4.0 || s.t - last_seen > 2.0 + 1e-9;
    if (now_lost && !lost) {
      ++m.lost;
      // The person's mean speed over the 5 s before (0.1 s samples of the true path).
      double length = 0.0;
      const double from = std::max(0.0, s.t - 5.0);
      TimedPose prev = sc.person.poseAt(from);
      for (double t = from + 0.1; t <= s.t + 1e-9; t += 0.1) {
        const TimedPose p = sc.person.poseAt(t);
        length += std::hypot(p.x - prev.x, p.y - prev.y);
        prev = p;
      }
      if (s.t - from < 1e-9 || length / (s.t - from) <= top_speed) ++m.lost_keepable;
    }
    lost = now_lost;
  }
  // Strandings: the person lost (as above, but from the first step out of sight) while the robot stands.
  int standing = 0;
  for (std::size_t k = 1; k < run.steps.size(); ++k) {
    const StepRecord& s = run.steps[k];
    const Pose2D& before = run.steps[k - 1].robot;
    const bool stands = std::hypot(s.robot.x - before.x, s.robot.y - before.y) < kStrandedMove;
    standing = (s.occluded || s.distance > 4.0) && stands ? standing + 1 : 0;
    if (standing == kStrandedSteps) ++m.strandings;
  }
  // Dithering (RunMetrics::dithering_steps).
  const auto jumped = [&](std::size_t k) {
    const StepRecord &a = run.steps[k - 1], &b = run.steps[k];
    return a.has_goal && b.has_goal && std::hypot(b.goal.x - a.goal.x, b.goal.y - a.goal.y) >= kDitherJump;
  };
  for (std::size_t k = 3; k < run.steps.size(); ++k) {
    const StepRecord &s = run.steps[k], &back = run.steps[k - 2];
    const bool stands = std::hypot(s.robot.x - back.robot.x, s.robot.y - back.robot.y) < kDitherStand;
    const bool walks = std::hypot(s.person.x - back.person.x, s.person.y - back.person.y) > kDitherWalk;
    if (stands && walks && !s.occluded && s.distance <= 4.0 && (jumped(k - 1) || jumped(k - 2)))
      ++m.dithering_steps;
  }
  // Heading reversals: the robot turned one way by more than 10 deg in one 0.5 s step and the other way by
  // more than 10 deg in the next (a wiggle).
  constexpr double kTurn = 10.0 * std::numbers::pi / 180.0;
  for (std::size_t k = 2; k < run.steps.size(); ++k) {
    const double a = wrapAngle(run.steps[k - 1].robot.theta - run.steps[k - 2].robot.theta);
    const double b = wrapAngle(run.steps[k].robot.theta - run.steps[k - 1].robot.theta);
    if (std::abs(a) > kTurn && std::abs(b) > kTurn && a * b < 0.0) ++m.reversals;
  }
  // Loops: the unwrapped heading turned a net full turn within 10 s.
  const std::size_t window = static_cast<std::size_t>(std::lround(10.0 / tick));
  std::vector<double> unwrapped;
  unwrapped.reserve(run.robot_trace.size());
  for (const TimedPose& p : run.robot_trace)
    unwrapped.push_back(unwrapped.empty() ? p.theta
                                          : unwrapped.back() + wrapAngle(p.theta - unwrapped.back()));
  // The unwrapped heading's spread over the last 10 s (monotonic queues of its running maximum and minimum).
  bool looping = false;
  std::deque<std::size_t> hi, lo;
  for (std::size_t i = 0; i < unwrapped.size(); ++i) {
    while (!hi.empty() && unwrapped[hi.back()] <= unwrapped[i]) hi.pop_back();
    while (!lo.empty() && unwrapped[lo.back()] >= unwrapped[i]) lo.pop_back();
    hi.push_back(i);
    lo.push_back(i);
    while (hi.front() + window < i) hi.pop_front();
    while (lo.front() + window < i) lo.pop_front();
    const bool now = unwrapped[hi.front()] - unwrapped[lo.front()] >= 2.0 * std::numbers::pi - 1e-9;
    if (now && !looping) ++m.loops;
    looping = now;
  }
  // Jerk of the forward speed.
  double ss = 0.0;
  std::size_t n = 0;
  for (std::size_t i = 2; i < run.speed_trace.size(); ++i) {
    const double j =
        (run.speed_trace[i] - 2.0 * run.speed_trace[i - 1] + run.speed_trace[i - 2]) / (tick * tick);
    ss += j * j;
    ++n;
  }
  m.jerk_rms = n ? std::sqrt(ss / static_cast<double>(n)) : 0.0;
  m.no_goal = 0;
  m.holds = 0;
  m.hold_reasons.clear();
  for (std::size_t k = 0; k + 1 < run.steps.size(); ++k) {
    const std::string& why = run.steps[k].hold;
    if (why.empty()) continue;
    ++m.holds;
    ++m.hold_reasons[why];
    m.no_goal += why.rfind("no goal", 0) == 0;
  }
}

RunResult simulate(const Scenario& sc, const World& world, PlanBackend* backend, const MethodSpec& method,
                   const SimOptions& opt) {
  opt.limits.validate();
  const bool planner = method.plans();
  if (planner && backend == nullptr) throw std::invalid_argument("simulate: method needs a plan backend");
  const DriveMode drive = sc.robot.drive;
  RunResult run;
  run.scenario = sc.name;
  run.method = method.name;
  run.seed = opt.seed;
  run.backend = planner ? backend->describe() : "none";

  std::shared_ptr<const NavCostmap> costmap = opt.costmap;
  if (drive == DriveMode::NavStack && !method.stand) {
    if (!costmap || std::abs(costmap->robotRadius() - sc.robot.radius) > 1e-12)
      costmap = std::make_shared<NavCostmap>(world, sc.robot.radius, opt.nav);
  }
  std::unique_ptr<NavStack> nav = costmap && !method.stand ? std::make_unique<NavStack>(costmap) : nullptr;

  const int n = static_cast<int>(std::floor(sc.duration / sc.dt + 1e-9));
  const int ticks = std::max(1, static_cast<int>(std::round(sc.dt * opt.limits.rate)));
  const double h = sc.dt / ticks;
  const double top_speed = drive == DriveMode::NavStack ? opt.nav.max_speed : opt.limits.v_max;

  SearchConfig config = SearchConfig::paper();
  config.method = method.search;
  config.predictor = method.predictor;
  config.leaf = method.leaf;
  config.map_aware_prediction = method.map_aware;
  if (!method.spread) config.person_spread = config.person_spread_rate = 0.0;
  config.reward_floor = method.reward_floor;
  config.keep_pace = method.keep_pace;
  config.follow_behind = method.follow_behind;
  config.formation_tail = method.formation_tail;
  config.person_radius = method.person_radius;
  config.occlusion_penalty = method.occlusion_penalty;
  config.person_margin_cost = method.person_margin_cost;
  config.heading_hold = method.heading_hold;
  config.leaf_near_obstacles = method.leaf_near_obstacles;
  config.max_speed = drive == DriveMode::NavStack ? opt.nav.max_speed : opt.limits.v_max;
  config.robot_radius = sc.robot.radius;  // the contact check below uses the radius alone
  config.safety_margin = sc.robot.plan_margin;
  const double plan_radius = config.robot_radius + config.safety_margin;
  // Where `dp_oracle` may put a goal: where the navigation stack accepts one, or the planner's clearance.
  const std::function<bool(double, double)> standable = [&](double x, double y) {
    if (costmap && costmap->bounded()) {
      const Eigen::Vector2i c = costmap->cellOf(x, y);
      return costmap->inside(c.x(), c.y()) && costmap->standable(c.x(), c.y());
    }
    return world.exactClearance(x, y, plan_radius) >= plan_radius;
  };

  LocalField prediction_field;  // dp_predicted's scratch
  std::vector<Hypothesis> hypotheses;
  Pose2D robot = sc.robot.start;
  UnicycleCommand cmd;  // the NavStack drive's current command (acceleration limits)
  std::vector<Pose2D> path;
  double path_step = config.time_step;  // seconds between consecutive poses of `path`
  PlanRequest request;
  PlanResult result;
  int collisions = 0, contact_ticks = 0;
  double collision_time = 0.0;
  bool touching = false;
  int person_touches = 0;
  double person_touch_time = 0.0;
  bool touching_person = false;

  // The other people of the scene: `truth` is the world with their bodies where they are at the time last
  // set by crowdAt (the tracker's sight and the scores use it); without a crowd it is the world itself.
  std::vector<PersonDisc> crowd_now;
  const PeopleWorld with_crowd(world, crowd_now);
  const World& truth = sc.crowd.empty() ? world : static_cast<const World&>(with_crowd);
  double crowd_time = std::numeric_limits<double>::quiet_NaN();  // the time crowd_now is for
  const auto crowdAt = [&](double time) {
    if (time == crowd_time) return;  // the ticks, the reports and the scores often ask for the same moment
    crowd_time = time;
    crowd_now.clear();
    double x = 0.0, y = 0.0;
    for (const CrowdWalker& w : sc.crowd)
      if (w.at(time, x, y)) crowd_now.push_back({x, y, sc.person_radius});
  };
  const auto observe = [&](Tracker& tr, double time) {
    if (!sc.crowd.empty()) crowdAt(time);
    tr.observe(time, robot, sc.person, truth);
  };
  // What the tracker reports of the others with each plan: in its range and sight of the map, noisy, some
  // dropped, from random numbers of their own (so that the followed person's reports are the same as without
  // a crowd).
  std::mt19937_64 crowd_rng(opt.seed * 6364136223846793005ull + 1442695040888963407ull);
  std::normal_distribution<double> crowd_noise(0.0, 1.0);
  std::mt19937_64 crowd_velocity_rng(opt.seed * 2862933555777941757ull + 3037000493ull);
  std::uniform_real_distribution<double> crowd_drop(0.0, 1.0);
  int others_touches = 0, others_driven_into = 0;
  double others_touch_time = 0.0;
  bool touching_others = false;
  std::vector<PersonObstacle> others_seen;  // the navigation stack's view of them

  // The tracker has been watching since a window before the start, the robot at its start pose.
  Tracker tracker(sc.observation, opt.seed);
  const double rate = sc.observation.rate;
  long report = static_cast<long>(std::ceil(-sc.observation.window * rate - 1e-9));
  for (; report <= 0; ++report) observe(tracker, static_cast<double>(report) / rate);
  const TimedPose p0 = sc.person.poseAt(0.0);
  AheadBaseline ahead(std::atan2(robot.y - p0.y, robot.x - p0.x));
  bool handed_over = false, holding = true;
  Pose2D last_handed;
  // fa-bridge's re-acquisition (BridgeCore::reacquire): the newest report's position while it is looked for,
  // and whether it was reached since the person was last reported.
  std::optional<Eigen::Vector2d> reacquire_target;
  bool reacquire_reached = false;
  const auto reacquire = [&](double unseen, const PlanRequest& req, Pose2D& goal) {
    const double near = opt.bridge.reacquire_near;
    if (unseen <= opt.bridge.reacquire_after + 1e-9 || req.history.empty()) {
      reacquire_target.reset();
      reacquire_reached = false;
      return;
    }
    if (!reacquire_target && !reacquire_reached && std::hypot(goal.x - robot.x, goal.y - robot.y) < near)
      reacquire_target = Eigen::Vector2d(req.history.back().x, req.history.back().y);
    if (!reacquire_target) return;
    const Eigen::Vector2d t = *reacquire_target;
    if (std::hypot(t.x() - robot.x, t.y() - robot.y) < near) {
      reacquire_target.reset();
      reacquire_reached = true;
      return;
    }
    goal = {t.x(), t.y(), std::atan2(t.y() - robot.y, t.x() - robot.x)};
  };

  run.steps.resize(static_cast<std::size_t>(n) + 1);
  run.steps[0].t = 0.0;
  run.steps[0].robot = robot;
  run.steps[0].person = toPose(p0);
  if (!sc.crowd.empty()) crowdAt(0.0);
  score(run.steps[0], truth);
  run.robot_trace.push_back({0.0, robot.x, robot.y, robot.theta});
  run.speed_trace.push_back(0.0);

  for (int k = 0; k < n; ++k) {
    const double t = k * sc.dt;
    StepRecord& step = run.steps[static_cast<std::size_t>(k)];
    auto hold = [&](std::string reason) {
      step.hold = std::move(reason);
      if (nav) nav->cancel();
      holding = true;
      path.clear();
    };
    if (!method.stand) {
      request.robot = robot;
      request.now = t;
      request.prediction.clear();
      request.people.clear();
      if (!sc.crowd.empty() && method.people) {
        const ObservationSpec& ob = sc.observation;
        double x = 0.0, y = 0.0, x0 = 0.0, y0 = 0.0;
        for (const CrowdWalker& w : sc.crowd) {
          if (!w.at(t, x, y)) continue;
          const double nx = crowd_noise(crowd_rng), ny = crowd_noise(crowd_rng), u = crowd_drop(crowd_rng);
          // A tracker's velocity: the displacement over the last 0.5 s, with the noise of two reports.
          double vx = 0.0, vy = 0.0;
          if (method.people_velocity) {
            const double sigma = std::sqrt(2.0) * ob.noise_std / kVelocityWindow;
            const double ex = crowd_noise(crowd_velocity_rng), ey = crowd_noise(crowd_velocity_rng);
            if (w.at(t - kVelocityWindow, x0, y0)) {
              vx = (x - x0) / kVelocityWindow + sigma * ex;
              vy = (y - y0) / kVelocityWindow + sigma * ey;
            }
          }
          if (u < ob.drop_rate || std::hypot(x - robot.x, y - robot.y) > ob.range) continue;
          if (ob.needs_sight && !world.lineOfSight(robot, {x, y, 0.0}, SightConfig{})) continue;
          request.people.push_back({x + ob.noise_std * nx, y + ob.noise_std * ny, sc.person_radius, vx, vy});
        }
      }
      tracker.history(t, request.history);
      bool have_goal = false;
      Pose2D goal;
      const double unseen = t - tracker.lastSeen();
      if (method.seek && unseen > opt.bridge.hold_after + 1e-9 &&
          unseen <= opt.bridge.hold_after + opt.bridge.seek_for + 1e-9)
        tracker.history(tracker.lastSeen(), request.history);  // the last window before the person was lost
      const bool seeking = method.seek && unseen <= opt.bridge.hold_after + opt.bridge.seek_for + 1e-9;
      if (request.history.size() < 2 || (unseen > opt.bridge.hold_after + 1e-9 && !seeking)) {
        hold("person lost");
      } else if (method.ahead) {
        goal = ahead.goal(request.history);
        have_goal = true;
      } else if (method.foresight) {
        ForesightConfig fc;
        fc.max_speed = top_speed;
        fc.horizon = opt.foresight_horizon;
        if (method.foresight_predicted) {
          predictWays(request.history, fc.horizon, t, sc.dt, world, config.person_clearance, prediction_field,
                      hypotheses, &robot);
          goal = foresightGoal(hypotheses.front().poses, sc.dt, robot, standable, fc);
        } else {
          goal = foresightGoal(sc, robot, t, standable, fc);
        }
        have_goal = true;
      } else {
        if (method.oracle) {
          // Lead reads 3 s past its horizon.
          const int steps = config.max_depth + (method.search == SearchMethod::Lead ? 6 : 0);
          for (int j = 0; j <= steps; ++j)
            request.prediction.push_back(sc.person.poseAt(t + j * config.time_step));
        }
        config.seed = opt.seed * 1000003ull + static_cast<std::uint64_t>(k);
        const auto t0 = std::chrono::steady_clock::now();
        backend->plan(request, config, sc.expansions, !method.blind, result);
        step.plan_ms =
            std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
        step.expansions = result.stats.expansions;
        step.nodes = result.stats.nodes;
        if (result.status == PlanStatus::Ok) {
          goal = result.goal;
          have_goal = true;
          if (method.reacquire) reacquire(unseen, request, goal);
        } else {
          hold("no goal: " + result.reason);
        }
      }
      if (have_goal) {
        step.has_goal = true;
        step.goal = goal;
        if (drive == DriveMode::NavStack) {
          // fa-bridge hands a goal over only when it moved or turned enough, and always after a hold.
          const bool moved =
              !handed_over || holding ||
              std::hypot(goal.x - last_handed.x, goal.y - last_handed.y) > opt.bridge.goal_min_move ||
              std::abs(wrapAngle(goal.theta - last_handed.theta)) > opt.bridge.goal_min_turn;
          if (moved) {
            handed_over = true;
            last_handed = goal;
            const TimedPose seen = sc.person.poseAt(t);
            nav->seePerson({{seen.x, seen.y}, sc.person_radius});
            if (!nav->setGoal(robot, goal)) step.hold = "navigation stack: no path to the goal";
          }
          holding = false;
        } else if (planner) {
          // The paper's robot (a navigation stack driving to the goal 3 s ahead): straight at the goal on the
          // plan's clock; where that line is blocked, the tree's collision-free path instead.
          const bool direct = drive == DriveMode::Direct &&
                              world.segmentClear({robot.x, robot.y}, {goal.x, goal.y}, plan_radius);
          if (direct || result.path.size() < 2) {
            path = {robot, goal};
            path_step =
                config.time_step *
                std::max<std::size_t>(1, result.path.size() > 1 ? result.path.size() - 1 : config.max_depth);
          } else {
            path = result.path;
            path.front() = robot;
            path_step = config.time_step;
          }
        } else {
          path = {robot, goal};
          path_step = config.time_step * config.max_depth;
        }
      }
    }
    bool hit = false;
    TimedPose person_now = sc.person.poseAt(t);  // at the tick's start; the nav stack may see them
    if (!sc.crowd.empty()) crowdAt(t);
    for (int i = 0; i < ticks; ++i) {
      const double tt = t + (i + 1) * h;
      UnicycleCommand c;
      if (!method.stand) {
        if (drive == DriveMode::NavStack) {
          nav->seePerson({{person_now.x, person_now.y}, sc.person_radius});
          if (!sc.crowd.empty()) {
            others_seen.clear();
            for (const PersonDisc& d : crowd_now) others_seen.push_back({{d.x, d.y}, d.radius});
            nav->seeOthers(others_seen);
          }
          cmd = nav->command(robot, cmd, h);
          c = cmd;
        } else if (!path.empty()) {
          c = trackPath(robot, path, i * h, path_step, opt.limits);
        } else if (!request.history.empty()) {
          // No goal with the paper's drives: turn in place towards the person, as a rotate recovery would.
          c = turnTowards(robot, request.history.back().x, request.history.back().y, opt.limits);
        }
      }
      const Pose2D next = integrateUnicycle(robot, c, h);
      // Contact is decided on the exact distance (the grid's clearance is a lower bound a cell and a half
      // short).
      const bool blocked = world.exactClearance(next.x, next.y, sc.robot.radius) < sc.robot.radius;
      if (blocked) {
        // A bumper: the robot cannot move into the obstacle; it may still turn.
        robot.theta = next.theta;
        if (!touching) ++collisions;
        ++contact_ticks;
        collision_time += h;
        hit = true;
        cmd.v = 0.0;
      } else {
        robot = next;
      }
      touching = blocked;
      person_now = sc.person.poseAt(tt);
      const bool on_person =
          std::hypot(robot.x - person_now.x, robot.y - person_now.y) < sc.robot.radius + sc.person_radius;
      if (on_person && !touching_person) ++person_touches;
      if (on_person) person_touch_time += h;
      touching_person = on_person;
      if (!sc.crowd.empty()) {
        crowdAt(tt);
        bool on_other = false, driven_into = false;
        const double v = blocked ? 0.0 : c.v;
        for (const PersonDisc& d : crowd_now) {
          const double dx = d.x - robot.x, dy = d.y - robot.y, dist = std::hypot(dx, dy);
          if (dist >= sc.robot.radius + d.radius) continue;
          on_other = true;
          // The robot's own speed towards them: a touch it drove into, not one they walked into.
          driven_into |= dist > 1e-9 && v * (std::cos(robot.theta) * dx + std::sin(robot.theta) * dy) / dist >
                                            kDrivenIntoSpeed;
        }
        if (on_other && !touching_others) ++others_touches;
        if (on_other && !touching_others && driven_into) ++others_driven_into;
        if (on_other) others_touch_time += h;
        touching_others = on_other;
      }
      run.robot_trace.push_back({tt, robot.x, robot.y, robot.theta});
      run.speed_trace.push_back(blocked ? 0.0 : c.v);
      for (; static_cast<double>(report) / rate <= tt + 1e-9; ++report)
        observe(tracker, static_cast<double>(report) / rate);
      if (!sc.crowd.empty()) crowdAt(tt);  // the navigation stack's view at the next tick's start
    }
    StepRecord& next_step = run.steps[static_cast<std::size_t>(k) + 1];
    next_step.t = (k + 1) * sc.dt;
    next_step.robot = robot;
    next_step.person = toPose(sc.person.poseAt(next_step.t));
    next_step.in_collision = hit;
    if (!sc.crowd.empty()) crowdAt(next_step.t);
    score(next_step, truth);
  }
  run.metrics = computeMetrics(run.steps, collisions, collision_time);
  run.metrics.contact_ticks = contact_ticks;
  run.metrics.person_touches = person_touches;
  run.metrics.person_touch_time = person_touch_time;
  run.metrics.crowd = !sc.crowd.empty();
  run.metrics.others_touches = others_touches;
  run.metrics.others_driven_into = others_driven_into;
  run.metrics.others_touch_time = others_touch_time;
  finishMetrics(run, sc, top_speed, h);
  return run;
}

}  // namespace followahead::sim
