#include "followahead/api/codec.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>

namespace followahead::api {

using nlohmann::json;
using ojson = nlohmann::ordered_json;

std::string pointerToken(std::string_view key) {
  std::string out;
  out.reserve(key.size());
  for (char c : key) {
    if (c == '~') {
      out += "~0";
    } else if (c == '/') {
      out += "~1";
    } else {
      out += c;
    }
  }
  return out;
}

bool validMapId(std::string_view id) {
  if (id.empty() || id.size() > 64) return false;
  auto alnum = [](char c) {
    return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9');
  };
  if (!alnum(id[0])) return false;
  for (char c : id)
    if (!alnum(c) && c != '.' && c != '_' && c != '-') return false;
  return true;
}

const char* toString(NodeStatus status) {
  switch (status) {
    case NodeStatus::Ok:
      return "ok";
    case NodeStatus::Collision:
      return "collision";
    case NodeStatus::Occluded:
      return "occluded";
  }
  return "ok";
}

namespace {

// A reader of one document: each accessor takes the member's key, records a field error with its pointer when
// the member is missing or of the wrong type, and returns a default. Nothing throws.
class Reader {
 public:
  std::vector<FieldError> errors;

  void fail(const std::string& pointer, std::string detail) {
    errors.push_back({pointer, std::move(detail)});
  }

  static std::string at(const std::string& pointer, std::string_view key) {
    return pointer + "/" + pointerToken(key);
  }
  static std::string at(const std::string& pointer, std::size_t index) {
    return pointer + "/" + std::to_string(index);
  }

  const json* member(const json& object, const char* key, const std::string& pointer, bool required) {
    if (!object.is_object()) {
      fail(pointer, "must be an object");
      return nullptr;
    }
    auto it = object.find(key);
    if (it == object.end() || (it->is_null() && !required)) {
      if (required) fail(at(pointer, key), "is required");
      return nullptr;
    }
    return &*it;
  }

  double number(const json& object, const char* key, const std::string& pointer) {
    const json* v = member(object, key, pointer, true);
    return v ? numberValue(*v, at(pointer, key)) : 0.0;
  }
  std::optional<double> optNumber(const json& object, const char* key, const std::string& pointer) {
    const json* v = member(object, key, pointer, false);
    if (!v) return std::nullopt;
    return numberValue(*v, at(pointer, key));
  }
  double numberValue(const json& v, const std::string& pointer) {
    if (!v.is_number()) {
      fail(pointer, "must be a number");
      return 0.0;
    }
    return v.get<double>();
  }

  // An integer, clamped to int's range (a caller's limit then reports a too large value).
  std::optional<int> optInt(const json& object, const char* key, const std::string& pointer) {
    const json* v = member(object, key, pointer, false);
    if (!v) return std::nullopt;
    return intValue(*v, at(pointer, key));
  }
  int integer(const json& object, const char* key, const std::string& pointer) {
    const json* v = member(object, key, pointer, true);
    return v ? intValue(*v, at(pointer, key)) : 0;
  }
  int intValue(const json& v, const std::string& pointer) {
    if (!v.is_number() || std::trunc(v.get<double>()) != v.get<double>()) {
      fail(pointer, "must be an integer");
      return 0;
    }
    const double d = v.get<double>();
    if (d > std::numeric_limits<int>::max()) return std::numeric_limits<int>::max();
    if (d < std::numeric_limits<int>::min()) return std::numeric_limits<int>::min();
    return static_cast<int>(d);
  }
  std::int64_t int64(const json& object, const char* key, const std::string& pointer) {
    const json* v = member(object, key, pointer, true);
    if (!v) return 0;
    if (v->is_number_integer()) return v->get<std::int64_t>();
    if (v->is_number_float() && std::trunc(v->get<double>()) == v->get<double>() &&
        std::fabs(v->get<double>()) < 9e18)
      return static_cast<std::int64_t>(v->get<double>());
    fail(at(pointer, key), "must be an integer");
    return 0;
  }
  std::optional<std::int64_t> optInt64(const json& object, const char* key, const std::string& pointer) {
    if (!member(object, key, pointer, false)) return std::nullopt;
    return int64(object, key, pointer);
  }
  std::optional<std::uint64_t> optUint64(const json& object, const char* key, const std::string& pointer) {
    const json* v = member(object, key, pointer, false);
    if (!v) return std::nullopt;
    if (v->is_number_unsigned()) return v->get<std::uint64_t>();
    if (v->is_number_integer() && v->get<std::int64_t>() >= 0)
      return static_cast<std::uint64_t>(v->get<std::int64_t>());
    fail(at(pointer, key), "must be an unsigned 64-bit integer");
    return std::nullopt;
  }

  std::string string(const json& object, const char* key, const std::string& pointer) {
    const json* v = member(object, key, pointer, true);
    if (!v) return {};
    if (!v->is_string()) {
      fail(at(pointer, key), "must be a string");
      return {};
    }
    return v->get<std::string>();
  }
  std::optional<std::string> optString(const json& object, const char* key, const std::string& pointer) {
    if (!member(object, key, pointer, false)) return std::nullopt;
    return string(object, key, pointer);
  }
  bool boolean(const json& object, const char* key, const std::string& pointer, bool fallback) {
    const json* v = member(object, key, pointer, false);
    if (!v) return fallback;
    if (!v->is_boolean()) {
      fail(at(pointer, key), "must be true or false");
      return fallback;
    }
    return v->get<bool>();
  }

  std::optional<bool> optBool(const json& object, const char* key, const std::string& pointer) {
    if (!member(object, key, pointer, false)) return std::nullopt;
    return boolean(object, key, pointer, false);
  }

