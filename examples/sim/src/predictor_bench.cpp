#include "followahead/sim/predictor_bench.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <numbers>
#include <random>
#include <sstream>
#include <stdexcept>

#include "followahead/config.hpp"
#include "followahead/human_predictor.hpp"
#include "followahead/sim/closed_loop.hpp"
#include "followahead/sim/scenario.hpp"
#include "followahead/sim/tracker.hpp"

namespace followahead::sim {

namespace fs = std::filesystem;

std::vector<BenchScene> standardScenes(const fs::path& data_dir) {
  const fs::path t = data_dir / "trajectories";
  return {{"ETH", {t / "eth.csv"}},
          {"HOTEL", {t / "hotel.csv"}},
          {"UNIV", {t / "students001.csv", t / "students003.csv"}},
          {"ZARA1", {t / "zara01.csv"}},
          {"ZARA2", {t / "zara02.csv"}}};
}

std::vector<std::string> benchPredictorNames() { return {"cv_last2", "linear", "ctrv", "cv"}; }

namespace {

// Predicted positions at the truth's times; `out` gets `predicted` entries.
void predictWindow(const std::string& name, const std::vector<HumanSample>& obs, double step, int predicted,
                   std::vector<TimedPose>& out) {
  out.clear();
  if (name == "cv_last2") {
    const HumanSample& a = obs[obs.size() - 2];
    const HumanSample& b = obs.back();
    const double vx = (b.x - a.x) / (b.t - a.t), vy = (b.y - a.y) / (b.t - a.t);
    for (int k = 1; k <= predicted; ++k)
      out.push_back({b.t + k * step, b.x + vx * k * step, b.y + vy * k * step, 0});
    return;
  }
  PredictorConfig pc;
  if (!parsePredictorKind(name, pc.kind)) throw std::invalid_argument("unknown predictor '" + name + "'");
  pc.time_step = step;
  const std::vector<TimedPose> p = HumanPredictor(pc).predict(obs, predicted);
  out.assign(p.begin() + 1, p.end());
}

}  // namespace

std::vector<PredictorScore> benchmarkPredictors(const std::vector<BenchScene>& scenes,
                                                const std::vector<std::string>& predictors,
                                                const PredictorBenchOptions& opt) {
  std::vector<PredictorScore> scores;
  const int span = opt.observed + opt.predicted;
  std::vector<HumanSample> obs;
  std::vector<TimedPose> pred;
  for (const BenchScene& scene : scenes) {
    std::vector<PredictorScore> row(predictors.size());
    for (std::size_t i = 0; i < predictors.size(); ++i) row[i] = {scene.name, predictors[i], 0, 0.0, 0.0};
    // The same noise for every predictor: one generator per scene, drawn per window.
    std::mt19937_64 rng(opt.seed);
    std::normal_distribution<double> noise(0.0, 1.0);
    for (const fs::path& file : scene.files) {
      for (const auto& [id, track] : readTracks(file)) {
        for (std::size_t w = 0; w + static_cast<std::size_t>(span) <= track.size(); ++w) {
          obs.clear();
          for (int k = 0; k < opt.observed; ++k) {
            const TimedPose& s = track[w + static_cast<std::size_t>(k)];
            HumanSample h;
            h.t = s.t;
            h.x = s.x + opt.noise_std * noise(rng);
            h.y = s.y + opt.noise_std * noise(rng);
            obs.push_back(h);
          }
          const double step = track[w + 1].t - track[w].t;
          for (std::size_t i = 0; i < predictors.size(); ++i) {
            predictWindow(predictors[i], obs, step, opt.predicted, pred);
            double ade = 0.0, fde = 0.0;
            for (int k = 0; k < opt.predicted; ++k) {
              const TimedPose& truth = track[w + static_cast<std::size_t>(opt.observed + k)];
              const double e = std::hypot(pred[static_cast<std::size_t>(k)].x - truth.x,
                                          pred[static_cast<std::size_t>(k)].y - truth.y);
              ade += e;
              fde = e;
            }
            row[i].ade += ade / opt.predicted;
            row[i].fde += fde;
            ++row[i].windows;
          }
        }
      }
    }
    for (PredictorScore& s : row) {
      if (s.windows > 0) {
        s.ade /= static_cast<double>(s.windows);
        s.fde /= static_cast<double>(s.windows);
      }
      scores.push_back(s);
    }
  }
  return scores;
}

std::string predictorTable(const std::vector<PredictorScore>& scores) {
  std::vector<std::string> scenes, predictors;
  std::map<std::pair<std::string, std::string>, const PredictorScore*> at;
  for (const PredictorScore& s : scores) {
    if (std::find(scenes.begin(), scenes.end(), s.scene) == scenes.end()) scenes.push_back(s.scene);
    if (std::find(predictors.begin(), predictors.end(), s.predictor) == predictors.end())
      predictors.push_back(s.predictor);
    at[{s.scene, s.predictor}] = &s;
  }
  std::ostringstream out;
  out << "| predictor |";
  for (const std::string& sc : scenes) out << " " << sc << " |";
  out << " mean |\n|---|";
  for (std::size_t i = 0; i <= scenes.size(); ++i) out << "---|";
  out << "\n";
  char buf[64];
  for (const std::string& p : predictors) {
    out << "| `" << p << "` |";
    double ade = 0, fde = 0;
    for (const std::string& sc : scenes) {
      const PredictorScore* s = at.at({sc, p});
      std::snprintf(buf, sizeof buf, " %.2f / %.2f |", s->ade, s->fde);
      out << buf;
      ade += s->ade;
      fde += s->fde;
    }
    std::snprintf(buf, sizeof buf, " **%.2f / %.2f** |\n", ade / scenes.size(), fde / scenes.size());
    out << buf;
  }
  return out.str();
}

std::vector<TimedPose> predictWays(std::span<const HumanSample> history, int steps, double t, double dt,
                                   const World& world, double clearance, LocalField& field,
                                   std::vector<Hypothesis>& ways, const Pose2D* robot) {
  PredictorConfig pc;
  pc.kind = PredictorKind::Cv;
  pc.time_step = dt;
  PredictionInfo info;
  std::vector<TimedPose> base = HumanPredictor(pc).predict(history, steps, t, &info);
  if (robot) faceRobotIfHeadingUnknown(info, *robot, base);
  predictAlongFreeSpace(world, clearance, base, field, ways);
  return base;
}

std::vector<WalkPredictionScore> scoreWalkPredictions(const ClosedLoopSpec& spec,
                                                      const WalkPredictionOptions& options) {
  constexpr double kStep = 0.5;
  constexpr double kWalkingSpeed = 0.25;  // m/s over the 0.5 s round a scored time
  std::vector<int> at_steps;
  for (double a : options.at_s) {
    const double k = a / kStep;
    if (!(std::isfinite(a) && a > 0.0 && std::abs(k - std::round(k)) < 1e-9))
      throw std::invalid_argument("walk predictions: lead times must be positive multiples of 0.5 s");
    at_steps.push_back(static_cast<int>(std::round(k)));
  }
  if (at_steps.empty()) throw std::invalid_argument("walk predictions: no lead time");
  const int horizon = *std::max_element(at_steps.begin(), at_steps.end());
  const std::vector<std::string> names{"stand", "cv", "map_likeliest", "map_best"};
  const std::filesystem::path dir = spec.file.parent_path();
  const SearchConfig config;
  std::vector<WalkPredictionScore> out;
  LocalField field;
  std::vector<Hypothesis> ways;
  std::vector<HumanSample> history;
  for (const ClosedLoopFamily& fam : spec.families) {
    if (!fam.in_suite) continue;  // the crowd family's walkers are the tracks family's
    std::vector<WalkPredictionScore> rows(names.size());
    std::vector<long> headings(at_steps.size(), 0);  // scored headings per lead time
    for (std::size_t i = 0; i < names.size(); ++i)
      rows[i] = {
          fam.id, names[i], 0, std::vector<double>(at_steps.size()),
          std::vector<double>(at_steps.size(), i == 0 ? std::numeric_limits<double>::quiet_NaN() : 0.0)};
    for (const std::string& file : fam.scenarios) {
      const Scenario sc = loadScenario(dir / file);
      const std::shared_ptr<const World> world = loadWorld(sc);
      const double end = sc.person.duration();
      for (int seed = options.first_seed; seed < options.first_seed + options.seeds; ++seed) {
        Tracker tracker(sc.observation, static_cast<std::uint64_t>(seed));
        const double rate = sc.observation.rate;
        long report = 0;
        for (double t = sc.observation.window; t + horizon * kStep <= end + 1e-9; t += kStep) {
          for (; static_cast<double>(report) / rate <= t + 1e-9; ++report) {
            const double tr = static_cast<double>(report) / rate;
            const TimedPose p = sc.person.poseAt(tr);
            tracker.observe(tr, {p.x, p.y, p.theta}, sc.person, *world);  // seen from where the person is
          }
          tracker.history(t, history);
          if (history.size() < 2) continue;
          const std::vector<TimedPose> base =
              predictWays(history, horizon, t, kStep, *world, config.person_clearance, field, ways);
          for (std::size_t j = 0; j < at_steps.size(); ++j) {
            const auto k = static_cast<std::size_t>(at_steps[j]);
            const double tk = t + k * kStep;
            const TimedPose truth = sc.person.poseAt(tk);
            const auto miss = [&](double x, double y) { return std::hypot(x - truth.x, y - truth.y); };
            // Headings only where the person walks: a standing person's heading is not where they go.
            const TimedPose before = sc.person.poseAt(tk - 0.25), after = sc.person.poseAt(tk + 0.25);
            const bool walking = std::hypot(after.x - before.x, after.y - before.y) / 0.5 >= kWalkingSpeed;
            if (walking) ++headings[j];
            const auto turn = [&](double theta) {
              return walking ? std::abs(wrapAngle(theta - truth.theta)) * 180.0 / std::numbers::pi : 0.0;
            };
            rows[0].error[j] += miss(history.back().x, history.back().y);
            rows[1].error[j] += miss(base[k].x, base[k].y);
            rows[1].heading_error[j] += turn(base[k].theta);
            rows[2].error[j] += miss(ways.front().poses[k].x, ways.front().poses[k].y);
            rows[2].heading_error[j] += turn(ways.front().poses[k].theta);
            const Hypothesis* best = nullptr;
            double best_miss = std::numeric_limits<double>::infinity();
            for (const Hypothesis& h : ways) {
              const double m = miss(h.poses[k].x, h.poses[k].y);
              if (m < best_miss) best_miss = m, best = &h;
            }
            rows[3].error[j] += best_miss;
            rows[3].heading_error[j] += turn(best->poses[k].theta);
          }
          for (WalkPredictionScore& r : rows) ++r.predictions;
        }
      }
    }
    for (WalkPredictionScore& r : rows) {
      for (double& e : r.error) e = r.predictions > 0 ? e / static_cast<double>(r.predictions) : 0.0;
      for (std::size_t j = 0; j < r.heading_error.size(); ++j)
        r.heading_error[j] = headings[j] > 0 ? r.heading_error[j] / static_cast<double>(headings[j]) : 0.0;
      out.push_back(std::move(r));
    }
  }
  return out;
}

std::string walkPredictionTable(const std::vector<WalkPredictionScore>& scores,
                                const WalkPredictionOptions& options) {
  std::ostringstream out;
  out << "| walks | predictor | predictions |";
  char buf[64];
  for (double a : options.at_s) {
    std::snprintf(buf, sizeof buf, " error at %.1f s (m) |", a);
    out << buf;
  }
  for (double a : options.at_s) {
    std::snprintf(buf, sizeof buf, " heading error at %.1f s (deg) |", a);
    out << buf;
  }
  out << "\n|---|---|---|";
  for (std::size_t i = 0; i < 2 * options.at_s.size(); ++i) out << "---|";
  out << "\n";
  for (const WalkPredictionScore& s : scores) {
    out << "| " << s.family << " | `" << s.predictor << "` | " << s.predictions << " |";
    for (double e : s.error) {
      std::snprintf(buf, sizeof buf, " %.2f |", e);
      out << buf;
    }
    for (double e : s.heading_error) {
      if (std::isnan(e)) {
        out << " - |";
        continue;
      }
      std::snprintf(buf, sizeof buf, " %.1f |", e);
      out << buf;
    }
    out << "\n";
  }
  return out.str();
}

}  // namespace followahead::sim
