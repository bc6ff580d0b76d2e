#include "followahead/sim/predictor_bench.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <random>
#include <sstream>
#include <stdexcept>

#include "followahead/config.hpp"
#include "followahead/human_predictor.hpp"
#include "followahead/sim/scenario.hpp"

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

}  // namespace followahead::sim