  const json* array(const json& object, const char* key, const std::string& pointer, bool required) {
    const json* v = member(object, key, pointer, required);
    if (v && !v->is_array()) {
      fail(at(pointer, key), "must be an array");
      return nullptr;
    }
    return v;
  }
  const json* object(const json& parent, const char* key, const std::string& pointer, bool required) {
    const json* v = member(parent, key, pointer, required);
    if (v && !v->is_object()) {
      fail(at(pointer, key), "must be an object");
      return nullptr;
    }
    return v;
  }

  Pose pose(const json& j, const std::string& pointer) {
    if (!j.is_object()) {
      fail(pointer, "must be a pose {x, y, theta}");
      return {};
    }
    return {number(j, "x", pointer), number(j, "y", pointer), number(j, "theta", pointer)};
  }
  TimedPose timedPose(const json& j, const std::string& pointer) {
    if (!j.is_object()) {
      fail(pointer, "must be a timed pose {t, x, y, theta}");
      return {};
    }
    return {number(j, "t", pointer), number(j, "x", pointer), number(j, "y", pointer),
            number(j, "theta", pointer)};
  }

  template <class T>
  Decoded<T> result(T value) {
    if (!errors.empty()) return std::move(errors);
    return value;
  }
};

ojson poseJson(const Pose& p) { return {{"x", p.x}, {"y", p.y}, {"theta", p.theta}}; }
ojson timedPoseJson(const TimedPose& p) { return {{"t", p.t}, {"x", p.x}, {"y", p.y}, {"theta", p.theta}}; }

bool finite(const Pose& p) { return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.theta); }

}  // namespace

// --- plan request
// --------------------------------------------------------------------------------------------

ojson toJson(const PlanRequest& r) {
  ojson history = ojson::array();
  for (const auto& s : r.history) {
    ojson o = {{"t", s.t}, {"x", s.x}, {"y", s.y}};
    if (s.theta) o["theta"] = *s.theta;
    history.push_back(std::move(o));
  }
  ojson human = {{"history", std::move(history)}};
  if (!r.prediction.empty()) {
    ojson prediction = ojson::array();
    for (const auto& s : r.prediction) prediction.push_back(timedPoseJson(s));
    human["prediction"] = std::move(prediction);
  }
  ojson j = {{"robot", poseJson(r.robot)}, {"human", std::move(human)}};
  if (r.map_id) j["map"] = {{"id", *r.map_id}};
  if (r.now) j["now"] = *r.now;
  if (!r.people.empty()) {
    ojson people = ojson::array();
    for (const auto& q : r.people) {
      ojson o = {{"x", q.x}, {"y", q.y}};
      if (q.radius) o["radius"] = *q.radius;
      if (q.vx) o["vx"] = *q.vx;
      if (q.vy) o["vy"] = *q.vy;
      people.push_back(std::move(o));
    }
    j["people"] = std::move(people);
  }
  ojson o = ojson::object();
  const PlanOptions& p = r.options;
  if (p.method) o["method"] = *p.method;
  if (p.expansions) o["expansions"] = *p.expansions;
  if (p.deadline_ms) o["deadline_ms"] = *p.deadline_ms;
  if (p.depth) o["depth"] = *p.depth;
  if (p.exploration) o["exploration"] = *p.exploration;
  if (p.time_step) o["time_step"] = *p.time_step;
  if (p.step_length) o["step_length"] = *p.step_length;
  if (p.predictor) o["predictor"] = *p.predictor;
  if (p.robot_radius) o["robot_radius"] = *p.robot_radius;
  if (p.safety_margin) o["safety_margin"] = *p.safety_margin;
  if (p.tree) o["tree"] = *p.tree;
  if (p.seed) o["seed"] = *p.seed;
  if (p.max_speed) o["max_speed"] = *p.max_speed;
  if (p.acceleration) o["acceleration"] = *p.acceleration;
  if (p.lead_distance) o["lead_distance"] = *p.lead_distance;
  if (p.leaf) o["leaf"] = *p.leaf;
  if (p.map_aware_prediction) o["map_aware_prediction"] = *p.map_aware_prediction;
  if (p.person_spread) o["person_spread"] = *p.person_spread;
  if (p.person_spread_rate) o["person_spread_rate"] = *p.person_spread_rate;
  if (p.reward_floor) o["reward_floor"] = *p.reward_floor;
  if (p.keep_pace) o["keep_pace"] = *p.keep_pace;
  if (p.follow_behind) o["follow_behind"] = *p.follow_behind;
  if (p.formation_tail) o["formation_tail"] = *p.formation_tail;
  if (p.person_radius) o["person_radius"] = *p.person_radius;
  if (p.occlusion_penalty) o["occlusion_penalty"] = *p.occlusion_penalty;
  if (p.person_margin_cost) o["person_margin_cost"] = *p.person_margin_cost;
  if (p.heading_hold) o["heading_hold"] = *p.heading_hold;
  if (p.leaf_near_obstacles) o["leaf_near_obstacles"] = *p.leaf_near_obstacles;
  if (!o.empty()) j["options"] = std::move(o);
  return j;
}

