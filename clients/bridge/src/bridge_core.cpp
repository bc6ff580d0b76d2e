#include "followahead/bridge/bridge_core.hpp"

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

InputResult refused(std::string why) { return {InputStatus::Refused, std::move(why)}; }

const char* reasonFor(client::ErrorKind kind) {
  switch (kind) {
    case client::ErrorKind::Connection: return "service unreachable";
    case client::ErrorKind::Timeout: return "service too slow";
    case client::ErrorKind::Overloaded: return "service overloaded";
    case client::ErrorKind::Problem: return "service rejected the request";
    case client::ErrorKind::Protocol: return "bad answer from service";
    case client::ErrorKind::InvalidArgument: return "invalid request";
  }
  return "service error";
}

}  // namespace

const char* toString(Mode mode) {
  switch (mode) {
    case Mode::Waiting: return "waiting";
    case Mode::Following: return "following";
    case Mode::Holding: return "holding";
  }
  return "unknown";
}

std::string State::text() const {
  return reason.empty() ? std::string(toString(mode)) : std::string(toString(mode)) + ": " + reason;
}

void BridgeConfig::validate() const {
  auto positive = [](double v, const char* name) {
    if (!(v > 0.0) || !finite(v)) throw std::invalid_argument(std::string("BridgeConfig.") + name + " must be > 0");
  };
  positive(period, "period");
  positive(history_window, "history_window");
  positive(person_timeout, "person_timeout");
  positive(odom_timeout, "odom_timeout");
  positive(occlusion_after, "occlusion_after");
  positive(lock_release, "lock_release");
  positive(start_distance, "start_distance");
  positive(call_deadline, "call_deadline");
  if (!(occlusion_tolerance >= 0.0)) throw std::invalid_argument("BridgeConfig.occlusion_tolerance must be >= 0");
  if (!(goal_min_move >= 0.0) || !(goal_min_turn >= 0.0)) {
    throw std::invalid_argument("BridgeConfig.goal_min_move / goal_min_turn must be >= 0");
  }
  if (map_frame.empty()) throw std::invalid_argument("BridgeConfig.map_frame must not be empty");
  if (!finite(person_tf.x) || !finite(person_tf.y) || !finite(person_tf.yaw)) {
    throw std::invalid_argument("BridgeConfig.person_tf must be finite");
  }
  if (max_tracks < 1) throw std::invalid_argument("BridgeConfig.max_tracks must be >= 1");
}

BridgeCore::BridgeCore(BridgeConfig config) : config_(std::move(config)) {
  config_.validate();
  if (config_.track_id) locked_ = *config_.track_id;
}

InputResult BridgeCore::addOdom(const OdomInput& odom, double now) {
  if (!finite(odom.stamp) || !finite(odom.pose.x) || !finite(odom.pose.y) || !finite(odom.pose.theta)) {
    return refused("odometry is not finite");
  }
  if (!odom.frame.empty() && odom.frame != config_.map_frame) {
    return refused("odometry in frame '" + odom.frame + "', expected the map frame '" + config_.map_frame + "'");
  }
  if (now - odom.stamp > config_.odom_timeout) {
    return refused("odometry stamp " + fmt(odom.stamp) + " is " + fmt(now - odom.stamp) + " s old (limit " +
                   fmt(config_.odom_timeout) + " s)");
  }
  if (odom_ && odom.stamp < odom_->stamp) {
    return refused("odometry stamp " + fmt(odom.stamp) + " is older than the previous " + fmt(odom_->stamp));
  }
  odom_ = odom;
  odom_->frame = config_.map_frame;
  return {};
}

