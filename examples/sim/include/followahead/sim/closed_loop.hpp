#pragma once

#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "followahead/sim/bound.hpp"
#include "followahead/sim/report.hpp"
#include "followahead/sim/simulator.hpp"

namespace followahead::sim {

/// One family of the closed-loop suite: walks scored together (real maps; real tracks in free space).
struct ClosedLoopFamily {
  std::string id;
  std::string title;
  std::vector<std::string> scenarios;  ///< files relative to the suite file's folder
  /// false (`in_suite: false`): its own table only, outside "the whole suite", its checks and the paired
  /// table, so that those stay what the checks were decided on (the crowd family).
  bool in_suite = true;
};

/// The thresholds of the suite's checks, written in the suite file before any result is seen (issue #14).
struct ClosedLoopChecks {
  double min_share_in_band = 0.85;   ///< the default, pooled over every walk
  double max_alpha_mean = 20.0;      ///< deg, pooled
  double maps_reward_factor = 1.25;  ///< maps: reward/step >= this x the best of `compare_on_maps`
  std::vector<std::string> compare_on_maps{"ahead", "mcts", "drl"};
  std::string tracks_family = "tracks";
  std::string maps_family = "maps";
  /// The checks whose failure fails `fa-sim closed-loop --check` and `fa-sim report --check` (CI): names of
  /// contacts, band, alpha, occlusion, lost, no_goal, tracks_reward, maps_reward. Every check is reported.
  std::vector<std::string> gate;
};

/// The closed-loop suite (examples/scenarios/real/suite.yaml): every method on every walk over `seeds` seeds
/// (the tracker noise and the rollouts), the baseline first.
struct ClosedLoopSpec {
  std::filesystem::path file;
  std::vector<ClosedLoopFamily> families;
  std::vector<std::string> methods;
  std::string baseline = "ahead";
  std::string default_method;           ///< the method the checks apply to (the service's default)
  std::vector<std::string> track_pick;  ///< the rule that picked the tracks, as text for the report
  int seeds = 3;
  int first_seed = 0;  ///< seeds first_seed .. first_seed + seeds - 1 (another set to tune on than to report)
  ClosedLoopChecks checks;
  /// Applied to every scenario of the suite when set (a development suite re-uses the paper's scenarios with
  /// the real robot's settings): the footprint, the planner's margin, the drive, the real tracker.
  std::optional<double> robot_radius, plan_margin;
  std::optional<DriveMode> drive;
  bool real_tracker = false;  ///< replace each scenario's observation by the default (real) tracker
  /// m/s: the robot base's top speed in place of the navigation stack's 0.65 (the planner is told it too):
  /// how much a faster base would follow better. Never set by a suite file, so the report's figures stay at
  /// 0.65.
  std::optional<double> max_speed;
  /// fa-bridge's goal hysteresis (BridgeSpec::goal_min_move, goal_min_turn) in place of its defaults: what
  /// another `goal_min_move` / `goal_min_turn_deg` in fa_bridge.yaml would do. Never set by a suite file
  /// either.
  std::optional<double> goal_min_move, goal_min_turn;
  /// Steps the `dp_oracle` / `dp_predicted` rows look ahead (SimOptions::foresight_horizon) in place of 16:
  /// how much of perfect foresight's gain needs the far future. Never set by a suite file.
  std::optional<int> foresight_horizon;
  /// The navigation stack's costmap sees the person (NavStackConfig::sees_person), as a robot's laser
  /// obstacle layer marks people: the suite file's `nav_sees_person`, and what the runs use (`fa-sim
  /// closed-loop --nav-sees-person / --nav-blind` change the second, a what-if the report flags).
  bool suite_nav_sees_person = false;
  bool nav_sees_person = false;
  /// The grid of each walk's bound (FollowBoundConfig::cells_per_step): finer to check that the bound has
  /// converged; 0 skips the bounds.
  int bound_cells_per_step = FollowBoundConfig{}.cells_per_step;
};

/// Reads the suite file; throws std::runtime_error naming the file and the field.
ClosedLoopSpec readClosedLoopSpec(const std::filesystem::path& file);

/// Sums of one method over a set of runs; the table's figures are derived from them (time-weighted: every
/// scored 0.5 s step counts once).
struct ClosedLoopTotals {
  long steps = 0;
  int runs = 0;
  int contacts = 0;
  int contact_ticks = 0;
  int person_touches = 0;
  double person_touch_time = 0.0;  ///< s
  int crowd_runs = 0;              ///< runs among other people (Scenario::crowd)
  int others_touches = 0;
  int others_driven_into = 0;
  double others_touch_time = 0.0;  ///< s
  double seconds = 0.0;            ///< s scored
  long in_band = 0;
  double alpha_sum = 0.0;
  long occluded = 0;
  /// Where the scored steps were, by the true distance and |alpha|: at 1-2 m in front (|alpha| <= 45 deg),
  /// beside (45-135 deg) and behind (above 135 deg); closer than 1 m; 2-4 m; farther than 4 m. The six add
  /// up to `steps`: where a method loses its time at 1-2 m, and where it is in the band but not ahead.
  long band_front = 0, band_beside = 0, band_behind = 0, too_close = 0, too_far = 0, far_off = 0;
  int lost = 0;
  int lost_keepable = 0;
  int strandings = 0;
  long dithering = 0;  ///< plan steps (RunMetrics::dithering_steps)
  double reward_sum = 0.0;
  int no_goal = 0;
  int holds = 0;
  std::map<std::string, int> hold_reasons;
  int reversals = 0;
  int loops = 0;
  double jerk_weighted = 0.0;  ///< sum over runs of jerk_rms * steps
  std::vector<double> plan_ms;