Decoded<PlanRequest> planRequestFromJson(const json& doc) {
  Reader in;
  PlanRequest r;
  if (!doc.is_object()) return std::vector<FieldError>{{"", "must be an object"}};
  if (const json* robot = in.member(doc, "robot", "", true)) r.robot = in.pose(*robot, "/robot");
  if (const json* human = in.object(doc, "human", "", true)) {
    if (const json* history = in.array(*human, "history", "/human", true)) {
      r.history.reserve(history->size());
      for (std::size_t i = 0; i < history->size(); ++i) {
        const std::string p = Reader::at("/human/history", i);
        const json& s = (*history)[i];
        if (!s.is_object()) {
          in.fail(p, "must be a sample {t, x, y, theta?}");
          continue;
        }
        r.history.push_back(
            {in.number(s, "t", p), in.number(s, "x", p), in.number(s, "y", p), in.optNumber(s, "theta", p)});
      }
    }
    if (const json* prediction = in.array(*human, "prediction", "/human", false)) {
      r.prediction.reserve(prediction->size());
      for (std::size_t i = 0; i < prediction->size(); ++i)
        r.prediction.push_back(in.timedPose((*prediction)[i], Reader::at("/human/prediction", i)));
    }
  }
  if (const json* map = in.object(doc, "map", "", false)) r.map_id = in.string(*map, "id", "/map");
  r.now = in.optNumber(doc, "now", "");
  if (const json* people = in.array(doc, "people", "", false)) {
    r.people.reserve(people->size());
    for (std::size_t i = 0; i < people->size(); ++i) {
      const std::string p = Reader::at("/people", i);
      const json& q = (*people)[i];
      if (!q.is_object()) {
        in.fail(p, "must be a person {x, y, radius?}");
        continue;
      }
      r.people.push_back({in.number(q, "x", p), in.number(q, "y", p), in.optNumber(q, "radius", p),
                          in.optNumber(q, "vx", p), in.optNumber(q, "vy", p)});
    }
  }
  if (const json* o = in.object(doc, "options", "", false)) {
    const std::string p = "/options";
    PlanOptions& opt = r.options;
    opt.method = in.optString(*o, "method", p);
    opt.expansions = in.optInt(*o, "expansions", p);
    opt.deadline_ms = in.optNumber(*o, "deadline_ms", p);
    opt.depth = in.optInt(*o, "depth", p);
    opt.exploration = in.optNumber(*o, "exploration", p);
    opt.time_step = in.optNumber(*o, "time_step", p);
    opt.step_length = in.optNumber(*o, "step_length", p);
    opt.predictor = in.optString(*o, "predictor", p);
    opt.robot_radius = in.optNumber(*o, "robot_radius", p);
    opt.safety_margin = in.optNumber(*o, "safety_margin", p);
    opt.tree = in.optString(*o, "tree", p);
    opt.seed = in.optUint64(*o, "seed", p);
    opt.max_speed = in.optNumber(*o, "max_speed", p);
    opt.acceleration = in.optNumber(*o, "acceleration", p);
    opt.lead_distance = in.optNumber(*o, "lead_distance", p);
    opt.leaf = in.optString(*o, "leaf", p);
    opt.map_aware_prediction = in.optBool(*o, "map_aware_prediction", p);
    opt.person_spread = in.optNumber(*o, "person_spread", p);
    opt.person_spread_rate = in.optNumber(*o, "person_spread_rate", p);
    opt.reward_floor = in.optNumber(*o, "reward_floor", p);
    opt.keep_pace = in.optBool(*o, "keep_pace", p);
    opt.follow_behind = in.optBool(*o, "follow_behind", p);
    opt.formation_tail = in.optBool(*o, "formation_tail", p);
    opt.person_radius = in.optNumber(*o, "person_radius", p);
    opt.occlusion_penalty = in.optNumber(*o, "occlusion_penalty", p);
    opt.person_margin_cost = in.optNumber(*o, "person_margin_cost", p);
    opt.heading_hold = in.optNumber(*o, "heading_hold", p);
    opt.leaf_near_obstacles = in.optNumber(*o, "leaf_near_obstacles", p);
  }
  return in.result(std::move(r));
}

// Finite is not enough: a robot at x = 1e300 or two samples 5e-324 s apart make the planner's distances and
// speeds overflow to infinity, and the 200 answer then carries nulls that break the response schema (found by
// fuzzing). Positions beyond 1000 km and samples closer than 1 ms apart are refused.
constexpr double kMaxCoordinate = 1e6;  // metres
constexpr double kMinSampleGap = 1e-3;  // seconds
// Seconds: Unix time is 1.8e9 s; a sample at 1e308 s made the planner's line fit overflow to NaN positions
// in a 200 answer (found by fuzzing). The planner refuses the same (followahead::kMaxTime).
constexpr double kMaxTime = 1e12;
constexpr double kMaxPersonRadius = 2.0;  // metres: a group, at most, not a wall
constexpr double kMaxPersonSpeed = 10.0;  // m/s: a runner, at most

