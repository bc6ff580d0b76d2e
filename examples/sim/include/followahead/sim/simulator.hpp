#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "followahead/config.hpp"
#include "followahead/mcts.hpp"
#include "followahead/plan.hpp"
#include "followahead/qnet.hpp"
#include "followahead/sim/bound.hpp"
#include "followahead/sim/nav_stack.hpp"
#include "followahead/sim/scenario.hpp"
#include "followahead/sim/unicycle.hpp"
#include "followahead/world.hpp"

namespace followahead::sim {

/// A named way of choosing the robot's goal. The three paper methods map onto SearchMethod; each added
/// variant has its own name so that "mcts_drl" always means the paper's method.
struct MethodSpec {
  std::string name;  ///< "drl", "mcts", "mcts_drl", "drl_masked", "mcts_drl_ctrv", "mcts_drl_oracle", "stand"
  SearchMethod search = SearchMethod::MctsDrl;
  PredictorKind predictor = PredictorKind::Linear;
  bool stand = false;   ///< the robot never moves (a baseline for tests: no planner call)
  bool random = false;  ///< results depend on the seed (run over many seeds)
  /// A diagnostic, not a method: the planner gets the person's true future poses (the request's
  /// `prediction`) instead of predicting them, so its row shows what the predictor costs.
  bool oracle = false;
  /// The planner is not given the map (it plans in free space); the robot still meets the obstacles. This is
  /// `drl`, the paper's DRL baseline as it describes it: trained without obstacles, unable to avoid them.
  bool blind = false;
  /// No planner: the goal is `ahead_distance` metres ahead of the newest observed position along the
  /// direction of the last second's observed displacement (kept while that is shorter than 0.15 m), facing
  /// that way. What a robotics team tries first; the `ahead` baseline beside every method.
  bool ahead = false;
  /// No planner either, and a diagnostic like `oracle`: the goal is foresightGoal's, the grid optimum over
  /// the person's true next 8 s (`dp_oracle`): what perfect foresight buys a robot driven by a goal every 0.5
  /// s.
  bool foresight = false;
  /// With `foresight`: the optimum over the service's own prediction (cv, along free space) of the person's
  /// next 8 s instead of the truth (`dp_predicted`).
  bool foresight_predicted = false;
  LeafValue leaf = LeafValue::Net;  ///< Lead's value beyond its horizon
  bool map_aware = true;            ///< Lead's prediction follows free space
  bool spread = true;               ///< Lead averages each step's reward over the person's spread
  double reward_floor = -2.0;       ///< Lead's floor of eq. 1 (-1: eq. 1's own)
  bool keep_pace = true;            ///< Lead also tries keeping pace with the formation
  bool follow_behind = true;        ///< Lead also tries following behind where the map can block
  bool formation_tail =
      SearchConfig{}.formation_tail;  ///< Lead: the tail in the open by the time to the front
  double person_radius = SearchConfig{}.person_radius;  ///< m: Lead's paths go round the person's body
  double occlusion_penalty = SearchConfig{}.occlusion_penalty;  ///< Lead: a step out of sight below the floor
  double person_margin_cost = SearchConfig{}.person_margin_cost;  ///< Lead: per metre in the person's margin
  double heading_hold = SearchConfig{}.heading_hold;  ///< Lead: rad of heading std predicted as standing
  double leaf_near_obstacles = SearchConfig{}.leaf_near_obstacles;  ///< Lead: the leaf's share near obstacles
  /// The bridge keeps planning for BridgeSpec::seek_for seconds after it would hold for a person out of
  /// sight: from the last history, the request's `now` the robot's time, so the service predicts the person
  /// forward and the robot goes where they are likely to be instead of stopping where it lost them.
  bool seek = false;
  /// The bridge re-acquires a person it lost: a planned goal beside the robot while they are unseen becomes
  /// where they were last reported (BridgeSpec::reacquire_near; fa-bridge's --reacquire-near).
  bool reacquire = false;
  /// The bridge sends the other people its tracker reports with each plan, as fa-bridge does by default
  /// (--people-max-age 0.5, every Lead row since stop 29); off (`lead_no_people` and the other methods): the
  /// planner knows only the map and the followed person.
  bool people = false;
  /// With `people`: their velocities too (from the tracker's displacement over 0.5 s, with its noise), as
  /// fa-bridge sends them, so that Lead predicts the walkers (off: `lead_people_still`, everyone standing).
  bool people_velocity = false;

