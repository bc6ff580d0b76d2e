#include "followahead/bridge/settings.hpp"

#include <cctype>
#include <cmath>
#include <fstream>
#include <numbers>
#include <sstream>
#include <stdexcept>

namespace followahead::bridge {
namespace {

constexpr double kDegPerRad = 180.0 / std::numbers::pi;

}  // namespace

BridgeSettings::BridgeSettings() { goal_min_turn_deg = core.goal_min_turn * kDegPerRad; }

std::string Setting::key() const {
  std::string first = names.substr(0, names.find(','));
  const auto start = first.find_first_not_of("-!");
  first = first.substr(start == std::string::npos ? 0 : start);
  for (char& c : first) {
    if (c == '-') c = '_';
  }
  return first;
}

std::vector<Setting> settingTable(BridgeSettings& s) {
  using S = Setting::Scope;
  auto& c = s.core;
  auto& r = s.ros;
  return {
      {"--server", &s.server, "fa-server base URL", "FA_SERVER"},
      {"--write-token-file", &s.write_token_file,
       "file holding the bearer token sent to fa-server (map uploads need it once the server asks for one)",
       "FA_BRIDGE_WRITE_TOKEN_FILE"},
      {"--clock", &s.clock, "ndjson: stamps (message stamps drive the loop) | live", "", S::Streams},
      {"--udp-listen", &s.udp_listen, "udp: host:port to receive on", "FA_BRIDGE_UDP_LISTEN", S::Streams},
      {"--udp-send", &s.udp_send, "udp: host:port to send to (default: the last sender)",
       "FA_BRIDGE_UDP_SEND", S::Streams},
      {"--period", &c.period, "s between plan requests"},
      {"--history", &c.history_window, "s of person poses kept"},
      {"--person-timeout", &c.person_timeout, "s; older person poses are refused"},
      {"--robot-pose-timeout,--odom-timeout", &c.odom_timeout,
       "s; a robot pose (tf map -> base, or odometry) older than this: hold"},
      {"--occlusion-after", &c.occlusion_after, "s unseen = occluded"},
      {"--occlusion-tolerance", &c.occlusion_tolerance, "s planning on the last prediction"},
      {"--seek-time", &c.seek_time,
       "s more planning from the last history once the person is lost (the robot seeks them); 0: hold at "
       "once"},
      {"--reacquire-near", &c.reacquire_near,
       "m; while the person is unseen, a service goal this close to the robot is replaced by where they were "
       "last seen, until the robot is this close to it (0: off)"},
      {"--people-max-age", &c.people_max_age,
       "s; other people seen this recently are sent with each plan, with their velocity (0: none)"},
      {"--lock-release", &c.lock_release, "s lost before the lock on a person is released"},
      {"--start-distance", &c.start_distance, "m; start when the person is this close"},
      {"--goal-min-move", &c.goal_min_move, "m; smaller goal changes are not re-sent"},
      {"--goal-min-turn-deg", &s.goal_min_turn_deg, "deg; smaller goal turns are not re-sent"},
      {"--call-deadline", &c.call_deadline, "s per plan call, retries included"},
      {"--track-id", &s.track_id, "follow this track id (default: lock on the nearest at start)",
       "FA_BRIDGE_TRACK_ID"},
      {"--association-gate", &c.association_gate,
       "m; a person without a track id farther than this from every track's prediction starts a new track"},
      {"--map-frame", &c.map_frame, "the map frame (REP-105): robot pose, person poses and goals are in it"},
      {"--person-frame", &s.core.person_frame, "frame of person poses mapped with --person-tf", "",
       S::Streams},
      {"--person-tf", &s.person_tf, "x,y,yaw (m, m, rad): person frame -> map frame", "", S::Streams},
      {"--person-heading,!--no-person-heading", &s.person_heading,
       "pass the person's heading to the service (--no-person-heading: position only)"},
      {"--map-id,--map", &s.map_id,
       "the service's map id: planned on; with --upload-map the robot's map is uploaded as it (ROS default: "
       "the node's name)",
       "FA_BRIDGE_MAP"},
      {"--upload-map,!--no-upload-map", &s.upload_map,
       "upload the robot's map (ROS: the map topic; NDJSON: map lines) and plan only on it (ROS default: "
       "on)"},
      {"--map-upload-timeout", &s.map_upload_timeout, "s per map upload call, retries included"},
      {"--map-retry-max", &c.map_retry_max,
       "s; longest wait between map upload retries (backoff from 0.5 s)"},
      {"--method", &s.method, "lead | mcts_drl | mcts | drl (default: the service's, lead)"},
      {"--expansions", &s.expansions, "search expansions per plan (default: the service's)"},
      {"--tree", &s.tree, "full | path | none (default: path, full for ros)"},
      {"--predictor", &s.predictor, "cv | linear | ctrv (default: the service's)"},
      {"--seed", &s.seed, "search seed (default: the service's)"},
      {"--robot-radius", &s.robot_radius, "m; the robot's footprint radius (default: the service's 0.3)",
       "FA_BRIDGE_ROBOT_RADIUS"},
      {"--safety-margin", &s.safety_margin,
       "m added to the radius for planned moves (default: the service's 0)", "FA_BRIDGE_SAFETY_MARGIN"},
      {"--max-speed", &s.max_speed,
       "m/s; lead: the robot's top speed, its navigation stack's limit (default: the service's 0.65)",
       "FA_BRIDGE_MAX_SPEED"},
      {"--acceleration", &s.acceleration,
       "m/s^2; lead: the robot's speed-up and braking (default: the service's 1.0)"},
      {"--connect-timeout", &s.client.connect_timeout, "s per connection attempt"},
      {"--attempts", &s.client.max_attempts, "HTTP attempts per call"},
      {"--base-frame", &r.base_frame, "the robot's frame: the robot pose is tf map frame -> this", "",
       S::Ros},
      {"--robot-pose", &r.robot_pose,
       "tf (map frame -> base frame) | odom (odometry already in the map frame)", "", S::Ros},
      {"--transform-wait", &r.transform_wait, "s a person pose may wait for the transform at its stamp", "",
       S::Ros},
      {"--marker-lifetime", &r.marker_lifetime, "s; markers not renewed vanish in rviz", "", S::Ros},
      {"--odom-topic", &r.odom_topic, "nav_msgs/Odometry in (--robot-pose odom)", "", S::Ros},
      {"--person-topic", &r.person_topic, "geometry_msgs/PoseStamped in: one person (\"\" = none)", "",
       S::Ros},
      {"--people-topic", &r.people_topic, "geometry_msgs/PoseArray in: several people (\"\" = none)", "",
       S::Ros},
      {"--map-topic", &r.map_topic, "nav_msgs/OccupancyGrid in (latched)", "", S::Ros},
      {"--goal-topic", &r.goal_topic, "geometry_msgs/PoseStamped out", "", S::Ros},
      {"--cancel-topic", &r.cancel_topic, "actionlib_msgs/GoalID out on hold (\"\" = do not cancel)", "",
       S::Ros1},
      {"--tree-topic,--markers-topic", &r.tree_topic, "visualization_msgs/MarkerArray out: the search tree",
       "", S::Ros},
      {"--people-markers-topic", &r.people_markers_topic, "visualization_msgs/MarkerArray out: the people",
       "", S::Ros},
      {"--state-topic", &r.state_topic, "std_msgs/String out (latched): the state", "", S::Ros},
      {"--select-target-topic", &r.select_target_topic,
       "std_msgs/String in: follow this track id (\"\": nearest)", "", S::Ros},
      {"--select-target-point-topic", &r.select_target_point_topic,
       "geometry_msgs/PointStamped in: follow the person nearest to it (rviz's Publish Point)", "", S::Ros},
      {"--node-name", &r.node_name, "ros2: the node's name (private ~/ topics live under it)", "", S::Ros2},
      {"--namespace", &r.ros_namespace, "ros2: the node's namespace (relative topics resolve in it)", "",
       S::Ros2},
      {"--domain-id", &r.domain_id, "ros2: the DDS domain id", "ROS_DOMAIN_ID", S::Ros2},
      {"--tf-topic", &r.tf_topic, "ros2: tf2_msgs/TFMessage in", "", S::Ros2},
      {"--tf-static-topic", &r.tf_static_topic, "ros2: tf2_msgs/TFMessage in (transient local)", "", S::Ros2},
      {"--use-sim-time", &r.use_sim_time, "ros2: run on the clock topic's time (rosgraph_msgs/Clock)", "",
       S::Ros2},
      {"--clock-topic", &r.clock_topic, "ros2: rosgraph_msgs/Clock in (--use-sim-time)", "", S::Ros2},
      {"--sensor-qos", &r.sensor_qos,
       "ros2: read person poses best effort (SensorDataQoS), which also matches best-effort trackers", "",
       S::Ros2},
      {"--start-goal-topic", &r.start_goal_topic,
       "ros2: the first goal after waiting or a hold also goes here (nav2 follow-point: goal_pose)", "",
       S::Ros2},
  };
}

void applyAdapterDefaults(BridgeSettings& s, const std::set<std::string>& explicit_keys) {
  if (s.adapter != "ros" && s.adapter != "ros2") return;
  if (!explicit_keys.count("upload_map")) s.upload_map = true;
  if (!explicit_keys.count("tree") && s.tree.empty()) s.tree = "full";
  if (s.adapter != "ros2") return;
  // nav2's bt_navigator takes goals on goal_pose; there is no move_base to cancel.
  if (!explicit_keys.count("goal_topic")) s.ros.goal_topic = "goal_pose";
  if (!explicit_keys.count("cancel_topic")) s.ros.cancel_topic.clear();
  // ROS 2 writes private names "~/x" (ROS 1's "~x" is accepted too).
  for (auto [key, topic] : {std::pair{"tree_topic", &s.ros.tree_topic},
                            {"people_markers_topic", &s.ros.people_markers_topic},
                            {"state_topic", &s.ros.state_topic},
                            {"select_target_topic", &s.ros.select_target_topic},
                            {"select_target_point_topic", &s.ros.select_target_point_topic}}) {
    if (!explicit_keys.count(key) && topic->rfind("~", 0) == 0 && topic->rfind("~/", 0) != 0)
      *topic = "~/" + topic->substr(1);
  }
}

std::string mapIdFromNodeName(const std::string& node) {
  std::string id;
  for (char c : node) {
    if (c == '/') {
      if (!id.empty()) id += '.';
    } else {
      id += std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.' ? c : '_';
    }
  }
  return id.empty() ? "fa_bridge" : id.substr(0, 64);
}

std::string readTokenFile(const std::string& path) {
  std::ifstream f(path);
  if (!f) throw std::invalid_argument("write_token_file: cannot read '" + path + "'");
  std::string text{std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>()};
  const auto b = text.find_first_not_of(" \t\r\n");
  if (b == std::string::npos) throw std::invalid_argument("write_token_file: '" + path + "' holds no token");
  const auto e = text.find_last_not_of(" \t\r\n");
  std::string token = text.substr(b, e - b + 1);
  if (token.find_first_of("\r\n") != std::string::npos) {
    throw std::invalid_argument("write_token_file: '" + path + "' holds more than one line");
  }
  return token;
}

BridgeSetup makeSetup(const BridgeSettings& s) {
  BridgeSetup out;
  BridgeConfig& cfg = out.core;
  cfg = s.core;
  auto fail = [](const std::string& what) { throw std::invalid_argument(what); };
  auto oneOf = [&](const std::string& v, std::initializer_list<const char*> allowed, const char* name) {
    if (v.empty()) return;
    for (const char* a : allowed) {
      if (v == a) return;
    }
    std::string list;
    for (const char* a : allowed) list += (list.empty() ? "" : " | ") + std::string(a);
    fail(std::string(name) + ": '" + v + "' is not one of " + list);
  };
  oneOf(s.method, {"lead", "mcts_drl", "mcts", "drl"}, "method");
  oneOf(s.tree, {"full", "path", "none"}, "tree");
  oneOf(s.predictor, {"cv", "linear", "ctrv"}, "predictor");
  oneOf(s.clock, {"stamps", "live"}, "clock");
  oneOf(s.ros.robot_pose, {"tf", "odom"}, "robot_pose");
  if (!std::isfinite(s.goal_min_turn_deg) || s.goal_min_turn_deg < 0) fail("goal_min_turn_deg must be >= 0");
  cfg.goal_min_turn = s.goal_min_turn_deg / kDegPerRad;
  cfg.person_heading = s.person_heading;
  cfg.track_id.reset();
  if (!s.track_id.empty()) cfg.track_id = s.track_id;
  cfg.map_id.reset();
  if (!s.map_id.empty()) cfg.map_id = s.map_id;
  cfg.upload_map = s.upload_map;
  if (s.upload_map && s.map_id.empty()) fail("upload_map needs a map id (--map-id)");
  if (!s.method.empty()) cfg.options.method = s.method;
  if (!s.predictor.empty()) cfg.options.predictor = s.predictor;
  if (s.expansions < 0) fail("expansions must be >= 1");
  if (s.expansions > 0) cfg.options.expansions = s.expansions;
  if (s.seed >= 0) cfg.options.seed = static_cast<std::uint64_t>(s.seed);
  auto length = [&](double v, const char* name, std::optional<double>& field) {
    if (v < 0) return;  // unset: the service's default
    if (!std::isfinite(v) || v > 10.0) fail(std::string(name) + " must be in [0, 10] m");
    field = v;
  };
  length(s.robot_radius, "robot_radius", cfg.options.robot_radius);
  length(s.safety_margin, "safety_margin", cfg.options.safety_margin);
  auto positive = [&](double v, const char* name, double most, std::optional<double>& field) {
    if (v < 0) return;  // unset: the service's default
    if (!std::isfinite(v) || v == 0.0 || v > most)
      fail(std::string(name) + " must be in (0, " + std::to_string(static_cast<int>(most)) + "]");
    field = v;
  };
  positive(s.max_speed, "max_speed", 10.0, cfg.options.max_speed);
  positive(s.acceleration, "acceleration", 20.0, cfg.options.acceleration);
  cfg.options.tree = s.tree.empty() ? "path" : s.tree;
  if (!s.person_tf.empty()) {
    std::istringstream in(s.person_tf);
    char c1 = 0, c2 = 0;
    if (!(in >> cfg.person_tf.x >> c1 >> cfg.person_tf.y >> c2 >> cfg.person_tf.yaw) || c1 != ',' ||
        c2 != ',') {
      fail("person_tf wants x,y,yaw, got '" + s.person_tf + "'");
    }
    if (cfg.person_frame.empty()) fail("person_tf needs person_frame");
  }
  if (!(s.map_upload_timeout > 0) || !std::isfinite(s.map_upload_timeout))
    fail("map_upload_timeout must be > 0");
  if (!(s.ros.transform_wait >= 0) || !std::isfinite(s.ros.transform_wait))
    fail("transform_wait must be >= 0");
  if (!(s.ros.marker_lifetime >= 0) || !std::isfinite(s.ros.marker_lifetime))
    fail("marker_lifetime must be >= 0");
  if ((s.adapter == "ros" || s.adapter == "ros2") && s.ros.base_frame.empty())
    fail("base_frame must not be empty");
  if (s.ros.domain_id < 0 || s.ros.domain_id > 232) fail("domain_id must be in [0, 232]");
  out.map_upload_timeout = s.map_upload_timeout;
  cfg.validate();

  out.client = s.client;
  out.client.base_url = s.server;
  out.client.read_timeout = std::max(cfg.call_deadline, s.map_upload_timeout);
  if (!s.write_token_file.empty()) out.client.bearer_token = readTokenFile(s.write_token_file);
  out.client.validate();
  return out;
}

}  // namespace followahead::bridge