std::vector<FieldError> checkPlanRequest(const PlanRequest& r) {
  std::vector<FieldError> errors;
  auto far = [](double x, double y) {
    return std::fabs(x) > kMaxCoordinate || std::fabs(y) > kMaxCoordinate;
  };
  if (!finite(r.robot)) {
    errors.push_back({"/robot", "number is not finite"});
  } else if (far(r.robot.x, r.robot.y)) {
    errors.push_back({"/robot", "positions must be within 1e6 m of the map origin"});
  }
  for (std::size_t i = 0; i < r.history.size(); ++i) {
    const HumanSample& s = r.history[i];
    const std::string p = "/human/history/" + std::to_string(i);
    if (!std::isfinite(s.t) || !std::isfinite(s.x) || !std::isfinite(s.y) ||
        (s.theta && !std::isfinite(*s.theta))) {
      errors.push_back({p, "number is not finite"});
      continue;
    }
    if (std::fabs(s.t) > kMaxTime) {
      errors.push_back({p + "/t", "times must be within 1e12 s of the clock's origin"});
    } else if (i > 0 && !(s.t > r.history[i - 1].t)) {
      errors.push_back({p + "/t", "history must be strictly increasing in t"});
    } else if (i > 0 && !(s.t - r.history[i - 1].t >= kMinSampleGap)) {
      errors.push_back({p + "/t", "samples must be at least 1 ms apart"});
    }
    if (far(s.x, s.y)) errors.push_back({p, "positions must be within 1e6 m of the map origin"});
  }
  for (std::size_t i = 0; i < r.prediction.size(); ++i) {
    const TimedPose& s = r.prediction[i];
    const std::string p = "/human/prediction/" + std::to_string(i);
    if (!std::isfinite(s.t) || !finite({s.x, s.y, s.theta})) {
      errors.push_back({p, "number is not finite"});
      continue;
    }
    if (std::fabs(s.t) > kMaxTime)
      errors.push_back({p + "/t", "times must be within 1e12 s of the clock's origin"});
    else if (i > 0 && !(s.t > r.prediction[i - 1].t))
      errors.push_back({p + "/t", "prediction must be strictly increasing in t"});
    if (far(s.x, s.y)) errors.push_back({p, "positions must be within 1e6 m of the map origin"});
  }
  if (r.now && !std::isfinite(*r.now)) errors.push_back({"/now", "number is not finite"});
  if (r.now && std::isfinite(*r.now) && std::fabs(*r.now) > kMaxTime)
    errors.push_back({"/now", "times must be within 1e12 s of the clock's origin"});
  for (std::size_t i = 0; i < r.people.size(); ++i) {
    const Person& q = r.people[i];
    const std::string p = "/people/" + std::to_string(i);
    if (!std::isfinite(q.x) || !std::isfinite(q.y)) {
      errors.push_back({p, "number is not finite"});
    } else if (far(q.x, q.y)) {
      errors.push_back({p, "positions must be within 1e6 m of the map origin"});
    }
    if (q.radius && !(std::isfinite(*q.radius) && *q.radius > 0.0 && *q.radius <= kMaxPersonRadius))
      errors.push_back({p + "/radius", "must be above 0 and at most 2 m"});
    if (q.vx.has_value() != q.vy.has_value())
      errors.push_back({p, "vx and vy come together (a velocity), or neither"});
    for (const auto& [v, name] : {std::pair{q.vx, "/vx"}, {q.vy, "/vy"}})
      if (v && !(std::isfinite(*v) && std::fabs(*v) <= kMaxPersonSpeed))
        errors.push_back({p + name, "must be a finite speed of at most 10 m/s"});
  }
  if (r.prediction.empty() && r.history.size() < 2)
    errors.push_back(
        {"/human/history", "at least 2 samples are needed to predict the person (or give human.prediction)"});
  if (r.map_id && !validMapId(*r.map_id))
    errors.push_back({"/map/id", "'" + *r.map_id + "' is not a map id (^[A-Za-z0-9][A-Za-z0-9._-]{0,63}$)"});
  const PlanOptions& o = r.options;
  for (const auto& [value, name] : {std::pair{o.deadline_ms, "deadline_ms"},
                                    {o.exploration, "exploration"},
                                    {o.time_step, "time_step"},
                                    {o.step_length, "step_length"},
                                    {o.robot_radius, "robot_radius"},
                                    {o.safety_margin, "safety_margin"},
                                    {o.max_speed, "max_speed"},
                                    {o.acceleration, "acceleration"},
                                    {o.lead_distance, "lead_distance"},
                                    {o.person_spread, "person_spread"},
                                    {o.person_spread_rate, "person_spread_rate"},
                                    {o.reward_floor, "reward_floor"},
                                    {o.person_radius, "person_radius"},
                                    {o.occlusion_penalty, "occlusion_penalty"},
                                    {o.person_margin_cost, "person_margin_cost"},
                                    {o.heading_hold, "heading_hold"},
                                    {o.leaf_near_obstacles, "leaf_near_obstacles"}}) {
    if (value && !std::isfinite(*value))
      errors.push_back({std::string("/options/") + name, "number is not finite"});
  }
  return errors;
}

// --- plan answer
// ---------------------------------------------------------------------------------------------

namespace {

// The answer is written by hand into one pre-sized buffer: constant fragments are memcpy'd and numbers are
// printed fixed-point with std::to_chars and a two-digit table. With RapidJSON's Writer, key escaping and
// shortest-form doubles cost about as much as the plan itself for a full tree (1093 nodes, 180 KB); with
// std::string::append per fragment, writing was still 40% of the plan (perf: append + Out::num).
class Out {
 public:
  Out(std::string& s, std::size_t reserve) : s_(s), used0_(s.size()) {
    s_.resize(used0_ + reserve);
    p_ = s_.data() + used0_;
    end_ = s_.data() + s_.size();
  }
  template <std::size_t N>
  void lit(const char (&text)[N]) {
    ensure(N);
    char* const p = p_;
    std::memcpy(p, text, N - 1);
    p_ = p + (N - 1);
  }
  void raw(const char* text) {
    const std::size_t n = std::strlen(text);
    ensure(n);
    std::memcpy(p_, text, n);
    p_ += n;
  }

