#include "followahead/bridge/bridge_core.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <sstream>
#include <stdexcept>

namespace followahead::bridge {
namespace {

double wrap(double a) {
  a = std::remainder(a, 2.0 * std::numbers::pi);
  return a <= -std::numbers::pi ? a + 2.0 * std::numbers::pi : a;
}

std::string fmt(double v) {
  std::ostringstream s;
  s.setf(std::ios::fixed);
  s.precision(2);
  s << v;
  return s.str();
}

bool finite(double v) { return std::isfinite(v); }

// A time-ascending prediction (>= 2 poses) at time t: linear between its poses, constant velocity past its
// ends.
client::TimedPose sampleAt(const std::vector<client::TimedPose>& p, double t) {
  std::size_t i = 0;
  while (i + 2 < p.size() && p[i + 1].t < t) ++i;
  const auto& a = p[i];
  const auto& b = p[i + 1];
  const double span = b.t - a.t;
  const double u = span > 0 ? (t - a.t) / span : 0.0;  // > 1 past the end: extrapolates
  const double theta = u <= 1.0 ? wrap(a.theta + u * wrap(b.theta - a.theta)) : b.theta;
  return {t, a.x + u * (b.x - a.x), a.y + u * (b.y - a.y), theta};
}

const char* reasonFor(client::ErrorKind kind) {
  switch (kind) {
    case client::ErrorKind::Connection:
      return "service unreachable";
    case client::ErrorKind::Timeout:
      return "service too slow";
    case client::ErrorKind::Overloaded:
      return "service overloaded";
    case client::ErrorKind::Problem:
      return "service rejected the request";
    case client::ErrorKind::Protocol:
      return "bad answer from service";
    case client::ErrorKind::InvalidArgument:
      return "invalid request";
  }
  return "service error";
}

State stateOf(Mode mode, std::string reason) {
  State s;
  s.mode = mode;
  s.reason = std::move(reason);
  return s;
}

}  // namespace

const char* toString(Mode mode) {
  switch (mode) {
    case Mode::Waiting:
      return "waiting";
    case Mode::Following:
      return "following";
    case Mode::Holding:
      return "holding";
  }
  return "unknown";
}

std::string State::text() const {
  std::string s = toString(mode);
  if (!reason.empty()) s += ": " + reason;
  std::string extra = target.empty() ? std::string() : "track " + target;
  if (others > 0) {
    extra += (extra.empty() ? "" : ", ") + std::to_string(others) +
             (!locked       ? ""
              : others == 1 ? " other"
                            : " others") +
             " in view";
  }
  return extra.empty() ? s : s + " (" + extra + ")";
}

void BridgeConfig::validate() const {
  auto positive = [](double v, const char* name) {
    if (!(v > 0.0) || !finite(v))
      throw std::invalid_argument(std::string("BridgeConfig.") + name + " must be > 0");
  };
  positive(period, "period");
  positive(history_window, "history_window");
  positive(person_timeout, "person_timeout");
  positive(odom_timeout, "odom_timeout");
  positive(occlusion_after, "occlusion_after");
  positive(lock_release, "lock_release");
  positive(start_distance, "start_distance");
  positive(call_deadline, "call_deadline");
  if (!(occlusion_tolerance >= 0.0))
    throw std::invalid_argument("BridgeConfig.occlusion_tolerance must be >= 0");
  if (!(seek_time >= 0.0 && seek_time <= 25.0))
    throw std::invalid_argument(
        "BridgeConfig.seek_time must be in [0, 25] s (the service predicts 30 s at most)");
  if (!(reacquire_near >= 0.0 && reacquire_near <= 5.0))
    throw std::invalid_argument("BridgeConfig.reacquire_near must be in [0, 5] m (0: off)");
  if (!(people_max_age >= 0.0 && people_max_age <= 10.0))
    throw std::invalid_argument("BridgeConfig.people_max_age must be in [0, 10] s (0: none sent)");
  if (!(goal_min_move >= 0.0) || !(goal_min_turn >= 0.0)) {
    throw std::invalid_argument("BridgeConfig.goal_min_move / goal_min_turn must be >= 0");
  }
  if (map_frame.empty()) throw std::invalid_argument("BridgeConfig.map_frame must not be empty");
  if (!finite(person_tf.x) || !finite(person_tf.y) || !finite(person_tf.yaw)) {
    throw std::invalid_argument("BridgeConfig.person_tf must be finite");
  }
  if (max_tracks < 1) throw std::invalid_argument("BridgeConfig.max_tracks must be >= 1");
  positive(association_gate, "association_gate");
  if (robot_pose_name.empty()) throw std::invalid_argument("BridgeConfig.robot_pose_name must not be empty");
  if (upload_map) {
    if (!map_id) throw std::invalid_argument("BridgeConfig.upload_map needs a map_id");
    MapSync::Config{*map_id, map_frame, map_retry_initial, map_retry_max}.validate();
  }
}

BridgeCore::BridgeCore(BridgeConfig config) : config_(std::move(config)) {
  config_.validate();
  if (config_.track_id) lockOn(*config_.track_id, true);
  if (config_.upload_map) {
    map_sync_.emplace(MapSync::Config{*config_.map_id, config_.map_frame, config_.map_retry_initial,
                                      config_.map_retry_max});
  }
}

void BridgeCore::lockOn(const std::string& id, bool pinned) {
  locked_ = id;
  pinned_ = pinned;
  lost_since_.reset();
  last_prediction_.clear();
  last_sent_.reset();
  reacquire_target_.reset();
  reacquire_reached_ = false;
}

InputResult BridgeCore::selectTarget(const std::string& track_id, double now) {
  (void)now;
  if (track_id.empty()) {
    releaseTarget();
    return {InputStatus::Accepted, "target released: locking on the nearest person", ""};
  }
  const bool seen = tracks_.count(track_id) > 0;
  lockOn(track_id, true);
  restart_ = true;
  restart_reason_ = "target changed";
  return {InputStatus::Accepted, "target: track " + track_id + (seen ? "" : " (not seen yet)"), ""};
}

InputResult BridgeCore::selectTargetNear(double x, double y, double now) {
  if (!finite(x) || !finite(y)) return {InputStatus::Refused, "target point is not finite", ""};
  const Track* best = nullptr;
  std::string best_id;
  double best_d = std::numeric_limits<double>::infinity();
  for (const auto& [id, track] : tracks_) {
    const auto& s = track.samples.back();
    if (now - s.t > config_.person_timeout) continue;
    const double d = std::hypot(s.x - x, s.y - y);
    if (d < best_d) best_d = d, best = &track, best_id = id;
  }
  if (!best || best_d > config_.association_gate) {
    return {InputStatus::Refused,
            "no person in view within " + fmt(config_.association_gate) + " m of (" + fmt(x) + ", " + fmt(y) +
                ")",
            ""};
  }
  lockOn(best_id, true);
  restart_ = true;
  restart_reason_ = "target changed";
  return {InputStatus::Accepted, "target: track " + best_id + ", " + fmt(best_d) + " m from the point", ""};
}

void BridgeCore::releaseTarget() {
  locked_.reset();
  pinned_ = false;
  restart_ = true;
  restart_reason_ = "target changed";
  lost_since_.reset();
  last_prediction_.clear();
}

void BridgeCore::resetTime() {
  odom_.reset();
  tracks_.clear();
  if (!pinned_) locked_.reset();
  lost_since_.reset();
  last_prediction_.clear();
  last_answer_.reset();
  last_sent_.reset();
  others_.clear();
  robot_refusal_.reset();
  person_refusal_.reset();
  pending_ = false;
  restart_ = true;
  restart_reason_ = "clock jumped back";
  if (map_sync_) map_sync_->resetTime();
}

void BridgeCore::refuseRobotPose(const std::string& reason, const std::string& detail, double now) {
  robot_refusal_ = Refusal{now, ++input_seq_, reason, detail};
}

void BridgeCore::refusePerson(const std::string& reason, const std::string& detail, double now) {
  person_refusal_ = Refusal{now, ++input_seq_, reason, detail};
}

InputResult BridgeCore::refusePersonInput(std::string reason, std::string why, double now) {
  refusePerson(reason, why, now);
  return {InputStatus::Refused, std::move(why), std::move(reason)};
}

std::string BridgeCore::robotReason(const std::string& fallback, std::string* detail) const {
  if (robot_refusal_ && robot_refusal_->seq > robot_accepted_seq_) {
    if (detail) *detail = robot_refusal_->detail;
    return robot_refusal_->reason;
  }
  return fallback;
}

std::string BridgeCore::personReason(const std::string& fallback, double now) const {
  if (person_refusal_ && person_refusal_->seq > person_accepted_seq_ &&
      now - person_refusal_->at <= config_.person_timeout) {
    return person_refusal_->reason;
  }
  return fallback;
}

std::optional<client::HumanSample> BridgeCore::followedPerson() const {
  const Track* t = lockedTrackData();
  if (!t) return std::nullopt;
  return t->samples.back();
}

InputResult BridgeCore::addMap(MapInput map, double now) {
  if (!map_sync_) return {InputStatus::Ignored, "map upload is off (BridgeConfig::upload_map)", ""};
  const auto o = map_sync_->offer(std::move(map), now);
  if (o.unchanged) return {InputStatus::Ignored, "the same map again: not uploaded", ""};
  if (!o.accepted) return {InputStatus::Refused, o.why, o.reason};
  return {};
}

const client::OccupancyGridMap* BridgeCore::mapUploadDue(double now) const {
  return map_sync_ ? map_sync_->due(now) : nullptr;
}

void BridgeCore::finishMapUpload(const client::Result<client::MapInfo>& result, double now) {
  if (map_sync_) map_sync_->finish(result, now);
}

InputResult BridgeCore::addOdom(const OdomInput& odom, double now) {
  const std::string& name = config_.robot_pose_name;
  auto refuse = [&](std::string reason, std::string why) {
    refuseRobotPose(reason, why, now);
    return InputResult{InputStatus::Refused, std::move(why), std::move(reason)};
  };
  if (!finite(odom.stamp) || !finite(odom.pose.x) || !finite(odom.pose.y) || !finite(odom.pose.theta)) {
    return refuse(name + " not finite", name + " is not finite");
  }
  if (!odom.frame.empty() && odom.frame != config_.map_frame) {
    return refuse(
        name + " in frame '" + odom.frame + "', not '" + config_.map_frame + "'",
        name + " in frame '" + odom.frame + "', expected the map frame '" + config_.map_frame + "'");
  }
  if (now - odom.stamp > config_.odom_timeout) {
    return refuse(name + " stale", name + " stamp " + fmt(odom.stamp) + " is " + fmt(now - odom.stamp) +
                                       " s old (limit " + fmt(config_.odom_timeout) + " s)");
  }
  if (odom_ && odom.stamp < odom_->stamp) {
    // Not a reason to stop: the newer pose is still there.
    return {InputStatus::Refused,
            name + " stamp " + fmt(odom.stamp) + " is older than the previous " + fmt(odom_->stamp),
            name + " out of order"};
  }
  odom_ = odom;
  odom_->frame = config_.map_frame;
  robot_accepted_seq_ = ++input_seq_;
  return {};
}

bool BridgeCore::toMapFrame(const std::string& frame, double& x, double& y,
                            std::optional<double>& theta) const {
  if (frame.empty() || frame == config_.map_frame) return true;
  if (config_.person_frame.empty() || frame != config_.person_frame) return false;
  const auto& tf = config_.person_tf;
  const double c = std::cos(tf.yaw), sn = std::sin(tf.yaw);
  const double mx = tf.x + c * x - sn * y;
  const double my = tf.y + sn * x + c * y;
  x = mx;
  y = my;
  if (theta) theta = wrap(*theta + tf.yaw);
  return true;
}

InputResult BridgeCore::addPerson(const PersonInput& person, double now) {
  if (!finite(person.stamp) || !finite(person.x) || !finite(person.y) ||
      (person.theta && !finite(*person.theta))) {
    return refusePersonInput("person pose not finite", "person pose is not finite", now);
  }
  client::HumanSample s{person.stamp, person.x, person.y,
                        config_.person_heading ? person.theta : std::nullopt};
  if (!toMapFrame(person.frame, s.x, s.y, s.theta)) {
    return refusePersonInput("person pose in frame '" + person.frame + "', not '" + config_.map_frame + "'",
                             "person in frame '" + person.frame + "', expected '" + config_.map_frame + "'" +
                                 (config_.person_frame.empty() ? "" : " or '" + config_.person_frame + "'"),
                             now);
  }
  return storePerson(person.id, s, now, false);
}

InputResult BridgeCore::storePerson(const std::string& id, const client::HumanSample& s, double now,
                                    bool anonymous) {
  if (now - s.t > config_.person_timeout) {
    return refusePersonInput("person pose stale",
                             "person stamp " + fmt(s.t) + " is " + fmt(now - s.t) + " s old (limit " +
                                 fmt(config_.person_timeout) + " s)",
                             now);
  }
  auto it = tracks_.find(id);
  if (it == tracks_.end()) {
    if (tracks_.size() >= config_.max_tracks) {
      // Drop the track seen longest ago, never the followed one.
      auto oldest = tracks_.end();
      for (auto t = tracks_.begin(); t != tracks_.end(); ++t) {
        if (locked_ && t->first == *locked_) continue;
        if (oldest == tracks_.end() || t->second.samples.back().t < oldest->second.samples.back().t)
          oldest = t;
      }
      if (oldest != tracks_.end()) tracks_.erase(oldest);
    }
    it = tracks_.emplace(id, Track{{}, anonymous}).first;
  }
  auto& samples = it->second.samples;
  if (!samples.empty() && s.t <= samples.back().t) {
    return {InputStatus::Refused,
            "person stamp " + fmt(s.t) + " is not newer than the previous " + fmt(samples.back().t),
            "person pose out of order"};
  }
  // fa-server wants history samples at least 1 ms apart (422 otherwise); a tracker's burst of poses closer
  // than that keeps only the newest, instead of a request the service refuses until the burst ages out.
  constexpr double kMinSampleGap = 1e-3;
  if (!samples.empty() && s.t - samples.back().t < kMinSampleGap) {
    samples.back() = s;
  } else {
    samples.push_back(s);
  }
  while (samples.front().t < s.t - config_.history_window) samples.pop_front();
  person_accepted_seq_ = ++input_seq_;
  if (locked_ && id != *locked_) return {InputStatus::Ignored, "not the followed track", ""};
  return {};
}

std::optional<client::HumanSample> BridgeCore::predictAt(const std::string& id, const Track& track,
                                                         double t) const {
  const auto& last = track.samples.back();
  // The followed track: the service's own prediction, when there is one.
  if (locked_ && id == *locked_ && last_prediction_.size() >= 2) {
    const auto p = sampleAt(last_prediction_, t);
    return client::HumanSample{t, p.x, p.y, p.theta};
  }
  if (track.samples.size() < 2) return last;
  const auto& prev = track.samples[track.samples.size() - 2];
  const double dt = last.t - prev.t;
  if (dt <= 0.0) return last;
  // Constant velocity, capped at a running person's speed so that a jittery pair of samples cannot throw the
  // prediction far away.
  constexpr double kMaxSpeed = 3.0;
  double vx = (last.x - prev.x) / dt, vy = (last.y - prev.y) / dt;
  const double v = std::hypot(vx, vy);
  if (v > kMaxSpeed) vx *= kMaxSpeed / v, vy *= kMaxSpeed / v;
  const double ahead = std::clamp(t - last.t, 0.0, config_.lock_release);
  return client::HumanSample{t, last.x + vx * ahead, last.y + vy * ahead, last.theta};
}

PeopleResult BridgeCore::addPeople(const PeopleInput& people, double now) {
  PeopleResult out;
  if (!finite(people.stamp)) {
    out.result = refusePersonInput("person pose not finite", "people stamp is not finite", now);
    return out;
  }
  std::vector<client::HumanSample> dets;
  for (const auto& d : people.people) {
    if (!finite(d.x) || !finite(d.y) || (d.theta && !finite(*d.theta))) {
      // One broken detection says the tracker's output cannot be trusted: refuse the whole message.
      out.result =
          refusePersonInput("person pose not finite", "a person pose in the array is not finite", now);
      return out;
    }
    client::HumanSample s{people.stamp, d.x, d.y, config_.person_heading ? d.theta : std::nullopt};
    if (!toMapFrame(people.frame, s.x, s.y, s.theta)) {
      out.result = refusePersonInput(
          "person pose in frame '" + people.frame + "', not '" + config_.map_frame + "'",
          "people in frame '" + people.frame + "', expected '" + config_.map_frame + "'", now);
      return out;
    }
    dets.push_back(s);
  }
  if (now - people.stamp > config_.person_timeout) {
    out.result = refusePersonInput("person pose stale",
                                   "people stamp " + fmt(people.stamp) + " is " + fmt(now - people.stamp) +
                                       " s old (limit " + fmt(config_.person_timeout) + " s)",
                                   now);
    return out;
  }
  // Candidate pairs (track, detection) within the gate, by distance to the track's prediction at the stamp.
  struct Pair {
    double d;
    std::string track;
    std::size_t det;
  };
  std::vector<Pair> pairs;
  for (const auto& [id, track] : tracks_) {
    if (!track.anonymous || track.samples.back().t >= people.stamp) continue;
    const auto p = predictAt(id, track, people.stamp);
    for (std::size_t i = 0; i < dets.size(); ++i) {
      const double d = std::hypot(dets[i].x - p->x, dets[i].y - p->y);
      if (d <= config_.association_gate) pairs.push_back({d, id, i});
    }
  }
  std::sort(pairs.begin(), pairs.end(), [](const Pair& a, const Pair& b) { return a.d < b.d; });
  out.track_ids.assign(dets.size(), std::string());
  std::vector<std::string> taken;
  auto assign = [&](const Pair& p) {
    if (!out.track_ids[p.det].empty() || std::find(taken.begin(), taken.end(), p.track) != taken.end())
      return;
    out.track_ids[p.det] = p.track;
    taken.push_back(p.track);
  };
  // The followed track chooses first: the detection nearest to its prediction is the followed person.
  if (locked_) {
    for (const auto& p : pairs) {
      if (p.track == *locked_) {
        assign(p);
        out.followed = p.det;
        out.followed_offset = p.d;
        break;
      }
    }
  }
  for (const auto& p : pairs) assign(p);
  for (std::size_t i = 0; i < dets.size(); ++i) {
    if (out.track_ids[i].empty()) out.track_ids[i] = "p" + std::to_string(next_anonymous_++);
  }
  int stored = 0;
  for (std::size_t i = 0; i < dets.size(); ++i) {
    auto r = storePerson(out.track_ids[i], dets[i], now, true);
    if (r.status == InputStatus::Refused) {
      out.track_ids[i].clear();
      out.result = r;
    } else {
      ++stored;
    }
  }
  if (out.result.status != InputStatus::Refused) {
    out.result.why =
        std::to_string(stored) + " people" +
        (out.followed ? ", the followed one " + fmt(out.followed_offset) + " m from its prediction" : "");
    if (locked_ && !out.followed) out.result.status = InputStatus::Ignored;
  }
  return out;
}

void BridgeCore::forgetOldTracks(double now) {
  const double keep = std::max(config_.history_window, config_.lock_release);
  for (auto it = tracks_.begin(); it != tracks_.end();) {
    const bool locked = locked_ && it->first == *locked_;
    if (!locked && now - it->second.samples.back().t > keep) {
      it = tracks_.erase(it);
    } else {
      ++it;
    }
  }
}

const BridgeCore::Track* BridgeCore::lockedTrackData() const {
  if (!locked_) return nullptr;
  auto it = tracks_.find(*locked_);
  return it == tracks_.end() ? nullptr : &it->second;
}

void BridgeCore::collectOthers(double now) {
  others_.clear();
  for (const auto& [id, track] : tracks_) {
    if (locked_ && id == *locked_) continue;
    if (now - track.samples.back().t > config_.person_timeout) continue;
    others_.push_back({id, track.samples.back()});
  }
}

void BridgeCore::setState(State next, TickOutput& out) {
  collectOthers(tick_now_);
  next.target = locked_ ? *locked_ : std::string();
  next.others = static_cast<int>(others_.size());
  next.locked = locked_.has_value();
  if (next.mode == Mode::Holding && (state_.mode != Mode::Holding || state_.reason != next.reason)) {
    out.hold = next.reason;
  }
  if (next.mode != Mode::Following) last_sent_.reset();
  if (next != state_) {
    state_ = std::move(next);
    out.state = state_;
  }
}

std::vector<client::TimedPose> BridgeCore::shiftedPrediction(double now) const {
  // The last prediction, resampled at now + k * dt.
  const double dt = config_.options.time_step.value_or(0.5);
  const int depth = config_.options.depth.value_or(6);
  std::vector<client::TimedPose> out;
  if (last_prediction_.size() < 2) return out;
  for (int k = 0; k <= depth; ++k) out.push_back(sampleAt(last_prediction_, now + k * dt));
  return out;
}

BridgeCore::Begin BridgeCore::beginTick(double now) {
  Begin b;
  TickOutput& out = b.output;
  pending_ = false;
  tick_now_ = now;
  forgetOldTracks(now);
  if (restart_) {
    // A new target (or none), or a clock that jumped back: start again with the start rule. Stop a base that
    // was following.
    restart_ = false;
    if (state_.mode == Mode::Following) out.hold = restart_reason_;
    if (state_.mode != Mode::Waiting) last_sent_.reset();
    state_.mode = Mode::Waiting;
  }

  const bool started = state_.mode != Mode::Waiting;
  const Mode blocked = started ? Mode::Holding : Mode::Waiting;
  const std::string& pose_name = config_.robot_pose_name;
  if (!odom_) {
    setState(stateOf(blocked, robotReason("no " + pose_name, &out.detail)), out);
    return b;
  }
  const double odom_age = now - odom_->stamp;
  if (odom_age > config_.odom_timeout) {
    out.detail = pose_name + " " + fmt(odom_age) + " s old (limit " + fmt(config_.odom_timeout) + " s)";
    setState(stateOf(blocked, robotReason(pose_name + " stale", &out.detail)), out);
    return b;
  }
  if (map_sync_ && map_sync_->status() != MapSync::Status::Uploaded) {
    out.detail = map_sync_->detail();
    setState(stateOf(blocked, map_sync_->reason()), out);
    return b;
  }

  if (state_.mode == Mode::Waiting && !pinned_) {
    // Lock on the nearest person seen recently enough, if close enough to start.
    const Track* best = nullptr;
    std::string best_id;
    double best_d = std::numeric_limits<double>::infinity();
    for (const auto& [id, track] : tracks_) {
      const auto& s = track.samples.back();
      if (now - s.t > config_.person_timeout || track.samples.size() < 2) continue;
      const double d = std::hypot(s.x - odom_->pose.x, s.y - odom_->pose.y);
      if (d < best_d) best_d = d, best = &track, best_id = id;
    }
    if (!best) {
      locked_.reset();
      setState(stateOf(Mode::Waiting, personReason("no person in view", now)), out);
      return b;
    }
    if (best_d > config_.start_distance) {
      locked_.reset();
      out.detail =
          "nearest person " + fmt(best_d) + " m away (start within " + fmt(config_.start_distance) + " m)";
      setState(stateOf(Mode::Waiting, "person too far"), out);
      return b;
    }
    if (!locked_ || *locked_ != best_id) lockOn(best_id, false);
  }

  const Track* track = lockedTrackData();
  const double person_age = track ? now - track->samples.back().t : std::numeric_limits<double>::infinity();
  if (state_.mode == Mode::Waiting) {
    // A pinned target (track_id, selectTarget): it must be seen and close.
    if (!track || person_age > config_.person_timeout || track->samples.size() < 2) {
      setState(stateOf(Mode::Waiting, personReason("no person in view", now)), out);
      return b;
    }
    const auto& s = track->samples.back();
    const double d = std::hypot(s.x - odom_->pose.x, s.y - odom_->pose.y);
    if (d > config_.start_distance) {
      out.detail = "person " + fmt(d) + " m away (start within " + fmt(config_.start_distance) + " m)";
      setState(stateOf(Mode::Waiting, "person too far"), out);
      return b;
    }
  }

  client::PlanRequest req;
  req.robot = odom_->pose;
  req.map_id = config_.map_id;
  req.options = config_.options;
  if (track) req.history.assign(track->samples.begin(), track->samples.end());
  if (config_.people_max_age > 0.0) {
    for (const auto& [id, other] : tracks_) {
      if ((locked_ && id == *locked_) || &other == track) continue;
      const auto& last = other.samples.back();
      if (now - last.t > config_.people_max_age) continue;
      client::Person p{last.x, last.y, std::nullopt, std::nullopt, std::nullopt};
      // Their velocity, as the service moves them: the displacement since the oldest sample of the last
      // 0.5 s, when that spans at least 0.3 s (shorter, the tracker's noise is most of it). 0.5 s is what the
      // closed-loop crowd family measured (fa-sim's bridge model): a longer window lags behind a turn.
      for (const auto& s : other.samples) {
        if (last.t - s.t > 0.5 + 1e-9) continue;
        if (last.t - s.t >= 0.3 - 1e-9) {
          p.vx = (last.x - s.x) / (last.t - s.t);
          p.vy = (last.y - s.y) / (last.t - s.t);
        }
        break;
      }
      req.people.push_back(p);
    }
  }

  const bool occluded = person_age > config_.occlusion_after;
  const bool have_prediction = last_prediction_.size() >= 2;
  const bool can_ride = occluded && have_prediction && person_age <= config_.occlusion_tolerance;
  // Lost from view: for seek_time more, plan from the last history at the robot's time, so that the robot
  // goes where the service predicts the person went (round the corner they took) instead of stopping where it
  // lost them, and the tracker can find them again.
  const double lost_after = have_prediction ? config_.occlusion_tolerance : config_.person_timeout;
  const bool seeking = !can_ride && track && track->samples.size() >= 2 && person_age > lost_after &&
                       person_age <= lost_after + config_.seek_time &&
                       personReason("", now).empty();  // refused poses are why: hold and say so
  if (!can_ride && !seeking &&
      (!track || track->samples.size() < 2 || person_age > config_.person_timeout ||
       (occluded && have_prediction))) {
    if (!lost_since_) lost_since_ = now;
    if (now - *lost_since_ >= config_.lock_release && !pinned_) {
      locked_.reset();
      lost_since_.reset();
      last_prediction_.clear();
      setState(stateOf(Mode::Waiting, personReason("no person in view", now)), out);
      return b;
    }
    out.detail =
        std::isfinite(person_age) ? "person unseen for " + fmt(person_age) + " s" : "person never seen";
    if (person_refusal_) out.detail += "; last refused person pose: " + person_refusal_->detail;
    setState(stateOf(Mode::Holding, personReason("person lost", now)), out);
    return b;
  }
  lost_since_.reset();
  if (!can_ride)
    req.now = now;  // the service predicts a person seen a moment ago forward to the robot pose's time
  if (can_ride) {
    req.prediction = shiftedPrediction(now);
    out.detail = "person occluded for " + fmt(person_age) + " s: planning on the last prediction";
  } else if (seeking) {
    out.detail = "person unseen for " + fmt(person_age) + " s: seeking where the service predicts them";
  }
  pending_ = true;
  pending_from_history_ = !can_ride;
  pending_since_ = now;
  pending_unseen_ = occluded && track != nullptr;
  pending_person_age_ = person_age;
  if (!occluded) {  // seen: nothing to look for
    reacquire_target_.reset();
    reacquire_reached_ = false;
  }
  if (pending_unseen_) {
    pending_robot_ = req.robot;
    const auto& last = track->samples.back();
    pending_last_seen_ = {last.x, last.y, 0.0};
  }
  b.request = std::move(req);
  return b;
}

TickOutput BridgeCore::finishTick(const client::Result<client::PlanAnswer>& answer, double now) {
  TickOutput out;
  if (!pending_) return out;
  pending_ = false;
  if (!answer) {
    const auto& e = answer.error();
    out.detail = e.message();
    if (map_sync_ && e.kind == client::ErrorKind::Problem && e.status == 404) {
      // The service lost our map (a new server without its maps folder, say): upload it again.
      map_sync_->invalidate("plan: " + e.message(), now);
      setState(stateOf(Mode::Holding, "map not on the service"), out);
      return out;
    }
    setState(stateOf(Mode::Holding, reasonFor(e.kind)), out);
    return out;
  }
  if (now - pending_since_ > config_.call_deadline) {
    out.detail = "answer came after " + fmt(now - pending_since_) + " s (deadline " +
                 fmt(config_.call_deadline) + " s)";
    setState(stateOf(Mode::Holding, "service too slow"), out);
    return out;
  }
  if (map_sync_ && map_sync_->version() && (!answer->map || answer->map->version != *map_sync_->version())) {
    // Someone else replaced the map under our id: this answer is not planned on the robot's map.
    out.detail = "the answer was planned on version " +
                 (answer->map ? std::to_string(answer->map->version) : std::string("(none)")) + " of map '" +
                 map_sync_->id() + "', the robot's is version " + std::to_string(*map_sync_->version());
    map_sync_->invalidate(out.detail, now);
    setState(stateOf(Mode::Holding, "map replaced on the service"), out);
    return out;
  }
  last_answer_ = *answer;
  if (pending_from_history_ && answer->human_prediction.size() >= 2)
    last_prediction_ = answer->human_prediction;
  if (!answer->ok || !answer->goal) {
    out.detail = answer->reason;
    setState(stateOf(Mode::Holding, "no goal"), out);
    return out;
  }
  client::Pose g = *answer->goal;
  setState(stateOf(Mode::Following, ""), out);
  if (config_.reacquire_near > 0.0 && pending_unseen_) reacquire(g, out);
  if (last_sent_) {
    const double moved = std::hypot(g.x - last_sent_->x, g.y - last_sent_->y);
    const double turned = std::abs(wrap(g.theta - last_sent_->theta));
    if (moved <= config_.goal_min_move && turned <= config_.goal_min_turn) {
      out.detail = "goal moved " + fmt(moved) + " m, turned " + fmt(turned) + " rad: not re-sent";
      return out;
    }
  }
  last_sent_ = g;
  out.goal = Goal{++seq_, pending_since_, g, config_.map_frame};
  return out;
}

void BridgeCore::reacquire(client::Pose& goal, TickOutput& out) {
  const client::Pose& r = pending_robot_;
  const double near = config_.reacquire_near;
  if (!reacquire_target_ && !reacquire_reached_ && std::hypot(goal.x - r.x, goal.y - r.y) < near)
    reacquire_target_ = pending_last_seen_;
  if (!reacquire_target_) return;
  const client::Pose& t = *reacquire_target_;
  if (std::hypot(t.x - r.x, t.y - r.y) < near) {
    // There and still unseen: the service's goals again.
    reacquire_target_.reset();
    reacquire_reached_ = true;
    return;
  }
  goal = {t.x, t.y, std::atan2(t.y - r.y, t.x - r.x)};
  out.detail = "person unseen for " + fmt(pending_person_age_) + " s: going where they were last seen";
}

TickOutput BridgeCore::tick(double now, const PlanFunction& plan, const std::function<double()>& now_after,
                            const PutMapFunction& put_map) {
  std::optional<std::string> map_event;
  if (const auto* grid = mapUploadDue(now); grid && put_map) {
    auto r = put_map(map_sync_->id(), *grid);
    if (now_after) now = std::max(now, now_after());
    finishMapUpload(r, now);
    map_event = map_sync_->detail();
  }
  Begin b = beginTick(now);
  b.output.map_event = map_event;
  if (!b.request) return b.output;
  TickOutput out = finishTick(plan(*b.request), now_after ? now_after() : now);
  // Merge: a state change in the first half (e.g. waiting -> locked) is reported with the second.
  if (!out.state && b.output.state) out.state = b.output.state;
  if (!out.hold && b.output.hold) out.hold = b.output.hold;
  if (out.detail.empty()) out.detail = b.output.detail;
  out.map_event = map_event;
  return out;
}

}  // namespace followahead::bridge
