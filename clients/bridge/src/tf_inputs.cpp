#include "followahead/bridge/tf_inputs.hpp"

#include <cmath>
#include <optional>

namespace followahead::bridge {

TfInputs::TfInputs(BridgeCore& core, const TfBuffer& tf, std::string base_frame, double transform_wait,
                   std::function<void(const std::string&)> log)
    : TfInputs(
          core,
          [&tf](const std::string& target, const std::string& source, std::optional<std::int64_t> time_ns) {
            return tf.lookup(target, source, time_ns);
          },
          std::move(base_frame), transform_wait, std::move(log)) {}

TfInputs::TfInputs(BridgeCore& core, TransformLookup lookup, std::string base_frame, double transform_wait,
                   std::function<void(const std::string&)> log)
    : core_(core),
      lookup_(std::move(lookup)),
      map_frame_(core.config().map_frame),
      base_frame_(std::move(base_frame)),
      transform_wait_(transform_wait),
      log_(std::move(log)),
      waiting_(64) {}

std::string TfInputs::transformName(const std::string& from) const {
  return "transform " + from + " -> " + map_frame_;
}

void TfInputs::lookUpRobotPose(double now) {
  const TfLookup t = lookup_(map_frame_, base_frame_, std::nullopt);
  if (!t) {
    core_.refuseRobotPose("no transform " + map_frame_ + " -> " + base_frame_, t.message, now);
    log_("no robot pose: " + t.message);
    return;
  }
  const double stamp = t.stamp_ns == 0 ? now : static_cast<double>(t.stamp_ns) * 1e-9;
  const auto r = core_.addOdom(
      {stamp, {t.transform.translation.x(), t.transform.translation.y(), t.transform.yaw()}, map_frame_},
      now);
  if (r.status == InputStatus::Refused) log_("robot pose refused: " + r.why);
}

WaitQueue<PersonMessage>::Try TfInputs::feed(const PersonMessage& msg, double now, std::string& reason,
                                             std::string& detail) {
  using Try = WaitQueue<PersonMessage>::Try;
  auto refuse = [&](const std::string& why_reason, const std::string& why) {
    core_.refusePerson(why_reason, why, now);
    log_("person pose refused: " + why);
    return Try::Done;
  };
  if (!msg.stamp_valid) return refuse("person pose stamp invalid", "header.stamp.nanosec >= 1e9");
  if (msg.stamp_ns == 0)
    return refuse("person pose without a stamp", "a zero stamp (stamps must be explicit)");
  if (msg.frame.empty()) return refuse("person pose without a frame_id", "an empty frame_id");
  if (msg.poses.empty() && !msg.array) return Try::Done;
  RigidTransform to_map;
  if (msg.frame != map_frame_) {
    const TfLookup t = lookup_(map_frame_, msg.frame, msg.stamp_ns);
    switch (t.error) {
      case TfError::None:
        to_map = t.transform;
        break;
      case TfError::ExtrapolationFuture:
        // tf has not caught up with the pose's stamp yet: wait a little.
        reason = transformName(msg.frame) + " stale";
        detail = t.message;
        return Try::Wait;
      case TfError::ExtrapolationPast:
        return refuse("person pose stale", "older than tf's history: " + t.message);
      default:
        return refuse("no " + transformName(msg.frame), t.message);
    }
  }
  const double stamp = static_cast<double>(msg.stamp_ns) * 1e-9;
  auto toMap = [&](const RawPose& p, double& x, double& y, std::optional<double>& theta) {
    const Eigen::Vector3d m = to_map.apply({p.x, p.y, p.z});
    x = m.x();
    y = m.y();
    const bool heading = p.qx != 0.0 || p.qy != 0.0 || p.qz != 0.0 || p.qw != 0.0;
    if (!heading) return;
    Eigen::Quaterniond q(p.qw, p.qx, p.qy, p.qz);
    const double n = q.norm();
    if (!(n > 0.0) || !std::isfinite(n)) {
      theta = std::nan("");  // the core refuses it as not finite
      return;
    }
    RigidTransform in;
    in.rotation = q.normalized();
    theta = (to_map * in).yaw();
  };
  if (!msg.array) {
    PersonInput in;
    in.stamp = stamp;
    toMap(msg.poses.front(), in.x, in.y, in.theta);
    const auto r = core_.addPerson(in, now);
    if (r.status == InputStatus::Refused) log_("person pose refused: " + r.why);
    return Try::Done;
  }
  PeopleInput in;
  in.stamp = stamp;
  for (const auto& p : msg.poses) {
    PersonDetection d;
    toMap(p, d.x, d.y, d.theta);
    in.people.push_back(d);
  }
  const auto r = core_.addPeople(in, now);
  if (r.result.status == InputStatus::Refused) log_("people refused: " + r.result.why);
  return Try::Done;
}

void TfInputs::addPerson(PersonMessage msg, double now) {
  std::string reason, detail;
  if (feed(msg, now, reason, detail) == WaitQueue<PersonMessage>::Try::Wait) {
    waiting_.push(
        std::move(msg), now + transform_wait_, reason, detail,
        [&](PersonMessage&, const std::string& r, const std::string& d) { core_.refusePerson(r, d, now); });
  }
}

void TfInputs::retryWaiting(double now) {
  if (waiting_.size() == 0) return;
  waiting_.retry(
      now,
      [&](PersonMessage& m, std::string& reason, std::string& detail) {
        return feed(m, now, reason, detail);
      },
      [&](PersonMessage&, const std::string& reason, const std::string& detail) {
        core_.refusePerson(reason, detail, now);
        log_("person pose refused: " + reason + " (" + detail + ")");
      });
}

InputResult TfInputs::selectTargetNear(const std::string& frame, double x, double y, double z, double now) {
  Eigen::Vector3d p(x, y, z);
  if (!frame.empty() && frame != map_frame_) {
    const TfLookup t = lookup_(map_frame_, frame, std::nullopt);
    if (!t) return {InputStatus::Refused, "no " + transformName(frame) + ": " + t.message, ""};
    p = t.transform.apply(p);
  }
  return core_.selectTargetNear(p.x(), p.y(), now);
}

}  // namespace followahead::bridge