  void add(const RunResult& run);
  double shareInBand() const { return steps ? static_cast<double>(in_band) / steps : 0.0; }
  double alphaMean() const { return steps ? alpha_sum / steps : 0.0; }
  double sharePersonTouched() const { return seconds > 0 ? person_touch_time / seconds : 0.0; }
  double shareOthersTouched() const { return seconds > 0 ? others_touch_time / seconds : 0.0; }
  double shareOccluded() const { return steps ? static_cast<double>(occluded) / steps : 0.0; }
  double share(long n) const { return steps ? static_cast<double>(n) / steps : 0.0; }
  double rewardPerStep() const { return steps ? reward_sum / steps : 0.0; }
  double jerk() const { return steps ? jerk_weighted / steps : 0.0; }
  double planMsQuantile(double q) const;
};

struct ClosedLoopResult {
  /// (scenario file, method) -> one run per seed.
  std::map<std::string, std::map<std::string, std::vector<RunResult>>> runs;
  /// Per scenario file: share of the walk at which the formation point (1.5 m straight ahead of the person)
  /// is inside an obstacle or out of the person's sight. A property of the walk, not of a method: above 0 the
  /// obstacles hide the person from a robot that stays in formation.
  std::map<std::string, double> formation_blocked;
  std::map<std::string, std::string> family_of;  ///< scenario file -> family id
  std::vector<std::string> outside_suite;        ///< ids of the families with in_suite false
  /// Per scenario file: what no planner could beat there (followBound at the suite's top speed).
  std::map<std::string, FollowBound> bound;
  double seconds = 0.0;  ///< wall time of the suite
};

/// Runs the suite, `jobs` runs at a time; prints progress to stderr.
ClosedLoopResult runClosedLoop(const ClosedLoopSpec& spec, const BackendFactory& factory, int jobs);

/// The walks' bounds pooled over the family, or over the whole suite when `family` is empty.
FollowBoundTotals boundTotals(const ClosedLoopResult& result, const std::string& family);

/// True when the scenario file belongs to `family`; with an empty `family`, to the whole suite (every family
/// but those outside it).
bool inFamily(const ClosedLoopResult& result, const std::string& file, const std::string& family);

/// Totals of `method` over the family (every seed), or over the whole suite when `family` is empty.
ClosedLoopTotals totals(const ClosedLoopResult& result, const std::string& family, const std::string& method);

/// One figure of `method` minus the same figure of a reference over the same runs, and a 95 % interval of it
/// from resampling the walks (each walk drawn with all its seeds, since a walk's seeds are alike): how much
/// of a difference another draw of walks would keep.
struct PairedDifference {
  double value = 0.0;
  double low = 0.0, high = 0.0;
};

/// The figures the rule for a new default reads (examples/results/analysis.md), as paired differences.
struct PairedDifferences {
  int walks = 0;
  int runs = 0;                      ///< pairs: one walk and seed both methods ran
  PairedDifference share_in_band;    ///< of the time (0..1)
  PairedDifference alpha_mean;       ///< deg
  PairedDifference share_occluded;   ///< of the time (0..1)
  PairedDifference lost_keepable;    ///< events
  PairedDifference reward_per_step;  ///< eq. 1
};

/// `method` minus `reference` over the family's walks (the whole suite when `family` is empty), pooled as
/// the tables pool (time-weighted); the interval from `resamples` draws with a fixed seed, so that a report
/// is reproducible. Walks that lack either method are left out; none left: all zero.
PairedDifferences pairedDifferences(const ClosedLoopResult& result, const std::string& family,
                                    const std::string& method, const std::string& reference,
                                    int resamples = 2000);

/// The report's closed-loop section: the checks (counting failures into `failed`), one table per family and
/// one for the whole suite, every method and the baseline, then a per-walk table.
std::string closedLoopMarkdown(const ClosedLoopSpec& spec, const ClosedLoopResult& result, int& failed);

/// One CSV row per run (scenario, family, method, seed and the run's metrics).
std::string closedLoopCsv(const ClosedLoopResult& result);

}  // namespace followahead::sim
