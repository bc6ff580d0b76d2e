#pragma once

#include <cstdint>
#include <deque>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "followahead/bridge/map_sync.hpp"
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
  double occlusion_tolerance = 1.5;  ///< unseen longer than this (from the newest pose): seek, then hold
  double seek_time = 8.0;  ///< after the tolerance (or, without a prediction, person_timeout), plan this long
                           ///< more from the last history with the request's `now`: the service predicts
                           ///< where the person went and the robot goes to find them; 0 = hold at once
  /// m: re-acquisition. While the person is unseen (longer than occlusion_after, riding or seeking), an
  /// answer whose goal lies within this of the robot (the service would have it wait where it lost them) is
  /// replaced by the person's last observed position, which then goes out as the goal until the robot is this
  /// close to it or the person is seen again: from there the line of sight along their way comes back. 0:
  /// off.
  double reacquire_near = 0.0;
  /// s: the other people (every track but the followed one) seen this recently go out with each plan as its
  /// `people`, where they were last seen, with their velocity over the last 0.5 s: the service plans round
  /// them, moves them along it and knows they hide the person. 0: none are sent. The default since stop 29:
  /// in the closed-loop crowd family it touched others a quarter to a third less and lost the person about
  /// half as often, within its rule (REPORT.md, `lead` against `lead_no_people`).
  double people_max_age = 0.5;
  double lock_release = 5.0;    ///< the followed person lost this long: release the lock, wait again
  double start_distance = 2.2;  ///< start following once the person is this close to the robot
  double goal_min_move = 0.15;  ///< a new goal is sent only if it moved more than this from the last one
  double goal_min_turn = 0.2;   ///< ... or turned more than this (rad)
  double call_deadline = 0.4;   ///< s per plan call, retries included; later = "service too slow"
  std::optional<std::string> track_id;  ///< follow this track only; unset = lock on the nearest at start
  std::string map_frame = "map";        ///< odometry and goals are in this frame
  std::string person_frame;             ///< if set, person poses in this frame are mapped with person_tf
  StaticTransform2D person_tf;          ///< person_frame -> map_frame
  bool person_heading = true;           ///< pass the person's heading to the service (false: position only)
  std::optional<std::string> map_id;    ///< the service's map; unset = free space
  client::PlanOptions options;          ///< forwarded to the service as is
  std::size_t max_tracks = 64;          ///< people remembered at once (the oldest is dropped)
  double association_gate = 1.0;        ///< m: a detection without a track id (addPeople) farther than this
                                        ///< from every track's prediction starts a new track
  std::string robot_pose_name = "odometry";  ///< what the robot pose is called in state reasons: "odometry"
                                             ///< or, from tf, "transform map -> base_link"
  bool upload_map = false;         ///< the robot sends its map (addMap): upload it as map_id, plan only on it
  double map_retry_initial = 0.5;  ///< s: first wait after a failed map upload (doubled per failure)
  double map_retry_max = 10.0;     ///< s: the longest wait between map upload retries
  void validate() const;           ///< throws std::invalid_argument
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

/// One detection of a person without a track id.
struct PersonDetection {
  double x = 0.0;
  double y = 0.0;
  std::optional<double> theta;
};

/// Several people seen at one time by a tracker that gives no ids (ROS: geometry_msgs/PoseArray). The bridge
/// keeps its own tracks for them ("p1", "p2", ...): the followed track takes the detection nearest to its
/// prediction, the others the nearest to theirs, within BridgeConfig::association_gate.
struct PeopleInput {
  double stamp = 0.0;
  std::vector<PersonDetection> people;
  std::string frame;  ///< empty = the map frame
};

enum class InputStatus { Accepted, Ignored, Refused };

/// What happened to an input: Ignored is normal operation (another person than the followed one, a map
/// that did not change), Refused carries why (stale stamp, wrong frame, out of order, not finite).
struct InputResult {
  InputStatus status = InputStatus::Accepted;
  std::string why;  ///< refused or ignored: with the numbers, for the log
  std::string
      reason;  ///< refused: a fixed phrase, shown in the state while it keeps the bridge from planning
};

