#include "followahead/sim/scenario.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <numbers>
#include <set>
#include <sstream>

#include <yaml-cpp/yaml.h>

#include "followahead/io/map_io.hpp"
#include "followahead/occupancy_grid.hpp"
#include "followahead/sim/nav_stack.hpp"

namespace followahead::sim {

namespace fs = std::filesystem;

ScenarioError::ScenarioError(const std::string& file, const std::string& field, const std::string& problem)
    : std::runtime_error(file + ": " + field + ": " + problem), field_(field) {}

// ---------------------------------------------------------------------------------------------------------------
// PersonTrajectory

PersonTrajectory::PersonTrajectory(std::vector<TimedPose> samples) : samples_(std::move(samples)) {
  if (samples_.size() < 2) throw std::invalid_argument("a person trajectory needs at least two samples");
  for (std::size_t i = 0; i < samples_.size(); ++i) {
    const TimedPose& s = samples_[i];
    if (!std::isfinite(s.t) || !std::isfinite(s.x) || !std::isfinite(s.y) || !std::isfinite(s.theta))
      throw std::invalid_argument("a person trajectory sample is not finite");
    if (i > 0 && !(s.t > samples_[i - 1].t))
      throw std::invalid_argument("person trajectory times must strictly increase");
  }
}

double PersonTrajectory::length() const {
  double sum = 0.0;
  for (std::size_t i = 1; i < samples_.size(); ++i)
    sum += std::hypot(samples_[i].x - samples_[i - 1].x, samples_[i].y - samples_[i - 1].y);
  return sum;
}

TimedPose PersonTrajectory::poseAt(double t) const {
  if (samples_.empty()) return TimedPose{t, 0, 0, 0};
  const TimedPose& first = samples_.front();
  if (t <= first.t) {
    // Walked in along the initial velocity (measured over the first 0.5 s).
    std::size_t j = 1;
    while (j + 1 < samples_.size() && samples_[j].t - first.t < 0.5) ++j;
    const double span = samples_[j].t - first.t;
    const double vx = (samples_[j].x - first.x) / span, vy = (samples_[j].y - first.y) / span;
    const double dt = t - first.t;
    return TimedPose{t, first.x + vx * dt, first.y + vy * dt, first.theta};
  }
  if (t >= samples_.back().t) {
    TimedPose p = samples_.back();
    p.t = t;
    return p;
  }
  auto it = std::upper_bound(samples_.begin(), samples_.end(), t,
                             [](double value, const TimedPose& s) { return value < s.t; });
  const TimedPose& b = *it;
  const TimedPose& a = *(it - 1);
  const double f = (t - a.t) / (b.t - a.t);
  return TimedPose{t, a.x + f * (b.x - a.x), a.y + f * (b.y - a.y),
                   wrapAngle(a.theta + f * wrapAngle(b.theta - a.theta))};
}

PersonTrajectory trajectoryFromSegments(const Pose2D& start, const std::vector<PathSegment>& segments,
                                        double sample_dt) {
  if (segments.empty()) throw std::invalid_argument("no segments");
  std::vector<TimedPose> out;
  double t = 0.0, x = start.x, y = start.y, th = wrapAngle(start.theta);
  out.push_back({t, x, y, th});
  for (const PathSegment& s : segments) {
    double seconds = 0.0;
    if (s.kind == PathSegment::Kind::Wait) {
      if (!(s.amount > 0)) throw std::invalid_argument("wait must be > 0 s");
      seconds = s.amount;
    } else {
      if (!(s.speed > 0)) throw std::invalid_argument("speed must be > 0");
      if (s.kind == PathSegment::Kind::Straight) {
        if (!(s.amount > 0)) throw std::invalid_argument("straight must be > 0 m");
        seconds = s.amount / s.speed;
      } else {
        if (!(s.turn_rate > 0)) throw std::invalid_argument("turn_rate must be > 0");
        if (s.amount == 0) throw std::invalid_argument("turn must not be 0");
        seconds = std::abs(s.amount) / s.turn_rate;
      }
    }
    const int n = std::max(1, static_cast<int>(std::ceil(seconds / sample_dt - 1e-9)));
    const double h = seconds / n;
    const double omega = s.kind == PathSegment::Kind::Turn ? std::copysign(s.turn_rate, s.amount) : 0.0;
    const double v = s.kind == PathSegment::Kind::Wait ? 0.0 : s.speed;
    for (int i = 0; i < n; ++i) {
      if (omega != 0.0) {  // exact arc
        const double th2 = th + omega * h;
        x += v / omega * (std::sin(th2) - std::sin(th));
        y -= v / omega * (std::cos(th2) - std::cos(th));
        th = th2;
      } else {
        x += v * h * std::cos(th);
        y += v * h * std::sin(th);
      }
      t += h;
      out.push_back({t, x, y, wrapAngle(th)});
    }
  }
  return PersonTrajectory(std::move(out));
}

PersonTrajectory trajectoryFromPolyline(const std::vector<Pose2D>& waypoints,
                                        const std::vector<double>& speeds, double sample_dt) {
  if (waypoints.size() < 2) throw std::invalid_argument("a polyline needs at least two waypoints");
  if (speeds.size() != 1 && speeds.size() != waypoints.size() - 1)
    throw std::invalid_argument("give one speed, or one per segment (" +
                                std::to_string(waypoints.size() - 1) + ")");
  std::vector<TimedPose> out;
  double t = 0.0;
  for (std::size_t i = 0; i + 1 < waypoints.size(); ++i) {
    const Pose2D& a = waypoints[i];
    const Pose2D& b = waypoints[i + 1];
    const double v = speeds.size() == 1 ? speeds[0] : speeds[i];
    if (!(v > 0)) throw std::invalid_argument("speeds must be > 0");
    const double len = std::hypot(b.x - a.x, b.y - a.y);
    if (!(len > 1e-6)) throw std::invalid_argument("two consecutive waypoints coincide");
    const double th = std::atan2(b.y - a.y, b.x - a.x);
    if (i == 0) out.push_back({0.0, a.x, a.y, th});
    const int n = std::max(1, static_cast<int>(std::ceil(len / v / sample_dt - 1e-9)));
    for (int k = 1; k <= n; ++k) {
      const double f = static_cast<double>(k) / n;
      out.push_back({t + f * len / v, a.x + f * (b.x - a.x), a.y + f * (b.y - a.y), th});
    }
    t += len / v;
  }
  return PersonTrajectory(std::move(out));
}

PersonTrajectory trajectoryFromRoute(const World& world, const std::vector<RouteWaypoint>& route,
                                     double speed, double clearance, double sample_dt) {
  if (route.size() < 2) throw std::invalid_argument("a route needs at least two waypoints");
  if (!(speed > 0)) throw std::invalid_argument("the route's speed must be > 0");
  NavStackConfig cfg;
  cfg.inflation = 0.0;
  cfg.cost_range = 0.8;
  cfg.cost_weight = 4.0;
  cfg.goal_search = 0.6;
  const NavCostmap costmap(world, clearance, cfg);
  // The straightened path keeps a margin more than the walk's clearance, so that rounding a corner on the way
  // (the walker cuts it by up to about a tenth of its lookahead) keeps the clearance.
  constexpr double kTurnRate = 1.5, kLookahead = 0.35, kArrive = 0.08, kShortcutMargin = 0.15;
  std::vector<TimedPose> out;
  double t = 0.0;
  Eigen::Vector2d p(route[0].x, route[0].y);
  double heading = 0.0;
  for (std::size_t leg = 0; leg + 1 < route.size(); ++leg) {
    const Eigen::Vector2d a(route[leg].x, route[leg].y), b(route[leg + 1].x, route[leg + 1].y);
    std::vector<Eigen::Vector2d> raw = costmap.plan(a, b);
    if (raw.size() < 2)
      throw std::invalid_argument("no walkable path (" + std::to_string(clearance) +
                                  " m from obstacles) from waypoint " + std::to_string(leg) + " to " +
                                  std::to_string(leg + 1));
    // Straighten: from each kept point, jump to the farthest later point the straight line reaches clear.
    std::vector<Eigen::Vector2d> line{raw.front()};
    for (std::size_t i = 0; i + 1 < raw.size();) {
      std::size_t j = raw.size() - 1;
      while (j > i + 1 && !world.segmentClear(raw[i], raw[j], clearance + kShortcutMargin)) --j;
      line.push_back(raw[j]);
      i = j;
    }
    if (leg == 0) {
      heading = std::atan2(line[1].y() - line[0].y(), line[1].x() - line[0].x());
      out.push_back({0.0, p.x(), p.y(), heading});
    }
    if (route[leg].wait > 0) {
      for (double w = sample_dt; w <= route[leg].wait + 1e-9; w += sample_dt)
        out.push_back({t += sample_dt, p.x(), p.y(), heading});
    }
    // Walk the polyline: steer at the point kLookahead ahead along it, turning at most kTurnRate.
    std::size_t seg = 0;
    for (int guard = 0; (p - line.back()).norm() > kArrive; ++guard) {
      if (guard > 200000)
        throw std::invalid_argument("the route walker did not arrive (leg " + std::to_string(leg) + ")");
      while (seg + 2 < line.size() && (p - line[seg + 1]).norm() < kLookahead) ++seg;
      Eigen::Vector2d target = line[seg + 1];
      // The lookahead point on the next segment once the current corner is within reach.
      const double to_corner = (line[seg + 1] - p).norm();
      if (to_corner < kLookahead && seg + 2 < line.size()) {
        const Eigen::Vector2d dir = (line[seg + 2] - line[seg + 1]).normalized();
        target =
            line[seg + 1] + dir * std::min(kLookahead - to_corner, (line[seg + 2] - line[seg + 1]).norm());
      }
      const double want = std::atan2(target.y() - p.y(), target.x() - p.x());
      const double err = wrapAngle(want - heading);
      heading = wrapAngle(heading + std::clamp(err, -kTurnRate * sample_dt, kTurnRate * sample_dt));
      const double v = speed * std::max(0.45, std::cos(err));
      const double step = std::min(v * sample_dt, (line.back() - p).norm());
      p += step * Eigen::Vector2d(std::cos(heading), std::sin(heading));
      out.push_back({t += sample_dt, p.x(), p.y(), heading});
    }
  }
  if (route.back().wait > 0) {
    for (double w = sample_dt; w <= route.back().wait + 1e-9; w += sample_dt)
      out.push_back({t += sample_dt, p.x(), p.y(), heading});
  }
  return PersonTrajectory(std::move(out));
}

std::map<int, std::vector<TimedPose>> readTracks(const fs::path& csv) {
  std::ifstream in(csv);
  if (!in) throw std::invalid_argument("cannot read track file " + csv.string());
  std::string line;
  std::getline(in, line);
  if (line.rfind("track_id,t,x,y", 0) != 0)
    throw std::invalid_argument(csv.string() + ": header is not 'track_id,t,x,y'");
  std::map<int, std::vector<TimedPose>> tracks;
  int lineno = 1;
  while (std::getline(in, line)) {
    ++lineno;
    if (line.empty()) continue;
    std::istringstream ss(line);
    std::string a, b, c, d;
    if (!std::getline(ss, a, ',') || !std::getline(ss, b, ',') || !std::getline(ss, c, ',') ||
        !std::getline(ss, d))
      throw std::invalid_argument(csv.string() + ":" + std::to_string(lineno) + ": expected 4 columns");
    try {
      tracks[std::stoi(a)].push_back({std::stod(b), std::stod(c), std::stod(d), 0.0});
    } catch (const std::exception&) {
      throw std::invalid_argument(csv.string() + ":" + std::to_string(lineno) + ": not a number");
    }
  }
  return tracks;
}

std::vector<TrackInfo> listTracks(const fs::path& csv) {
  std::vector<TrackInfo> out;
  for (const auto& [id, s] : readTracks(csv)) {
    TrackInfo info;
    info.id = id;
    info.duration = s.back().t - s.front().t;
    for (std::size_t i = 1; i < s.size(); ++i) {
      const double d = std::hypot(s[i].x - s[i - 1].x, s[i].y - s[i - 1].y);
      info.length += d;
      info.max_speed = std::max(info.max_speed, d / (s[i].t - s[i - 1].t));
    }
    info.mean_speed = info.duration > 0 ? info.length / info.duration : 0.0;
    out.push_back(info);
  }
  return out;
}

std::vector<int> pickTracks(const fs::path& csv, int count, double min_duration, double min_speed,
                            double max_speed, double max_step_speed) {
  std::vector<TrackInfo> ok;
  for (const TrackInfo& t : listTracks(csv))
    if (t.duration >= min_duration && t.mean_speed >= min_speed && t.mean_speed <= max_speed &&
        t.max_speed <= max_step_speed)
      ok.push_back(t);
  std::sort(ok.begin(), ok.end(), [](const TrackInfo& a, const TrackInfo& b) {
    return a.duration != b.duration ? a.duration > b.duration : a.id < b.id;
  });
  std::vector<int> ids;
  for (std::size_t i = 0; i < ok.size() && static_cast<int>(i) < count; ++i) ids.push_back(ok[i].id);
  return ids;
}

namespace {

// A track cut to its window, and the rigid motion and clock shift that put its start at `place`.
struct PlacedTrack {
  std::vector<TimedPose> samples;  // in the file's frame and clock
  double rot = 0.0, ts = 0.0, xs = 0.0, ys = 0.0;
  Pose2D place;
  double window_end = 0.0;  // file clock; +inf without `to`
  TimedPose moved(const TimedPose& p) const {
    const double c = std::cos(rot), sn = std::sin(rot), dx = p.x - xs, dy = p.y - ys;
    return TimedPose{p.t - ts, place.x + c * dx - sn * dy, place.y + sn * dx + c * dy, 0.0};
  }
};

PlacedTrack placeTrack(const std::map<int, std::vector<TimedPose>>& tracks, const fs::path& csv, int track_id,
                       double from, double to, const Pose2D& place) {
  auto it = tracks.find(track_id);
  if (it == tracks.end())
    throw std::invalid_argument("track id " + std::to_string(track_id) + " not in " + csv.string());
  const double t0 = it->second.front().t;
  PlacedTrack out;
  std::vector<TimedPose>& s = out.samples;
  for (const TimedPose& p : it->second)
    if (p.t - t0 >= from - 1e-9 && (to < 0 || p.t - t0 <= to + 1e-9)) s.push_back(p);
  if (s.size() < 5)
    throw std::invalid_argument("track " + std::to_string(track_id) + " has < 5 samples in [from, to]");
  // Initial direction: displacement over the first 1.2 s (3 samples at 2.5 Hz), robust to annotation jitter.
  std::size_t j = 1;
  while (j + 1 < s.size() && s[j].t - s[0].t < 1.2) ++j;
  const double dir = std::atan2(s[j].y - s[0].y, s[j].x - s[0].x);
  out.rot = place.theta - dir;
  out.ts = s[0].t;
  out.xs = s[0].x;
  out.ys = s[0].y;
  out.place = place;
  out.window_end = s.back().t;
  return out;
}

}  // namespace

bool CrowdWalker::at(double t, double& x, double& y) const {
  if (samples.size() < 2 || t < samples.front().t || t > samples.back().t) return false;
  auto b = std::upper_bound(samples.begin(), samples.end(), t,
                            [](double v, const TimedPose& p) { return v < p.t; });
  if (b == samples.end()) b = samples.end() - 1;
  const auto a = b == samples.begin() ? b : b - 1;
  const double span = b->t - a->t, f = span > 0 ? std::clamp((t - a->t) / span, 0.0, 1.0) : 0.0;
  x = a->x + f * (b->x - a->x);
  y = a->y + f * (b->y - a->y);
  return true;
}

std::vector<CrowdWalker> crowdFromTrack(const fs::path& csv, int track_id, double from, double to,
                                        const Pose2D& place) {
  const auto tracks = readTracks(csv);
  const PlacedTrack placed = placeTrack(tracks, csv, track_id, from, to, place);
  std::vector<CrowdWalker> out;
  for (const auto& [id, samples] : tracks) {
    if (id == track_id) continue;
    CrowdWalker w;
    w.id = id;
    for (const TimedPose& p : samples)
      if (p.t >= placed.ts - 1e-9 && p.t <= placed.window_end + 1e-9) w.samples.push_back(placed.moved(p));
    if (w.samples.size() >= 2) out.push_back(std::move(w));
  }
  return out;
}

PersonTrajectory trajectoryFromTrack(const fs::path& csv, int track_id, double from, double to,
                                     const Pose2D& place) {
  const PlacedTrack placed = placeTrack(readTracks(csv), csv, track_id, from, to, place);
  std::vector<TimedPose> s;
  for (const TimedPose& p : placed.samples) s.push_back(placed.moved(p));
  // Heading from the central-difference velocity; kept while the person stands (< 0.05 m/s).
  double heading = place.theta;
  for (std::size_t i = 0; i < s.size(); ++i) {
    const std::size_t a = i == 0 ? 0 : i - 1, b = std::min(i + 1, s.size() - 1);
    const double dx = s[b].x - s[a].x, dy = s[b].y - s[a].y, dt = s[b].t - s[a].t;
    if (dt > 0 && std::hypot(dx, dy) / dt > 0.05) heading = std::atan2(dy, dx);
    s[i].theta = heading;
  }
  return PersonTrajectory(std::move(s));
}

fs::path defaultDataDir() { return fs::path(FA_DATA_DIR); }

// ---------------------------------------------------------------------------------------------------------------
// Parsing

namespace {

/// Reads fields of one YAML map, remembers which were used, and reports bad or unknown ones with their path.
class Fields {
 public:
  Fields(const YAML::Node& node, std::string path, const std::string& file)
      : node_(node), path_(std::move(path)), file_(file) {
    if (!node_.IsMap()) fail("", "must be a mapping (key: value)");
  }

