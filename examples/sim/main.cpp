// fa-sim: the closed-loop follow-ahead simulator (see examples/sim/README.md).
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>

#include <CLI/CLI.hpp>

#include "followahead/io/map_io.hpp"
#include "followahead/io/weights_io.hpp"
#include "followahead/sim/closed_loop.hpp"
#include "followahead/sim/figure.hpp"
#include "followahead/sim/predictor_bench.hpp"
#include "followahead/sim/report.hpp"
#include "followahead/sim/scenario.hpp"
#include "followahead/sim/simulator.hpp"
#include "followahead/sim/synthetic_maps.hpp"

namespace fs = std::filesystem;
using namespace followahead;
using namespace followahead::sim;

namespace {

std::shared_ptr<const QNet> loadQNet(const fs::path& file, bool required) {
  if (!fs::exists(file)) {
    if (required) throw std::runtime_error("weights file " + file.string() + " not found (--weights FILE)");
    return nullptr;
  }
  return std::make_shared<const QNet>(io::readWeightsFile(file));
}

BackendFactory makeFactory(const std::string& server, std::shared_ptr<const QNet> qnet,
                           std::shared_ptr<const QNet> lead_qnet = nullptr) {
  return [server, qnet, lead_qnet](const Scenario& sc,
                                   std::shared_ptr<const World> world) -> std::unique_ptr<PlanBackend> {
    if (!server.empty()) return std::make_unique<HttpBackend>(server, sc.map.id, world.get());
    return std::make_unique<LocalBackend>(qnet, world, lead_qnet);
  };
}

void printMetrics(const RunResult& r) {
  const RunMetrics& m = r.metrics;
  std::printf(
      "%-28s %-14s seed %-3llu reward %7.2f  d %.2f±%.2f m  |alpha| %5.1f±%5.1f deg  in[1,2] %.2f  "
      "contacts %d  occluded %.2f  no_goal %d  plan %.2f ms (p95 %.2f)\n",
      r.scenario.c_str(), r.method.c_str(), static_cast<unsigned long long>(r.seed), m.reward_sum,
      m.distance_mean, m.distance_std, m.alpha_mean, m.alpha_std, m.share_in_band, m.collisions,
      m.share_occluded, m.no_goal, m.plan_ms_mean, m.plan_ms_p95);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"fa-sim: closed-loop follow-ahead simulator and the paper-reproduction report"};
  app.require_subcommand(1);
  const fs::path source_dir(FA_SOURCE_DIR);
  std::string weights = (source_dir / "models/qnet-default.json").string();
  std::string server;
  app.add_option("--weights", weights, "Q-net weights JSON")->capture_default_str();
  std::string lead_weights = (source_dir / "models/qnet-lead.json").string();
  app.add_option("--lead-weights", lead_weights, "Lead's leaf-value Q-net (fa-train --actions lead)")
      ->capture_default_str();
  app.add_option("--server", server, "plan through a running fa-server at this URL (http://127.0.0.1:8080)");

  auto* run = app.add_subcommand("run", "run one scenario with one method");
  std::vector<std::string> scenario_files;
  std::string method_name = "mcts_drl", png, csv;
  int seed = 0, seeds = 1;
  double noise = -1.0;
  run->add_option("scenario", scenario_files, "scenario file(s) (YAML or JSON)")
      ->required()
      ->check(CLI::ExistingFile);
  run->add_option("--method", method_name,
                  "drl | mcts | mcts_drl | drl_masked | mcts_drl_ctrv | mcts_drl_oracle | stand")
      ->capture_default_str();
  run->add_option("--seed", seed, "first seed")->capture_default_str();
  run->add_option("--seeds", seeds, "number of seeds (seed, seed+1, ...)")->capture_default_str();
  run->add_option("--noise", noise, "override observation.noise_std (m)");
  run->add_option("--png", png, "write the figure of the (last) run");
  run->add_option("--csv", csv, "write the steps of the (last) run");

