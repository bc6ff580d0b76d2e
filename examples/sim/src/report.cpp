#include "followahead/sim/report.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>
#include <thread>

#include <yaml-cpp/yaml.h>

#include "followahead/io/weights_io.hpp"
#include "followahead/sim/closed_loop.hpp"
#include "followahead/sim/figure.hpp"
#include "followahead/sim/predictor_bench.hpp"
#include "text.hpp"

namespace followahead::sim {

namespace fs = std::filesystem;

namespace {

// "17.0 s of 18.7 s" for formationReachTime's answer, or "not within 18.7 s".
std::string reachText(double reach, double duration) {
  return std::isfinite(reach) ? fmt("%.1f", reach) + " s of " + fmt("%.1f", duration) + " s"
                              : "not within " + fmt("%.1f", duration) + " s";
}

std::string readText(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

}  // namespace

void writeStepsCsv(const RunResult& run, const fs::path& path) {
  if (path.has_parent_path()) fs::create_directories(path.parent_path());
  std::ofstream out(path);
  out << "t,robot_x,robot_y,robot_theta,person_x,person_y,person_theta,distance,alpha_deg,alpha_signed_deg,"
         "reward,"
         "occluded,collision,has_goal,goal_x,goal_y,goal_theta,plan_ms,expansions,nodes\n";
  char buf[512];
  for (const StepRecord& s : run.steps) {
    std::snprintf(
        buf, sizeof buf,
        "%.2f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.2f,%.2f,%.4f,%d,%d,%d,%.4f,%.4f,%.4f,%.3f,%d,%d\n", s.t,
        s.robot.x, s.robot.y, s.robot.theta, s.person.x, s.person.y, s.person.theta, s.distance, s.alpha_deg,
        s.alpha_signed_deg, s.reward, s.occluded, s.in_collision, s.has_goal, s.goal.x, s.goal.y,
        s.goal.theta, s.plan_ms, s.expansions, s.nodes);
    out << buf;
  }
}

std::string metricsCsvHeader() {
  return "scenario,method,seed,backend,steps,reward_sum,distance_mean,distance_std,alpha_mean,alpha_std,"
         "alpha_signed_mean,alpha_signed_std,share_in_band,collisions,collision_time_s,share_occluded,no_"
         "goal,"
         "plan_ms_mean,plan_ms_p50,plan_ms_p95,plan_ms_max";
}

std::string metricsCsvRow(const RunResult& r) {
  const RunMetrics& m = r.metrics;
  char buf[768];
  std::snprintf(
      buf, sizeof buf,
      "%s,%s,%llu,%s,%d,%.4f,%.4f,%.4f,%.3f,%.3f,%.3f,%.3f,%.4f,%d,%.2f,%.4f,%d,%.3f,%.3f,%.3f,%.3f",
      r.scenario.c_str(), r.method.c_str(), static_cast<unsigned long long>(r.seed), r.backend.c_str(),
      m.steps, m.reward_sum, m.distance_mean, m.distance_std, m.alpha_mean, m.alpha_std, m.alpha_signed_mean,
      m.alpha_signed_std, m.share_in_band, m.collisions, m.collision_time, m.share_occluded, m.no_goal,
      m.plan_ms_mean, m.plan_ms_p50, m.plan_ms_p95, m.plan_ms_max);
  return buf;
}

namespace {

struct RunEntry {
  std::string scenario_file;
  std::string label;
  std::map<std::string, std::string> paper;  ///< method -> the paper's figure, as printed
  std::string pair;  ///< figure drawn beside this entry's (same method), e.g. without obstacle
};

struct Group {
  std::string id, title, table, text, paper_figure;
  int seeds = 0;  ///< seeds of random methods in this group; 0: ReportOptions::seeds
  std::vector<std::string> methods;
  std::vector<std::string> figure_methods;
  std::vector<RunEntry> runs;
};

/// Results of one (scenario, method): one run per seed.
struct Cell {
  std::vector<RunResult> runs;
  double mean(double RunMetrics::*f) const {
    double s = 0;
    for (const RunResult& r : runs) s += r.metrics.*f;
    return runs.empty() ? 0.0 : s / static_cast<double>(runs.size());
  }
  double stdev(double RunMetrics::*f) const {
    const double m = mean(f);
    double s = 0;
    for (const RunResult& r : runs) s += (r.metrics.*f - m) * (r.metrics.*f - m);
    return runs.empty() ? 0.0 : std::sqrt(s / static_cast<double>(runs.size()));
  }
  int collisions() const {
    int c = 0;
    for (const RunResult& r : runs) c += r.metrics.collisions;
    return c;
  }
  int runsWithCollision() const {
    int c = 0;
    for (const RunResult& r : runs) c += r.metrics.collisions > 0;
    return c;
  }
  /// The run whose reward is the median (for figures of random methods).
  const RunResult& median() const {
    std::vector<std::size_t> idx(runs.size());
    for (std::size_t i = 0; i < idx.size(); ++i) idx[i] = i;
    std::sort(idx.begin(), idx.end(), [&](std::size_t a, std::size_t b) {
      return runs[a].metrics.reward_sum < runs[b].metrics.reward_sum;
    });
    return runs[idx[idx.size() / 2]];
  }
};

std::vector<std::string> strings(const YAML::Node& n) {
  std::vector<std::string> out;
  if (n && n.IsSequence())
    for (const auto& v : n) out.push_back(v.as<std::string>());
  return out;
}

std::vector<Group> readSuite(const fs::path& file) {
  YAML::Node root = YAML::LoadFile(file.string());
  std::vector<Group> groups;
  for (const auto& g : root["groups"]) {
    Group gr;
    gr.id = g["id"].as<std::string>();
    gr.title = g["title"].as<std::string>();
    gr.table = g["table"].as<std::string>("runs");
    gr.text = g["text"].as<std::string>("");
    gr.paper_figure = g["paper_figure"].as<std::string>("");
    gr.seeds = g["seeds"].as<int>(0);
    gr.methods = strings(g["methods"]);
    gr.figure_methods = strings(g["figure_methods"]);
    if (gr.figure_methods.empty()) gr.figure_methods = gr.methods;
    for (const auto& r : g["runs"]) {
      RunEntry e;
      e.scenario_file = r["scenario"].as<std::string>();
      e.label = r["label"].as<std::string>(e.scenario_file);
      e.pair = r["pair"].as<std::string>("");
      if (r["paper"])
        for (const auto& kv : r["paper"]) e.paper[kv.first.as<std::string>()] = kv.second.as<std::string>();
      gr.runs.push_back(e);
    }
    groups.push_back(gr);
  }
  return groups;
}

std::string pm(const Cell& c, double RunMetrics::*f, const char* format) {
  if (c.runs.size() <= 1) return fmt(format, c.mean(f));
  return fmt(format, c.mean(f)) + " ± " + fmt(format, c.stdev(f));
}

std::string pmWithin(const RunResult& r, double mean, double sd, const char* format) {
  (void)r;
  return fmt(format, mean) + " ± " + fmt(format, sd);
}

}  // namespace

int generateReport(const ReportOptions& opt, const BackendFactory& factory,
                   std::shared_ptr<const QNet> qnet) {
  const auto t_start = std::chrono::steady_clock::now();
  const std::vector<Group> groups = readSuite(opt.scenarios_dir / "suite.yaml");
  fs::create_directories(opt.out_dir / "figures");
  fs::create_directories(opt.out_dir / "steps");

  // Every (scenario file, method) once, even when several groups show it.
  std::map<std::string, std::map<std::string, Cell>> cells;
  std::map<std::string, Scenario> scenarios;
  std::map<std::string, std::string> label_of;  // the first group's label of each scenario file
  std::map<std::string, std::shared_ptr<const World>> worlds;
  std::ofstream runs_csv(opt.out_dir / "runs.csv");
  runs_csv << metricsCsvHeader() << "\n";
  for (const Group& g : groups) {
    for (const RunEntry& e : g.runs) {
      if (!scenarios.count(e.scenario_file)) {
        Scenario sc = loadScenario(opt.scenarios_dir / e.scenario_file);
        auto world = loadWorld(sc);
        checkAgainstWorld(sc, *world);
        scenarios[e.scenario_file] = sc;
        label_of[e.scenario_file] = e.label;
        worlds[e.scenario_file] = world;
      }
      const Scenario& sc = scenarios[e.scenario_file];
      auto world = worlds[e.scenario_file];
      std::unique_ptr<PlanBackend> backend;
      for (const std::string& mname : g.methods) {
        if (cells[e.scenario_file].count(mname)) continue;
        MethodSpec method;
        if (!findMethod(mname, method)) throw std::runtime_error("suite.yaml: unknown method " + mname);
        if (!backend && !method.stand) backend = factory(sc, world);
        Cell& cell = cells[e.scenario_file][mname];
        const int seeds = method.random ? (g.seeds > 0 ? std::min(g.seeds, opt.seeds) : opt.seeds) : 1;
        cell.runs.resize(static_cast<std::size_t>(seeds));
        if (seeds == 1 || opt.jobs <= 1) {
          for (int s = 0; s < seeds; ++s) {
            SimOptions so;
            so.seed = static_cast<std::uint64_t>(s);
            cell.runs[static_cast<std::size_t>(s)] = simulate(sc, *world, backend.get(), method, so);
          }
        } else {
          // Seeds split over threads, each with its own backend (a Planner serves one thread).
          std::vector<std::thread> pool;
          std::vector<std::exception_ptr> errors(static_cast<std::size_t>(opt.jobs));
          for (int j = 0; j < opt.jobs; ++j) {
            pool.emplace_back([&, j] {
              try {
                auto own = factory(sc, world);
                for (int s = j; s < seeds; s += opt.jobs) {
                  SimOptions so;
                  so.seed = static_cast<std::uint64_t>(s);
                  cell.runs[static_cast<std::size_t>(s)] = simulate(sc, *world, own.get(), method, so);
                }
              } catch (...) {
                errors[static_cast<std::size_t>(j)] = std::current_exception();
              }
            });
          }
          for (auto& t : pool) t.join();
          for (auto& err : errors)
            if (err) std::rethrow_exception(err);
        }
        for (const RunResult& r : cell.runs) runs_csv << metricsCsvRow(r) << "\n";
        std::cerr << "  " << sc.name << " / " << mname << ": " << seeds << " run(s), reward "
                  << fmt("%.2f", cell.mean(&RunMetrics::reward_sum)) << "\n";
      }
    }
  }

  // Figures: per (scenario, method) the (median) run; steps CSV beside it.
  auto figureOf = [&](const std::string& file, const std::string& method) {
    const Cell& c = cells.at(file).at(method);
    const RunResult& r = c.median();
    FigureOptions fo;
    fo.arrows_at = scenarios.at(file).arrows_at;
    fo.title = scenarios.at(file).name + "  [" + method +
               (c.runs.size() > 1 ? ", median seed " + std::to_string(r.seed) : "") + "]";
    writeStepsCsv(r, opt.out_dir / "steps" / (scenarios.at(file).name + "__" + method + ".csv"));
    return drawRun(r, *worlds.at(file), fo);
  };

  int failed = 0;
  std::ostringstream md;
  std::ostringstream checks;
  md << "# fa-sim report: reproducing Section IV of the paper\n\n"
     << "Generated by `scripts/report.sh` (fa-sim report). Do not edit by hand: edit `examples/scenarios/` "
        "or the "
        "simulator and regenerate. The paper is \"An MCTS-DRL Based Obstacle and Occlusion Avoidance "
        "Methodology in "
        "Robotic Follow-Ahead Applications\" (Leisiazar, Park, Lim, Chen; IROS 2023); its figures are not in "
        "our copy "
        "of the paper, so each section names the figure it corresponds to and quotes its caption's "
        "claim.\n\n";
  md << "- Weights: `" << opt.weights_file.filename().string() << "`";
  if (fs::exists(opt.weights_file))
    md << ", SHA-256 `" << io::sha256Hex(readText(opt.weights_file)).substr(0, 16) << "…`";
  md << "\n";
  if (qnet) {
    for (const auto& [k, v] : qnet->weights().metadata) md << "  - " << k << ": " << v << "\n";
  }
  if (!opt.weights_note.empty()) md << "- **Note on the weights:** " << opt.weights_note << "\n";
  md << "- Simulator: plan every 0.5 s from the true robot pose and 3 s of observed person poses (10 Hz); "
        "the robot "
        "drives at 20 Hz straight at the returned goal on the plan's clock (the tree's path where that line "
        "is blocked) "
        "with v in [0.5, 0.65] m/s (or standing within 0.15 m of the goal), |omega| <= 2 rad/s; without a "
        "goal it turns in "
        "place towards the person (a rotate recovery); the planner plans with the radius plus a 0.1 m safety "
        "margin (and "
        "plans a robot inside the margin out of it); a move into an obstacle (clearance < robot radius 0.3 "
        "m) is blocked and counted as a "
        "contact. Scores use the true poses at each 0.5 s step (eq. 1).\n"
     << "- Random methods (`mcts`) run over " << opt.seeds
     << " seeds, as the paper does (mean ± std over seeds); "
        "`drl` and `mcts_drl` are deterministic. `mcts_drl_ctrv` is our variant (the CTRV predictor in place "
        "of the paper's line fit); it "
        "never replaces `mcts_drl`. `mcts_drl_oracle` is a diagnostic, not a method: `mcts_drl` given the "
        "person's true future "
        "poses instead of a prediction, to show what the predictor costs. `drl` is the paper's DRL "
        "baseline as the paper describes it (\"trained in an obstacle-free environment\", \"unable to ... "
        "avoid obstacles\"): the greedy Q policy planned without the map, while the robot still meets the "
        "obstacles. `drl_masked` is ours, the service's `drl` method given the map: it masks colliding moves "
        "and prefers visible ones. It is not in the paper, and it is shown beside `drl` (and checked against "
        "below, as information) so that a stronger baseline is not hidden.\n"
     << "- Every number below is also in `runs.csv` (one row per run); the figures' runs are in "
        "`steps/`.\n\n";

  for (const Group& g : groups) {
    md << "## " << g.title << "\n\n";
    if (!g.paper_figure.empty()) md << "*Paper:* " << g.paper_figure << "\n\n";
    if (!g.text.empty()) md << g.text << "\n\n";
    if (g.table == "rewards") {
      md << "| walk | method | paper: sum of rewards | ours: sum of rewards | steps | contacts (runs with "
            "any) | occluded | d in [1,2] m |\n"
         << "|---|---|---|---|---|---|---|---|\n";
      for (const RunEntry& e : g.runs) {
        for (const std::string& mname : g.methods) {
          const Cell& c = cells[e.scenario_file][mname];
          const auto pit = e.paper.find(mname);
          md << "| " << e.label << " | " << mname << " | " << (pit == e.paper.end() ? "—" : pit->second)
             << " | " << pm(c, &RunMetrics::reward_sum, "%.2f") << " | " << c.runs.front().metrics.steps
             << " | " << c.collisions() << " (" << c.runsWithCollision() << "/" << c.runs.size() << ") | "
             << pm(c, &RunMetrics::share_occluded, "%.2f") << " | "
             << pm(c, &RunMetrics::share_in_band, "%.2f") << " |\n";
        }
        // The claim of Table I: MCTS-DRL above MCTS (mean) and above DRL.
        if (cells[e.scenario_file].count("mcts_drl") && cells[e.scenario_file].count("mcts") &&
            cells[e.scenario_file].count("drl")) {
          const double ours = cells[e.scenario_file]["mcts_drl"].mean(&RunMetrics::reward_sum);
          const double m = cells[e.scenario_file]["mcts"].mean(&RunMetrics::reward_sum);
          const double d = cells[e.scenario_file]["drl"].mean(&RunMetrics::reward_sum);
          const bool ok = ours > m && ours > d;
          failed += !ok;
          checks << "- " << (ok ? "PASS" : "**FAIL**") << ": " << e.label << ": mcts_drl "
                 << fmt("%.2f", ours) << " vs mcts mean " << fmt("%.2f", m) << " and drl " << fmt("%.2f", d)
                 << " (Table I ordering)\n";
          if (cells[e.scenario_file].count("drl_masked")) {
            // Not a claim of the paper (its DRL knows no obstacles), so not counted; printed so it is not
            // hidden.
            const double dm = cells[e.scenario_file]["drl_masked"].mean(&RunMetrics::reward_sum);
            checks << "  - information, not a paper claim: mcts_drl " << fmt("%.2f", ours)
                   << (ours > dm ? " above" : " **below**") << " our drl_masked " << fmt("%.2f", dm) << "\n";
          }
        }
      }
      md << "\n";
    } else if (g.table == "distance") {
      md << "| walk | formation reachable after | method | paper (Table II, MCTS-DRL) | ours: distance (m) | "
            "ours: alpha signed (deg) | ours: |alpha| (deg) | d in [1,2] m | sum of rewards | contacts |\n"
         << "|---|---|---|---|---|---|---|---|---|---|\n";
      for (const RunEntry& e : g.runs) {
        const Scenario& sc = scenarios.at(e.scenario_file);
        const double reach = formationReachTime(sc, UnicycleLimits{}.v_max);
        const std::string reach_text = reachText(reach, sc.duration);
        for (const std::string& mname : g.methods) {
          const Cell& c = cells[e.scenario_file][mname];
          const RunMetrics& m0 = c.runs.front().metrics;
          const auto pit = e.paper.find(mname);
          std::string dist, alpha_s, alpha_u;
          if (c.runs.size() == 1) {
            dist = pmWithin(c.runs.front(), m0.distance_mean, m0.distance_std, "%.2f");
            alpha_s = pmWithin(c.runs.front(), m0.alpha_signed_mean, m0.alpha_signed_std, "%.1f");
            alpha_u = pmWithin(c.runs.front(), m0.alpha_mean, m0.alpha_std, "%.1f");
          } else {
            dist = pm(c, &RunMetrics::distance_mean, "%.2f") + " (seed means)";
            alpha_s = pm(c, &RunMetrics::alpha_signed_mean, "%.1f");
            alpha_u = pm(c, &RunMetrics::alpha_mean, "%.1f");
          }
          md << "| " << e.label << " | " << reach_text << " | " << mname << " | "
             << (pit == e.paper.end() ? "—" : pit->second) << " | " << dist << " | " << alpha_s << " | "
             << alpha_u << " | " << pm(c, &RunMetrics::share_in_band, "%.2f") << " | "
             << pm(c, &RunMetrics::reward_sum, "%.2f") << " | " << c.collisions() << " |\n";
        }
      }
      md << "\n";
    } else {
      md << "| scenario | method | sum of rewards | distance (m) | |alpha| (deg) | d in [1,2] m | contacts | "
            "occluded | no goal | plan ms p50 / p95 |\n"
         << "|---|---|---|---|---|---|---|---|---|---|\n";
      for (const RunEntry& e : g.runs) {
        for (const std::string& mname : g.methods) {
          const Cell& c = cells[e.scenario_file][mname];
          const RunMetrics& m0 = c.runs.front().metrics;
          md << "| " << e.label << " | " << mname << " | " << pm(c, &RunMetrics::reward_sum, "%.2f") << " | "
             << (c.runs.size() == 1 ? pmWithin(c.runs.front(), m0.distance_mean, m0.distance_std, "%.2f")
                                    : pm(c, &RunMetrics::distance_mean, "%.2f"))
             << " | "
             << (c.runs.size() == 1 ? pmWithin(c.runs.front(), m0.alpha_mean, m0.alpha_std, "%.1f")
                                    : pm(c, &RunMetrics::alpha_mean, "%.1f"))
             << " | " << pm(c, &RunMetrics::share_in_band, "%.2f") << " | " << c.collisions() << " | "
             << pm(c, &RunMetrics::share_occluded, "%.2f") << " | " << m0.no_goal << " | "
             << fmt("%.2f", c.mean(&RunMetrics::plan_ms_p50)) << " / "
             << fmt("%.2f", c.mean(&RunMetrics::plan_ms_p95)) << " |\n";
        }
      }
      md << "\n";
    }
    // Figures of this group.
    std::vector<std::string> drawn;
    for (const RunEntry& e : g.runs)
      if (!e.pair.empty()) drawn.push_back(e.pair);  // drawn beside the entry that names it
    for (const RunEntry& e : g.runs) {
      if (std::find(drawn.begin(), drawn.end(), e.scenario_file) != drawn.end()) continue;
      std::vector<cv::Mat> panels;
      std::string name = g.id + "__" + scenarios.at(e.scenario_file).name;
      if (!e.pair.empty()) {
        // "Without" beside "with", the layout of the paper's Figs. 5-7.
        for (const std::string& mname : g.figure_methods) {
          panels.push_back(figureOf(e.pair, mname));
          panels.push_back(figureOf(e.scenario_file, mname));
        }
      } else {
        for (const std::string& mname : g.figure_methods) panels.push_back(figureOf(e.scenario_file, mname));
      }
      drawn.push_back(e.scenario_file);
      const fs::path png = opt.out_dir / "figures" / (name + ".png");
      writePng(sideBySide(panels), png);
      md << "![" << e.label << "](figures/" << png.filename().string() << ")\n\n";
    }
  }

  // Table II's claim, on every free-space run (Table II's walks and the replayed tracks). It is about being
  // in formation: a start from which the robot cannot stand in front within the first half of the run
  // measures the approach, not the following, so such runs are listed with their numbers but not counted.
  for (const auto& [file, by_method] : cells) {
    const Scenario& sc = scenarios.at(file);
    auto it = by_method.find("mcts_drl");
    if (!sc.map.file.empty() || it == by_method.end()) continue;
    const double dm = it->second.mean(&RunMetrics::distance_mean);
    const bool ok = dm >= 1.0 && dm <= 2.0;
    const double reach = formationReachTime(sc, UnicycleLimits{}.v_max);
    const std::string what =
        "free space, " + label_of.at(file) + ": mcts_drl mean distance " + fmt("%.2f", dm) + " m";
    if (reach <= 0.5 * sc.duration) {
      failed += !ok;
      checks << "- " << (ok ? "PASS" : "**FAIL**") << ": " << what << " (must lie in [1, 2] m)\n";
    } else {
      checks << "- not checked: " << what << (ok ? "" : " (outside [1, 2] m)") << "; at "
             << fmt("%.2f", UnicycleLimits{}.v_max) << " m/s the robot can be 1.5 m in front "
             << (std::isfinite(reach) ? "only after " + reachText(reach, sc.duration)
                                      : "not within the " + fmt("%.1f", sc.duration) + " s run")
             << "\n";
    }
  }

  // Collision-free claim: mcts_drl never touches an obstacle, in any scenario.
  for (const auto& [file, by_method] : cells) {
    auto it = by_method.find("mcts_drl");
    if (it == by_method.end()) continue;
    const int c = it->second.collisions();
    failed += c > 0;
    checks << "- " << (c == 0 ? "PASS" : "**FAIL**") << ": " << scenarios.at(file).name
           << ": mcts_drl contacts = " << c << "\n";
  }

  // Beyond the paper: the service as a robot uses it (issue #14).
  if (!opt.closed_loop_suite.empty()) {
    const ClosedLoopSpec spec = readClosedLoopSpec(opt.closed_loop_suite);
    std::cerr << "closed-loop suite " << opt.closed_loop_suite.string() << "\n";
    const ClosedLoopResult result = runClosedLoop(spec, factory, opt.jobs);
    int closed_failed = 0;
    const std::string section = closedLoopMarkdown(spec, result, closed_failed);
    failed += closed_failed;
    std::ofstream(opt.out_dir / "closed_loop_runs.csv") << closedLoopCsv(result);
    md << "## Beyond the paper: closed loop on the real maps and real tracks (issue #14)\n\n"
       << "The suite of `examples/scenarios/real/suite.yaml`, " << spec.seeds
       << " seeds each (the tracker's noise and "
       << "the rollouts): the service as a robot uses it. The tracker reports the person at 10 Hz with 0.05 "
          "m of "
          "noise, drops 10 % of its reports, sees nothing through walls or beyond 8 m and gives no heading; "
          "the "
          "bridge plans every 0.5 s with the last 3 s of reports, holds after 1.5 s without one and hands a "
          "goal over "
          "only when it moved 0.15 m or turned 11.5 deg; the navigation stack plans over the map inflated by "
          "the "
          "footprint + 0.15 m"
       << (spec.nav_sees_person
               ? " and over the person its costmap sees (as a laser's obstacle layer marks them: their disc "
                 "is impassable and inflated as a wall; it replans every second while it sees them)"
               : "")
       << " and follows with regulated pure pursuit (v <= 0.65 m/s, |omega| <= 2 rad/s, 1 "
          "m/s^2, "
          "a 1 s collision check"
       << (spec.nav_sees_person ? " that stops short of the person too" : "")
       << "). Scores use the true poses. Time-weighted over every scored 0.5 s step; "
          "\"lost\": farther than 4 m or out of sight for more than 2 s (keepable: the person walked no "
          "faster "
          "than 0.65 m/s over the 5 s before); stranded: how often the robot stood while the person was "
          "lost, "
          "moving less than 5 cm a step for 8 s on end with the person out of sight or farther than 4 m (a "
          "lost event counts such a run once, however long it stands); dithering: the share of the time the "
          "robot moved less than 10 cm in a second while the person, in sight and within 4 m, walked more "
          "than 25 cm, and a goal it drove to in that second was handed over 0.8 m or more from the one "
          "before (answers flipping between places, the robot turning on the spot between them); reversals: "
          "the heading turned more "
          "than 10 deg one way in a "
          "0.5 s step and more than 10 deg back in the next; "
          "loops: the heading covered a full turn within 10 s; touching the person: the share of the time "
          "(20 Hz) the robot's footprint overlaps the person's disc (the walk's person_radius, 0.25 m by "
          "default), and how often it began"
       << (spec.nav_sees_person ? " (the navigation stack sees the person and stops short of them, but a "
                                  "person may still walk into the robot)"
                                : " (the navigation stack plans over the map alone, so only the "
                                  "planner keeps the robot off the person)")
       << ". Every run is in `closed_loop_runs.csv`.\n\n"
       << section << "\n";
    // What the planner plans on: how far its prediction of the person is from the truth, seconds on.
    WalkPredictionOptions wp;
    wp.seeds = spec.seeds;
    wp.first_seed = spec.first_seed;
    md << "**How far the person predictions are from the truth** (`fa-sim walk-predictions`: at every plan "
          "time "
          "of every walk, "
       << spec.seeds
       << " tracker seeds, the tracker's reports of the last 3 s, always in sight; `stand`: the newest "
          "report, "
          "the trivial baseline; `cv`: the constant-velocity prediction; `map_likeliest`: the heaviest of "
          "the map-aware ways over it, what `lead` paces on; `map_best`: the way nearest the truth, a "
          "diagnostic; heading error: from the true walking direction, scored only where the person walks "
          "(0.25 m/s or more), `cv` holding the heading it has now, the trivial heading, and `stand` having "
          "none)\n\n"
       << walkPredictionTable(scoreWalkPredictions(spec, wp), wp) << "\n";
    // Figures: the default beside the baseline on a few walks (the first seed).
    const std::vector<std::string> shown{"willow_corridor_t.yaml", "house_kitchen_loop.yaml",
                                         "bookstore_shelf_loop.yaml", "track_zara01_76.yaml"};
    for (const std::string& file : shown) {
      auto it = result.runs.find(file);
      if (it == result.runs.end() || spec.default_method.empty()) continue;
      const Scenario sc = loadScenario(opt.closed_loop_suite.parent_path() / file);
      const auto world = loadWorld(sc);
      std::vector<cv::Mat> panels;
      for (const std::string& m : {spec.baseline, spec.default_method}) {
        FigureOptions fo;
        fo.title = sc.name + "  [" + m + ", seed 0]";
        panels.push_back(drawRun(it->second.at(m).front(), *world, fo));
      }
      const fs::path png = opt.out_dir / "figures" / ("closed_loop__" + sc.name + ".png");
      writePng(sideBySide(panels), png);
      md << "![" << sc.name << "](figures/" << png.filename().string() << ")\n\n";
    }
  }
  if (!opt.data_dir.empty()) {
    md << "## The person predictor on ETH/UCY (issue #14)\n\n"
       << "`fa-sim predictors`: every window of every track of the five standard scenes, 8 observed samples "
          "at "
          "2.5 Hz and 12 predicted (4.8 s); ADE / FDE in metres. `cv_last2` is the field's constant-velocity "
          "anchor "
          "(the velocity of the last two samples); `linear` is the paper's line fit over 3 s; `cv` (the "
          "service's "
          "default) and `ctrv` are ours. The second table adds 0.05 m of Gaussian noise to every observed "
          "position "
          "(a tracker), the same draws for every predictor.\n\n";
    for (double noise : {0.0, 0.05}) {
      PredictorBenchOptions po;
      po.noise_std = noise;
      md << "**Noise " << fmt("%.2f", noise) << " m**\n\n"
         << predictorTable(benchmarkPredictors(standardScenes(opt.data_dir), benchPredictorNames(), po))
         << "\n";
    }
  }

  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
  std::ostringstream head;
  head << "## What it must show (checked automatically at each regeneration)\n\n"
       << checks.str() << "\n"
       << failed << " check(s) failed. Generation took " << fmt("%.0f", secs) << " s.\n\n";
  const fs::path notes = opt.out_dir / "analysis.md";
  std::ofstream out(opt.out_dir / "REPORT.md");
  std::string body = md.str();
  // The checks go right after the header (before the first section).
  const std::size_t first = body.find("\n## ");
  out << body.substr(0, first + 1) << head.str();
  if (fs::exists(notes)) out << readText(notes) << "\n";
  out << body.substr(first + 1);
  return failed;
}

}  // namespace followahead::sim