  [[noreturn]] void fail(const std::string& key, const std::string& problem) const {
    throw ScenarioError(file_, join(key), problem);
  }
  std::string join(const std::string& key) const {
    if (key.empty()) return path_.empty() ? "(top level)" : path_;
    return path_.empty() ? key : path_ + "." + key;
  }
  bool has(const std::string& key) {
    used_.insert(key);
    return static_cast<bool>(node_[key]);
  }
  YAML::Node get(const std::string& key) {
    used_.insert(key);
    return node_[key];
  }
  double number(const std::string& key, std::optional<double> fallback = std::nullopt) {
    YAML::Node n = get(key);
    if (!n) {
      if (fallback) return *fallback;
      fail(key, "is required");
    }
    if (!n.IsScalar()) fail(key, "must be a number");
    double v = 0;
    try {
      v = n.as<double>();
    } catch (const YAML::Exception&) {
      fail(key, "must be a number, not '" + n.Scalar() + "'");
    }
    if (!std::isfinite(v)) fail(key, "must be finite");
    return v;
  }
  double positive(const std::string& key, std::optional<double> fallback = std::nullopt) {
    const double v = number(key, fallback);
    if (!(v > 0)) fail(key, "must be > 0 (got " + fmt(v) + ")");
    return v;
  }
  double nonNegative(const std::string& key, std::optional<double> fallback = std::nullopt) {
    const double v = number(key, fallback);
    if (v < 0) fail(key, "must be >= 0 (got " + fmt(v) + ")");
    return v;
  }
  std::string text(const std::string& key, std::optional<std::string> fallback = std::nullopt) {
    YAML::Node n = get(key);
    if (!n) {
      if (fallback) return *fallback;
      fail(key, "is required");
    }
    if (!n.IsScalar()) fail(key, "must be a string");
    return n.Scalar();
  }
  bool flag(const std::string& key, bool fallback) {
    YAML::Node n = get(key);
    if (!n) return fallback;
    try {
      return n.as<bool>();
    } catch (const YAML::Exception&) {
      fail(key, "must be true or false");
    }
  }
  /// An angle given as `key` (radians) or `key_deg` (degrees), not both.
  double angle(const std::string& key, std::optional<double> fallback = std::nullopt) {
    const bool rad = has(key), deg = has(key + "_deg");
    if (rad && deg) fail(key, "give " + key + " (radians) or " + key + "_deg (degrees), not both");
    if (deg) return degToRad(number(key + "_deg"));
    if (rad) return number(key);
    if (fallback) return *fallback;
    fail(key, "is required (" + key + " in radians or " + key + "_deg in degrees)");
  }
  void finish() const {
    for (const auto& kv : node_) {
      const std::string key = kv.first.Scalar();
      if (!used_.count(key))
        fail(key, "unknown field (check the spelling; see examples/scenarios/README.md)");
    }
  }
  const std::string& path() const { return path_; }
  const std::string& file() const { return file_; }
  static std::string fmt(double v) {
    std::ostringstream s;
    s << v;
    return s.str();
  }