InputResult BridgeCore::addPerson(const PersonInput& person, double now) {
  if (!finite(person.stamp) || !finite(person.x) || !finite(person.y) || (person.theta && !finite(*person.theta))) {
    return refused("person pose is not finite");
  }
  client::HumanSample s{person.stamp, person.x, person.y, config_.person_heading ? person.theta : std::nullopt};
  if (!person.frame.empty() && person.frame != config_.map_frame) {
    if (config_.person_frame.empty() || person.frame != config_.person_frame) {
      return refused("person in frame '" + person.frame + "', expected '" + config_.map_frame + "'" +
                     (config_.person_frame.empty() ? "" : " or '" + config_.person_frame + "'"));
    }
    const auto& tf = config_.person_tf;
    const double c = std::cos(tf.yaw), sn = std::sin(tf.yaw);
    s.x = tf.x + c * person.x - sn * person.y;
    s.y = tf.y + sn * person.x + c * person.y;
    if (s.theta) s.theta = wrap(*s.theta + tf.yaw);
  }
  if (config_.track_id && person.id != *config_.track_id) return {InputStatus::Ignored, "not the followed track"};
  if (locked_ && person.id != *locked_) return {InputStatus::Ignored, "not the followed track"};
  if (now - person.stamp > config_.person_timeout) {
    return refused("person stamp " + fmt(person.stamp) + " is " + fmt(now - person.stamp) + " s old (limit " +
                   fmt(config_.person_timeout) + " s)");
  }
  auto it = tracks_.find(person.id);
  if (it == tracks_.end()) {
    if (tracks_.size() >= config_.max_tracks) {
      // Drop the track seen longest ago (never the locked one: it is the only one kept once locked).
      auto oldest = tracks_.begin();
      for (auto t = tracks_.begin(); t != tracks_.end(); ++t) {
        if (t->second.samples.back().t < oldest->second.samples.back().t) oldest = t;
      }
      tracks_.erase(oldest);
    }
    it = tracks_.emplace(person.id, Track{}).first;
  }
  auto& samples = it->second.samples;
  if (!samples.empty() && person.stamp <= samples.back().t) {
    return refused("person stamp " + fmt(person.stamp) + " is not newer than the previous " + fmt(samples.back().t));
  }
  // fa-server wants history samples at least 1 ms apart (422 otherwise); a tracker's burst of poses closer than
  // that keeps only the newest, instead of a request the service refuses until the burst ages out.
  constexpr double kMinSampleGap = 1e-3;
  if (!samples.empty() && person.stamp - samples.back().t < kMinSampleGap) {
    samples.back() = s;
  } else {
    samples.push_back(s);
  }
  while (samples.front().t < person.stamp - config_.history_window) samples.pop_front();
  return {};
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

void BridgeCore::setState(State next, TickOutput& out) {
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
  // The last prediction, resampled at now + k * dt: linear between its poses, constant velocity past its end.
  const auto& p = last_prediction_;
  const double dt = config_.options.time_step.value_or(0.5);
  const int depth = config_.options.depth.value_or(6);
  std::vector<client::TimedPose> out;
  if (p.size() < 2) return out;
  for (int k = 0; k <= depth; ++k) {
    const double t = now + k * dt;
    std::size_t i = 0;
    while (i + 2 < p.size() && p[i + 1].t < t) ++i;
    const auto& a = p[i];
    const auto& b = p[i + 1];
    const double span = b.t - a.t;
    const double u = span > 0 ? (t - a.t) / span : 0.0;  // > 1 past the end: extrapolates
    const double theta = u <= 1.0 ? wrap(a.theta + u * wrap(b.theta - a.theta)) : b.theta;
    out.push_back({t, a.x + u * (b.x - a.x), a.y + u * (b.y - a.y), theta});
  }
  return out;
}

BridgeCore::Begin BridgeCore::beginTick(double now) {
  Begin b;
  TickOutput& out = b.output;
  pending_ = false;
  forgetOldTracks(now);

  const bool started = state_.mode != Mode::Waiting;
  if (!odom_) {
    setState(started ? State{Mode::Holding, "no odometry"} : State{Mode::Waiting, "no odometry"}, out);
    return b;
  }
  const double odom_age = now - odom_->stamp;
  if (odom_age > config_.odom_timeout) {
    out.detail = "odometry " + fmt(odom_age) + " s old (limit " + fmt(config_.odom_timeout) + " s)";
    setState(started ? State{Mode::Holding, "odometry stale"} : State{Mode::Waiting, "odometry stale"}, out);
    return b;
  }

  if (state_.mode == Mode::Waiting && !config_.track_id) {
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
      setState({Mode::Waiting, "no person in view"}, out);
      return b;
    }
    if (best_d > config_.start_distance) {
      out.detail = "nearest person " + fmt(best_d) + " m away (start within " + fmt(config_.start_distance) + " m)";
      setState({Mode::Waiting, "person too far"}, out);
      return b;
    }
    locked_ = best_id;
  }

  const Track* track = lockedTrackData();
  const double person_age = track ? now - track->samples.back().t : std::numeric_limits<double>::infinity();
  if (state_.mode == Mode::Waiting) {
    // Only with a configured track id: it must be seen and close.
    if (!track || person_age > config_.person_timeout || track->samples.size() < 2) {
      setState({Mode::Waiting, "no person in view"}, out);
      return b;
    }
    const auto& s = track->samples.back();
    const double d = std::hypot(s.x - odom_->pose.x, s.y - odom_->pose.y);
    if (d > config_.start_distance) {
      out.detail = "person " + fmt(d) + " m away (start within " + fmt(config_.start_distance) + " m)";
      setState({Mode::Waiting, "person too far"}, out);
      return b;
    }
  }

  client::PlanRequest req;
  req.robot = odom_->pose;
  req.map_id = config_.map_id;
  req.options = config_.options;
  if (track) req.history.assign(track->samples.begin(), track->samples.end());

  const bool occluded = person_age > config_.occlusion_after;
  const bool have_prediction = last_prediction_.size() >= 2;
  const bool can_ride = occluded && have_prediction && person_age <= config_.occlusion_tolerance;
  if (!can_ride && (!track || track->samples.size() < 2 || person_age > config_.person_timeout ||
                    (occluded && have_prediction))) {
    if (!lost_since_) lost_since_ = now;
    if (now - *lost_since_ >= config_.lock_release && !config_.track_id) {
      locked_.reset();
      lost_since_.reset();
      last_prediction_.clear();
      setState({Mode::Waiting, "no person in view"}, out);
      return b;
    }
    out.detail = std::isfinite(person_age) ? "person unseen for " + fmt(person_age) + " s" : "person never seen";
    setState({Mode::Holding, "person lost"}, out);
    return b;
  }
  lost_since_.reset();
  if (can_ride) {
    req.prediction = shiftedPrediction(now);
    out.detail = "person occluded for " + fmt(person_age) + " s: planning on the last prediction";
  }
  pending_ = true;
  pending_from_history_ = !can_ride;
  pending_since_ = now;
  b.request = std::move(req);
  return b;
}

