#pragma once

#include <cstdint>
#include <string>

// ROS 2's conventions that a plain DDS participant must follow to be a ROS 2 node's peer, without ROS:
// names (ros2/design "Topic and Service name mapping to DDS"), builtin_interfaces/Time and the QoS
// profiles rclcpp and its users pick. No DDS types here, so it is unit-tested without a middleware.
namespace followahead::bridge::ros2 {

/// A node's namespace made canonical: "" and "/" are the root "/", "robot1" is "/robot1", a trailing '/'
/// is dropped. Throws std::invalid_argument unless it is a valid ROS 2 namespace.
std::string canonicalNamespace(const std::string& ns);

/// A node name: [A-Za-z_][A-Za-z0-9_]*. Throws std::invalid_argument otherwise.
void checkNodeName(const std::string& node);

/// A topic name expanded as rcl does: absolute names ("/tf") as they are; relative ones ("goal_pose") in
/// the namespace ("/robot1/goal_pose"); private ones ("~/state", also ROS 1's "~state") under the node's
/// full name ("/robot1/fa_bridge/state"). Throws std::invalid_argument for a name ROS 2 does not accept
/// (empty, "//", a trailing '/', a token starting with a digit, characters other than [A-Za-z0-9_/~]).
std::string resolveTopic(const std::string& name, const std::string& ns, const std::string& node);

/// The DDS topic of a fully qualified ROS 2 topic: "/goal_pose" -> "rt/goal_pose".
inline std::string ddsTopic(const std::string& fully_qualified) { return "rt" + fully_qualified; }

/// The DDS type name of a ROS 2 message type: ("geometry_msgs", "PoseStamped") ->
/// "geometry_msgs::msg::dds_::PoseStamped_". (idlc and fastddsgen take it from the IDL modules.)
inline std::string ddsTypeName(const std::string& package, const std::string& type) {
  return package + "::msg::dds_::" + type + "_";
}

/// builtin_interfaces/Time: whole seconds and nanoseconds in [0, 1e9).
struct Time {
  std::int32_t sec = 0;
  std::uint32_t nanosec = 0;
};

/// Time in integer nanoseconds (exact).
inline std::int64_t toNanoseconds(const Time& t) {
  return static_cast<std::int64_t>(t.sec) * 1000000000 + static_cast<std::int64_t>(t.nanosec);
}
/// Nanoseconds as a Time (floor division, so negative times keep nanosec in range).
Time fromNanoseconds(std::int64_t ns);
/// Seconds (the bridge clock) as a Time, rounded to the nearest nanosecond.
Time fromSeconds(double s);
inline double toSeconds(const Time& t) { return static_cast<double>(t.sec) + 1e-9 * t.nanosec; }
/// A stamp ROS 2 would accept: nanosec < 1e9.
inline bool valid(const Time& t) { return t.nanosec < 1000000000u; }
inline bool isZero(const Time& t) { return t.sec == 0 && t.nanosec == 0; }

/// The QoS of one endpoint, in ROS 2's terms (rmw_qos_profile_t without the liveliness and deadline parts,
/// which every profile below leaves at their defaults).
struct Qos {
  int depth = 10;                ///< KEEP_LAST depth
  bool reliable = true;          ///< RELIABLE, else BEST_EFFORT
  bool transient_local = false;  ///< TRANSIENT_LOCAL (latched), else VOLATILE
};

/// rclcpp's QoS(10): what a ROS 2 node uses unless told otherwise (goals, markers, the state's readers).
inline constexpr Qos kDefaultQos{10, true, false};
/// rclcpp's SensorDataQoS: best effort, so it also matches best-effort publishers (trackers, drivers).
inline constexpr Qos kSensorQos{5, false, false};
/// tf2_ros's listener on /tf (DynamicListenerQoS).
inline constexpr Qos kTfQos{100, true, false};
/// tf2_ros's listener on /tf_static (StaticListenerQoS): latched.
inline constexpr Qos kTfStaticQos{100, true, true};
/// nav2 map_server's /map, and any latched topic (a late subscriber gets the last message).
inline constexpr Qos kLatchedQos{1, true, true};
/// rclcpp's ClockQoS for /clock.
inline constexpr Qos kClockQos{1, false, false};

}  // namespace followahead::bridge::ros2
