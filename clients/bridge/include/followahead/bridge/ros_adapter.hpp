#pragma once

#include <atomic>
#include <ostream>
#include <set>
#include <string>

#include "followahead/bridge/settings.hpp"

namespace followahead::bridge {

/// Runs the ROS 1 node until ROS shuts down or `stop` becomes true. Reads the node's private parameters for
/// every setting not in `explicit_keys` (given on the command line or in the environment), then builds the
/// core and the client. The clock is ROS time (so /use_sim_time works); message stamps are checked against it
/// (a zero stamp is refused). `argc`/`argv` go to ros::init, which takes the remapping arguments out.
/// Returns the process exit code (2 for a bad setting).
int runRos(BridgeSettings settings, const std::set<std::string>& explicit_keys, int argc, char** argv,
           std::ostream& log, const std::atomic<bool>& stop);

}  // namespace followahead::bridge
