#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "followahead/bridge/bridge_core.hpp"
#include "followahead/bridge/tf_buffer.hpp"
#include "followahead/bridge/wait_queue.hpp"

// The inputs that need tf, without ROS or DDS: the robot pose looked up as map -> base_link, person poses
// transformed from their header frame at their stamp (waiting a little for tf to catch up), target points.
// Both ROS modes use it: the ROS 2 mode over the bridge's own TfBuffer, the ROS 1 node over tf2_ros's
// buffer. The adapter turns messages into these plain structs; this class feeds BridgeCore. Not thread-safe.
namespace followahead::bridge {

/// A geometry_msgs/Pose as received: the quaternion unchecked (all zero = "no heading", as many trackers
/// send).
struct RawPose {
  double x = 0.0, y = 0.0, z = 0.0;
  double qx = 0.0, qy = 0.0, qz = 0.0, qw = 0.0;
};

/// A PoseStamped (one pose, `array` false) or a PoseArray of people without ids.
struct PersonMessage {
  std::int64_t stamp_ns = 0;  ///< header.stamp, exactly
  bool stamp_valid = true;    ///< header.stamp.nanosec < 1e9
  std::string frame;          ///< header.frame_id
  std::vector<RawPose> poses;
  bool array = false;
};

/// Looks up the transform that maps points in `source` to `target`, at `time_ns` or, when unset, at the
/// newest time the whole chain is known; TfBuffer::lookup's contract (extrapolation errors say which way).
using TransformLookup = std::function<TfLookup(const std::string& target, const std::string& source,
                                               std::optional<std::int64_t> time_ns)>;

class TfInputs {
 public:
  /// `log` gets one line per refusal (the adapter throttles it). `transform_wait` (s): how long a person pose
  /// may wait for the transform at its stamp.
  TfInputs(BridgeCore& core, TransformLookup lookup, std::string base_frame, double transform_wait,
           std::function<void(const std::string&)> log);
  /// Over the bridge's own buffer, which must outlive this.
  TfInputs(BridgeCore& core, const TfBuffer& tf, std::string base_frame, double transform_wait,
           std::function<void(const std::string&)> log);

  /// The robot pose: tf map -> base at the newest time the whole chain is known (a chain of static
  /// transforms holds now).
  void lookUpRobotPose(double now);
  /// A person message: fed to the core now, or kept until its transform arrives (at most transform_wait).
  void addPerson(PersonMessage msg, double now);
  /// Tries the waiting person messages again (call after new tf data, and before each tick).
  void retryWaiting(double now);
  /// rviz's Publish Point: follow the person nearest to (x, y, z) in `frame` (newest transform).
  InputResult selectTargetNear(const std::string& frame, double x, double y, double z, double now);
  std::size_t waiting() const { return waiting_.size(); }
  void clear() { waiting_.clear(); }

  /// "transform FRAME -> map".
  std::string transformName(const std::string& from) const;

 private:
  WaitQueue<PersonMessage>::Try feed(const PersonMessage& msg, double now, std::string& reason,
                                     std::string& detail);

  BridgeCore& core_;
  TransformLookup lookup_;
  std::string map_frame_;
  std::string base_frame_;
  double transform_wait_;
  std::function<void(const std::string&)> log_;
  WaitQueue<PersonMessage> waiting_;
};

}  // namespace followahead::bridge
