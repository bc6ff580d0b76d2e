#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace followahead::sim {

/// One scene of the trajectory-prediction benchmark: its name and the CSVs (`track_id,t,x,y`) it pools.
struct BenchScene {
  std::string name;
  std::vector<std::filesystem::path> files;
};

/// The field's standard leave-one-out scenes (ETH, HOTEL, UNIV = students001 + students003, ZARA1, ZARA2) in
/// `data_dir`/trajectories.
std::vector<BenchScene> standardScenes(const std::filesystem::path& data_dir);

struct PredictorBenchOptions {
  int observed = 8;    ///< samples given to the predictor (2.5 Hz: 2.8 s)
  int predicted = 12;  ///< samples predicted and scored (4.8 s)
  double noise_std =
      0.0;  ///< m of Gaussian noise added to each observed x and y (tracker noise); 0: as annotated
  std::uint64_t seed = 1;  ///< seeds the noise
};

/// ADE / FDE (metres) of one predictor on one scene, averaged over every window of every track.
struct PredictorScore {
  std::string scene;
  std::string predictor;
  long windows = 0;
  double ade = 0.0;
  double fde = 0.0;
};

/// The predictors the benchmark knows: the planner's (`linear`, `ctrv`, `cv`) and the field's anchor
/// `cv_last2` (a constant velocity from the last two observed samples).
std::vector<std::string> benchPredictorNames();

/// Scores every predictor on every scene: each window of `observed + predicted` consecutive samples of a
/// track (sliding by one sample) gives the first `observed` (noised) to the predictor at the samples' own
/// spacing and scores its next `predicted` positions against the annotation. Throws std::invalid_argument for
/// an unknown predictor name or an unreadable file.
std::vector<PredictorScore> benchmarkPredictors(const std::vector<BenchScene>& scenes,
                                                const std::vector<std::string>& predictors,
                                                const PredictorBenchOptions& options);

/// A Markdown table: one row per predictor, ADE / FDE per scene and their mean over the scenes.
std::string predictorTable(const std::vector<PredictorScore>& scores);

}  // namespace followahead::sim