  /// Fixed-point, at most 6 decimals (micrometres, microradians), always with a decimal point; null when
  /// not finite.
  void num(double v) {
    ensure(kMaxNumber);
    // A local cursor: stores through char* may alias the member, which would be reloaded after every byte.
    char* p = p_;
    if (!std::isfinite(v)) {
      std::memcpy(p, "null", 4);
      p_ = p + 4;
      return;
    }
    if (!(std::fabs(v) < 9e12)) {
      p_ = p + std::snprintf(p, kMaxNumber, "%.17g", v);
      return;
    }
    const double scaled = v * 1e6;  // |scaled| < 9e18: fits in long long; rounded half away from zero
    const long long n = static_cast<long long>(scaled < 0 ? scaled - 0.5 : scaled + 0.5);
    const unsigned long long u =
        n < 0 ? static_cast<unsigned long long>(-n) : static_cast<unsigned long long>(n);
    if (n < 0) *p++ = '-';
    const unsigned long long whole = u / 1000000ULL;
    if (whole < 100) {
      if (whole >= 10) {
        pair(p, static_cast<unsigned>(whole));
      } else {
        *p++ = static_cast<char>('0' + whole);
      }
    } else {
      p = std::to_chars(p, p + 24, whole).ptr;
    }
    *p++ = '.';
    const auto frac = static_cast<unsigned>(u - whole * 1000000ULL);
    if (frac == 0) {
      *p++ = '0';
    } else {
      pair(p, frac / 10000);
      pair(p, frac / 100 % 100);
      pair(p, frac % 100);
      while (p[-1] == '0') --p;  // frac != 0: a non-zero digit stops this before the point
    }
    p_ = p;
  }
  void integer(long long v) {
    ensure(24);
    p_ = std::to_chars(p_, end_, v).ptr;
  }
  /// A JSON string with the escapes RFC 8259 requires.
  void str(const std::string& text) {
    ensure(6 * text.size() + 2);
    *p_++ = '"';
    for (char c : text) {
      const auto u = static_cast<unsigned char>(c);
      if (c == '"' || c == '\\') {
        *p_++ = '\\';
        *p_++ = c;
      } else if (u < 0x20) {
        static constexpr char kHex[] = "0123456789abcdef";
        std::memcpy(p_, "\\u00", 4);
        p_[4] = kHex[u >> 4];
        p_[5] = kHex[u & 15];
        p_ += 6;
      } else {
        *p_++ = c;
      }
    }
    *p_++ = '"';
  }
  void pose(const Pose& p) {
    lit("{\"x\":");
    num(p.x);
    lit(",\"y\":");
    num(p.y);
    lit(",\"theta\":");
    num(p.theta);
    lit("}");
  }
  void timedPose(const TimedPose& p) {
    lit("{\"t\":");
    num(p.t);
    lit(",\"x\":");
    num(p.x);
    lit(",\"y\":");
    num(p.y);
    lit(",\"theta\":");
    num(p.theta);
    lit("}");
  }
  void node(const TreeNode& n) {
    lit("{\"id\":");
    integer(n.id);
    lit(",\"parent\":");
    if (n.parent < 0) {
      lit("null");
    } else {
      integer(n.parent);
    }
    lit(",\"depth\":");
    integer(n.depth);
    lit(",\"action\":");
    if (!n.action) {
      lit("null");
    } else {
      integer(*n.action);
    }
    lit(",\"robot\":");
    pose(n.robot);
    lit(",\"human\":");
    humanPose(static_cast<std::size_t>(std::max(0, n.depth)), n.human);
    lit(",\"visits\":");
    integer(n.visits);
    lit(",\"value\":");
    num(n.value);
    lit(",\"status\":\"");
    raw(toString(n.status));
    lit("\"}");
  }
  // Every node of one depth holds the same predicted person pose (the prediction at that step): it is
  // formatted once per depth and copied after (checked bit for bit, so any pose is still written exactly).
  void humanPose(std::size_t depth, const Pose& p) {
    if (depth >= kCachedDepths) return pose(p);
    PoseText& c = human_text_[depth];
    if (!c.valid || std::memcmp(&c.pose, &p, sizeof p) != 0) {
      char* const from = p_;
      pose(p);
      c.len = static_cast<std::size_t>(p_ - from);
      if (c.len > sizeof c.text) {
        c.valid = false;
        return;
      }
      std::memcpy(c.text, from, c.len);
      c.pose = p;
      c.valid = true;
      return;
    }
    ensure(c.len);
    std::memcpy(p_, c.text, c.len);
    p_ += c.len;
  }
  void finish() { s_.resize(static_cast<std::size_t>(p_ - s_.data())); }

 private:
  static constexpr std::size_t kMaxNumber = 32;  // "%.17g" is at most 24 characters; fixed-point at most 21

  // Room for n more bytes; the buffer doubles when short (pointers are re-derived after the resize).
  void ensure(std::size_t n) {
    if (static_cast<std::size_t>(end_ - p_) < n) [[unlikely]]
      grow(n);
  }
  [[gnu::noinline]] void grow(std::size_t n) {
    const std::size_t used = static_cast<std::size_t>(p_ - s_.data());
    s_.resize(std::max(2 * s_.size(), used + n));
    p_ = s_.data() + used;
    end_ = s_.data() + s_.size();
  }
  static void pair(char*& p, unsigned two_digits) {
    static constexpr char kPairs[] =
        "00010203040506070809101112131415161718192021222324252627282930313233343536373839"
        "40414243444546474849505152535455565758596061626364656667686970717273747576777879"
        "8081828384858687888990919293949596979899";
    std::memcpy(p, kPairs + 2 * two_digits, 2);
    p += 2;
  }

  struct PoseText {
    Pose pose;
    std::size_t len = 0;
    bool valid = false;
    char text[3 * kMaxNumber + 24];
  };
  static constexpr std::size_t kCachedDepths = 32;

  std::string& s_;
  std::size_t used0_;
  char* p_ = nullptr;
  char* end_ = nullptr;
  PoseText human_text_[kCachedDepths];
};

}  // namespace