/// What addPeople did with each detection.
struct PeopleResult {
  InputResult result;
  std::vector<std::string> track_ids;   ///< per detection (same order), the track it went to; empty = refused
  std::optional<std::size_t> followed;  ///< the detection the followed track took
  double followed_offset = 0.0;         ///< m between that detection and the track's prediction
};

/// A person in view at the last tick who is not the followed one (kept for the request once the service
/// accepts other people; counted in the state).
struct OtherPerson {
  std::string id;
  client::HumanSample last;  ///< the newest sample, map frame
};

enum class Mode { Waiting, Following, Holding };

/// What the operator sees: "waiting", "waiting: person too far", "following (track p2, 1 other in view)",
/// "holding: service unreachable". Reasons are short fixed phrases (no numbers), so a change of State is a
/// real change.
struct State {
  Mode mode = Mode::Waiting;
  std::string reason;
  std::string target;   ///< the followed track's id; empty when none, or the source has no ids
  int others = 0;       ///< people in view other than the followed one (everyone in view while none is)
  bool locked = false;  ///< a person is followed (or picked): `others` excludes them
  std::string text() const;
  bool operator==(const State& o) const {
    return mode == o.mode && reason == o.reason && target == o.target && others == o.others &&
           locked == o.locked;
  }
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
  std::optional<std::string> map_event;  ///< a map upload was made: what came of it (for the log)
};

using PlanFunction = std::function<client::Result<client::PlanAnswer>(const client::PlanRequest&)>;
/// PUT /v1/maps/{id}: the map upload BridgeCore asks for (see BridgeConfig::upload_map).
using PutMapFunction =
    std::function<client::Result<client::MapInfo>(const std::string& id, const client::OccupancyGridMap&)>;

/// The receding-horizon loop and its safety rules, without I/O: the adapters feed it inputs and a clock and
/// make the HTTP call it asks for. The clock is whatever the adapter says `now` is (stamp-driven in NDJSON
/// mode, the message stamps' clock in UDP mode, ROS time in the ROS node); it must not go backwards.
/// Not thread-safe: one thread, or a lock around every call.
class BridgeCore {
 public:
  explicit BridgeCore(BridgeConfig config);  ///< throws std::invalid_argument on a bad config

  /// The robot's pose in the map frame (odometry in the map frame, or the tf lookup map -> base).
  InputResult addOdom(const OdomInput& odom, double now);
  InputResult addPerson(const PersonInput& person, double now);
  /// Detections without ids: matched to the bridge's own tracks (see PeopleInput).
  PeopleResult addPeople(const PeopleInput& people, double now);
  /// The robot's map (needs BridgeConfig::upload_map): uploaded at the next tick when it changed.
  InputResult addMap(MapInput map, double now);

  /// The adapter could not turn an input into a map-frame pose (a transform missing or too old): `reason`
  /// (a fixed phrase such as "no transform map -> base_link") is shown in the state while the lack of that
  /// input keeps the bridge from planning; `detail` goes to the log.
  void refuseRobotPose(const std::string& reason, const std::string& detail, double now);
  void refusePerson(const std::string& reason, const std::string& detail, double now);

  /// Follow this track from now on (and only it, like BridgeConfig::track_id), starting again with the start
  /// rule (within start_distance). Refused when no such track has been seen.
  InputResult selectTarget(const std::string& track_id, double now);
  /// Follow the track seen nearest to (x, y) (map frame), within association_gate.
  InputResult selectTargetNear(double x, double y, double now);
  /// Back to locking on the nearest person.
  void releaseTarget();

  /// Forgets every timed input (poses, tracks, predictions, refusals, the pending tick), for a clock that
  /// jumped back (a bag played again). Keeps the map, the target selection and the goal count.
  void resetTime();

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

  /// The map upload due now, if any (upload_map): call finishMapUpload with its outcome before beginTick.
  const client::OccupancyGridMap* mapUploadDue(double now) const;
  void finishMapUpload(const client::Result<client::MapInfo>& result, double now);

  /// The map upload if due, beginTick, the call, finishTick. `now_after` gives the time after a call
  /// (defaults to `now`).
  TickOutput tick(double now, const PlanFunction& plan, const std::function<double()>& now_after = {},
                  const PutMapFunction& put_map = {});