  auto* report = app.add_subcommand("report", "run the suite and write REPORT.md, runs.csv and the figures");
  std::string scenarios_dir = (source_dir / "examples/scenarios").string();
  std::string out_dir = (source_dir / "examples/results").string();
  std::string weights_note;
  int report_seeds = 20;
  report->add_option("--scenarios", scenarios_dir, "folder with suite.yaml")->capture_default_str();
  report->add_option("--out", out_dir, "output folder")->capture_default_str();
  report->add_option("--seeds", report_seeds, "seeds of the random methods")->capture_default_str();
  int jobs = 2;
  report->add_option("--jobs", jobs, "threads for the seeds of random methods")->capture_default_str();
  report->add_option("--weights-note", weights_note, "a note on the weights put into the report");
  bool report_check = false;
  bool no_closed_loop = false;
  std::string closed_loop_suite = (source_dir / "examples/scenarios/real/suite.yaml").string();
  report->add_option("--closed-loop", closed_loop_suite, "the closed-loop suite of its section")
      ->capture_default_str();
  report->add_flag("--no-closed-loop", no_closed_loop,
                   "leave the closed-loop section out (the paper's part only)");
  report->add_flag("--check", report_check,
                   "exit with 1 when a check of \"what it must show\" fails (for ctest)");

  auto* maps =
      app.add_subcommand("make-maps", "write the synthetic maps of the suite (map_server YAML + PGM)");
  std::string maps_dir = (source_dir / "examples/scenarios/maps").string();
  maps->add_option("dir", maps_dir, "output folder")->capture_default_str();

  auto* check = app.add_subcommand("check", "parse scenario files and check them against their maps");
  std::vector<std::string> check_files;
  check->add_option("scenario", check_files, "scenario file(s)")->required();

  auto* show = app.add_subcommand("show-map", "draw a map_server map with a metre grid (to pick waypoints)");
  std::string show_map, show_png;
  show->add_option("map", show_map, "map_server YAML")->required()->check(CLI::ExistingFile);
  show->add_option("png", show_png, "output PNG")->required();
  double show_ppm = 20.0;
  show->add_option("--ppm", show_ppm, "pixels per metre")->capture_default_str();
  std::vector<double> show_area;
  show->add_option("--area", show_area, "min_x min_y max_x max_y (m): draw only this part")->expected(4);

  auto* tracks = app.add_subcommand("tracks", "list the tracks of an ETH/UCY CSV (to pick one to replay)");
  std::string track_csv;
  double min_duration = 20.0, max_speed = 0.7;
  tracks->add_option("csv", track_csv, "track CSV (track_id,t,x,y)")->required()->check(CLI::ExistingFile);
  tracks->add_option("--min-duration", min_duration, "s")->capture_default_str();
  tracks->add_option("--max-mean-speed", max_speed, "m/s")->capture_default_str();

  auto* predictors = app.add_subcommand(
      "predictors",
      "ADE / FDE of the person predictors on the ETH/UCY scenes (8 observed, 12 predicted at 2.5 Hz)");
  std::string data_dir = defaultDataDir().string();
  std::vector<double> bench_noise{0.0};
  std::vector<std::string> bench_predictors = benchPredictorNames();
  predictors->add_option("--data", data_dir, "folder with trajectories/")->capture_default_str();
  predictors
      ->add_option("--noise", bench_noise, "m of Gaussian noise on the observed positions; one table each")
      ->capture_default_str();
  predictors->add_option("--predictor", bench_predictors, "predictors to score")->capture_default_str();

  auto* walk_predictions = app.add_subcommand("walk-predictions",
                                              "how far the planner's person predictions are from the truth "
                                              "seconds on, along the closed-loop suite's walks");
  std::string walk_suite = (source_dir / "examples/scenarios/real/suite.yaml").string();
  WalkPredictionOptions walk_options;
  walk_predictions->add_option("suite", walk_suite, "suite file")->capture_default_str();
  walk_predictions->add_option("--at", walk_options.at_s, "lead times in s (multiples of 0.5)")
      ->capture_default_str();
  walk_predictions->add_option("--seeds", walk_options.seeds, "tracker seeds per walk")
      ->check(CLI::Range(1, 100))
      ->capture_default_str();
  walk_predictions->add_option("--first-seed", walk_options.first_seed, "first tracker seed")
      ->capture_default_str();

