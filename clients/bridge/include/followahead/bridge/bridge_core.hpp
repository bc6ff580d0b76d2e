#pragma once

#include <cstdint>
#include <deque>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "followahead/client/result.hpp"
#include "followahead/client/types.hpp"

namespace followahead::bridge {

/// A fixed planar transform that maps poses given in a child frame (e.g. the person tracker's frame) into the
/// map frame: p_map = R(yaw) * p_child + (x, y), theta_map = theta_child + yaw.
struct StaticTransform2D {
  double x = 0.0;
  double y = 0.0;
  double yaw = 0.0;
};

/// Every time below is in seconds of the bridge clock (see BridgeCore), every length in metres.
struct BridgeConfig {
  double period = 0.5;               ///< between plan requests (the paper's receding horizon)
  double history_window = 3.0;       ///< person poses kept, counted back from the newest
  double person_timeout = 1.0;       ///< person poses older than this are refused; without a prediction to
                                     ///< ride on, a person unseen this long means hold
  double odom_timeout = 0.5;         ///< odometry older than this: hold (and such stamps are refused)
  double occlusion_after = 0.5;      ///< unseen this long = occluded: plan on the last prediction, shifted
  double occlusion_tolerance = 1.5;  ///< occluded longer than this: hold ("person lost")
  double lock_release = 5.0;         ///< the followed person lost this long: release the lock, wait again
  double start_distance = 2.2;       ///< start following once the person is this close to the robot
  double goal_min_move = 0.15;       ///< a new goal is sent only if it moved more than this from the last one
  double goal_min_turn = 0.2;        ///< ... or turned more than this (rad)
  double call_deadline = 0.4;        ///< s per plan call, retries included; later = "service too slow"
  std::optional<std::string> track_id;  ///< follow this track only; unset = lock on the nearest at start
  std::string map_frame = "map";     ///< odometry and goals are in this frame
  std::string person_frame;          ///< if set, person poses in this frame are mapped with person_tf
  StaticTransform2D person_tf;       ///< person_frame -> map_frame
  bool person_heading = true;        ///< pass the person's heading to the service (false: position only)
  std::optional<std::string> map_id;  ///< the service's map; unset = free space
  client::PlanOptions options;       ///< forwarded to the service as is
  std::size_t max_tracks = 64;       ///< people remembered at once (the oldest is dropped)
  void validate() const;             ///< throws std::invalid_argument
};

struct OdomInput {
  double stamp = 0.0;
  client::Pose pose;
  std::string frame;  ///< empty = the map frame
};

struct PersonInput {
  double stamp = 0.0;
  double x = 0.0;
  double y = 0.0;
  std::optional<double> theta;
  std::string id;     ///< track id; empty when the source has only one person
  std::string frame;  ///< empty = the map frame
};

enum class InputStatus { Accepted, Ignored, Refused };

/// What happened to an input: Ignored is normal operation (another person than the followed one), Refused
/// carries why (stale stamp, wrong frame, out of order, not finite).
struct InputResult {
  InputStatus status = InputStatus::Accepted;
  std::string why;
};

enum class Mode { Waiting, Following, Holding };

/// What the operator sees: "waiting", "waiting: person too far", "following", "holding: service unreachable".
/// Reasons are short fixed phrases (no numbers), so a change of State is a real change.
struct State {
  Mode mode = Mode::Waiting;
  std::string reason;
  std::string text() const;
  bool operator==(const State& o) const { return mode == o.mode && reason == o.reason; }
  bool operator!=(const State& o) const { return !(*this == o); }
};

const char* toString(Mode mode);

/// A goal for the base, in the map frame. `seq` grows by one per goal sent; `stamp` is the bridge time of the
/// tick that planned it. A goal is sent once: never again, and never from an earlier tick's answer.
struct Goal {
  std::uint64_t seq = 0;
  double stamp = 0.0;
  client::Pose pose;
  std::string frame;
};

/// What one tick asks of the adapter. Each field is set only when there is something to do.
struct TickOutput {
  std::optional<Goal> goal;         ///< hand this to the base
  std::optional<std::string> hold;  ///< stop the base: sent on entering holding, and when the reason changes
  std::optional<State> state;       ///< the state changed: print and publish it
  std::string detail;               ///< for the log: numbers behind the state (ages, distances, errors)
};

using PlanFunction = std::function<client::Result<client::PlanAnswer>(const client::PlanRequest&)>;

/// The receding-horizon loop and its safety rules, without I/O: the adapters feed it inputs and a clock and
/// make the HTTP call it asks for. The clock is whatever the adapter says `now` is (stamp-driven in NDJSON
/// mode, the message stamps' clock in UDP mode, ROS time in the ROS node); it must not go backwards.
/// Not thread-safe: one thread, or a lock around every call.
class BridgeCore {
 public:
  explicit BridgeCore(BridgeConfig config);  ///< throws std::invalid_argument on a bad config

  InputResult addOdom(const OdomInput& odom, double now);
  InputResult addPerson(const PersonInput& person, double now);

  /// The first half of a tick: either a request to send (then call finishTick with its outcome) or, when no
  /// plan is due (waiting, holding on stale inputs), the tick's final output.
  struct Begin {
    std::optional<client::PlanRequest> request;
    TickOutput output;
  };
  Begin beginTick(double now);

  /// The second half: the call's outcome, at `now` (after the call). An answer later than call_deadline after
  /// beginTick is dropped as "service too slow". Without a pending beginTick it does nothing.
  TickOutput finishTick(const client::Result<client::PlanAnswer>& answer, double now);

  /// beginTick, the call, finishTick. `now_after` gives the time after the call (defaults to `now`).
  TickOutput tick(double now, const PlanFunction& plan, const std::function<double()>& now_after = {});

  const State& state() const { return state_; }
  const BridgeConfig& config() const { return config_; }
  /// The followed person's track id once locked ("" for a source without ids).
  std::optional<std::string> lockedTrack() const { return locked_; }
  /// The last answer the service gave (for visualisation), if any.
  const std::optional<client::PlanAnswer>& lastAnswer() const { return last_answer_; }

 private:
  struct Track {
    std::deque<client::HumanSample> samples;  // time-ascending, at most history_window long
  };

  void setState(State next, TickOutput& out);
  std::vector<client::TimedPose> shiftedPrediction(double now) const;
  const Track* lockedTrackData() const;
  void forgetOldTracks(double now);

  BridgeConfig config_;
  State state_;
  std::optional<OdomInput> odom_;
  std::map<std::string, Track> tracks_;
  std::optional<std::string> locked_;
  std::optional<double> lost_since_;  // first tick at which the locked person was lost
  // The prediction of the last answer planned on a real sighting, and which track it belongs to.
  std::vector<client::TimedPose> last_prediction_;
  std::optional<client::PlanAnswer> last_answer_;
  std::optional<client::Pose> last_sent_;  // reset on every hold: after one, the next fresh goal goes out
  std::uint64_t seq_ = 0;
  bool pending_ = false;
  bool pending_from_history_ = false;
  double pending_since_ = 0.0;
};

}  // namespace followahead::bridge