void writePlanAnswer(const PlanAnswer& a, std::string& out) {
  Out o(out, 512 + a.tree.size() * 200 + a.path.size() * 64 + a.human_prediction.size() * 80);
  o.lit("{\"status\":");
  if (a.ok) {
    o.lit("\"ok\"");
  } else {
    o.lit("\"no_goal\",\"reason\":");
    o.str(a.reason);
  }
  o.lit(",\"goal\":");
  if (a.goal) {
    o.pose(*a.goal);
  } else {
    o.lit("null");
  }
  o.lit(",\"value\":");
  o.num(a.value);
  o.lit(",\"path\":[");
  for (std::size_t i = 0; i < a.path.size(); ++i) {
    if (i) o.lit(",");
    o.pose(a.path[i]);
  }
  o.lit("],\"human_prediction\":[");
  for (std::size_t i = 0; i < a.human_prediction.size(); ++i) {
    if (i) o.lit(",");
    o.timedPose(a.human_prediction[i]);
  }
  o.lit("],\"tree\":");
  if (!a.has_tree) {
    o.lit("null");
  } else {
    o.lit("{\"nodes\":[");
    for (std::size_t i = 0; i < a.tree.size(); ++i) {
      if (i) o.lit(",");
      o.node(a.tree[i]);
    }
    o.lit("]}");
  }
  const PlanStats& s = a.stats;
  o.lit(",\"stats\":{\"expansions\":");
  o.integer(s.expansions);
  o.lit(",\"nodes\":");
  o.integer(s.nodes);
  o.lit(",\"collisions\":");
  o.integer(s.collisions);
  o.lit(",\"occlusions\":");
  o.integer(s.occlusions);
  o.lit(",\"plan_ms\":");
  o.num(s.plan_ms);
  o.lit(",\"stopped_by_deadline\":");
  if (s.stopped_by_deadline) {
    o.lit("true");
  } else {
    o.lit("false");
  }
  o.lit(",\"map_cache\":");
  o.str(s.map_cache.empty() ? std::string("none") : s.map_cache);
  o.lit("},\"map\":");
  if (!a.map) {
    o.lit("null");
  } else {
    o.lit("{\"id\":");
    o.str(a.map->id);
    o.lit(",\"version\":");
    o.integer(a.map->version);
    o.lit("}");
  }
  o.lit("}");
  o.finish();
}

std::string planAnswerJson(const PlanAnswer& answer) {
  std::string out;
  writePlanAnswer(answer, out);
  return out;
}

Decoded<PlanAnswer> planAnswerFromJson(const json& j) {
  Reader in;
  PlanAnswer a;
  if (!j.is_object()) return std::vector<FieldError>{{"", "the answer must be an object"}};
  const std::string status = in.string(j, "status", "");
  if (status == "ok") {
    a.ok = true;
  } else if (status != "no_goal" && in.errors.empty()) {
    in.fail("/status", "expected \"ok\" or \"no_goal\", got '" + status + "'");
  }
  if (auto reason = in.optString(j, "reason", "")) a.reason = *reason;
  if (const json* g = in.member(j, "goal", "", false)) a.goal = in.pose(*g, "/goal");
  if (a.ok && !a.goal) in.fail("/goal", "is required with status ok");
  a.value = in.optNumber(j, "value", "").value_or(0.0);
  if (const json* path = in.array(j, "path", "", false))
    for (std::size_t i = 0; i < path->size(); ++i)
      a.path.push_back(in.pose((*path)[i], Reader::at("/path", i)));
  if (const json* pred = in.array(j, "human_prediction", "", false))
    for (std::size_t i = 0; i < pred->size(); ++i)
      a.human_prediction.push_back(in.timedPose((*pred)[i], Reader::at("/human_prediction", i)));
  a.has_tree = false;
  if (const json* tree = in.object(j, "tree", "", false)) {
    a.has_tree = true;
    if (const json* nodes = in.array(*tree, "nodes", "/tree", true)) {
      a.tree.reserve(nodes->size());
      for (std::size_t i = 0; i < nodes->size(); ++i) {
        const json& e = (*nodes)[i];
        const std::string p = Reader::at("/tree/nodes", i);
        if (!e.is_object()) {
          in.fail(p, "must be an object");
          continue;
        }
        TreeNode n;
        n.id = in.integer(e, "id", p);
        n.parent = in.optInt(e, "parent", p).value_or(-1);
        n.depth = in.optInt(e, "depth", p).value_or(0);
        n.action = in.optInt(e, "action", p);
        if (const json* robot = in.member(e, "robot", p, true)) n.robot = in.pose(*robot, p + "/robot");
        if (const json* human = in.member(e, "human", p, false)) n.human = in.pose(*human, p + "/human");
        n.visits = in.optInt(e, "visits", p).value_or(0);
        n.value = in.optNumber(e, "value", p).value_or(0.0);
        const std::string st = in.optString(e, "status", p).value_or("ok");
        n.status = st == "collision"  ? NodeStatus::Collision
                   : st == "occluded" ? NodeStatus::Occluded
                                      : NodeStatus::Ok;
        a.tree.push_back(n);
      }
    }
  }
  if (const json* s = in.object(j, "stats", "", false)) {
    a.stats.expansions = in.optInt(*s, "expansions", "/stats").value_or(0);
    a.stats.nodes = in.optInt(*s, "nodes", "/stats").value_or(0);
    a.stats.collisions = in.optInt(*s, "collisions", "/stats").value_or(0);
    a.stats.occlusions = in.optInt(*s, "occlusions", "/stats").value_or(0);
    a.stats.plan_ms = in.optNumber(*s, "plan_ms", "/stats").value_or(0.0);
    a.stats.stopped_by_deadline = in.boolean(*s, "stopped_by_deadline", "/stats", false);
    a.stats.map_cache = in.optString(*s, "map_cache", "/stats").value_or("");
  }
  if (const json* m = in.object(j, "map", "", false))
    a.map = MapRef{in.string(*m, "id", "/map"), in.int64(*m, "version", "/map")};
  return in.result(std::move(a));
}

// --- maps
// ----------------------------------------------------------------------------------------------------

ojson toJson(const OccupancyGridMap& m) {
  ojson data = ojson::array();
  for (std::int8_t v : m.data) data.push_back(static_cast<int>(v));
  return {{"resolution", m.resolution},
          {"width", m.width},
          {"height", m.height},
          {"origin", poseJson(m.origin)},
          {"data", std::move(data)}};
}