TickOutput BridgeCore::finishTick(const client::Result<client::PlanAnswer>& answer, double now) {
  TickOutput out;
  if (!pending_) return out;
  pending_ = false;
  if (!answer) {
    out.detail = answer.error().message();
    setState({Mode::Holding, reasonFor(answer.error().kind)}, out);
    return out;
  }
  if (now - pending_since_ > config_.call_deadline) {
    out.detail = "answer came after " + fmt(now - pending_since_) + " s (deadline " + fmt(config_.call_deadline) + " s)";
    setState({Mode::Holding, "service too slow"}, out);
    return out;
  }
  last_answer_ = *answer;
  if (pending_from_history_ && answer->human_prediction.size() >= 2) last_prediction_ = answer->human_prediction;
  if (!answer->ok || !answer->goal) {
    out.detail = answer->reason;
    setState({Mode::Holding, "no goal"}, out);
    return out;
  }
  const client::Pose g = *answer->goal;
  setState({Mode::Following, ""}, out);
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

TickOutput BridgeCore::tick(double now, const PlanFunction& plan, const std::function<double()>& now_after) {
  Begin b = beginTick(now);
  if (!b.request) return b.output;
  TickOutput out = finishTick(plan(*b.request), now_after ? now_after() : now);
  // Merge: a state change in the first half (e.g. waiting -> locked) is reported with the second.
  if (!out.state && b.output.state) out.state = b.output.state;
  if (!out.hold && b.output.hold) out.hold = b.output.hold;
  if (out.detail.empty()) out.detail = b.output.detail;
  return out;
}

}  // namespace followahead::bridge
