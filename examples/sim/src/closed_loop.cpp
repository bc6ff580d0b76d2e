#include "followahead/sim/closed_loop.hpp"
#include "text.hpp"

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <mutex>
#include <random>
#include <sstream>
#include <stdexcept>
#include <thread>

#include <yaml-cpp/yaml.h>

namespace followahead::sim {

namespace fs = std::filesystem;

namespace {

std::vector<std::string> stringList(const YAML::Node& n, const std::string& where) {
  std::vector<std::string> out;
  if (!n) return out;
  if (!n.IsSequence()) throw std::runtime_error(where + ": must be a list");
  for (const auto& v : n) out.push_back(v.as<std::string>());
  return out;
}

}  // namespace

ClosedLoopSpec readClosedLoopSpec(const fs::path& file) {
  ClosedLoopSpec spec;
  spec.file = file;
  YAML::Node root;
  try {
    root = YAML::LoadFile(file.string());
  } catch (const YAML::Exception& e) {
    throw std::runtime_error(file.string() + ": " + e.what());
  }
  const std::string f = file.string();
  spec.methods = stringList(root["methods"], f + ": methods");
  spec.baseline = root["baseline"].as<std::string>("ahead");
  spec.default_method = root["default"].as<std::string>("");
  spec.seeds = root["seeds"].as<int>(3);
  spec.suite_nav_sees_person = root["nav_sees_person"].as<bool>(false);
  spec.nav_sees_person = spec.suite_nav_sees_person;
  spec.track_pick = stringList(root["track_pick"], f + ": track_pick");
  if (spec.methods.empty()) throw std::runtime_error(f + ": methods: list at least one method");
  if (std::find(spec.methods.begin(), spec.methods.end(), spec.baseline) == spec.methods.end())
    throw std::runtime_error(f + ": baseline '" + spec.baseline + "' is not in methods");
  if (!spec.default_method.empty() &&
      std::find(spec.methods.begin(), spec.methods.end(), spec.default_method) == spec.methods.end())
    throw std::runtime_error(f + ": default '" + spec.default_method + "' is not in methods");
  for (const std::string& m : spec.methods) {
    MethodSpec ms;
    if (!findMethod(m, ms)) throw std::runtime_error(f + ": methods: unknown method '" + m + "'");
  }
  if (const YAML::Node o = root["override"]) {
    if (o["robot_radius"]) spec.robot_radius = o["robot_radius"].as<double>();
    if (o["plan_margin"]) spec.plan_margin = o["plan_margin"].as<double>();
    if (o["drive"]) {
      const std::string d = o["drive"].as<std::string>();
      if (d == "nav_stack")
        spec.drive = DriveMode::NavStack;
      else if (d == "direct")
        spec.drive = DriveMode::Direct;
      else if (d == "path")
        spec.drive = DriveMode::Path;
      else
        throw std::runtime_error(f + ": override.drive: nav_stack, direct or path");
    }
    spec.real_tracker = o["real_tracker"].as<bool>(false);
  }
  if (const YAML::Node c = root["checks"]) {
    spec.checks.min_share_in_band = c["min_share_in_band"].as<double>(spec.checks.min_share_in_band);
    spec.checks.max_alpha_mean = c["max_alpha_mean_deg"].as<double>(spec.checks.max_alpha_mean);
    spec.checks.maps_reward_factor = c["maps_reward_factor"].as<double>(spec.checks.maps_reward_factor);
    if (c["compare_on_maps"])
      spec.checks.compare_on_maps = stringList(c["compare_on_maps"], f + ": checks.compare_on_maps");
    spec.checks.maps_family = c["maps_family"].as<std::string>(spec.checks.maps_family);
    spec.checks.tracks_family = c["tracks_family"].as<std::string>(spec.checks.tracks_family);
    spec.checks.gate = stringList(c["gate"], f + ": checks.gate");
    for (const std::string& g : spec.checks.gate) {
      static const char* kNames[] = {"contacts", "band",          "alpha",       "occlusion", "lost",
                                     "no_goal",  "tracks_reward", "maps_reward", "bound"};
      if (std::find(std::begin(kNames), std::end(kNames), g) == std::end(kNames))
        throw std::runtime_error(f + ": checks.gate: unknown check '" + g + "'");
    }
  }
  for (const auto& g : root["families"]) {
    ClosedLoopFamily fam;
    fam.id = g["id"].as<std::string>();
    fam.title = g["title"].as<std::string>(fam.id);
    fam.scenarios = stringList(g["scenarios"], f + ": families." + fam.id + ".scenarios");
    fam.in_suite = g["in_suite"].as<bool>(true);
    if (fam.scenarios.empty()) throw std::runtime_error(f + ": families." + fam.id + ": no scenarios");
    spec.families.push_back(fam);
  }
  if (spec.families.empty()) throw std::runtime_error(f + ": families: none");
  return spec;
}

void ClosedLoopTotals::add(const RunResult& run) {
  const RunMetrics& m = run.metrics;
  ++runs;
  steps += m.steps;
  contacts += m.collisions;
  contact_ticks += m.contact_ticks;
  person_touches += m.person_touches;
  person_touch_time += m.person_touch_time;
  crowd_runs += m.crowd;
  others_touches += m.others_touches;
  others_driven_into += m.others_driven_into;
  others_touch_time += m.others_touch_time;
  if (!run.steps.empty()) seconds += run.steps.back().t;
  for (std::size_t k = 1; k < run.steps.size(); ++k) {
    const StepRecord& s = run.steps[k];
    const bool band = s.distance >= 1.0 && s.distance <= 2.0;
    in_band += band;
    alpha_sum += s.alpha_deg;
    if (band) {
      (s.alpha_deg <= 45.0 ? band_front : s.alpha_deg <= 135.0 ? band_beside : band_behind) += 1;
    } else {
      (s.distance < 1.0 ? too_close : s.distance <= 4.0 ? too_far : far_off) += 1;
    }
    occluded += s.occluded;
    reward_sum += s.reward;
  }
  lost += m.lost;
  lost_keepable += m.lost_keepable;
  strandings += m.strandings;
  dithering += m.dithering_steps;
  no_goal += m.no_goal;
  holds += m.holds;
  for (const auto& [why, n] : m.hold_reasons) hold_reasons[why] += n;
  reversals += m.reversals;
  loops += m.loops;
  jerk_weighted += m.jerk_rms * m.steps;
  for (std::size_t k = 0; k + 1 < run.steps.size(); ++k)
    if (run.steps[k].plan_ms > 0) plan_ms.push_back(run.steps[k].plan_ms);
}

double ClosedLoopTotals::planMsQuantile(double q) const {
  if (plan_ms.empty()) return 0.0;
  std::vector<double> v = plan_ms;
  const auto i = std::min(v.size() - 1, static_cast<std::size_t>(q * static_cast<double>(v.size())));
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(i), v.end());
  return v[i];
}

