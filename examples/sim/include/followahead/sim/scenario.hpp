#pragma once

#include <cstdint>
#include <filesystem>
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "followahead/pose.hpp"
#include "followahead/world.hpp"

namespace followahead::sim {

/// Thrown for a scenario file that cannot be used. what() is "<file>: <field>: <problem>", the field written
/// as a dotted path ("person.path[2].straight"), so the user knows which line to fix.
class ScenarioError : public std::runtime_error {
 public:
  ScenarioError(const std::string& file, const std::string& field, const std::string& problem);
  const std::string& field() const { return field_; }

 private:
  std::string field_;
};

/// The person's ground-truth motion: poses densely sampled in time (map frame, seconds from the run's start).
/// Before the first sample the person is extrapolated backwards at its initial velocity (it walked into the
/// scene), after the last one it stands still. Immutable; thread-safe.
class PersonTrajectory {
 public:
  PersonTrajectory() = default;
  /// `samples` strictly increasing in t, starting at t = 0, at least two. Throws std::invalid_argument.
  explicit PersonTrajectory(std::vector<TimedPose> samples);

  /// Pose at time t (linear interpolation of position, heading of the segment's motion, or the sample's
  /// heading while standing).
  TimedPose poseAt(double t) const;
  double duration() const { return samples_.empty() ? 0.0 : samples_.back().t; }
  const std::vector<TimedPose>& samples() const { return samples_; }
  double length() const;

 private:
  std::vector<TimedPose> samples_;
};

/// One piece of a segment path: walk straight, walk an arc (turn by `turn` at the turn rate), or stand.
struct PathSegment {
  enum class Kind { Straight, Turn, Wait } kind = Kind::Straight;
  double amount = 0.0;  ///< Straight: metres (> 0); Turn: radians, + counter-clockwise; Wait: seconds (> 0)
  double speed = 0.0;   ///< m/s along the path (> 0; for Wait unused)
  double turn_rate = 0.0;  ///< rad/s magnitude during a Turn (> 0); the arc radius is speed / turn_rate
};

/// Integrates segments from `start` at `sample_dt` seconds. Throws std::invalid_argument on a bad segment.
PersonTrajectory trajectoryFromSegments(const Pose2D& start, const std::vector<PathSegment>& segments,
                                        double sample_dt = 0.05);

/// Walks the polyline through `waypoints` (x, y in metres), segment i at speeds[i] m/s (one speed for all
/// when speeds has one entry). Heading: the segment's direction. Throws std::invalid_argument.
PersonTrajectory trajectoryFromPolyline(const std::vector<Pose2D>& waypoints,
                                        const std::vector<double>& speeds, double sample_dt = 0.05);

/// A stop of a route: a point the person walks to, and how long they stand there (s, 0: walk on).
struct RouteWaypoint {
  double x = 0.0;
  double y = 0.0;
  double wait = 0.0;
};

/// A walk planned on the map, as people walk: the shortest path between consecutive waypoints that keeps
/// `clearance` metres from obstacles (and prefers the middle of corridors), straightened where the straight
/// line keeps that clearance, then walked at `speed` m/s by a walker that turns at most 1.5 rad/s and slows
/// down to round a corner (speed times max(0.45, cos(heading error))). Throws std::invalid_argument when a
/// leg has no such path.
PersonTrajectory trajectoryFromRoute(const World& world, const std::vector<RouteWaypoint>& route,
                                     double speed, double clearance, double sample_dt = 0.05);

/// A track of the ETH/UCY CSVs (`track_id,t,x,y`), cut to [from, to] seconds of the track's own clock (to <
/// 0: to the end), moved rigidly so its first sample lies at `place` (x, y) and its initial direction of
/// motion (first 1.2 s) points along place.theta. Time restarts at 0. Throws std::invalid_argument (unknown
/// id, too short, unreadable file).
PersonTrajectory trajectoryFromTrack(const std::filesystem::path& csv, int track_id, double from, double to,
                                     const Pose2D& place);

/// Someone else walking through the scene (a replayed ETH/UCY track): there only from their first sample to
/// their last, on the run's clock. Immutable; thread-safe.
struct CrowdWalker {
  int id = 0;                      ///< the track's id in its CSV
  std::vector<TimedPose> samples;  ///< strictly increasing in t, at least two (theta unused)
  /// Where they are at time t (linear interpolation); false before their first sample or after their last.
  bool at(double t, double& x, double& y) const;
};

/// The other tracks of the CSV that trajectoryFromTrack(csv, track_id, from, to, place) replays: every track
/// with at least two samples within the same window, moved by the same rigid motion and put on the same
/// clock. Throws std::invalid_argument as trajectoryFromTrack does.
std::vector<CrowdWalker> crowdFromTrack(const std::filesystem::path& csv, int track_id, double from,
                                        double to, const Pose2D& place);

/// Every track of an ETH/UCY CSV (`track_id,t,x,y`) by id, samples in file order (theta 0). Throws
/// std::invalid_argument naming the file and line of a bad row.
std::map<int, std::vector<TimedPose>> readTracks(const std::filesystem::path& csv);

/// Summary of one track of a CSV, for choosing tracks to replay (fa-sim tracks).
struct TrackInfo {
  int id = 0;
  double duration = 0.0;    ///< s
  double length = 0.0;      ///< m
  double mean_speed = 0.0;  ///< m/s
  double max_speed = 0.0;   ///< m/s between consecutive samples
};
std::vector<TrackInfo> listTracks(const std::filesystem::path& csv);

/// The closed-loop suite's rule for a scene's tracks to lead: the `count` longest that last at least
/// `min_duration` s, walk `min_speed`..`max_speed` m/s on average and never faster than `max_step_speed` m/s
/// between two samples (ties: the lower id). Throws std::invalid_argument for an unreadable file.
std::vector<int> pickTracks(const std::filesystem::path& csv, int count = 2, double min_duration = 20.0,
                            double min_speed = 0.3, double max_speed = 0.65, double max_step_speed = 1.5);

/// Where a scenario's map comes from. An empty `file` is obstacle-free space (the paper's Table II setting).
struct MapSpec {
  std::filesystem::path file;  ///< map_server YAML, absolute after parsing
  std::string id;              ///< map id used with --server (file stem, or given)
};

/// How the robot drives the planner's answer.
enum class DriveMode {
  /// The goal goes to a navigation stack (NavStack: a global path over the inflated map, a pure-pursuit
  /// follower, acceleration limits), as the ROS bridge hands it to move_base or nav2; no goal: it stops.
  NavStack,
  /// Straight at the goal on the plan's clock, the tree's path where that line is blocked, v in [0.5, 0.65]
  /// m/s
  /// (the paper's robot; the reproduction of its Tables I and II).
  Direct,
  /// The tree's path from the root to the goal, step by step, at the same limits as Direct.
  Path,
};

struct RobotSpec {
  Pose2D start;
  double radius = 0.3;  ///< m; the footprint: the simulator counts a contact closer than this to an obstacle
  /// m added to `radius` for the planner (its safety_margin, as a costmap's inflation): with the Direct drive
  /// the tracker cuts the plan's 45 degree corners by a few centimetres, so a plan that grazes a wall at
  /// exactly `radius` would touch it.
  double plan_margin = 0.1;
  DriveMode drive = DriveMode::NavStack;
};

/// The person tracker: what the bridge is told about the person. The defaults are a real tracker's: noisy
/// positions, dropped detections, no heading, nothing through walls or beyond its range.
struct ObservationSpec {
  double window = 3.0;      ///< s of person history sent with each plan (the paper's 3 s)
  double rate = 10.0;       ///< Hz at which the tracker reports
  double noise_std = 0.05;  ///< m; Gaussian noise on each reported x and y
  double drop_rate = 0.1;   ///< probability that a detection is missing (independently per report)
  double range = 8.0;       ///< m; no detection farther than this from the robot
  bool needs_sight = true;  ///< no detection without line of sight from the robot (World::lineOfSight)
  bool heading = false;     ///< report the person's heading too
  double heading_noise_std = 0.15;  ///< rad of Gaussian noise on a reported heading