Decoded<OccupancyGridMap> occupancyGridFromJson(const json& doc) {
  Reader in;
  OccupancyGridMap m;
  if (!doc.is_object()) return std::vector<FieldError>{{"", "must be an object"}};
  m.resolution = in.number(doc, "resolution", "");
  m.width = in.integer(doc, "width", "");
  m.height = in.integer(doc, "height", "");
  if (const json* origin = in.member(doc, "origin", "", true)) m.origin = in.pose(*origin, "/origin");
  if (!std::isfinite(m.resolution) || !finite(m.origin)) in.fail("/origin", "number is not finite");
  if (const json* data = in.array(doc, "data", "", true); data && in.errors.empty()) {
    const auto expected =
        static_cast<std::size_t>(std::max(0, m.width)) * static_cast<std::size_t>(std::max(0, m.height));
    if (data->size() != expected) {
      in.fail("/data", "data has " + std::to_string(data->size()) + " values; width * height is " +
                           std::to_string(expected));
    } else {
      m.data.resize(expected);
      for (std::size_t i = 0; i < expected; ++i) {
        const json& v = (*data)[i];
        if (!v.is_number_integer() || v.get<std::int64_t>() < -1 || v.get<std::int64_t>() > 100) {
          in.fail("/data/" + std::to_string(i), "must be an integer in [-1, 100]");
          break;
        }
        m.data[i] = static_cast<std::int8_t>(v.get<int>());
      }
    }
  }
  return in.result(std::move(m));
}

ojson toJson(const MapInfo& m) {
  ojson j;
  j["id"] = m.id;
  j["kind"] = m.kind;
  j["format"] = m.format;
  j["resolution"] = m.resolution;
  j["width"] = m.width ? ojson(*m.width) : ojson(nullptr);
  j["height"] = m.height ? ojson(*m.height) : ojson(nullptr);
  j["origin"] = m.origin ? poseJson(*m.origin) : ojson(nullptr);
  j["bytes"] = m.bytes;
  j["memory_bytes"] = m.memory_bytes ? ojson(*m.memory_bytes) : ojson(nullptr);
  j["version"] = m.version;
  j["loaded"] = m.loaded;
  return j;
}

namespace {
MapInfo readMapInfo(Reader& in, const json& j, const std::string& p) {
  MapInfo m;
  if (!j.is_object()) {
    in.fail(p, "must be an object");
    return m;
  }
  m.id = in.string(j, "id", p);
  m.kind = in.string(j, "kind", p);
  m.format = in.optString(j, "format", p).value_or("");
  m.resolution = in.optNumber(j, "resolution", p).value_or(0.0);
  m.width = in.optInt(j, "width", p);
  m.height = in.optInt(j, "height", p);
  if (const json* o = in.member(j, "origin", p, false)) m.origin = in.pose(*o, p + "/origin");
  m.bytes = in.optInt64(j, "bytes", p).value_or(0);
  m.memory_bytes = in.optInt64(j, "memory_bytes", p);
  m.version = in.optInt64(j, "version", p).value_or(0);
  m.loaded = in.boolean(j, "loaded", p, false);
  return m;
}
}  // namespace

Decoded<MapInfo> mapInfoFromJson(const json& j) {
  Reader in;
  MapInfo m = readMapInfo(in, j, "");
  return in.result(std::move(m));
}

ojson mapListJson(const std::vector<MapInfo>& maps) {
  ojson list = ojson::array();
  for (const auto& m : maps) list.push_back(toJson(m));
  return {{"maps", std::move(list)}};
}

Decoded<std::vector<MapInfo>> mapListFromJson(const json& j) {
  Reader in;
  const json* list = &j;
  std::string p;
  if (j.is_object()) {
    list = in.array(j, "maps", "", true);
    p = "/maps";
  } else if (!j.is_array()) {
    in.fail("", "must be {\"maps\": [...]}");
    list = nullptr;
  }
  std::vector<MapInfo> out;
  if (list)
    for (std::size_t i = 0; i < list->size(); ++i)
      out.push_back(readMapInfo(in, (*list)[i], Reader::at(p, i)));
  return in.result(std::move(out));
}

// --- problems and info
// ---------------------------------------------------------------------------------------

std::string problemJson(const Problem& p) {
  nlohmann::ordered_json body;
  body["type"] = p.type;
  body["title"] = p.title;
  body["status"] = p.status;
  body["detail"] = p.detail;
  body["instance"] = p.instance;
  body["request_id"] = p.request_id;
  if (!p.errors.empty()) {
    auto& errors = body["errors"] = nlohmann::ordered_json::array();
    // "message" repeats "detail" for clients of 0.1 (deprecated).
    for (const auto& e : p.errors)
      errors.push_back({{"pointer", e.pointer}, {"detail", e.detail}, {"message", e.detail}});
  }
  return body.dump(-1, ' ', false, nlohmann::ordered_json::error_handler_t::replace);
}

Decoded<Problem> problemFromJson(const json& j) {
  Reader in;
  Problem p;
  if (!j.is_object()) return std::vector<FieldError>{{"", "a problem must be an object"}};
  p.type = in.optString(j, "type", "").value_or("");
  p.title = in.optString(j, "title", "").value_or("");
  p.status = in.optInt(j, "status", "").value_or(0);
  p.detail = in.optString(j, "detail", "").value_or("");
  p.instance = in.optString(j, "instance", "").value_or("");
  p.request_id = in.optString(j, "request_id", "").value_or("");
  if (const json* errors = in.array(j, "errors", "", false)) {
    for (std::size_t i = 0; i < errors->size(); ++i) {
      const json& e = (*errors)[i];
      const std::string ep = Reader::at("/errors", i);
      if (!e.is_object()) continue;
      // RFC 9457 names it detail; servers of 0.1 sent message.
      std::string detail = in.optString(e, "detail", ep).value_or("");
      if (detail.empty()) detail = in.optString(e, "message", ep).value_or("");
      p.errors.push_back({in.optString(e, "pointer", ep).value_or(""), std::move(detail)});
    }
  }
  return in.result(std::move(p));
}