namespace {

/// Steps a run may exceed its walk's bound by before the bound counts as wrong: the grid's optimum is a
/// close lower estimate of the continuous one, not a proof.
constexpr int kBoundSlackSteps = 2;

double boundSpeed(const ClosedLoopSpec& spec) { return spec.max_speed.value_or(NavStackConfig{}.max_speed); }

double formationBlocked(const Scenario& sc, const World& world) {
  int blocked = 0, n = 0;
  for (double t = 0.0; t <= sc.duration + 1e-9; t += sc.dt) {
    const TimedPose p = sc.person.poseAt(t);
    const Pose2D f{p.x + kAheadDistance * std::cos(p.theta), p.y + kAheadDistance * std::sin(p.theta),
                   p.theta};
    ++n;
    blocked += world.exactClearance(f.x, f.y, sc.robot.radius) < sc.robot.radius ||
               !world.lineOfSight(f, Pose2D{p.x, p.y, p.theta}, SightConfig{});
  }
  return n ? static_cast<double>(blocked) / n : 0.0;
}

}  // namespace

ClosedLoopResult runClosedLoop(const ClosedLoopSpec& spec, const BackendFactory& factory, int jobs) {
  const auto start = std::chrono::steady_clock::now();
  ClosedLoopResult out;
  struct Entry {
    std::string file;
    Scenario scenario;
    std::shared_ptr<const World> world;
    std::shared_ptr<const NavCostmap> costmap;
  };
  std::vector<Entry> entries;
  const fs::path dir = spec.file.parent_path();
  SimOptions defaults;
  if (spec.max_speed) {
    if (!(std::isfinite(*spec.max_speed) && *spec.max_speed > 0.0))
      throw std::invalid_argument("closed loop: max_speed must be a positive number of m/s");
    defaults.nav.max_speed = *spec.max_speed;
  }
  for (const std::optional<double>* v : {&spec.goal_min_move, &spec.goal_min_turn})
    if (*v && !(std::isfinite(**v) && **v >= 0.0))
      throw std::invalid_argument("closed loop: goal_min_move and goal_min_turn must be >= 0");
  if (spec.goal_min_move) defaults.bridge.goal_min_move = *spec.goal_min_move;
  if (spec.goal_min_turn) defaults.bridge.goal_min_turn = *spec.goal_min_turn;
  if (spec.foresight_horizon) {
    if (*spec.foresight_horizon < 3 || *spec.foresight_horizon > 40)
      throw std::invalid_argument("closed loop: foresight_horizon must be 3-40 steps");
    defaults.foresight_horizon = *spec.foresight_horizon;
  }
  defaults.nav.sees_person = spec.nav_sees_person;
  for (const ClosedLoopFamily& fam : spec.families) {
    for (const std::string& file : fam.scenarios) {
      Entry e;
      e.file = file;
      e.scenario = loadScenario(dir / file);
      if (spec.robot_radius) e.scenario.robot.radius = *spec.robot_radius;
      if (spec.plan_margin) e.scenario.robot.plan_margin = *spec.plan_margin;
      if (spec.drive) e.scenario.robot.drive = *spec.drive;
      if (spec.real_tracker) e.scenario.observation = ObservationSpec{};
      e.world = loadWorld(e.scenario);
      checkAgainstWorld(e.scenario, *e.world);
      e.costmap = std::make_shared<NavCostmap>(*e.world, e.scenario.robot.radius, defaults.nav);
      out.family_of[file] = fam.id;
      if (!fam.in_suite && (out.outside_suite.empty() || out.outside_suite.back() != fam.id))
        out.outside_suite.push_back(fam.id);
      out.formation_blocked[file] = formationBlocked(e.scenario, *e.world);
      entries.push_back(std::move(e));
    }
  }
  struct Task {
    std::size_t entry;
    std::string method;
    int seed;
  };
  std::vector<Task> tasks;
  for (std::size_t i = 0; i < entries.size(); ++i) {
    if (spec.bound_cells_per_step > 0) tasks.push_back({i, "", 0});  // the walk's bound
    for (const std::string& m : spec.methods)
      for (int s = 0; s < spec.seeds; ++s) tasks.push_back({i, m, s});
  }
  for (const Entry& e : entries)
    for (const std::string& m : spec.methods)
      out.runs[e.file][m].resize(static_cast<std::size_t>(spec.seeds));

  std::atomic<std::size_t> next{0};
  std::mutex mu;
  std::exception_ptr error;
  auto worker = [&] {
    std::map<std::size_t, std::unique_ptr<PlanBackend>> backends;  // one per scenario for this thread
    for (;;) {
      const std::size_t t = next++;
      if (t >= tasks.size()) return;
      const Task& task = tasks[t];
      const Entry& e = entries[task.entry];
      try {
        if (task.method.empty()) {
          FollowBoundConfig bc;
          bc.max_speed = defaults.nav.max_speed;
          bc.cells_per_step = spec.bound_cells_per_step;
          FollowBound b = followBound(e.scenario, *e.world, bc);
          std::lock_guard<std::mutex> lock(mu);
          out.bound[e.file] = std::move(b);
          continue;
        }
        MethodSpec method;
        findMethod(task.method, method);
        PlanBackend* backend = nullptr;
        if (method.plans()) {
          auto& b = backends[task.entry];
          if (!b) b = factory(e.scenario, e.world);
          backend = b.get();
        }
        SimOptions so;
        so.nav = defaults.nav;
        so.bridge = defaults.bridge;
        so.foresight_horizon = defaults.foresight_horizon;
        so.seed = static_cast<std::uint64_t>(spec.first_seed + task.seed);
        so.costmap = e.costmap;
        RunResult r = simulate(e.scenario, *e.world, backend, method, so);
        std::lock_guard<std::mutex> lock(mu);
        out.runs[e.file][task.method][static_cast<std::size_t>(task.seed)] = std::move(r);
      } catch (...) {
        std::lock_guard<std::mutex> lock(mu);
        if (!error) error = std::current_exception();
        next = tasks.size();
        return;
      }
    }
  };
  std::vector<std::thread> pool;
  for (int j = 0; j < std::max(1, jobs); ++j) pool.emplace_back(worker);
  for (auto& th : pool) th.join();
  if (error) std::rethrow_exception(error);
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return out;
}