  /// Exact, complete observations with heading (`observation: ideal`): the paper's simulation.
  static ObservationSpec ideal() {
    ObservationSpec o;
    o.noise_std = 0.0;
    o.drop_rate = 0.0;
    o.range = std::numeric_limits<double>::infinity();
    o.needs_sight = false;
    o.heading = true;
    o.heading_noise_std = 0.0;
    return o;
  }
};

/// Everything one closed-loop experiment needs: a parsed scenario file.
struct Scenario {
  std::string name;  ///< file stem unless given
  std::string description;
  std::filesystem::path source;  ///< the scenario file
  MapSpec map;
  RobotSpec robot;
  ObservationSpec observation;
  PersonTrajectory person;
  /// The other people of a replayed track's scene (`person.path.crowd: true`), each a disc of person_radius:
  /// they hide the person from the robot and its tracker, its navigation stack stops short of them, and
  /// they walk on as recorded (they do not make way for the robot; a touch is counted, not prevented).
  std::vector<CrowdWalker> crowd;
  double person_radius = 0.25;    ///< m; the person's path must keep this clearance from obstacles
  double duration = 0.0;          ///< s simulated (default: the person's path, plus 2 s)
  double dt = 0.5;                ///< s between plans (the paper's delta t)
  int expansions = 300;           ///< search budget per plan
  std::vector<double> arrows_at;  ///< s: times where figures draw pose arrows
};

/// Directory that `@data/...` paths in scenario files resolve against (the shared data set). The default is
/// the build's FA_DATA_DIR.
std::filesystem::path defaultDataDir();

/// Parses a scenario file (YAML or JSON; JSON is read as YAML). Relative paths resolve against the file's
/// folder;
/// `@data/` against `data_dir`. Checks every field and throws ScenarioError naming the first bad one. Does
/// not load the map; checkAgainstWorld() does the map-dependent checks.
Scenario loadScenario(const std::filesystem::path& file,
                      const std::filesystem::path& data_dir = defaultDataDir());
/// Same from text; `file` is used for messages and to resolve relative paths.
Scenario parseScenario(const std::string& text, const std::filesystem::path& file,
                       const std::filesystem::path& data_dir = defaultDataDir());

/// Checks that the robot's start is clear at its radius and that the person's path keeps person_radius from
/// obstacles (sampled every 0.1 s). Throws ScenarioError ("robot.start" / "person.path").
void checkAgainstWorld(const Scenario& scenario, const World& world);

/// Loads the scenario's world: its map (OccupancyGrid) or FreeSpace. Throws ScenarioError ("map") when the
/// map cannot be loaded.
std::shared_ptr<const World> loadWorld(const Scenario& scenario);

}  // namespace followahead::sim
