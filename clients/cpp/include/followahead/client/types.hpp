#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

// Plain structs mirroring the fa-server API v1 (schemas/ is the contract). Units: metres, radians
// counter-clockwise, seconds; every pose is in the map frame (REP-103). These are deliberately the client's own
// types so that robot code needs no planner library to talk to the service.
namespace followahead::client {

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

/// Every field optional: an unset field is left out of the request and the server's default applies.
struct PlanOptions {
  std::optional<std::string> method;     ///< "mcts_drl" | "mcts" | "drl"
  std::optional<int> expansions;
  std::optional<int> deadline_ms;        ///< the server's search deadline (not the HTTP timeout)
  std::optional<int> depth;
  std::optional<double> exploration;
  std::optional<double> time_step;       ///< s
  std::optional<double> step_length;     ///< m
  std::optional<std::string> predictor;  ///< "linear" | "ctrv"
  std::optional<double> robot_radius;    ///< m
  std::optional<double> safety_margin;   ///< m added to robot_radius for planned moves
  std::optional<std::string> tree;       ///< "full" | "path" | "none"
  std::optional<std::uint64_t> seed;
};

struct PlanRequest {
  Pose robot;
  std::vector<HumanSample> history;    ///< time-ascending, >= 2 samples unless `prediction` is given
  std::vector<TimedPose> prediction;   ///< optional: replaces the server's predictor when not empty
  std::optional<std::string> map_id;   ///< absent = free space
  PlanOptions options;
};

enum class NodeStatus { Ok, Collision, Occluded };

struct TreeNode {
  int id = 0;
  int parent = -1;  ///< -1 for the root
  int depth = 0;
  std::optional<double> action;  ///< as the server sent it (null at the root)
  Pose robot;
  TimedPose human;
  int visits = 0;
  double value = 0.0;
  NodeStatus status = NodeStatus::Ok;
};

struct PlanStats {
  int expansions = 0;
  int nodes = 0;
  int collisions = 0;
  int occlusions = 0;
  double plan_ms = 0.0;
  std::string map_cache;  ///< "hit" | "miss" | "none"
};

struct MapRef {
  std::string id;
  std::int64_t version = 0;
};

struct PlanAnswer {
  bool ok = false;      ///< status "ok": `goal` is set. false = "no_goal", `reason` says why
  std::string reason;
  std::optional<Pose> goal;
  double value = 0.0;
  std::vector<Pose> path;                   ///< root to goal
  std::vector<TimedPose> human_prediction;  ///< the prediction the search used, absolute times
  std::vector<TreeNode> tree;               ///< empty with tree "none"
  PlanStats stats;
  std::optional<MapRef> map;
  std::string request_id;  ///< X-Request-ID of the answer
};

struct MapInfo {
  std::string id;
  std::string kind;  ///< "grid" | "octomap"
  double resolution = 0.0;
  int width = 0;
  int height = 0;
  Pose origin;
  std::int64_t bytes = 0;
  std::int64_t version = 0;
  bool loaded = false;
};

/// A nav_msgs/OccupancyGrid-shaped map: `data` row-major from the origin, -1 unknown, 0..100 occupancy.
struct OccupancyGridMap {
  double resolution = 0.05;
  int width = 0;
  int height = 0;
  Pose origin;
  std::vector<std::int8_t> data;
};

}  // namespace followahead::client