bool inFamily(const ClosedLoopResult& result, const std::string& file, const std::string& family) {
  const std::string& of = result.family_of.at(file);
  if (!family.empty()) return of == family;
  return std::find(result.outside_suite.begin(), result.outside_suite.end(), of) ==
         result.outside_suite.end();
}

FollowBoundTotals boundTotals(const ClosedLoopResult& result, const std::string& family) {
  FollowBoundTotals t;
  for (const auto& [file, bound] : result.bound)
    if (inFamily(result, file, family)) t.add(bound);
  return t;
}

ClosedLoopTotals totals(const ClosedLoopResult& result, const std::string& family,
                        const std::string& method) {
  ClosedLoopTotals t;
  for (const auto& [file, by_method] : result.runs) {
    if (!inFamily(result, file, family)) continue;
    const auto it = by_method.find(method);
    if (it == by_method.end()) continue;
    for (const RunResult& r : it->second) t.add(r);
  }
  return t;
}

namespace {

// The sums the pooled figures are ratios of, per walk and method.
struct WalkSums {
  double steps = 0, in_band = 0, alpha = 0, occluded = 0, lost_keepable = 0, reward = 0;
  WalkSums& operator+=(const WalkSums& o) {
    steps += o.steps, in_band += o.in_band, alpha += o.alpha, occluded += o.occluded;
    lost_keepable += o.lost_keepable, reward += o.reward;
    return *this;
  }
};

WalkSums sumsOf(const std::vector<RunResult>& runs, std::size_t n) {
  ClosedLoopTotals t;
  for (std::size_t i = 0; i < n; ++i) t.add(runs[i]);
  return {static_cast<double>(t.steps),    static_cast<double>(t.in_band),       t.alpha_sum,
          static_cast<double>(t.occluded), static_cast<double>(t.lost_keepable), t.reward_sum};
}

// The five figures of a - b, each a ratio of pooled sums as in the tables.
std::array<double, 5> figures(const WalkSums& a, const WalkSums& b) {
  const auto ratio = [](double x, double n) { return n > 0 ? x / n : 0.0; };
  return {ratio(a.in_band, a.steps) - ratio(b.in_band, b.steps),
          ratio(a.alpha, a.steps) - ratio(b.alpha, b.steps),
          ratio(a.occluded, a.steps) - ratio(b.occluded, b.steps), a.lost_keepable - b.lost_keepable,
          ratio(a.reward, a.steps) - ratio(b.reward, b.steps)};
}

}  // namespace