 private:
  YAML::Node node_;
  std::string path_;
  std::string file_;
  std::set<std::string> used_;
};

Pose2D readPose(Fields& f) {
  Pose2D p;
  p.x = f.number("x");
  p.y = f.number("y");
  p.theta = wrapAngle(f.angle("theta", 0.0));
  f.finish();
  return p;
}

fs::path resolvePath(const std::string& text, const fs::path& base, const fs::path& data_dir) {
  if (text.rfind("@data/", 0) == 0) return data_dir / text.substr(6);
  fs::path p(text);
  return p.is_absolute() ? p : base / p;
}

}  // namespace

Scenario parseScenario(const std::string& text, const fs::path& file, const fs::path& data_dir) {
  const std::string fname = file.string();
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::ParserException& e) {
    throw ScenarioError(fname, "line " + std::to_string(e.mark.line + 1),
                        std::string("not valid YAML/JSON: ") + e.msg);
  }
  if (!root || root.IsNull()) throw ScenarioError(fname, "(top level)", "the file is empty");
  Fields top(root, "", fname);
  const fs::path base = file.has_parent_path() ? file.parent_path() : fs::path(".");

  Scenario sc;
  sc.source = file;
  sc.name = top.text("name", file.stem().string());
  sc.description = top.text("description", "");
  sc.dt = top.positive("dt", 0.5);
  sc.expansions = static_cast<int>(top.positive("expansions", 300));