  const State& state() const { return state_; }
  const BridgeConfig& config() const { return config_; }
  /// The followed person's track id once locked ("" for a source without ids).
  std::optional<std::string> lockedTrack() const { return locked_; }
  /// The last answer the service gave (for visualisation), if any.
  const std::optional<client::PlanAnswer>& lastAnswer() const { return last_answer_; }
  /// The people in view at the last tick other than the followed one.
  const std::vector<OtherPerson>& others() const { return others_; }
  /// The followed track's newest sample, if any.
  std::optional<client::HumanSample> followedPerson() const;
  /// The map upload state (nullptr without upload_map).
  const MapSync* mapSync() const { return map_sync_ ? &*map_sync_ : nullptr; }

 private:
  struct Track {
    std::deque<client::HumanSample> samples;  // time-ascending, at most history_window long
    bool anonymous = false;                   // made by addPeople (its id is the bridge's own)
  };

  struct Refusal {
    double at = 0.0;        // bridge time of the refusal
    std::uint64_t seq = 0;  // input count at the refusal: later accepted inputs make it moot
    std::string reason;
    std::string detail;
  };

  void setState(State next, TickOutput& out);
  std::vector<client::TimedPose> shiftedPrediction(double now) const;
  void reacquire(client::Pose& goal, TickOutput& out);
  const Track* lockedTrackData() const;
  void forgetOldTracks(double now);
  InputResult storePerson(const std::string& id, const client::HumanSample& s, double now, bool anonymous);
  std::optional<client::HumanSample> predictAt(const std::string& id, const Track& track, double t) const;
  std::string robotReason(const std::string& fallback, std::string* detail) const;
  std::string personReason(const std::string& fallback, double now) const;
  void collectOthers(double now);
  void lockOn(const std::string& id, bool pinned);
  InputResult refusePersonInput(std::string reason, std::string why, double now);
  // Maps a pose in `frame` to the map frame (person_frame's static transform); false if the frame is foreign.
  bool toMapFrame(const std::string& frame, double& x, double& y, std::optional<double>& theta) const;

  BridgeConfig config_;
  State state_;
  std::optional<OdomInput> odom_;
  std::map<std::string, Track> tracks_;
  std::optional<std::string> locked_;
  bool pinned_ = false;               // the lock was asked for (track_id, selectTarget): never released
  bool restart_ = false;              // a new target, a clock jump: apply the start rule again
  std::string restart_reason_;        // the hold sent to a base that was following
  std::optional<double> lost_since_;  // first tick at which the locked person was lost
  std::vector<OtherPerson> others_;
  std::optional<Refusal> robot_refusal_, person_refusal_;
  std::uint64_t input_seq_ = 0;  // inputs seen; the last accepted robot / person pose's number
  std::uint64_t robot_accepted_seq_ = 0;
  std::uint64_t person_accepted_seq_ = 0;
  double tick_now_ = 0.0;             // the running tick's time (others_ is computed at it)
  std::uint64_t next_anonymous_ = 1;  // ids of addPeople's tracks: "p1", "p2", ...
  std::optional<MapSync> map_sync_;
  // The prediction of the last answer planned on a real sighting, and which track it belongs to.
  std::vector<client::TimedPose> last_prediction_;
  std::optional<client::PlanAnswer> last_answer_;
  std::optional<client::Pose> last_sent_;  // reset on every hold: after one, the next fresh goal goes out
  std::uint64_t seq_ = 0;
  bool pending_ = false;
  bool pending_from_history_ = false;
  double pending_since_ = 0.0;
  // Re-acquisition (BridgeConfig::reacquire_near): at the pending request, whether the person was unseen,
  // the robot's position and where the person was last seen; the position being looked for, and whether it
  // was reached (not looked for again until the person is seen).
  bool pending_unseen_ = false;
  double pending_person_age_ = 0.0;
  client::Pose pending_robot_, pending_last_seen_;
  std::optional<client::Pose> reacquire_target_;
  bool reacquire_reached_ = false;
};

}  // namespace followahead::bridge