namespace {
ojson weightsJson(const Info::Weights& w) {
  ojson layers = ojson::array();
  for (const auto& l : w.layers)
    layers.push_back({{"inputs", l.inputs}, {"outputs", l.outputs}, {"activation", l.activation}});
  ojson metadata = ojson::object();
  for (const auto& [k, v] : w.metadata) metadata[k] = v;
  return {{"sha256", w.sha256},           {"path", w.path},
          {"observation", w.observation}, {"layers", layers},
          {"parameters", w.parameters},   {"action_turns", w.action_turns},
          {"step_length", w.step_length}, {"time_step", w.time_step},
          {"metadata", metadata}};
}

Info::Weights readWeights(Reader& in, const json& w, const std::string& p) {
  Info::Weights out;
  out.sha256 = in.string(w, "sha256", p);
  out.path = in.optString(w, "path", p).value_or("");
  out.observation = in.optString(w, "observation", p).value_or("");
  out.parameters = in.optInt64(w, "parameters", p).value_or(0);
  if (const json* layers = in.array(w, "layers", p, false))
    for (std::size_t i = 0; i < layers->size(); ++i) {
      const std::string at = Reader::at(p + "/layers", i);
      out.layers.push_back({in.integer((*layers)[i], "inputs", at), in.integer((*layers)[i], "outputs", at),
                            in.string((*layers)[i], "activation", at)});
    }
  return out;
}
}  // namespace

ojson toJson(const Info& info) {
  const Info::Planner& d = info.planner;
  const Info::Limits& l = info.limits;
  ojson j = {{"service", "followahead"},
             {"version", info.version},
             {"weights", weightsJson(info.weights)},
             {"planner",
              {{"method", d.method},
               {"expansions", d.expansions},
               {"depth", d.depth},
               {"exploration", d.exploration},
               {"time_step", d.time_step},
               {"step_length", d.step_length},
               {"action_turns", d.action_turns},
               {"predictor", d.predictor},
               {"robot_radius", d.robot_radius},
               {"safety_margin", d.safety_margin},
               {"tree", d.tree},
               {"seed", d.seed},
               {"max_speed", d.max_speed},
               {"acceleration", d.acceleration},
               {"lead_distance", d.lead_distance},
               {"leaf", d.leaf},
               {"map_aware_prediction", d.map_aware_prediction},
               {"person_spread", d.person_spread},
               {"person_spread_rate", d.person_spread_rate},
               {"reward_floor", d.reward_floor},
               {"keep_pace", d.keep_pace},
               {"follow_behind", d.follow_behind},
               {"formation_tail", d.formation_tail},
               {"person_radius", d.person_radius},
               {"occlusion_penalty", d.occlusion_penalty},
               {"person_margin_cost", d.person_margin_cost},
               {"heading_hold", d.heading_hold},
               {"leaf_near_obstacles", d.leaf_near_obstacles}}},
             {"limits",
              {{"max_expansions", l.max_expansions},
               {"max_body_kb", l.max_body_kb},
               {"max_map_pixels", l.max_map_pixels},
               {"planner_threads", l.planner_threads},
               {"queue", l.queue},
               {"map_cache_mb", l.map_cache_mb},
               {"max_connections", l.max_connections}}},
             {"methods", info.methods},
             {"map_writes", info.map_writes}};
  if (info.lead_weights) j["lead_weights"] = weightsJson(*info.lead_weights);
  return j;
}

Decoded<Info> infoFromJson(const json& j) {
  Reader in;
  Info info;
  if (!j.is_object()) return std::vector<FieldError>{{"", "must be an object"}};
  info.version = in.string(j, "version", "");
  if (const json* w = in.object(j, "weights", "", true)) info.weights = readWeights(in, *w, "/weights");
  if (const json* w = in.object(j, "lead_weights", "", false))
    info.lead_weights = readWeights(in, *w, "/lead_weights");
  if (const json* methods = in.array(j, "methods", "", false))
    for (std::size_t i = 0; i < methods->size(); ++i) {
      const json& m = (*methods)[i];
      if (m.is_string()) info.methods.push_back(m.get<std::string>());
    }
  if (const json* d = in.object(j, "planner", "", true)) {
    const std::string p = "/planner";
    info.planner.method = in.optString(*d, "method", p).value_or("");
    info.planner.expansions = in.optInt(*d, "expansions", p).value_or(0);
    info.planner.depth = in.optInt(*d, "depth", p).value_or(0);
    info.planner.robot_radius = in.optNumber(*d, "robot_radius", p).value_or(0.0);
    info.planner.safety_margin = in.optNumber(*d, "safety_margin", p).value_or(0.0);
    info.planner.predictor = in.optString(*d, "predictor", p).value_or("");
    info.planner.max_speed = in.optNumber(*d, "max_speed", p).value_or(0.0);
    info.planner.lead_distance = in.optNumber(*d, "lead_distance", p).value_or(0.0);
    info.planner.leaf = in.optString(*d, "leaf", p).value_or("");
    if (const json* turns = in.array(*d, "action_turns", p, false))
      for (std::size_t i = 0; i < turns->size(); ++i)
        info.planner.action_turns.push_back(in.numberValue((*turns)[i], Reader::at(p + "/action_turns", i)));
  }
  if (const json* l = in.object(j, "limits", "", true)) {
    info.limits.max_expansions = in.optInt(*l, "max_expansions", "/limits").value_or(0);
    info.limits.max_body_kb = in.optInt64(*l, "max_body_kb", "/limits").value_or(0);
    info.limits.max_connections = in.optInt(*l, "max_connections", "/limits").value_or(0);
  }
  info.map_writes = in.boolean(j, "map_writes", "", false);
  return in.result(std::move(info));
}

}  // namespace followahead::api