PairedDifferences pairedDifferences(const ClosedLoopResult& result, const std::string& family,
                                    const std::string& method, const std::string& reference, int resamples) {
  PairedDifferences out;
  std::vector<std::pair<WalkSums, WalkSums>> walks;
  for (const auto& [file, by_method] : result.runs) {
    if (!inFamily(result, file, family)) continue;
    const auto a = by_method.find(method), b = by_method.find(reference);
    if (a == by_method.end() || b == by_method.end()) continue;
    const std::size_t n = std::min(a->second.size(), b->second.size());
    if (n == 0) continue;
    walks.emplace_back(sumsOf(a->second, n), sumsOf(b->second, n));
    out.runs += static_cast<int>(n);
  }
  out.walks = static_cast<int>(walks.size());
  if (walks.empty()) return out;
  PairedDifference* fields[5] = {&out.share_in_band, &out.alpha_mean, &out.share_occluded, &out.lost_keepable,
                                 &out.reward_per_step};
  WalkSums all_a, all_b;
  for (const auto& [a, b] : walks) all_a += a, all_b += b;
  const std::array<double, 5> value = figures(all_a, all_b);
  std::array<std::vector<double>, 5> draws;
  std::mt19937_64 rng(20231001);  // fixed: the same runs give the same intervals
  std::uniform_int_distribution<std::size_t> pick(0, walks.size() - 1);
  for (int r = 0; r < std::max(1, resamples); ++r) {
    WalkSums a, b;
    for (std::size_t i = 0; i < walks.size(); ++i) {
      const auto& w = walks[pick(rng)];
      a += w.first, b += w.second;
    }
    const std::array<double, 5> f = figures(a, b);
    for (std::size_t k = 0; k < 5; ++k) draws[k].push_back(f[k]);
  }
  for (std::size_t k = 0; k < 5; ++k) {
    std::vector<double>& d = draws[k];
    std::sort(d.begin(), d.end());
    const auto at = [&](double q) {
      return d[std::min(d.size() - 1, static_cast<std::size_t>(q * static_cast<double>(d.size())))];
    };
    *fields[k] = {value[k], at(0.025), at(0.975)};
  }
  return out;
}