  auto* closed = app.add_subcommand(
      "closed-loop", "run the closed-loop suite (real maps, real tracks) and print its tables");
  std::string closed_suite = (source_dir / "examples/scenarios/real/suite.yaml").string();
  std::vector<std::string> closed_methods;
  std::vector<std::string> closed_only;
  int closed_seeds = -1, closed_jobs = 2;
  std::string closed_csv;
  closed->add_option("suite", closed_suite, "suite file")->capture_default_str();
  closed->add_option("--methods", closed_methods,
                     "methods to run in place of the suite's (the baseline is kept)");
  closed->add_option("--only", closed_only, "run only these scenario files (names as in the suite)");
  closed->add_option("--seeds", closed_seeds, "seeds in place of the suite's");
  int closed_first_seed = 0;
  closed->add_option("--first-seed", closed_first_seed,
                     "first seed (0: the suite's; another set to tune on than the one reported)");
  double closed_max_speed = 0.0;
  closed
      ->add_option("--max-speed", closed_max_speed,
                   "the robot base's top speed in m/s in place of 0.65 (what a faster base would do)")
      ->check(CLI::Range(0.1, 3.0));
  double closed_goal_min_move = 0.0, closed_goal_min_turn_deg = 0.0;
  closed
      ->add_option("--goal-min-move", closed_goal_min_move,
                   "m: fa-bridge's goal_min_move in place of 0.15 (a smaller goal change is not re-sent)")
      ->check(CLI::Range(0.0, 2.0));
  closed
      ->add_option("--goal-min-turn-deg", closed_goal_min_turn_deg,
                   "deg: fa-bridge's goal_min_turn_deg in place of 11.5 (a smaller goal turn is not re-sent)")
      ->check(CLI::Range(0.0, 180.0));
  bool closed_nav_sees_person = false, closed_nav_blind = false;
  CLI::Option* sees_flag = closed->add_flag(
      "--nav-sees-person", closed_nav_sees_person,
      "the navigation stack's costmap sees the person: it plans round them, replans every second "
      "and stops short of them (a what-if for a suite whose file does not set nav_sees_person)");
  closed
      ->add_flag("--nav-blind", closed_nav_blind,
                 "the navigation stack plans over the map alone, blind to the person (a what-if for a suite "
                 "whose file sets nav_sees_person)")
      ->excludes(sees_flag);
  int closed_foresight = 0;
  closed
      ->add_option("--foresight-steps", closed_foresight,
                   "0.5 s steps the dp_oracle / dp_predicted rows look ahead in place of 16 (a what-if)")
      ->check(CLI::Range(3, 40));
  std::string closed_default;
  int closed_bound_cells = 0;
  closed
      ->add_option("--bound-cells", closed_bound_cells,
                   "grid cells per step of the bound of what no planner could beat (default 5; 0: no bound)")
      ->check(CLI::Range(0, 12));
  closed->add_option("--default", closed_default, "the method the checks and the per-walk table are for");
  closed->add_option("--jobs", closed_jobs, "runs at a time")->capture_default_str();
  closed->add_option("--csv", closed_csv, "write one row per run");
  std::string closed_png_dir;
  closed->add_option("--png", closed_png_dir,
                     "write a figure of every run into this folder (to read a failure)");
  std::string closed_steps_dir;
  closed->add_option("--steps", closed_steps_dir,
                     "write the steps of every run into this folder as CSV (to read a failure)");
  bool closed_check = false;
  closed->add_flag("--check", closed_check, "exit with 1 when a gated check fails (for ctest)");

