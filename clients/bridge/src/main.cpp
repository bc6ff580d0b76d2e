// fa-bridge: asks fa-server for a follow-ahead goal every period and hands it to the robot base through one
// of three adapters (NDJSON on stdin/stdout, UDP datagrams, a ROS 1 node). See clients/README.md.
#include <unistd.h>

#include <atomic>
#include <csignal>
#include <cstdlib>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "followahead/bridge/bridge_core.hpp"
#include "followahead/bridge/stream_adapters.hpp"
#include "followahead/client/client.hpp"
#ifdef FA_BRIDGE_HAVE_ROS
#include "followahead/bridge/ros_adapter.hpp"
#endif

namespace {

std::atomic<bool> g_stop{false};

void onSignal(int) { g_stop.store(true); }

bool parseHostPort(const std::string& s, std::string& host, int& port) {
  const auto colon = s.rfind(':');
  if (colon == std::string::npos) return false;
  host = s.substr(0, colon);
  try {
    port = std::stoi(s.substr(colon + 1));
  } catch (...) {
    return false;
  }
  return !host.empty() && port > 0 && port < 65536;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace followahead;
  // ROS remapping arguments (a:=b) are for ros::init only.
  std::vector<char*> cli_args;
  for (int i = 0; i < argc; ++i) {
    if (i == 0 || std::string(argv[i]).find(":=") == std::string::npos) cli_args.push_back(argv[i]);
  }

  CLI::App app{"fa-bridge: the follow-ahead receding-horizon loop between fa-server and a robot base"};
  std::string adapter = "ndjson";
  std::string server = "http://127.0.0.1:8080";
  std::string clock = "stamps";
  std::string udp_listen = "127.0.0.1:47800";
  std::string udp_send;
  std::string person_tf;
  std::string track_id;
  std::string map_id;
  std::string method, tree, predictor;
  int expansions = 0;
  long long seed = -1;
  double robot_radius = -1, safety_margin = -1;
  double goal_min_turn_deg = 0;
  bridge::BridgeConfig cfg;
  client::ClientConfig ccfg;
  goal_min_turn_deg = cfg.goal_min_turn * 180.0 / 3.14159265358979323846;

  // The deployment settings also come from FA_BRIDGE_* variables (containers: docker/compose.yaml).
  app.add_option("--adapter", adapter, "ndjson | udp | ros")
      ->check(CLI::IsMember({"ndjson", "udp", "ros"}))
      ->envname("FA_BRIDGE_ADAPTER");
  app.add_option("--server", server, "fa-server base URL")->envname("FA_SERVER")->capture_default_str();
  app.add_option("--clock", clock, "ndjson: stamps (message stamps drive the loop) | live")
      ->check(CLI::IsMember({"stamps", "live"}))->capture_default_str();
  app.add_option("--udp-listen", udp_listen, "udp: host:port to receive on")
      ->envname("FA_BRIDGE_UDP_LISTEN")
      ->capture_default_str();
  app.add_option("--udp-send", udp_send, "udp: host:port to send to (default: the last sender)")
      ->envname("FA_BRIDGE_UDP_SEND");
  app.add_option("--period", cfg.period, "s between plan requests")->capture_default_str();
  app.add_option("--history", cfg.history_window, "s of person poses kept")->capture_default_str();
  app.add_option("--person-timeout", cfg.person_timeout, "s; older person poses are refused")->capture_default_str();
  app.add_option("--odom-timeout", cfg.odom_timeout, "s; older odometry: hold")->capture_default_str();
  app.add_option("--occlusion-after", cfg.occlusion_after, "s unseen = occluded")->capture_default_str();
  app.add_option("--occlusion-tolerance", cfg.occlusion_tolerance, "s planning on the last prediction")
      ->capture_default_str();
  app.add_option("--lock-release", cfg.lock_release, "s lost before the lock on a person is released")
      ->capture_default_str();
  app.add_option("--start-distance", cfg.start_distance, "m; start when the person is this close")
      ->capture_default_str();
  app.add_option("--goal-min-move", cfg.goal_min_move, "m; smaller goal changes are not re-sent")
      ->capture_default_str();
  app.add_option("--goal-min-turn-deg", goal_min_turn_deg, "deg; smaller goal turns are not re-sent")
      ->capture_default_str();
  app.add_option("--call-deadline", cfg.call_deadline, "s per plan call, retries included")->capture_default_str();
  app.add_option("--track-id", track_id, "follow this track id (default: lock on the nearest at start)")
      ->envname("FA_BRIDGE_TRACK_ID");
  app.add_option("--map-frame", cfg.map_frame, "the map frame")->capture_default_str();
  app.add_option("--person-frame", cfg.person_frame, "frame of person poses mapped with --person-tf");
  app.add_option("--person-tf", person_tf, "x,y,yaw (m, m, rad): person frame -> map frame");
  bool no_heading = false;
  app.add_flag("--no-person-heading", no_heading, "ignore the person's heading (position only)");
  app.add_option("--map", map_id, "the service's map id (default: free space)")->envname("FA_BRIDGE_MAP");
  app.add_option("--method", method, "mcts_drl | mcts | drl");
  app.add_option("--expansions", expansions, "search expansions per plan");
  app.add_option("--tree", tree, "full | path | none (default: path, full for ros)");
  app.add_option("--predictor", predictor, "linear | ctrv");
  app.add_option("--seed", seed, "search seed");
  app.add_option("--robot-radius", robot_radius,
                 "m; the robot's footprint radius (default: the service's 0.3)")
      ->check(CLI::Range(0.0, 10.0))
      ->envname("FA_BRIDGE_ROBOT_RADIUS");
  app.add_option("--safety-margin", safety_margin,
                 "m added to the radius for planned moves (default: the service's 0)")
      ->check(CLI::Range(0.0, 10.0))
      ->envname("FA_BRIDGE_SAFETY_MARGIN");
  app.add_option("--connect-timeout", ccfg.connect_timeout, "s")->capture_default_str();
  app.add_option("--attempts", ccfg.max_attempts, "HTTP attempts per call")->capture_default_str();
#ifdef FA_BRIDGE_HAVE_ROS
  bridge::RosOptions ros;
  app.add_option("--odom-topic", ros.odom_topic)->capture_default_str();
  app.add_option("--person-topic", ros.person_topic)->capture_default_str();
  app.add_option("--goal-topic", ros.goal_topic)->capture_default_str();
  app.add_option("--markers-topic", ros.markers_topic)->capture_default_str();
  app.add_option("--state-topic", ros.state_topic)->capture_default_str();
  app.add_option("--cancel-topic", ros.cancel_topic, "\"\" = do not cancel move_base on hold")
      ->capture_default_str();
#endif
  try {
    app.parse(static_cast<int>(cli_args.size()), cli_args.data());
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }

  cfg.goal_min_turn = goal_min_turn_deg * 3.14159265358979323846 / 180.0;
  cfg.person_heading = !no_heading;
  if (!track_id.empty()) cfg.track_id = track_id;
  if (!map_id.empty()) cfg.map_id = map_id;
  if (!method.empty()) cfg.options.method = method;
  if (!predictor.empty()) cfg.options.predictor = predictor;
  if (expansions > 0) cfg.options.expansions = expansions;
  if (seed >= 0) cfg.options.seed = static_cast<std::uint64_t>(seed);
  if (robot_radius >= 0) cfg.options.robot_radius = robot_radius;
  if (safety_margin >= 0) cfg.options.safety_margin = safety_margin;
  cfg.options.tree = tree.empty() ? (adapter == "ros" ? "full" : "path") : tree;
  if (!person_tf.empty()) {
    std::istringstream s(person_tf);
    char c1 = 0, c2 = 0;
    if (!(s >> cfg.person_tf.x >> c1 >> cfg.person_tf.y >> c2 >> cfg.person_tf.yaw) || c1 != ',' || c2 != ',') {
      std::cerr << "fa-bridge: --person-tf wants x,y,yaw, got '" << person_tf << "'\n";
      return 2;
    }
    if (cfg.person_frame.empty()) {
      std::cerr << "fa-bridge: --person-tf needs --person-frame\n";
      return 2;
    }
  }
  ccfg.base_url = server;
  ccfg.read_timeout = cfg.call_deadline;

  try {
    bridge::BridgeCore core(cfg);
    client::Client client(ccfg);
    std::signal(SIGTERM, onSignal);
    if (adapter != "ros") std::signal(SIGINT, onSignal);
    std::signal(SIGPIPE, SIG_IGN);
    bridge::PlanFunction plan = [&client, deadline = cfg.call_deadline](const client::PlanRequest& r) {
      client::CallOptions call;
      call.deadline = deadline;
      return client.plan(r, call);
    };
    std::cerr << "fa-bridge: adapter " << adapter << ", server " << server << ", period " << cfg.period << " s"
              << std::endl;
    if (adapter == "ndjson") {
      const auto mode = clock == "live" ? bridge::ClockMode::Live : bridge::ClockMode::Stamps;
      return bridge::runNdjson(core, plan, mode, STDIN_FILENO, std::cout, std::cerr, g_stop);
    }
    if (adapter == "udp") {
      bridge::UdpOptions u;
      if (!parseHostPort(udp_listen, u.listen_host, u.listen_port) ||
          (!udp_send.empty() && !parseHostPort(udp_send, u.send_host, u.send_port))) {
        std::cerr << "fa-bridge: --udp-listen / --udp-send want host:port\n";
        return 2;
      }
      return bridge::runUdp(core, plan, u, std::cerr, g_stop);
    }
#ifdef FA_BRIDGE_HAVE_ROS
    return bridge::runRos(core, client, ros, argc, argv, std::cerr, g_stop);
#else
    std::cerr << "fa-bridge: built without ROS (roscpp was not found at configure time)\n";
    return 2;
#endif
  } catch (const std::invalid_argument& e) {
    std::cerr << "fa-bridge: " << e.what() << '\n';
    return 2;
  }
}
