#include "followahead/sim/tracker.hpp"

#include <cmath>
#include <limits>

#include "followahead/sim/simulator.hpp"

namespace followahead::sim {

Tracker::Tracker(const ObservationSpec& spec, std::uint64_t seed)
    : spec_(spec), rng_(seed * 0x9E3779B97F4A7C15ull + 17) {}

void Tracker::observe(double t, const Pose2D& robot, const PersonTrajectory& person, const World& world) {
  const double u = uniform_(rng_), nx = normal_(rng_), ny = normal_(rng_), nt = normal_(rng_);
  const TimedPose p = person.poseAt(t);
  if (u < spec_.drop_rate) return;
  if (std::hypot(p.x - robot.x, p.y - robot.y) > spec_.range) return;
  if (spec_.needs_sight && !world.lineOfSight(robot, Pose2D{p.x, p.y, p.theta}, SightConfig{})) return;
  HumanSample h;
  h.t = t;
  h.x = p.x + spec_.noise_std * nx;
  h.y = p.y + spec_.noise_std * ny;
  if (spec_.heading) h.theta = wrapAngle(p.theta + spec_.heading_noise_std * nt);
  reports_.push_back(h);
  while (!reports_.empty() && reports_.front().t < t - spec_.window - 1e-9) reports_.pop_front();
}

void Tracker::history(double now, std::vector<HumanSample>& out) const {
  out.clear();
  for (const HumanSample& h : reports_)
    if (h.t >= now - spec_.window - 1e-9 && h.t <= now + 1e-9) out.push_back(h);
}

double Tracker::lastSeen() const {
  return reports_.empty() ? -std::numeric_limits<double>::infinity() : reports_.back().t;
}

Pose2D AheadBaseline::goal(const std::vector<HumanSample>& history) {
  const HumanSample& last = history.back();
  const HumanSample* before = &history.front();
  for (const HumanSample& h : history)
    if (h.t <= last.t - 1.0 + 1e-9) before = &h;
  const double dx = last.x - before->x, dy = last.y - before->y;
  if (std::hypot(dx, dy) >= 0.15) heading_ = std::atan2(dy, dx);
  return {last.x + kAheadDistance * std::cos(heading_), last.y + kAheadDistance * std::sin(heading_),
          heading_};
}

}  // namespace followahead::sim