namespace {

std::string row(const std::string& label, const ClosedLoopTotals& t, bool others) {
  std::ostringstream s;
  s << "| " << label << " | " << t.contacts << " | " << fmt("%.1f %%", 100.0 * t.sharePersonTouched()) << " ("
    << t.person_touches << ") | ";
  if (others)
    s << fmt("%.1f %%", 100.0 * t.shareOthersTouched()) << " (" << t.others_touches << " / "
      << t.others_driven_into << ") | ";
  s << fmt("%.1f %%", 100.0 * t.shareInBand()) << " | " << fmt("%.1f", t.alphaMean()) << " | "
    << fmt("%.1f %%", 100.0 * t.shareOccluded()) << " | " << t.lost << " (" << t.lost_keepable << ") | "
    << t.strandings << " | " << fmt("%.1f %%", 100.0 * t.share(t.dithering)) << " | "
    << fmt("%.3f", t.rewardPerStep()) << " | " << t.no_goal << " / " << t.holds << " | " << t.reversals
    << " | " << t.loops << " | " << fmt("%.2f", t.jerk()) << " | "
    << (t.plan_ms.empty() ? std::string("-")
                          : fmt("%.2f", t.planMsQuantile(0.5)) + " / " + fmt("%.2f", t.planMsQuantile(0.95)))
    << " |\n";
  return s.str();
}

std::string header(bool others) {
  return std::string("| method | contacts | touching the person (entries) | ") +
         (others ? "touching others (entries / driven into) | " : "") +
         "time at 1-2 m | mean \\|alpha\\| (deg) | occluded | lost (keepable) | stranded | dithering | "
         "reward/step | "
         "no-goal "
         "answers / "
         "holds | reversals | loops | jerk (m/s³, RMS) | plan ms p50 / p95 |\n" +
         (others ? "|---" : "") + "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
}

}  // namespace