  CLI11_PARSE(app, argc, argv);
  try {
    if (*maps) {
      for (const fs::path& p : writeSuiteMaps(maps_dir)) std::cout << "wrote " << p.string() << "\n";
      return 0;
    }
    if (*check) {
      int bad = 0;
      for (const std::string& f : check_files) {
        try {
          const Scenario sc = loadScenario(f);
          checkAgainstWorld(sc, *loadWorld(sc));
          std::cout << "ok " << f << " (" << sc.duration << " s, person path " << sc.person.length()
                    << " m)\n";
        } catch (const ScenarioError& e) {
          std::cerr << e.what() << "\n";
          ++bad;
        }
      }
      return bad ? 2 : 0;
    }
    if (*show) {
      const OccupancyGrid grid = io::loadMapServerMap(show_map);
      WorldBounds area = grid.bounds();
      if (show_area.size() == 4) area = WorldBounds{show_area[0], show_area[1], show_area[2], show_area[3]};
      writePng(drawMap(grid, show_ppm, &area), show_png);
      return 0;
    }
    if (*predictors) {
      for (double n : bench_noise) {
        PredictorBenchOptions po;
        po.noise_std = n;
        std::cout << "noise " << n << " m:\n"
                  << predictorTable(benchmarkPredictors(standardScenes(data_dir), bench_predictors, po))
                  << "\n";
      }
      return 0;
    }
    if (*walk_predictions) {
      std::cout << walkPredictionTable(scoreWalkPredictions(readClosedLoopSpec(walk_suite), walk_options),
                                       walk_options);
      return 0;
    }
    if (*tracks) {
      std::printf("%6s %9s %9s %9s %9s\n", "id", "dur_s", "len_m", "mean_m/s", "max_m/s");
      for (const TrackInfo& t : listTracks(track_csv))
        if (t.duration >= min_duration && t.mean_speed <= max_speed)
          std::printf("%6d %9.1f %9.1f %9.2f %9.2f\n", t.id, t.duration, t.length, t.mean_speed, t.max_speed);
      return 0;
    }
    if (*closed) {
      ClosedLoopSpec spec = readClosedLoopSpec(closed_suite);
      if (!closed_methods.empty()) {
        std::vector<std::string> m{spec.baseline};
        for (const std::string& x : closed_methods)
          if (x != spec.baseline) m.push_back(x);
        spec.methods = m;
        if (std::find(m.begin(), m.end(), spec.default_method) == m.end()) spec.default_method = m.back();
      }
      if (closed_seeds > 0) spec.seeds = closed_seeds;
      spec.first_seed = closed_first_seed;
      if (closed_max_speed > 0.0) spec.max_speed = closed_max_speed;
      if (closed_nav_sees_person) spec.nav_sees_person = true;
      if (closed_nav_blind) spec.nav_sees_person = false;
      if (closed->count("--goal-min-move")) spec.goal_min_move = closed_goal_min_move;
      if (closed->count("--goal-min-turn-deg")) spec.goal_min_turn = closed_goal_min_turn_deg * M_PI / 180.0;
      if (closed->count("--bound-cells")) spec.bound_cells_per_step = closed_bound_cells;
      if (closed->count("--foresight-steps")) spec.foresight_horizon = closed_foresight;
      if (!closed_default.empty()) spec.default_method = closed_default;
      if (!closed_only.empty()) {
        // A walk is named by its file, with or without ".yaml"; a name that picks nothing is a typo, not an
        // empty run that reports every check as passed.
        auto picks = [](const std::string& name, const std::string& file) {
          return name == file || name + ".yaml" == file;
        };
        for (const std::string& name : closed_only) {
          bool found = false;
          for (const ClosedLoopFamily& f : spec.families)
            for (const std::string& file : f.scenarios) found = found || picks(name, file);
          if (!found) throw std::runtime_error("--only " + name + ": no such walk in " + closed_suite);
        }
        for (ClosedLoopFamily& f : spec.families)
          std::erase_if(f.scenarios, [&](const std::string& file) {
            return std::none_of(closed_only.begin(), closed_only.end(),
                                [&](const std::string& name) { return picks(name, file); });
          });
        std::erase_if(spec.families, [](const ClosedLoopFamily& f) { return f.scenarios.empty(); });
      }
      auto qnet = loadQNet(weights, false);
      const ClosedLoopResult result =
          runClosedLoop(spec, makeFactory(server, qnet, loadQNet(lead_weights, false)), closed_jobs);
      int failed = 0;
      std::cout << closedLoopMarkdown(spec, result, failed) << "\n(" << result.seconds << " s, " << failed
                << " check(s) failed)\n";
      if (!closed_csv.empty()) {
        std::ofstream out(closed_csv);
        out << closedLoopCsv(result);
      }
      if (!closed_steps_dir.empty()) {
        for (const auto& [file, by_method] : result.runs)
          for (const auto& [name, runs] : by_method)
            for (std::size_t seed = 0; seed < runs.size(); ++seed)
              writeStepsCsv(runs[seed],
                            fs::path(closed_steps_dir) / (fs::path(file).stem().string() + "__" + name +
                                                          "__" + std::to_string(seed) + ".csv"));
      }
      if (!closed_png_dir.empty()) {
        const fs::path suite_dir = fs::path(closed_suite).parent_path();
        for (const auto& [file, by_method] : result.runs) {
          const Scenario sc = loadScenario(suite_dir / file);
          const auto world = loadWorld(sc);
          for (const auto& [name, runs] : by_method)
            for (std::size_t seed = 0; seed < runs.size(); ++seed) {
              FigureOptions fo;
              fo.title = sc.name + "  [" + name + ", seed " + std::to_string(seed) + "]";
              writePng(
                  drawRun(runs[seed], *world, fo),
                  fs::path(closed_png_dir) / (sc.name + "__" + name + "__" + std::to_string(seed) + ".png"));
            }
        }
      }
      return closed_check && failed > 0 ? 1 : 0;
    }
    if (*report) {
      auto qnet = loadQNet(weights, false);
      if (!qnet) {
        std::cerr << "fa-sim: no weights at " << weights << ": the report needs them (drl, mcts_drl)\n";
        return 2;
      }
      ReportOptions ro;
      ro.scenarios_dir = scenarios_dir;
      ro.out_dir = out_dir;
      ro.weights_file = weights;
      ro.seeds = report_seeds;
      ro.weights_note = weights_note;
      ro.jobs = jobs;
      if (!no_closed_loop) ro.closed_loop_suite = closed_loop_suite;
      ro.data_dir = defaultDataDir();
      const int failed = generateReport(ro, makeFactory(server, qnet, loadQNet(lead_weights, false)), qnet);
      std::cout << "wrote " << (fs::path(out_dir) / "REPORT.md").string() << " (" << failed
                << " check(s) failed)\n";
      return report_check && failed > 0 ? 1 : 0;
    }
    if (*run) {
      MethodSpec method;
      if (!findMethod(method_name, method)) {
        std::cerr << "fa-sim: unknown method '" << method_name << "'\n";
        return 2;
      }
      auto qnet = loadQNet(weights, method.search != SearchMethod::Mcts && !method.stand && server.empty());
      for (const std::string& f : scenario_files) {
        Scenario sc = loadScenario(f);
        if (noise >= 0) sc.observation.noise_std = noise;
        auto world = loadWorld(sc);
        checkAgainstWorld(sc, *world);
        auto backend =
            method.stand ? nullptr : makeFactory(server, qnet, loadQNet(lead_weights, false))(sc, world);
        RunResult last;
        for (int s = seed; s < seed + seeds; ++s) {
          SimOptions so;
          so.seed = static_cast<std::uint64_t>(s);
          last = simulate(sc, *world, backend.get(), method, so);
          printMetrics(last);
        }
        if (!csv.empty()) writeStepsCsv(last, csv);
        if (!png.empty()) {
          FigureOptions fo;
          fo.arrows_at = sc.arrows_at;
          fo.title = sc.name + "  [" + method.name + "]";
          writePng(drawRun(last, *world, fo), png);
        }
      }
      return 0;
    }
  } catch (const std::exception& e) {
    std::cerr << "fa-sim: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