  // map
  if (top.has("map")) {
    const std::string m = top.text("map");
    if (m != "free") {
      sc.map.file = fs::absolute(resolvePath(m, base, data_dir)).lexically_normal();
      if (!fs::is_regular_file(sc.map.file))
        top.fail("map", "map file '" + sc.map.file.string() + "' not found (a map_server YAML, or 'free')");
      sc.map.id = sc.map.file.stem().string();
    }
  }
  if (top.has("map_id")) sc.map.id = top.text("map_id");

  // person
  if (!top.has("person")) top.fail("person", "is required");
  Fields person(top.get("person"), "person", fname);
  sc.person_radius = person.positive("radius", 0.25);
  if (!person.has("path")) person.fail("path", "is required");
  YAML::Node path = person.get("path");
  if (path.IsSequence()) {
    if (path.size() == 0)
      person.fail("path", "is empty: list at least one segment ({straight: m}, {turn_deg: deg}, {wait: s})");
    Pose2D start;
    if (!person.has("start")) person.fail("start", "is required with a segment path");
    {
      Fields st(person.get("start"), "person.start", fname);
      start = readPose(st);
    }
    const double speed = person.positive("speed", 0.6);
    const double turn_rate = person.positive("turn_rate", 0.3);
    std::vector<PathSegment> segs;
    for (std::size_t i = 0; i < path.size(); ++i) {
      Fields s(path[i], "person.path[" + std::to_string(i) + "]", fname);
      PathSegment seg;
      seg.speed = s.positive("speed", speed);
      seg.turn_rate = s.positive("turn_rate", turn_rate);
      const int kinds = s.has("straight") + (s.has("turn") || s.has("turn_deg")) + s.has("wait");
      if (kinds != 1) s.fail("", "each segment has exactly one of straight (m), turn / turn_deg, wait (s)");
      if (s.has("straight")) {
        seg.kind = PathSegment::Kind::Straight;
        seg.amount = s.positive("straight");
      } else if (s.has("wait")) {
        seg.kind = PathSegment::Kind::Wait;
        seg.amount = s.positive("wait");
      } else {
        seg.kind = PathSegment::Kind::Turn;
        seg.amount = s.angle("turn");
        if (seg.amount == 0) s.fail(s.has("turn") ? "turn" : "turn_deg", "must not be 0");
      }
      s.finish();
      segs.push_back(seg);
    }
    sc.person = trajectoryFromSegments(start, segs);
  } else if (path.IsMap()) {
    Fields p(path, "person.path", fname);
    if (p.has("waypoints")) {
      YAML::Node wp = p.get("waypoints");
      if (!wp.IsSequence() || wp.size() < 2) p.fail("waypoints", "needs at least two [x, y] points");
      std::vector<Pose2D> pts;
      for (std::size_t i = 0; i < wp.size(); ++i) {
        const std::string field = "waypoints[" + std::to_string(i) + "]";
        if (!wp[i].IsSequence() || wp[i].size() != 2) p.fail(field, "must be [x, y]");
        try {
          pts.push_back({wp[i][0].as<double>(), wp[i][1].as<double>(), 0.0});
        } catch (const YAML::Exception&) {
          p.fail(field, "must be two numbers");
        }
        if (i > 0 && std::hypot(pts[i].x - pts[i - 1].x, pts[i].y - pts[i - 1].y) < 1e-6)
          p.fail(field, "coincides with the previous waypoint");
      }
      std::vector<double> speeds;
      if (p.has("speeds")) {
        YAML::Node sp = p.get("speeds");
        if (!sp.IsSequence() || (sp.size() != 1 && sp.size() != pts.size() - 1))
          p.fail("speeds", "must list one speed or one per segment (" + std::to_string(pts.size() - 1) + ")");
        for (std::size_t i = 0; i < sp.size(); ++i) {
          double v = 0;
          try {
            v = sp[i].as<double>();
          } catch (const YAML::Exception&) {
            p.fail("speeds[" + std::to_string(i) + "]", "must be a number");
          }
          if (!(v > 0))
            p.fail("speeds[" + std::to_string(i) + "]", "must be > 0 (got " + Fields::fmt(v) + ")");
          speeds.push_back(v);
        }
      } else {
        speeds.push_back(person.positive("speed", 0.6));
      }
      p.finish();
      sc.person = trajectoryFromPolyline(pts, speeds);
    } else if (p.has("route")) {
      YAML::Node rt = p.get("route");
      if (!rt.IsSequence() || rt.size() < 2)
        p.fail("route", "needs at least two [x, y] (or [x, y, wait_s]) points");
      std::vector<RouteWaypoint> via;
      for (std::size_t i = 0; i < rt.size(); ++i) {
        const std::string field = "route[" + std::to_string(i) + "]";
        if (!rt[i].IsSequence() || (rt[i].size() != 2 && rt[i].size() != 3))
          p.fail(field, "must be [x, y] or [x, y, wait_s]");
        RouteWaypoint w;
        try {
          w.x = rt[i][0].as<double>();
          w.y = rt[i][1].as<double>();
          if (rt[i].size() == 3) w.wait = rt[i][2].as<double>();
        } catch (const YAML::Exception&) {
          p.fail(field, "must be numbers");
        }
        if (!(w.wait >= 0)) p.fail(field, "wait must be >= 0");
        via.push_back(w);
      }
      const double speed = p.positive("speed", 0.5);
      const double clearance = p.positive("clearance", 0.4);
      p.finish();
      if (sc.map.file.empty()) p.fail("route", "needs a map (route planning walks the map's free space)");
      try {
        const OccupancyGrid grid = io::loadMapServerMap(sc.map.file);
        sc.person = trajectoryFromRoute(grid, via, speed, clearance);
      } catch (const std::invalid_argument& e) {
        p.fail("route", e.what());
      } catch (const std::exception& e) {
        top.fail("map", std::string("cannot load: ") + e.what());
      }
    } else if (p.has("track")) {
      const fs::path csv = resolvePath(p.text("track"), base, data_dir);
      if (!fs::is_regular_file(csv)) p.fail("track", "track file '" + csv.string() + "' not found");
      const int id = static_cast<int>(p.number("id"));
      const double from = p.nonNegative("from", 0.0);
      const double to = p.number("to", -1.0);
      if (to >= 0 && to <= from + 2.0) p.fail("to", "must be at least 2 s after from");
      if (!p.has("place")) p.fail("place", "is required: where the track's start is put ({x, y, theta_deg})");
      Fields pl(p.get("place"), "person.path.place", fname);
      const Pose2D place = readPose(pl);
      const bool crowd = p.flag("crowd", false);
      p.finish();
      try {
        sc.person = trajectoryFromTrack(csv, id, from, to, place);
        if (crowd) sc.crowd = crowdFromTrack(csv, id, from, to, place);
      } catch (const std::invalid_argument& e) {
        p.fail("id", e.what());
      }
    } else {
      p.fail("", "must be a list of segments, or a mapping with waypoints, route or track");
    }
  } else {
    person.fail("path", "must be a list of segments, or a mapping with waypoints or track");
  }
  // start / speed / turn_rate belong to segment paths (speed also to waypoints): elsewhere they are unknown.
  person.finish();