std::string closedLoopMarkdown(const ClosedLoopSpec& spec, const ClosedLoopResult& result, int& failed) {
  std::ostringstream md, checks;
  const ClosedLoopChecks& c = spec.checks;
  const std::string& def = spec.default_method;
  auto check = [&](const char* name, bool ok, const std::string& text) {
    const bool gated = std::find(c.gate.begin(), c.gate.end(), name) != c.gate.end();
    failed += gated && !ok;
    checks << "- " << (ok ? "PASS" : gated ? "**FAIL**" : "**FAIL (open)**") << ": " << text << "\n";
  };
  if (!def.empty()) {
    const ClosedLoopTotals all = totals(result, "", def);
    const ClosedLoopTotals base_all = totals(result, "", spec.baseline);
    check("contacts", all.contacts == 0,
          "`" + def + "`: no contact over the suite (" + std::to_string(all.contacts) + ")");
    check("band", all.shareInBand() >= c.min_share_in_band,
          "`" + def + "`: time at 1-2 m " + fmt("%.1f %%", 100 * all.shareInBand()) +
              " >= " + fmt("%.0f %%", 100 * c.min_share_in_band) + " over the suite");
    check("alpha", all.alphaMean() <= c.max_alpha_mean,
          "`" + def + "`: mean |alpha| " + fmt("%.1f", all.alphaMean()) +
              " deg <= " + fmt("%.0f", c.max_alpha_mean) + " deg over the suite");
    check("occlusion", all.shareOccluded() <= base_all.shareOccluded(),
          "`" + def + "`: occluded " + fmt("%.1f %%", 100 * all.shareOccluded()) + " <= the baseline's " +
              fmt("%.1f %%", 100 * base_all.shareOccluded()));
    check("lost", all.lost_keepable == 0,
          "`" + def + "`: no lost event where a walking robot could have kept up (" +
              std::to_string(all.lost_keepable) + " of " + std::to_string(all.lost) + ")");
    check("no_goal", all.no_goal == 0,
          "`" + def + "`: no answer without a goal for a robot out of contact (" +
              std::to_string(all.no_goal) + ")");
    const ClosedLoopTotals tr = totals(result, c.tracks_family, def);
    const ClosedLoopTotals tr_base = totals(result, c.tracks_family, spec.baseline);
    check("tracks_reward", tr.rewardPerStep() >= tr_base.rewardPerStep(),
          "`" + def + "`: reward/step on the tracks " + fmt("%.3f", tr.rewardPerStep()) +
              " >= the baseline's " + fmt("%.3f", tr_base.rewardPerStep()));
    double best = -1e9;
    std::string best_name;
    for (const std::string& m : c.compare_on_maps) {
      const ClosedLoopTotals t = totals(result, c.maps_family, m);
      if (t.runs == 0) continue;  // not in this run (--methods): it has no reward to beat
      if (t.rewardPerStep() > best) best = t.rewardPerStep(), best_name = m;
    }
    const double maps = totals(result, c.maps_family, def).rewardPerStep();
    if (best_name.empty()) {
      checks << "- not checked: `" << def
             << "`'s reward/step on the maps against the best of the baseline, mcts "
             << "and drl (none of them ran on the maps)\n";
    } else {
      const double need = best >= 0 ? c.maps_reward_factor * best : best / c.maps_reward_factor;
      check("maps_reward", maps >= need,
            "`" + def + "`: reward/step on the maps " + fmt("%.3f", maps) +
                " >= " + fmt("%.2f", c.maps_reward_factor) + " x the best of the baseline, mcts and drl (" +
                best_name + " " + fmt("%.3f", best) + ")");
    }
  }
  if (!result.bound.empty()) {
    // A real robot is a unicycle under the bound's limits, so a run above its walk's bound is a wrong bound.
    int above = 0, runs = 0;
    std::string worst;
    for (const auto& [file, by_method] : result.runs) {
      const auto b = result.bound.find(file);
      if (b == result.bound.end() || b->second.value.empty()) continue;
      for (const auto& [m, rs] : by_method)
        for (const RunResult& r : rs) {
          ++runs;
          const double in_band = r.metrics.share_in_band * r.metrics.steps;
          if (in_band > b->second.value.front() + kBoundSlackSteps + 1e-9) {
            ++above;
            if (worst.empty()) worst = "; first: `" + m + "` on " + fs::path(file).stem().string();
          }
        }
    }
    check("bound", above == 0,
          "no run is at 1-2 m for more steps than its walk's bound allows (+" +
              std::to_string(kBoundSlackSteps) + "): " + std::to_string(above) + " of " +
              std::to_string(runs) + " runs" + worst);
  }
  if (spec.max_speed)
    md << "**The robot base's top speed is " << fmt("%.2f", *spec.max_speed) << " m/s here, not the suite's "
       << fmt("%.2f", NavStackConfig{}.max_speed)
       << " m/s (`--max-speed`): a what-if, not the suite's figures.**\n\n";
  if (spec.nav_sees_person && !spec.suite_nav_sees_person)
    md << "**The navigation stack's costmap sees the person here (it plans round them, replans every "
       << fmt("%.1f", NavStackConfig{}.replan_period)
       << " s and stops short of them; `--nav-sees-person`): a what-if, not the suite's figures.**\n\n";
  if (!spec.nav_sees_person && spec.suite_nav_sees_person)
    md << "**The navigation stack plans over the map alone here, blind to the person (`--nav-blind`): a "
          "what-if, not the suite's figures.**\n\n";
  if (spec.foresight_horizon)
    md << "**The `dp_` rows look " << fmt("%.1f", *spec.foresight_horizon * 0.5) << " s ahead here, not "
       << fmt("%.1f", ForesightConfig{}.horizon * 0.5)
       << " s (`--foresight-steps`): a what-if, not the suite's figures.**\n\n";
  if (spec.goal_min_move || spec.goal_min_turn) {
    const BridgeSpec stock;
    md << "**fa-bridge re-sends a goal only when it moved "
       << fmt("%.2f", spec.goal_min_move.value_or(stock.goal_min_move)) << " m or turned "
       << fmt("%.1f", spec.goal_min_turn.value_or(stock.goal_min_turn) * 180.0 / M_PI) << " deg here, not "
       << fmt("%.2f", stock.goal_min_move) << " m or " << fmt("%.1f", stock.goal_min_turn * 180.0 / M_PI)
       << " deg (`--goal-min-move`, `--goal-min-turn-deg`): a what-if, not the suite's figures.**\n\n";
  }
  md << checks.str() << "\n";
  auto table = [&](const std::string& family, const std::string& title) {
    bool others = false;  // a column for touching the others where there are any
    for (const std::string& m : spec.methods) others |= totals(result, family, m).crowd_runs > 0;
    md << "**" << title << "**\n\n" << header(others);
    for (const std::string& m : spec.methods) {
      std::string label =
          m == spec.baseline ? "baseline: `" + m + "` (1.5 m ahead + nav stack)" : "`" + m + "`";
      if (m == def) label += " (default)";
      md << row(label, totals(result, family, m), others);
    }
    md << "\n";
  };
  for (const ClosedLoopFamily& fam : spec.families)
    if (fam.in_suite) table(fam.id, fam.title);
  table("", "The whole suite");
  for (const ClosedLoopFamily& fam : spec.families)
    if (!fam.in_suite) table(fam.id, fam.title + " (outside the whole suite and its checks)");
  // Where each method spends its time: the band's share split by |alpha|, and the rest by how far off. Every
  // method over the whole suite; per family the baseline and the default.
  md << "**Where the time goes** (share of the scored steps by the true distance and \\|alpha\\|: at 1-2 m "
        "in front (\\|alpha\\| <= 45 deg), beside (45-135 deg) or behind (above 135 deg); out of the band "
        "closer than 1 m, at 2-4 m or farther than 4 m; a row adds up to 100 %)\n\n"
     << "| walks | method | at 1-2 m in front | at 1-2 m beside | at 1-2 m behind | closer than 1 m | "
        "2-4 m | farther than 4 m |\n|---|---|---|---|---|---|---|---|\n";
  const auto where = [&](const std::string& walks, const std::string& family, const std::string& m) {
    const ClosedLoopTotals t = totals(result, family, m);
    if (t.steps == 0) return;
    std::string label = m == spec.baseline ? "baseline: `" + m + "`" : "`" + m + "`";
    if (m == def) label += " (default)";
    md << "| " << walks << " | " << label;
    for (long n : {t.band_front, t.band_beside, t.band_behind, t.too_close, t.too_far, t.far_off})
      md << " | " << fmt("%.1f %%", 100.0 * t.share(n));
    md << " |\n";
  };
  for (const std::string& m : spec.methods) where("the whole suite", "", m);
  for (const ClosedLoopFamily& fam : spec.families) {
    where(fam.id, fam.id, spec.baseline);
    if (def != spec.baseline) where(fam.id, fam.id, def);
  }
  md << "\n";
  if (!def.empty()) {
    // How far each row is from the default beyond the noise of which walks and seeds were drawn: a 0.4
    // point difference in time at 1-2 m over three seeds says nothing unless its interval excludes 0.
    const int kResamples = 2000;
    md << "**Against the default, paired** (each row minus `" << def
       << "` on the same walks and seeds; in brackets a 95 % interval from " << kResamples
       << " resamples of the walks, each walk with all its seeds: a difference whose interval spans 0 is "
          "one another draw of walks could reverse)\n\n"
       << "| method | time at 1-2 m (points) | mean \\|alpha\\| (deg) | occluded (points) | keepable lost "
          "events | reward/step, "
       << c.maps_family << " | reward/step, " << c.tracks_family << " |\n|---|---|---|---|---|---|---|\n";
    const auto cell = [](const PairedDifference& d, double scale, const char* f) {
      return fmt(f, scale * d.value) + " [" + fmt(f, scale * d.low) + ", " + fmt(f, scale * d.high) + "]";
    };
    for (const std::string& m : spec.methods) {
      if (m == def) continue;
      const PairedDifferences all = pairedDifferences(result, "", m, def, kResamples);
      if (all.walks == 0) continue;
      const PairedDifferences maps = pairedDifferences(result, c.maps_family, m, def, kResamples);
      const PairedDifferences tracks = pairedDifferences(result, c.tracks_family, m, def, kResamples);
      md << "| " << (m == spec.baseline ? "baseline: `" + m + "`" : "`" + m + "`") << " | "
         << cell(all.share_in_band, 100.0, "%+.1f") << " | " << cell(all.alpha_mean, 1.0, "%+.1f") << " | "
         << cell(all.share_occluded, 100.0, "%+.1f") << " | " << cell(all.lost_keepable, 1.0, "%+.0f")
         << " | " << (maps.walks ? cell(maps.reward_per_step, 1.0, "%+.3f") : std::string("-")) << " | "
         << (tracks.walks ? cell(tracks.reward_per_step, 1.0, "%+.3f") : std::string("-")) << " |\n";
    }
    md << "\n";
  }
  if (!result.bound.empty()) {
    md << "**What no planner could beat** (each walk's offline optimum: a robot that knows the person's "
          "whole walk and moves anywhere at "
       << fmt("%.2f", boundSpeed(spec)) << " m/s with no heading and no acceleration limit, its footprint "
       << "off the obstacles, on a grid of "
       << fmt("%.3f", boundSpeed(spec) * 0.5 / spec.bound_cells_per_step)
       << " m; `fa-sim closed-loop --bound-cells` for a finer grid. The least mean \\|alpha\\| and the most "
          "time at 1-2 m under a limit on the other are Lagrangian bounds over "
       << "several optima)\n\n"
       << "| walks | time at 1-2 m: the most | mean \\|alpha\\| (deg) at "
       << fmt("%.0f %%", 100 * c.min_share_in_band)
       << " at 1-2 m: the least | time at 1-2 m at mean \\|alpha\\| <= " << fmt("%.0f", c.max_alpha_mean)
       << " deg: the most |";
    if (!def.empty()) md << " `" << def << "`: time at 1-2 m, mean \\|alpha\\| |";
    md << "\n|---|---|---|---|" << (def.empty() ? "" : "---|") << "\n";
    auto boundRow = [&](const std::string& family, const std::string& label) {
      const FollowBoundTotals b = boundTotals(result, family);
      const double least = b.minAlphaAtShare(c.min_share_in_band);
      md << "| " << label << " | " << fmt("%.1f %%", 100 * b.maxShareInBand()) << " | "
         << (std::isfinite(least) ? fmt("%.1f", least) : std::string("none reaches it")) << " | "
         << fmt("%.1f %%", 100 * b.maxShareAtAlpha(c.max_alpha_mean)) << " |";
      if (!def.empty()) {
        const ClosedLoopTotals t = totals(result, family, def);
        md << " " << fmt("%.1f %%", 100 * t.shareInBand()) << ", " << fmt("%.1f", t.alphaMean()) << " |";
      }
      md << "\n";
    };
    for (const ClosedLoopFamily& fam : spec.families) boundRow(fam.id, fam.id);
    boundRow("", "the whole suite");
    md << "\n";
  }
  // Per walk: the default against the baseline, and how much the walk hides the person from the formation.
  md << "**Per walk** (mean over the seeds; `formation blocked`: share of the walk at which the point 1.5 m "
        "straight ahead of the person is in an obstacle or out of the person's sight, a property of the "
        "walk)\n\n"
     << "| walk | family | formation blocked | at 1-2 m: the most any planner could | baseline: at 1-2 m, "
        "reward/step, occluded |";
  if (!def.empty()) md << " `" << def << "`: at 1-2 m, reward/step, occluded |";
  md << "\n|---|---|---|---|---|" << (def.empty() ? "" : "---|") << "\n";
  for (const ClosedLoopFamily& fam : spec.families) {
    for (const std::string& file : fam.scenarios) {
      md << "| " << fs::path(file).stem().string() << " | " << fam.id << " | "
         << fmt("%.0f %%", 100 * result.formation_blocked.at(file)) << " | ";
      const auto b = result.bound.find(file);
      md << (b == result.bound.end() || b->second.steps == 0
                 ? std::string("-")
                 : fmt("%.0f %%", 100 * b->second.value.front() / b->second.steps))
         << " |";
      for (const std::string& m : {spec.baseline, def}) {
        if (m.empty()) continue;
        ClosedLoopTotals t;
        for (const RunResult& r : result.runs.at(file).at(m)) t.add(r);
        md << " " << fmt("%.0f %%", 100 * t.shareInBand()) << ", " << fmt("%.2f", t.rewardPerStep()) << ", "
           << fmt("%.0f %%", 100 * t.shareOccluded()) << " |";
      }
      md << "\n";
    }
  }
  // Why the robot got no goal, by method.
  md << "\n**Holds by reason** (plan steps at which the robot was given no goal)\n\n| method | reasons "
        "|\n|---|---|\n";
  for (const std::string& m : spec.methods) {
    const ClosedLoopTotals t = totals(result, "", m);
    md << "| `" << m << "` | ";
    if (t.hold_reasons.empty()) md << "none";
    bool first = true;
    for (const auto& [why, n] : t.hold_reasons) {
      md << (first ? "" : "; ") << why << ": " << n;
      first = false;
    }
    md << " |\n";
  }
  return md.str();
}

std::string closedLoopCsv(const ClosedLoopResult& result) {
  std::ostringstream out;
  out << "family," << metricsCsvHeader()
      << ",reward_mean,contact_ticks,person_touches,person_touch_s,lost,lost_keepable,holds,reversals,loops,"
         "jerk_rms,others_touches,others_driven_into,others_touch_s,strandings,dithering_steps\n";
  for (const auto& [file, by_method] : result.runs) {
    for (const auto& [method, runs] : by_method) {
      for (const RunResult& r : runs) {
        const RunMetrics& m = r.metrics;
        out << result.family_of.at(file) << "," << metricsCsvRow(r) << "," << fmt("%.4f", m.reward_mean)
            << "," << m.contact_ticks << "," << m.person_touches << "," << fmt("%.2f", m.person_touch_time)
            << "," << m.lost << "," << m.lost_keepable << "," << m.holds << "," << m.reversals << ","
            << m.loops << "," << fmt("%.3f", m.jerk_rms) << "," << m.others_touches << ","
            << m.others_driven_into << "," << fmt("%.2f", m.others_touch_time) << "," << m.strandings << ","
            << m.dithering_steps << "\n";
      }
    }
  }
  return out.str();
}

}  // namespace followahead::sim
