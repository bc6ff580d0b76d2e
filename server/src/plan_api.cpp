#include "followahead/server/plan_api.hpp"

#include <algorithm>
#include <bit>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>

#include <nlohmann/json.hpp>

#include "followahead/server/schema_validator.hpp"

namespace followahead::server {

namespace {

Problem unprocessable(std::string pointer, std::string message) {
  Problem p{ProblemKind::Unprocessable, message, {}};
  p.errors.push_back({std::move(pointer), std::move(message)});
  return p;
}

std::string escapeToken(const std::string& key) {
  std::string out;
  for (char c : key) {
    if (c == '~') out += "~0";
    else if (c == '/') out += "~1";
    else out += c;
  }
  return out;
}

// JSON has no NaN or infinity, but 1e999 parses to infinity: find the first non-finite number.
std::optional<std::string> firstNonFinite(const nlohmann::json& value, const std::string& pointer) {
  if (value.is_number_float()) {
    if (!std::isfinite(value.get<double>())) return pointer;
  } else if (value.is_object()) {
    for (auto it = value.begin(); it != value.end(); ++it)
      if (auto p = firstNonFinite(it.value(), pointer + "/" + escapeToken(it.key()))) return p;
  } else if (value.is_array()) {
    for (std::size_t i = 0; i < value.size(); ++i)
      if (auto p = firstNonFinite(value[i], pointer + "/" + std::to_string(i))) return p;
  }
  return std::nullopt;
}

Pose2D poseFrom(const nlohmann::json& j) {
  return {j.at("x").get<double>(), j.at("y").get<double>(), j.at("theta").get<double>()};
}

}  // namespace

std::optional<Problem> parseJsonBody(const std::string& body, nlohmann::json& doc) {
  try {
    doc = nlohmann::json::parse(body);
  } catch (const nlohmann::json::parse_error& e) {
    Problem p{ProblemKind::MalformedJson, std::string("the body is not valid JSON: ") + e.what(), {}};
    p.errors.push_back({"", "syntax error at byte " + std::to_string(e.byte)});
    return p;
  } catch (const nlohmann::json::out_of_range& e) {
    // A number literal beyond double's range (1e999): valid JSON syntax, but not a finite number.
    return Problem{ProblemKind::Unprocessable, std::string("a number is not finite: ") + e.what(),
                   {{"", "number out of range"}}};
  } catch (const nlohmann::json::exception& e) {
    return Problem{ProblemKind::MalformedJson, e.what(), {{"", e.what()}}};
  }
  return std::nullopt;
}

// Finite is not enough: a robot at x = 1e300 or two samples 5e-324 s apart make the planner's distances and
// speeds overflow to infinity, and the 200 answer then carries null values that break the response schema
// (found by fuzzing). Positions beyond 1000 km and samples closer than 1 ms apart answer 422 instead.
constexpr double kMaxCoordinate = 1e6;  // metres
constexpr double kMinSampleGap = 1e-3;  // seconds

std::optional<Problem> farAway(double x, double y, const std::string& pointer) {
  if (std::fabs(x) > kMaxCoordinate || std::fabs(y) > kMaxCoordinate)
    return unprocessable(pointer, "positions must be within 1e6 m of the map origin");
  return std::nullopt;
}

std::optional<Problem> planQueryFromJson(const nlohmann::json& doc, int max_expansions, PlanQuery& out) {
  if (auto p = firstNonFinite(doc, "")) return unprocessable(*p, "number is not finite");
  out = PlanQuery{};
  out.request.robot = poseFrom(doc.at("robot"));
  if (auto p = farAway(out.request.robot.x, out.request.robot.y, "/robot")) return p;

  const auto& human = doc.at("human");
  const auto& history = human.at("history");
  out.request.history.reserve(history.size());
  for (std::size_t i = 0; i < history.size(); ++i) {
    const auto& s = history[i];
    HumanSample sample;
    sample.t = s.at("t").get<double>();
    sample.x = s.at("x").get<double>();
    sample.y = s.at("y").get<double>();
    if (auto th = s.find("theta"); th != s.end()) sample.theta = th->get<double>();
    if (i > 0 && !(sample.t > out.request.history.back().t))
      return unprocessable("/human/history/" + std::to_string(i) + "/t",
                           "history must be strictly increasing in t");
    if (i > 0 && !(sample.t - out.request.history.back().t >= kMinSampleGap))
      return unprocessable("/human/history/" + std::to_string(i) + "/t", "samples must be at least 1 ms apart");
    if (auto p = farAway(sample.x, sample.y, "/human/history/" + std::to_string(i))) return p;
    out.request.history.push_back(sample);
  }
  if (auto pred = human.find("prediction"); pred != human.end()) {
    out.request.prediction.reserve(pred->size());
    for (std::size_t i = 0; i < pred->size(); ++i) {
      const auto& s = (*pred)[i];
      TimedPose pose{s.at("t").get<double>(), s.at("x").get<double>(), s.at("y").get<double>(),
                     s.at("theta").get<double>()};
      if (i > 0 && !(pose.t > out.request.prediction.back().t))
        return unprocessable("/human/prediction/" + std::to_string(i) + "/t",
                             "prediction must be strictly increasing in t");
      if (auto p = farAway(pose.x, pose.y, "/human/prediction/" + std::to_string(i))) return p;
      out.request.prediction.push_back(pose);
    }
  } else if (out.request.history.size() < 2) {
    return unprocessable("/human/history", "at least 2 samples are needed to predict the person (or give "
                                           "human.prediction)");
  }

  if (auto map = doc.find("map"); map != doc.end()) out.map_id = map->at("id").get<std::string>();

  SearchConfig& c = out.config;
  if (auto o = doc.find("options"); o != doc.end()) {
    const auto& opt = *o;
    if (auto v = opt.find("method"); v != opt.end()) parseSearchMethod(v->get<std::string>(), c.method);
    if (auto v = opt.find("predictor"); v != opt.end()) parsePredictorKind(v->get<std::string>(), c.predictor);
    if (auto v = opt.find("expansions"); v != opt.end()) {
      // The schema guarantees an integer >= 1; it may still be far beyond int.
      const double requested = v->get<double>();
      if (requested > max_expansions)
        return unprocessable("/options/expansions",
                             "expansions above this server's cap of " + std::to_string(max_expansions));
      out.expansions = static_cast<int>(requested);
    }
    if (auto v = opt.find("deadline_ms"); v != opt.end()) out.deadline_ms = v->get<double>();
    if (auto v = opt.find("depth"); v != opt.end()) c.max_depth = v->get<int>();
    if (auto v = opt.find("exploration"); v != opt.end()) c.exploration = v->get<double>();
    if (auto v = opt.find("time_step"); v != opt.end()) c.time_step = v->get<double>();
    if (auto v = opt.find("step_length"); v != opt.end()) c.step_length = v->get<double>();
    if (auto v = opt.find("robot_radius"); v != opt.end()) c.robot_radius = v->get<double>();
    if (auto v = opt.find("safety_margin"); v != opt.end()) c.safety_margin = v->get<double>();
    if (auto v = opt.find("seed"); v != opt.end()) c.seed = v->get<std::uint64_t>();
    if (auto v = opt.find("tree"); v != opt.end()) {
      const auto t = v->get<std::string>();
      out.tree = t == "none" ? TreeOutput::None : t == "path" ? TreeOutput::Path : TreeOutput::Full;
    }
  }
  try {
    c.validate();
  } catch (const std::invalid_argument& e) {
    return unprocessable("/options", e.what());
  }
  return std::nullopt;
}

std::optional<Problem> decodePlanRequest(const std::string& body, const SchemaValidator& validator,
                                         int max_expansions, PlanQuery& out) {
  nlohmann::json doc;
  if (auto p = parseJsonBody(body, doc)) return p;
  auto errors = validator.validate("plan-request.schema.json", doc);
  if (!errors.empty()) {
    Problem p{ProblemKind::SchemaViolation, "", std::move(errors)};
    p.detail = "at '" + p.errors.front().pointer + "': " + p.errors.front().message;
    return p;
  }
  try {
    return planQueryFromJson(doc, max_expansions, out);
  } catch (const nlohmann::json::exception& e) {
    // Only reachable if the schema and this function disagree: report it as a schema problem, never a crash.
    return Problem{ProblemKind::SchemaViolation, e.what(), {{"", e.what()}}};
  }
}

namespace {

// The answer is written by hand into one pre-sized buffer: constant fragments are memcpy'd and numbers are
// printed fixed-point with std::to_chars and a two-digit table. With RapidJSON's Writer, key escaping and
// shortest-form doubles cost about as much as the plan itself for a full tree (1093 nodes, 180 KB); with
// std::string::append per fragment, writing was still 40% of the plan (perf: append + Out::num).
class Out {
 public:
  explicit Out(std::size_t reserve) {
    s_.resize(reserve);
    p_ = s_.data();
    end_ = p_ + s_.size();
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
  void uinteger(unsigned long long v) {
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
  void pose(const Pose2D& p) {
    lit("{\"x\":"); num(p.x);
    lit(",\"y\":"); num(p.y);
    lit(",\"theta\":"); num(p.theta);
    lit("}");
  }
  void timedPose(const TimedPose& p) {
    lit("{\"t\":"); num(p.t);
    lit(",\"x\":"); num(p.x);
    lit(",\"y\":"); num(p.y);
    lit(",\"theta\":"); num(p.theta);
    lit("}");
  }
  void node(const SearchTree& tree, std::int32_t index) {
    const Node& n = tree[static_cast<std::size_t>(index)];
    lit("{\"id\":"); uinteger(static_cast<unsigned long long>(index));
    lit(",\"parent\":"); if (n.parent < 0) lit("null"); else uinteger(static_cast<unsigned long long>(n.parent));
    lit(",\"depth\":"); uinteger(n.depth);
    lit(",\"action\":"); if (n.action < 0) lit("null"); else uinteger(static_cast<unsigned long long>(n.action));
    lit(",\"robot\":"); pose(n.robot);
    lit(",\"human\":"); humanPose(n.depth, n.human);
    lit(",\"visits\":"); uinteger(n.visits);
    lit(",\"value\":"); num(n.visits > 0 ? n.value / n.visits : n.own_value);
    lit(",\"status\":\""); raw(toString(n.status)); lit("\"}");
  }
  // Every node of one depth holds the same predicted person pose (the prediction at that step): it is
  // formatted once per depth and copied after (checked bit for bit, so any pose is still written exactly).
  void humanPose(std::size_t depth, const Pose2D& p) {
    if (depth >= kCachedDepths) return pose(p);
    PoseText& c = human_text_[depth];
    if (!c.valid || !sameBits(c.pose, p)) {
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
  std::string take() {
    s_.resize(static_cast<std::size_t>(p_ - s_.data()));
    return std::move(s_);
  }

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
    Pose2D pose;
    std::size_t len = 0;
    bool valid = false;
    char text[3 * kMaxNumber + 24];
  };
  static constexpr std::size_t kCachedDepths = 32;
  static bool sameBits(const Pose2D& a, const Pose2D& b) {
    return std::bit_cast<std::uint64_t>(a.x) == std::bit_cast<std::uint64_t>(b.x) &&
           std::bit_cast<std::uint64_t>(a.y) == std::bit_cast<std::uint64_t>(b.y) &&
           std::bit_cast<std::uint64_t>(a.theta) == std::bit_cast<std::uint64_t>(b.theta);
  }

  std::string s_;
  char* p_ = nullptr;
  char* end_ = nullptr;
  PoseText human_text_[kCachedDepths];
};

}  // namespace

std::string planResponseJson(const PlanResult& r, TreeOutput tree, const PlanMapInfo& map, double plan_ms) {
  Out o(512 + (tree == TreeOutput::Full ? r.tree.size() * 200 : 0) + r.path.size() * 64 +
        r.human_prediction.size() * 80);
  const bool ok = r.status == PlanStatus::Ok;
  o.lit("{\"status\":");
  if (ok) {
    o.lit("\"ok\"");
  } else {
    o.lit("\"no_goal\",\"reason\":");
    o.str(r.reason);
  }
  o.lit(",\"goal\":");
  if (ok) o.pose(r.goal); else o.lit("null");
  o.lit(",\"value\":"); o.num(r.value);
  o.lit(",\"path\":[");
  for (std::size_t i = 0; i < r.path.size(); ++i) {
    if (i) o.lit(",");
    o.pose(r.path[i]);
  }
  o.lit("],\"human_prediction\":[");
  for (std::size_t i = 0; i < r.human_prediction.size(); ++i) {
    if (i) o.lit(",");
    o.timedPose(r.human_prediction[i]);
  }
  o.lit("],\"tree\":");
  if (tree == TreeOutput::None) {
    o.lit("null");
  } else {
    o.lit("{\"nodes\":[");
    if (tree == TreeOutput::Full) {
      for (std::size_t i = 0; i < r.tree.size(); ++i) {
        if (i) o.lit(",");
        o.node(r.tree, static_cast<std::int32_t>(i));
      }
    } else if (!r.tree.empty()) {
      std::vector<std::int32_t> ids;
      r.tree.pathTo(r.goal_node >= 0 ? r.goal_node : 0, ids);
      for (std::size_t i = 0; i < ids.size(); ++i) {
        if (i) o.lit(",");
        o.node(r.tree, ids[i]);
      }
    }
    o.lit("]}");
  }
  o.lit(",\"stats\":{\"expansions\":"); o.integer(r.stats.expansions);
  o.lit(",\"nodes\":"); o.integer(r.stats.nodes);
  o.lit(",\"collisions\":"); o.integer(r.stats.collisions);
  o.lit(",\"occlusions\":"); o.integer(r.stats.occlusions);
  o.lit(",\"plan_ms\":"); o.num(plan_ms);
  o.lit(",\"stopped_by_deadline\":"); if (r.stats.stopped_by_deadline) o.lit("true"); else o.lit("false");
  o.lit(",\"map_cache\":\""); o.raw(map.cache); o.lit("\"}");
  o.lit(",\"map\":");
  if (map.id.empty()) {
    o.lit("null");
  } else {
    o.lit("{\"id\":"); o.str(map.id);
    o.lit(",\"version\":"); o.uinteger(map.version);
    o.lit("}");
  }
  o.lit("}");
  return o.take();
}

}  // namespace followahead::server