  // robot
  if (!top.has("robot")) top.fail("robot", "is required");
  Fields robot(top.get("robot"), "robot", fname);
  sc.robot.radius = robot.positive("radius", 0.3);
  sc.robot.plan_margin = robot.nonNegative("plan_margin", 0.1);
  if (robot.has("drive")) {
    const std::string d = robot.text("drive");
    if (d == "nav_stack")
      sc.robot.drive = DriveMode::NavStack;
    else if (d == "direct")
      sc.robot.drive = DriveMode::Direct;
    else if (d == "path")
      sc.robot.drive = DriveMode::Path;
    else
      robot.fail("drive", "must be nav_stack, direct or path (got '" + d + "')");
  }
  const bool abs = robot.has("start"), rel = robot.has("start_relative");
  if (abs == rel)
    robot.fail("start",
               "give exactly one of start {x, y, theta_deg} or start_relative {ahead, left, theta_deg}");
  if (abs) {
    Fields st(robot.get("start"), "robot.start", fname);
    sc.robot.start = readPose(st);
  } else {
    Fields st(robot.get("start_relative"), "robot.start_relative", fname);
    const double ahead = st.number("ahead"), left = st.number("left", 0.0), th = st.angle("theta", 0.0);
    st.finish();
    const TimedPose p0 = sc.person.poseAt(0.0);
    const double c = std::cos(p0.theta), s = std::sin(p0.theta);
    sc.robot.start =
        Pose2D{p0.x + c * ahead - s * left, p0.y + s * ahead + c * left, wrapAngle(p0.theta + th)};
  }
  robot.finish();

