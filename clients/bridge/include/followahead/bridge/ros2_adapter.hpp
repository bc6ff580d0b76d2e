#pragma once

#include <atomic>
#include <ostream>
#include <set>
#include <string>
#include <vector>

#include "followahead/bridge/settings.hpp"

namespace followahead::bridge {

/// Runs the ROS 2 mode (Cyclone DDS, no ROS install) until `stop` becomes true. `ros_args` are the words
/// after --ros-args (ros2 launch's remaps, parameters and parameter files: ros2_params.hpp); they fill every
/// setting not in `explicit_keys` (given on the command line or in the environment). The clock is the
/// system's, or /clock with use_sim_time. Returns the process exit code (2 for a bad setting, 1 when DDS
/// cannot be set up).
int runRos2(BridgeSettings settings, const std::set<std::string>& explicit_keys,
            const std::vector<std::string>& ros_args, std::ostream& log, const std::atomic<bool>& stop);

}  // namespace followahead::bridge