  /// True when the goal comes from a plan backend (the planner library or a server), not from the simulator.
  bool plans() const { return !stand && !ahead && !foresight; }
};

/// Metres ahead of the person the `ahead` baseline puts its goal (the middle of eq. 1's [1, 2] m band).
constexpr double kAheadDistance = 1.5;

/// Looks a method up by name; returns false for an unknown name.
bool findMethod(const std::string& name, MethodSpec& out);
/// All method names, the paper's three first.
std::vector<std::string> methodNames();

/// Something that answers plans: the library in-process, or a running fa-server.
class PlanBackend {
 public:
  virtual ~PlanBackend() = default;
  /// Plans with the given settings, on the backend's map, or in free space when `use_map` is false.
  /// `out.status`, `out.goal`, `out.path` and `out.stats` must be filled.
  virtual void plan(const PlanRequest& request, const SearchConfig& config, int expansions, bool use_map,
                    PlanResult& out) = 0;
  virtual std::string describe() const = 0;
};

/// The planner library in this process, planning on `world`. Not thread-safe (one Planner).
class LocalBackend final : public PlanBackend {
 public:
  /// `lead_qnet`: Lead's leaf value (null: `qnet`).
  LocalBackend(std::shared_ptr<const QNet> qnet, std::shared_ptr<const World> world,
               std::shared_ptr<const QNet> lead_qnet = nullptr);
  void plan(const PlanRequest& request, const SearchConfig& config, int expansions, bool use_map,
            PlanResult& out) override;
  std::string describe() const override { return "library"; }