  if (top.has("observation")) {
    const YAML::Node node = top.get("observation");
    if (node.IsScalar()) {
      if (node.Scalar() != "ideal")
        top.fail("observation", "must be 'ideal' or a mapping of tracker settings");
      sc.observation = ObservationSpec::ideal();
    } else {
      Fields ob(node, "observation", fname);
      const ObservationSpec d;
      sc.observation.window = ob.positive("window", d.window);
      sc.observation.rate = ob.positive("rate", d.rate);
      sc.observation.noise_std = ob.nonNegative("noise_std", d.noise_std);
      sc.observation.drop_rate = ob.nonNegative("drop_rate", d.drop_rate);
      if (sc.observation.drop_rate >= 1.0) ob.fail("drop_rate", "must be below 1");
      sc.observation.range = ob.positive("range", d.range);
      sc.observation.needs_sight = ob.flag("needs_sight", d.needs_sight);
      sc.observation.heading = ob.flag("heading", d.heading);
      sc.observation.heading_noise_std = ob.nonNegative("heading_noise_std", d.heading_noise_std);
      ob.finish();
    }
  }
  sc.duration = top.positive("duration", sc.person.duration() + 2.0);
  if (top.has("figure")) {
    Fields fig(top.get("figure"), "figure", fname);
    if (fig.has("arrows_at")) {
      YAML::Node a = fig.get("arrows_at");
      if (!a.IsSequence()) fig.fail("arrows_at", "must be a list of times in seconds");
      for (std::size_t i = 0; i < a.size(); ++i) {
        double v = 0;
        try {
          v = a[i].as<double>();
        } catch (const YAML::Exception&) {
          fig.fail("arrows_at[" + std::to_string(i) + "]", "must be a number");
        }
        if (v < 0 || v > sc.duration)
          fig.fail("arrows_at[" + std::to_string(i) + "]", "must lie in [0, duration]");
        sc.arrows_at.push_back(v);
      }
    }
    fig.finish();
  }
  top.finish();
  return sc;
}

