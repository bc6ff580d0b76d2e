// fa-bridge: asks fa-server for a follow-ahead goal every period and hands it to the robot base through one
// of four adapters (NDJSON on stdin/stdout, UDP datagrams, a ROS 1 node, ROS 2 over DDS). See
// clients/README.md.
#include <unistd.h>

#include <atomic>
#include <csignal>
#include <cstdlib>
#include <iostream>
#include <set>
#include <string>
#include <type_traits>
#include <vector>

#include <CLI/CLI.hpp>

#include "followahead/bridge/bridge_core.hpp"
#include "followahead/bridge/settings.hpp"
#include "followahead/bridge/stream_adapters.hpp"
#include "followahead/client/client.hpp"
#ifdef FA_BRIDGE_HAVE_ROS
#include "followahead/bridge/ros_adapter.hpp"
#endif
#ifdef FA_BRIDGE_HAVE_ROS2
#include "followahead/bridge/ros2_adapter.hpp"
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

#ifdef FA_BRIDGE_HAVE_ROS
constexpr bool kHaveRos = true;
#else
constexpr bool kHaveRos = false;
#endif
#ifdef FA_BRIDGE_HAVE_ROS2
constexpr bool kHaveRos2 = true;
#else
constexpr bool kHaveRos2 = false;
#endif

// Settings of an adapter this build does not have are left out of --help.
bool built(followahead::bridge::Setting::Scope scope) {
  using S = followahead::bridge::Setting::Scope;
  switch (scope) {
    case S::Ros:
      return kHaveRos || kHaveRos2;
    case S::Ros1:
      return kHaveRos;
    case S::Ros2:
      return kHaveRos2;
    default:
      return true;
  }
}

}  // namespace

int main(int argc, char** argv) {
  using namespace followahead;
  // ROS 1 remapping arguments (a:=b, _param:=value) are for ros::init only; ROS 2's --ros-args ... [--]
  // (what ros2 launch passes: remaps, parameters, parameter files) for the ros2 mode.
  std::vector<char*> cli_args;
  std::vector<std::string> ros_args;
  for (int i = 0; i < argc; ++i) {
    if (i > 0 && std::string(argv[i]) == "--ros-args") {
      for (++i; i < argc && std::string(argv[i]) != "--"; ++i) ros_args.emplace_back(argv[i]);
      continue;
    }
    if (i == 0 || std::string(argv[i]).find(":=") == std::string::npos) cli_args.push_back(argv[i]);
  }

  CLI::App app{"fa-bridge: the follow-ahead receding-horizon loop between fa-server and a robot base"};
  bridge::BridgeSettings settings;
  app.add_option("--adapter", settings.adapter, "ndjson | udp | ros (ROS 1) | ros2 (ROS 2 over DDS)")
      ->check(CLI::IsMember({"ndjson", "udp", "ros", "ros2"}))
      ->envname("FA_BRIDGE_ADAPTER")
      ->capture_default_str();
  // Every other setting comes from the one table (the ROS node reads the same names as private parameters).
  auto table = bridge::settingTable(settings);
  std::vector<std::pair<std::string, CLI::Option*>> options;
  for (auto& s : table) {
    if (!built(s.scope)) continue;
    CLI::Option* o = std::visit(
        [&](auto* field) -> CLI::Option* {
          using T = std::remove_pointer_t<decltype(field)>;
          if constexpr (std::is_same_v<T, bool>) {
            return app.add_flag(s.names, *field, s.help);
          } else {
            return app.add_option(s.names, *field, s.help)->capture_default_str();
          }
        },
        s.value);
    if (!s.env.empty()) o->envname(s.env);
    options.emplace_back(s.key(), o);
  }
  try {
    app.parse(static_cast<int>(cli_args.size()), cli_args.data());
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  // Given on the command line or in the environment: these win over the ROS parameters.
  std::set<std::string> explicit_keys;
  for (const auto& [key, o] : options) {
    if (o->count() > 0) explicit_keys.insert(key);
  }
  bridge::applyAdapterDefaults(settings, explicit_keys);

  std::signal(SIGTERM, onSignal);
  if (settings.adapter != "ros") std::signal(SIGINT, onSignal);  // roscpp handles SIGINT itself
  std::signal(SIGPIPE, SIG_IGN);
  if (settings.adapter == "ros") {
#ifdef FA_BRIDGE_HAVE_ROS
    return bridge::runRos(settings, explicit_keys, argc, argv, std::cerr, g_stop);
#else
    std::cerr << "fa-bridge: built without ROS (roscpp was not found at configure time)\n";
    return 2;
#endif
  }
  if (settings.adapter == "ros2") {
#ifdef FA_BRIDGE_HAVE_ROS2
    return bridge::runRos2(settings, explicit_keys, ros_args, std::cerr, g_stop);
#else
    std::cerr
        << "fa-bridge: built without ROS 2 (Cyclone DDS was not found at configure time: -DFA_ROS2=ON)\n";
    return 2;
#endif
  }
  if (!ros_args.empty()) {
    std::cerr << "fa-bridge: --ros-args is for --adapter ros2\n";
    return 2;
  }
  try {
    const bridge::BridgeSetup setup = bridge::makeSetup(settings);
    bridge::BridgeCore core(setup.core);
    client::Client client(setup.client);
    bridge::PlanFunction plan = [&client, deadline = setup.core.call_deadline](const client::PlanRequest& r) {
      client::CallOptions call;
      call.deadline = deadline;
      return client.plan(r, call);
    };
    bridge::PutMapFunction put_map = [&client, deadline = setup.map_upload_timeout](
                                         const std::string& id, const client::OccupancyGridMap& grid) {
      client::CallOptions call;
      call.deadline = deadline;
      return client.putMap(id, grid, call);
    };
    std::cerr << "fa-bridge: adapter " << settings.adapter << ", server " << settings.server << ", period "
              << setup.core.period << " s" << std::endl;
    if (settings.adapter == "ndjson") {
      const auto mode = settings.clock == "live" ? bridge::ClockMode::Live : bridge::ClockMode::Stamps;
      return bridge::runNdjson(core, plan, mode, STDIN_FILENO, std::cout, std::cerr, g_stop, put_map);
    }
    bridge::UdpOptions u;
    if (!parseHostPort(settings.udp_listen, u.listen_host, u.listen_port) ||
        (!settings.udp_send.empty() && !parseHostPort(settings.udp_send, u.send_host, u.send_port))) {
      std::cerr << "fa-bridge: --udp-listen / --udp-send want host:port\n";
      return 2;
    }
    return bridge::runUdp(core, plan, u, std::cerr, g_stop, put_map);
  } catch (const std::invalid_argument& e) {
    std::cerr << "fa-bridge: " << e.what() << '\n';
    return 2;
  }
}
