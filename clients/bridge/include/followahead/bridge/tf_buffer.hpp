#pragma once

#include <cstdint>
#include <deque>
#include <optional>
#include <string>
#include <unordered_map>
#include <unordered_set>
#include <vector>

#include <Eigen/Geometry>

// A tf buffer without ROS (C++17-clean: the oracle test compiles it next to ROS 1's tf2). The ROS 2 mode
// feeds it the TFMessages of /tf and /tf_static and asks it what tf2's BufferCore answers: the transform
// between two frames of a tree, at a time (interpolated) or at the newest time the whole chain is known.
namespace followahead::bridge {

/// p_parent = rotation * p_child + translation (m). Rotation is a unit quaternion.
struct RigidTransform {
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();
  Eigen::Quaterniond rotation = Eigen::Quaterniond::Identity();

  RigidTransform operator*(const RigidTransform& b) const;
  RigidTransform inverse() const;
  Eigen::Vector3d apply(const Eigen::Vector3d& p) const { return rotation * p + translation; }
  /// Rotation about z (rad) of the rotation's x axis projected onto the xy plane.
  double yaw() const;
};

/// One edge of the tree at one time, as a geometry_msgs/TransformStamped says it: `transform` maps points in
/// `child` to `parent`. Stamps are integer nanoseconds (builtin_interfaces/Time exactly; no rounding).
struct StampedTransform {
  std::string parent;
  std::string child;
  std::int64_t stamp_ns = 0;
  RigidTransform transform;
};

enum class TfError {
  None,
  UnknownFrame,         ///< a frame no transform has named
  NotConnected,         ///< both frames known, but in different trees
  ExtrapolationFuture,  ///< some edge has no data yet at the time asked (tf has not caught up)
  ExtrapolationPast,    ///< the time asked is older than some edge's oldest data kept
  Loop,                 ///< the parents form a cycle
};

/// The answer of TfBuffer::lookup.
struct TfLookup {
  TfError error = TfError::None;
  RigidTransform transform;   ///< maps points in the source frame to the target frame
  std::int64_t stamp_ns = 0;  ///< the time the transform holds at; 0 = every edge on the way is static
  std::string message;        ///< why it failed, with the frames and times (tf2's wording)
  /// Extrapolation errors: the newest (Future) or oldest (Past) time the failing edge has, ns.
  std::int64_t limit_ns = 0;
  explicit operator bool() const { return error == TfError::None; }
};

/// The transform tree. Each child frame has one parent; a child given a new parent forgets its history
/// with the old one. Frame names are remembered until clear(), so a frame that lost its edges is "not
/// connected" rather than unknown. Dynamic edges keep `cache_time` of samples behind their newest (tf2's
/// default: 10 s); a lookup between samples interpolates (translation linearly, rotation by slerp), outside
/// them fails with an extrapolation error, as tf2 does. Static edges (/tf_static) hold at every time. Not
/// thread-safe.
class TfBuffer {
 public:
  explicit TfBuffer(double cache_time = 10.0);

  /// Adds one edge sample. Refused (returns why; "" = added): empty frame ids, a frame its own parent,
  /// non-finite numbers, a quaternion whose squared norm is off 1 by more than 1e-5 (tf2's rule; others
  /// are normalised), a stamp <= 0 on a dynamic edge. A leading '/' of a frame id is dropped (tf2 does too).
  std::string add(StampedTransform t, bool is_static);

  /// The transform that maps points in `source` to `target`, at `time_ns` or, when unset, at the newest
  /// time every edge on the way is known (tf2's lookupTransform at time 0). The same frame twice gives the
  /// identity.
  TfLookup lookup(const std::string& target, const std::string& source,
                  std::optional<std::int64_t> time_ns = std::nullopt) const;

  bool hasFrame(const std::string& frame) const;
  /// Every frame named so far (children and parents).
  std::vector<std::string> frames() const;
  void clear();

 private:
  struct Sample {
    std::int64_t stamp_ns;
    RigidTransform transform;
  };
  struct Edge {
    std::string parent;
    bool is_static = false;
    std::deque<Sample> samples;  // time-ascending; exactly one when static
  };
  // The edge's transform at `t` (unset: its newest), or an extrapolation error.
  TfLookup edgeAt(const std::string& child, const Edge& edge, std::optional<std::int64_t> t) const;

  std::int64_t cache_ns_;
  std::unordered_map<std::string, Edge> edges_;  // by child frame
  std::unordered_set<std::string> named_;        // every frame named so far (tf2 never forgets one)
};

}  // namespace followahead::bridge
