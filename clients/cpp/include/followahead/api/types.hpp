#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

// The API's types as plain structs, one per JSON document of schemas/ (the contract). Units: metres, radians
// counter-clockwise, seconds; every pose is in the map frame (REP-103). fa-server and the client library
// share them and their one codec (codec.hpp), so that robot code needs no planner library to talk to the
// service. C++17: the ROS 1 adapter, built as C++17, includes them.
namespace followahead::api {

struct Pose {
  double x = 0.0;
  double y = 0.0;
  double theta = 0.0;
};

struct TimedPose {
  double t = 0.0;
  double x = 0.0;
  double y = 0.0;
  double theta = 0.0;
};

/// One observation of the person. `theta` is optional: many trackers give none.
struct HumanSample {
  double t = 0.0;
  double x = 0.0;
  double y = 0.0;
  std::optional<double> theta;
};

/// A person other than the followed one, where the robot's sensors see them now. `radius` unset: 0.25 m.
/// `vx`, `vy` (m/s, both or neither): how they walk; lead then predicts them along it.
struct Person {
  double x = 0.0;
  double y = 0.0;
  std::optional<double> radius;
  std::optional<double> vx;
  std::optional<double> vy;
};

/// Every field optional: an unset field is left out of the request and the server's default applies.
struct PlanOptions {
  std::optional<std::string>
      method;  ///< "lead" (default) | "mcts_drl" | "mcts" | "drl" (GET /v1/info lists them)
  std::optional<int> expansions;
  std::optional<double> deadline_ms;  ///< the server's search deadline (not the HTTP timeout)
  std::optional<int> depth;
  std::optional<double> exploration;
  std::optional<double> time_step;       ///< s
  std::optional<double> step_length;     ///< m
  std::optional<std::string> predictor;  ///< "cv" | "linear" | "ctrv" (default: cv for lead, else linear)
  std::optional<double> robot_radius;    ///< m
  std::optional<double> safety_margin;   ///< m added to robot_radius for planned moves
  std::optional<std::string> tree;       ///< "full" | "path" | "none"
  // lead only
  std::optional<double> max_speed;           ///< m/s, the robot's top speed (its navigation stack's)
  std::optional<double> acceleration;        ///< m/s^2 of its speed-up and braking
  std::optional<double> lead_distance;       ///< m in front of the person
  std::optional<std::string> leaf;           ///< "net" | "zero" | "rollout"
  std::optional<bool> map_aware_prediction;  ///< the person walks along free space
  std::optional<double> person_spread;       ///< m, the person's position spread the reward is averaged over
  std::optional<double> person_spread_rate;  ///< m/s, its growth with the lead time
  std::optional<double> reward_floor;        ///< the search's floor of eq. 1
  std::optional<bool> keep_pace;             ///< also try keeping pace with the formation
  std::optional<bool> follow_behind;         ///< where the map can block, also try following behind
  std::optional<bool> formation_tail;        ///< value beyond the horizon by the time to the formation point
  std::optional<double> person_radius;       ///< m of the person's body that the robot's moves keep off
  std::optional<double> occlusion_penalty;   ///< how much less than the floor a step out of sight is worth
  std::optional<double> person_margin_cost;  ///< per metre of path inside the margin round the person
  std::optional<double> heading_hold;        ///< rad: a walker's heading this uncertain is predicted standing
  std::optional<double> leaf_near_obstacles;  ///< share of the leaf value counted near the map's obstacles
  std::optional<std::uint64_t> seed;
};

/// POST /v1/plan (plan-request.schema.json).
struct PlanRequest {
  Pose robot;
  std::vector<HumanSample> history;   ///< time-ascending, >= 2 samples unless `prediction` is given
  std::vector<TimedPose> prediction;  ///< optional: replaces the server's predictor when not empty
  std::optional<std::string> map_id;  ///< absent = free space
  /// Time of `robot` on the history's clock: a person not seen since is predicted forward to it.
  std::optional<double> now;
  /// Other people in view: planned round and blocking the line of sight to the followed person.
  std::vector<Person> people;
  PlanOptions options;
};

enum class NodeStatus { Ok, Collision, Occluded };

struct TreeNode {
  int id = 0;
  int parent = -1;  ///< -1 for the root (null in JSON)
  int depth = 0;
  std::optional<int> action;  ///< index into the action turns; unset at the root (null in JSON)
  Pose robot;
  Pose human;  ///< the predicted person at this node's depth
  int visits = 0;
  double value = 0.0;  ///< mean backed-up value (own value when never visited)
  NodeStatus status = NodeStatus::Ok;
};

struct PlanStats {
  int expansions = 0;
  int nodes = 0;
  int collisions = 0;
  int occlusions = 0;
  double plan_ms = 0.0;
  bool stopped_by_deadline = false;
  std::string map_cache;  ///< "hit" | "miss" | "none"
};

struct MapRef {
  std::string id;
  std::int64_t version = 0;
};

/// The 200 answer of POST /v1/plan (plan-response.schema.json).
struct PlanAnswer {
  bool ok = false;  ///< status "ok": `goal` is set. false = "no_goal", `reason` says why
  std::string reason;
  std::optional<Pose> goal;
  double value = 0.0;
  std::vector<Pose> path;                   ///< root to goal
  std::vector<TimedPose> human_prediction;  ///< the prediction the search used, absolute times
  /// Every node with tree "full", root..goal with "path"; `has_tree` false (JSON null) with "none".
  std::vector<TreeNode> tree;
  bool has_tree = true;
  PlanStats stats;
  std::optional<MapRef> map;
  std::string request_id;  ///< X-Request-ID of the answer (a header, not part of the JSON)
};

/// One map (map-info.schema.json): GET /v1/maps/{id}, PUT's answer, an entry of GET /v1/maps.
struct MapInfo {
  std::string id;
  std::string kind;    ///< "grid" | "octomap"
  std::string format;  ///< "yaml" | "bt" | "ot": the file it is stored as
  double resolution = 0.0;
  std::optional<int> width;  ///< cells; unknown for an OctoMap not loaded yet
  std::optional<int> height;
  std::optional<Pose> origin;
  std::int64_t bytes = 0;                    ///< of its files on disk
  std::optional<std::int64_t> memory_bytes;  ///< held in the cache, when loaded
  std::int64_t version = 0;
  bool loaded = false;
};

/// A nav_msgs/OccupancyGrid-shaped map (map-upload.schema.json): `data` row-major from the origin, -1
/// unknown, 0..100 occupancy.
struct OccupancyGridMap {
  double resolution = 0.05;
  int width = 0;
  int height = 0;
  Pose origin;
  std::vector<std::int8_t> data;
};

/// One entry of a problem's `errors` (RFC 9457 section 3): an RFC 6901 pointer into the request and what is
/// wrong there.
struct FieldError {
  std::string pointer;
  std::string detail;
};

/// An application/problem+json body (problem.schema.json, RFC 9457).
struct Problem {
  std::string type;
  std::string title;
  int status = 0;
  std::string detail;
  std::string instance;
  std::string request_id;
  std::vector<FieldError> errors;
};

/// GET /v1/info (info.schema.json).
struct Info {
  struct Layer {
    int inputs = 0;
    int outputs = 0;
    std::string activation;
  };
  std::string version;
  struct Weights {
    std::string sha256;
    std::string path;
    std::string observation;
    std::vector<Layer> layers;
    long long parameters = 0;
    std::vector<double> action_turns;
    double step_length = 0.0;
    double time_step = 0.0;
    std::map<std::string, std::string> metadata;
  };
  Weights weights;                      ///< the paper's net: methods mcts_drl and drl
  std::optional<Weights> lead_weights;  ///< the leaf value of method lead (absent: it uses `weights`)
  std::vector<std::string> methods;     ///< what options.method accepts
  /// The defaults a request's options override.
  struct Planner {
    std::string method;
    int expansions = 0;
    int depth = 0;
    double exploration = 0.0;
    double time_step = 0.0;
    double step_length = 0.0;
    std::vector<double> action_turns;  ///< radians; TreeNode::action indexes them
    std::string predictor;
    double robot_radius = 0.0;
    double safety_margin = 0.0;
    std::string tree;
    std::uint64_t seed = 0;
    // lead
    double max_speed = 0.0;
    double acceleration = 0.0;
    double lead_distance = 0.0;
    std::string leaf;
    bool map_aware_prediction = false;
    double person_spread = 0.0;
    double person_spread_rate = 0.0;
    double reward_floor = 0.0;
    bool keep_pace = false;
    bool follow_behind = false;
    bool formation_tail = false;
    double person_radius = 0.25;
    double occlusion_penalty = 0.0;
    double person_margin_cost = 20.0;
    double heading_hold = 0.0;
    double leaf_near_obstacles = 1.0;
  } planner;
  struct Limits {
    int max_expansions = 0;
    long long max_body_kb = 0;
    long long max_map_pixels = 0;
    int planner_threads = 0;
    int queue = 0;
    long long map_cache_mb = 0;
    int max_connections = 0;
  } limits;
  bool map_writes = false;  ///< PUT/DELETE on /v1/maps accepted (with the write token when one is configured)
};

}  // namespace followahead::api
