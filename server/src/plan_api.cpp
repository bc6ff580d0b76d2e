#include "followahead/server/plan_api.hpp"

#include <cmath>
#include <limits>

#include <nlohmann/json.hpp>
#include <rapidjson/stringbuffer.h>
#include <rapidjson/writer.h>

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

std::optional<Problem> planQueryFromJson(const nlohmann::json& doc, int max_expansions, PlanQuery& out) {
  if (auto p = firstNonFinite(doc, "")) return unprocessable(*p, "number is not finite");
  out = PlanQuery{};
  out.request.robot = poseFrom(doc.at("robot"));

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

using Writer = rapidjson::Writer<rapidjson::StringBuffer>;

void number(Writer& w, double v) {
  if (std::isfinite(v)) w.Double(v);
  else w.Null();
}

void pose(Writer& w, const Pose2D& p) {
  w.StartObject();
  w.Key("x"); number(w, p.x);
  w.Key("y"); number(w, p.y);
  w.Key("theta"); number(w, p.theta);
  w.EndObject();
}

void timedPose(Writer& w, const TimedPose& p) {
  w.StartObject();
  w.Key("t"); number(w, p.t);
  w.Key("x"); number(w, p.x);
  w.Key("y"); number(w, p.y);
  w.Key("theta"); number(w, p.theta);
  w.EndObject();
}

void node(Writer& w, const SearchTree& tree, std::int32_t index) {
  const Node& n = tree[static_cast<std::size_t>(index)];
  w.StartObject();
  w.Key("id"); w.Int(index);
  w.Key("parent"); if (n.parent < 0) w.Null(); else w.Int(n.parent);
  w.Key("depth"); w.Uint(n.depth);
  w.Key("action"); if (n.action < 0) w.Null(); else w.Int(n.action);
  w.Key("robot"); pose(w, n.robot);
  w.Key("human"); pose(w, n.human);
  w.Key("visits"); w.Uint(n.visits);
  w.Key("value"); number(w, n.visits > 0 ? n.value / n.visits : n.own_value);
  w.Key("status"); w.String(toString(n.status));
  w.EndObject();
}

}  // namespace

std::string planResponseJson(const PlanResult& r, TreeOutput tree, const PlanMapInfo& map, double plan_ms) {
  rapidjson::StringBuffer buffer;
  Writer w(buffer);
  w.SetMaxDecimalPlaces(6);  // micrometres and microradians: plenty, and a third shorter than shortest-form
  const bool ok = r.status == PlanStatus::Ok;
  w.StartObject();
  w.Key("status"); w.String(ok ? "ok" : "no_goal");
  if (!ok) { w.Key("reason"); w.String(r.reason.c_str()); }
  w.Key("goal"); if (ok) pose(w, r.goal); else w.Null();
  w.Key("value"); number(w, r.value);
  w.Key("path"); w.StartArray(); for (const auto& p : r.path) pose(w, p); w.EndArray();
  w.Key("human_prediction"); w.StartArray(); for (const auto& p : r.human_prediction) timedPose(w, p); w.EndArray();
  w.Key("tree");
  if (tree == TreeOutput::None) {
    w.Null();
  } else {
    w.StartObject();
    w.Key("nodes");
    w.StartArray();
    if (tree == TreeOutput::Full) {
      for (std::size_t i = 0; i < r.tree.size(); ++i) node(w, r.tree, static_cast<std::int32_t>(i));
    } else if (!r.tree.empty()) {
      std::vector<std::int32_t> ids;
      r.tree.pathTo(r.goal_node >= 0 ? r.goal_node : 0, ids);
      for (auto id : ids) node(w, r.tree, id);
    }
    w.EndArray();
    w.EndObject();
  }
  w.Key("stats");
  w.StartObject();
  w.Key("expansions"); w.Int(r.stats.expansions);
  w.Key("nodes"); w.Int(r.stats.nodes);
  w.Key("collisions"); w.Int(r.stats.collisions);
  w.Key("occlusions"); w.Int(r.stats.occlusions);
  w.Key("plan_ms"); number(w, plan_ms);
  w.Key("stopped_by_deadline"); w.Bool(r.stats.stopped_by_deadline);
  w.Key("map_cache"); w.String(map.cache);
  w.EndObject();
  w.Key("map");
  if (map.id.empty()) {
    w.Null();
  } else {
    w.StartObject();
    w.Key("id"); w.String(map.id.c_str());
    w.Key("version"); w.Uint64(map.version);
    w.EndObject();
  }
  w.EndObject();
  return std::string(buffer.GetString(), buffer.GetSize());
}

}  // namespace followahead::server