Scenario loadScenario(const fs::path& file, const fs::path& data_dir) {
  std::ifstream in(file);
  if (!in) throw ScenarioError(file.string(), "(file)", "cannot be read");
  std::stringstream ss;
  ss << in.rdbuf();
  return parseScenario(ss.str(), file, data_dir);
}

void checkAgainstWorld(const Scenario& sc, const World& world) {
  const std::string fname = sc.source.string();
  const double c0 = world.clearance(sc.robot.start.x, sc.robot.start.y);
  if (c0 < sc.robot.radius)
    throw ScenarioError(fname, "robot.start",
                        "(" + Fields::fmt(sc.robot.start.x) + ", " + Fields::fmt(sc.robot.start.y) + ") is " +
                            Fields::fmt(c0) + " m from an obstacle, closer than the robot radius " +
                            Fields::fmt(sc.robot.radius) + " m");
  for (double t = 0.0; t <= sc.person.duration() + 1e-9; t += 0.1) {
    const TimedPose p = sc.person.poseAt(t);
    const double c = world.clearance(p.x, p.y);
    if (c < sc.person_radius)
      throw ScenarioError(
          fname, "person.path",
          "at t = " + Fields::fmt(std::round(t * 10) / 10) + " s the person is at (" +
              Fields::fmt(std::round(p.x * 100) / 100) + ", " + Fields::fmt(std::round(p.y * 100) / 100) +
              "), " + Fields::fmt(std::round(c * 100) / 100) +
              " m from an obstacle (needs person.radius = " + Fields::fmt(sc.person_radius) + ")");
  }
}

std::shared_ptr<const World> loadWorld(const Scenario& sc) {
  if (sc.map.file.empty()) return std::make_shared<FreeSpace>();
  try {
    return std::make_shared<OccupancyGrid>(io::loadMapServerMap(sc.map.file));
  } catch (const std::exception& e) {
    throw ScenarioError(sc.source.string(), "map", std::string("cannot load: ") + e.what());
  }
}

}  // namespace followahead::sim