 private:
  Planner planner_;
  std::shared_ptr<const World> world_;
};

/// A running fa-server at `url` (http://host:port). The scenario's map is uploaded once with PUT
/// /v1/maps/{id} (nav_msgs/OccupancyGrid-shaped JSON); `map_id` empty plans in free space. Keep-alive,
/// TCP_NODELAY. Throws std::runtime_error when the server cannot be reached or answers an error.
class HttpBackend final : public PlanBackend {
 public:
  HttpBackend(const std::string& url, std::string map_id, const World* world_to_upload);
  ~HttpBackend() override;
  void plan(const PlanRequest& request, const SearchConfig& config, int expansions, bool use_map,
            PlanResult& out) override;
  std::string describe() const override;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// One planning step of a run, scored at its time (the end of the previous control interval).
struct StepRecord {
  double t = 0.0;                 ///< s
  Pose2D robot;                   ///< true robot pose
  Pose2D person;                  ///< true person pose
  double distance = 0.0;          ///< m
  double alpha_deg = 0.0;         ///< eq. 1's alpha, [0, 180]
  double alpha_signed_deg = 0.0;  ///< signed: + when the robot is to the person's left
  double reward = 0.0;            ///< eq. 1
  bool occluded = false;          ///< no line of sight from robot to person (World::lineOfSight)
  bool in_collision = false;      ///< the robot touched an obstacle during the interval that ended here
  bool has_goal = false;          ///< the plan made at this step returned a goal (the bridge did not hold)
  Pose2D goal;
  std::string hold;      ///< why the robot got no goal at this step (RunMetrics::hold_reasons); empty: it did
  double plan_ms = 0.0;  ///< wall-clock of the plan call (0 without one)
  int expansions = 0;
  int nodes = 0;
};

/// The figures of one run (see the list). Means and shares are over the scored steps (t > 0).
struct RunMetrics {
  int steps = 0;
  double reward_sum = 0.0;
  double reward_mean = 0.0;  ///< eq. 1 per scored step
  double distance_mean = 0.0, distance_std = 0.0;
  double alpha_mean = 0.0, alpha_std = 0.0;                ///< unsigned, degrees
  double alpha_signed_mean = 0.0, alpha_signed_std = 0.0;  ///< signed, degrees (the paper's Table II)
  double share_in_band = 0.0;                              ///< distance in [1, 2] m
  int collisions = 0;           ///< contact events: free -> touching an obstacle (20 Hz)
  int contact_ticks = 0;        ///< 20 Hz ticks spent touching
  double collision_time = 0.0;  ///< s spent touching
  /// The robot bumping into the person: entries into, and seconds of, the footprint overlapping the person's
  /// disc (centres closer than the robot's radius + Scenario::person_radius), at 20 Hz. A navigation stack
  /// model blind to the person (NavStackConfig::sees_person false) plans round the map only, so then nothing
  /// but the planner keeps the robot off the person.
  int person_touches = 0;
  double person_touch_time = 0.0;
  /// The same for the other people of the scene (Scenario::crowd): entries into, and seconds of, the
  /// footprint overlapping anyone else's disc. They walk on as recorded, so some touches no robot can avoid.
  bool crowd = false;  ///< the scene had other people (Scenario::crowd)
  int others_touches = 0;
  /// Of those entries, the ones the robot drove into: its own velocity closed on someone it began to touch
  /// faster than 0.1 m/s (the others do not make way, so they walk into a waiting robot too).
  int others_driven_into = 0;
  double others_touch_time = 0.0;
  double share_occluded = 0.0;
  /// Entries into "lost": the person farther than 4 m, or out of sight for more than 2 s.
  int lost = 0;
  /// Of those, the ones a walking robot could have prevented: the person's mean speed over the 5 s before was
  /// within the robot's top speed.
  int lost_keepable = 0;
  /// Times the robot stood while the person was lost: 16 plan steps in a row (8 s) with the person
  /// out of sight or farther than 4 m and the robot moving less than 5 cm a step. Lost events count such a
  /// run once however long it stands, and a robot that seeks, finds and loses the person again twice.
  int strandings = 0;
  /// Plan steps at which the robot dithered: it moved less than 10 cm over the last second while the person,
  /// in sight and within 4 m, walked more than 25 cm, and one of the two goals it drove to over that second
  /// was handed over 0.8 m or more from the goal before it (the answers flip between places and the robot
  /// turns on the spot between them: a goal oscillation its own stack cannot smooth).
  int dithering_steps = 0;
  int no_goal = 0;  ///< planner answers without a goal
  int holds = 0;    ///< plan steps at which the robot was given no goal (those answers included)
  /// Holds by reason: "no goal: <the planner's reason>", "person lost" (no report for
  /// BridgeSpec::hold_after), "navigation stack: no path to the goal" (the goal was handed over but the stack
  /// found no path).
  std::map<std::string, int> hold_reasons;
  int reversals = 0;      ///< heading reversals: > 10 deg one way in a 0.5 s step, > 10 deg back the next
  int loops = 0;          ///< times the heading's range within 10 s reached a full turn
  double jerk_rms = 0.0;  ///< m/s^3, of the forward speed at 20 Hz
  double plan_ms_mean = 0.0, plan_ms_p50 = 0.0, plan_ms_p95 = 0.0, plan_ms_max = 0.0;
};

struct RunResult {
  std::string scenario;
  std::string method;
  std::uint64_t seed = 0;
  std::string backend;
  std::vector<StepRecord> steps;       ///< index 0 is t = 0 (not scored)
  std::vector<TimedPose> robot_trace;  ///< every control tick (20 Hz), for figures
  std::vector<double> speed_trace;     ///< forward speed at every control tick, m/s
  RunMetrics metrics;
};

/// What fa-bridge does between the tracker and the planner, and between the planner and the base.
struct BridgeSpec {
  /// s without a detection: hold (or seek), as fa-bridge does after its occlusion_tolerance, 1.5 s from the
  /// newest pose (until stop 32 this model waited 2 s, 0.5 s longer than the bridge it stands for).
  double hold_after = 1.5;
  double seek_for = 8.0;  ///< s after hold_after that a seeking method (MethodSpec::seek) still plans
  /// Re-acquisition (MethodSpec::reacquire; fa-bridge's reacquire_near): unseen longer than reacquire_after
  /// (fa-bridge's occlusion_after), a planned goal within reacquire_near of the robot becomes the newest
  /// report's position until the robot is that close to it or the person is reported again.
  double reacquire_after = 0.5;
  double reacquire_near = 0.3;
  double goal_min_move = 0.15;  ///< m: a new goal is handed over only when it moved this much ...
  double goal_min_turn = 0.2;   ///< rad (11.5 deg) ... or turned this much from the last one handed over
};

struct SimOptions {
  UnicycleLimits limits;  ///< the Direct and Path drives
  NavStackConfig nav;     ///< the NavStack drive
  /// The NavStack drive's costmap, built once per world and radius; built by simulate() when null.
  std::shared_ptr<const NavCostmap> costmap;
  BridgeSpec bridge;
  std::uint64_t seed = 0;  ///< seeds the tracker and the MCTS rollouts
  /// Steps of the future (0.5 s each) the `dp_oracle` / `dp_predicted` optimum looks ahead.
  int foresight_horizon = ForesightConfig{}.horizon;
};

/// Runs one closed loop: every scenario.dt the bridge plans from the true robot pose and the tracker's
/// history of the person (scenario.observation), or holds; the robot drives the answer
/// (scenario.robot.drive); it cannot enter obstacles (a blocked move is a contact, counted). Scoring uses the
/// true poses. `world` is the simulator's ground truth (collisions, occlusion, the tracker's sight); the
/// backend plans on its own copy.
RunResult simulate(const Scenario& scenario, const World& world, PlanBackend* backend,
                   const MethodSpec& method, const SimOptions& options);

/// Metrics of a list of steps (index 0 skipped) plus the collision figures. Lost events, smoothness and the
/// no-goal reasons need the run: finishMetrics() adds them.
RunMetrics computeMetrics(const std::vector<StepRecord>& steps, int collisions, double collision_time);

/// Adds to run.metrics what needs the whole run: lost events (and the keepable ones, against `top_speed`
/// m/s), reversals, loops, jerk (from the traces at `tick` s) and the holds by reason. simulate() calls it.
void finishMetrics(RunResult& run, const Scenario& scenario, double top_speed, double tick);

/// Earliest time (s, on a 0.05 s grid) at which a robot leaving the scenario's start at `v_max` in a straight
/// line could stand `lead` metres straight in front of the person, or +infinity if not within the scenario's
/// duration. A lower bound (no turning, no obstacles): a start with a late time cannot be in the paper's
/// formation for most of the run, whatever the planner does (0.65 m/s against a 0.6 m/s walker).
double formationReachTime(const Scenario& scenario, double v_max, double lead = 1.5);

/// Signed alpha in degrees: the angle from the person's heading to the person-to-robot vector, (-180, 180].
double signedAheadAngleDeg(const Pose2D& robot, const Pose2D& person);

}  // namespace followahead::sim
