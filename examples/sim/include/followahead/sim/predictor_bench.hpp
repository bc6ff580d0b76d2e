#pragma once

#include <cstdint>
#include <filesystem>
#include <span>
#include <string>
#include <vector>

#include "followahead/human_predictor.hpp"
#include "followahead/local_field.hpp"
#include "followahead/map_prediction.hpp"
#include "followahead/world.hpp"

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

struct ClosedLoopSpec;

/// The prediction `lead` plans on, as Planner::plan makes it: constant velocity from `history` for `steps` of
/// `dt` from `t` (returned), and the ways along free space over it (predictAlongFreeSpace) into `ways`. With
/// `robot`, a standing person of unknown heading faces it (faceRobotIfHeadingUnknown). `field` is scratch.
std::vector<TimedPose> predictWays(std::span<const HumanSample> history, int steps, double t, double dt,
                                   const World& world, double clearance, LocalField& field,
                                   std::vector<Hypothesis>& ways, const Pose2D* robot = nullptr);

/// How far the person predictions the planner plans on are from where the person of the closed-loop suite's
/// walks really is, a few seconds on: at every plan time (every 0.5 s once the tracker's window is full,
/// while the walk lasts that long), the tracker's noisy reports (the suite's tracker, always in sight) of the
/// last window, the constant-velocity prediction and the map-aware ways over it (predictAlongFreeSpace),
/// against the true pose. Rows: `stand` (the person stays at the newest report: the trivial baseline), `cv`,
/// `map_likeliest` (the heaviest way, what `lead` plans its pacing on), `map_best` (the way nearest the
/// truth, a diagnostic: what a perfect pick among the ways would give). Headings are scored too, against the
/// true pose's: `cv` holds the heading it has now (the trivial heading), `stand` has none (NaN).
struct WalkPredictionScore {
  std::string family;
  std::string predictor;
  long predictions = 0;
  std::vector<double> error;          ///< mean metres at each of WalkPredictionOptions::at_s
  std::vector<double> heading_error;  ///< mean |heading difference| in degrees, the same lead times
};

struct WalkPredictionOptions {
  std::vector<double> at_s{1.0, 2.0, 4.0, 6.0, 8.0};  ///< lead times scored, s (multiples of 0.5)
  int seeds = 1;                                      ///< tracker seeds per walk, from first_seed
  int first_seed = 0;
};

/// Per family in the suite (ClosedLoopFamily::in_suite; the crowd family walks the tracks family's walkers)
/// and predictor. Throws what readClosedLoopSpec / loadScenario throw, and std::invalid_argument for lead
/// times that are not positive multiples of 0.5 s.
std::vector<WalkPredictionScore> scoreWalkPredictions(const ClosedLoopSpec& spec,
                                                      const WalkPredictionOptions& options);

/// A Markdown table: one row per family and predictor, the mean error at each lead time, then the mean
/// heading error at each ("-" where a predictor has no heading).
std::string walkPredictionTable(const std::vector<WalkPredictionScore>& scores,
                                const WalkPredictionOptions& options);

}  // namespace followahead::sim
