#include "followahead/client/json.hpp"

#include <cmath>
#include <stdexcept>

#include "followahead/client/client.hpp"

namespace followahead::client {
namespace {

using nlohmann::json;

// Thrown inside the parsers only, turned into a Protocol error at their boundary.
struct FieldProblem : std::runtime_error {
  using std::runtime_error::runtime_error;
};

double number(const json& j, const char* key, const std::string& where) {
  auto it = j.find(key);
  if (it == j.end() || !it->is_number()) {
    throw FieldProblem(where + "/" + key + ": missing or not a number");
  }
  return it->get<double>();
}

double numberOr(const json& j, const char* key, double fallback) {
  auto it = j.find(key);
  return (it != j.end() && it->is_number()) ? it->get<double>() : fallback;
}

std::string stringOr(const json& j, const char* key, std::string fallback = {}) {
  auto it = j.find(key);
  return (it != j.end() && it->is_string()) ? it->get<std::string>() : fallback;
}

const json& object(const json& j, const char* key, const std::string& where) {
  auto it = j.find(key);
  if (it == j.end() || !it->is_object()) {
    throw FieldProblem(where + "/" + key + ": missing or not an object");
  }
  return *it;
}

Pose pose(const json& j, const std::string& where) {
  if (!j.is_object()) throw FieldProblem(where + ": not an object");
  return {number(j, "x", where), number(j, "y", where), numberOr(j, "theta", 0.0)};
}

TimedPose timedPose(const json& j, const std::string& where) {
  if (!j.is_object()) throw FieldProblem(where + ": not an object");
  return {numberOr(j, "t", 0.0), number(j, "x", where), number(j, "y", where), numberOr(j, "theta", 0.0)};
}

json poseJson(const Pose& p) { return {{"x", p.x}, {"y", p.y}, {"theta", p.theta}}; }

bool finite(const Pose& p) { return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.theta); }

Error protocol(const std::string& what) {
  Error e;
  e.kind = ErrorKind::Protocol;
  e.detail = what;
  return e;
}

}  // namespace

std::string checkRequest(const PlanRequest& r) {
  if (!finite(r.robot)) return "robot pose is not finite";
  for (const auto& s : r.history) {
    if (!std::isfinite(s.t) || !std::isfinite(s.x) || !std::isfinite(s.y) || (s.theta && !std::isfinite(*s.theta))) {
      return "a history sample is not finite";
    }
  }
  for (const auto& s : r.prediction) {
    if (!std::isfinite(s.t) || !std::isfinite(s.x) || !std::isfinite(s.y) || !std::isfinite(s.theta)) {
      return "a prediction sample is not finite";
    }
  }
  if (r.map_id && !isValidMapId(*r.map_id)) return "map id '" + *r.map_id + "' is not a valid map id";
  return {};
}

json toJson(const PlanRequest& r) {
  json history = json::array();
  for (const auto& s : r.history) {
    json o = {{"t", s.t}, {"x", s.x}, {"y", s.y}};
    if (s.theta) o["theta"] = *s.theta;
    history.push_back(std::move(o));
  }
  json human = {{"history", std::move(history)}};
  if (!r.prediction.empty()) {
    json prediction = json::array();
    for (const auto& s : r.prediction) {
      prediction.push_back({{"t", s.t}, {"x", s.x}, {"y", s.y}, {"theta", s.theta}});
    }
    human["prediction"] = std::move(prediction);
  }
  json j = {{"robot", poseJson(r.robot)}, {"human", std::move(human)}};
  if (r.map_id) j["map"] = {{"id", *r.map_id}};
  json o = json::object();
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
  if (!o.empty()) j["options"] = std::move(o);
  return j;
}

json toJson(const OccupancyGridMap& m) {
  json data = json::array();
  for (std::int8_t v : m.data) data.push_back(static_cast<int>(v));
  return {{"resolution", m.resolution}, {"width", m.width}, {"height", m.height},
          {"origin", poseJson(m.origin)}, {"data", std::move(data)}};
}

Result<PlanAnswer> parsePlanAnswer(const json& j) {
  try {
    if (!j.is_object()) throw FieldProblem("answer: not an object");
    PlanAnswer a;
    const std::string status = stringOr(j, "status");
    if (status == "ok") {
      a.ok = true;
    } else if (status != "no_goal") {
      throw FieldProblem("/status: expected \"ok\" or \"no_goal\", got '" + status + "'");
    }
    a.reason = stringOr(j, "reason");
    if (auto g = j.find("goal"); g != j.end() && !g->is_null()) a.goal = pose(*g, "/goal");
    if (a.ok && !a.goal) throw FieldProblem("/goal: missing with status ok");
    a.value = numberOr(j, "value", 0.0);
    if (auto p = j.find("path"); p != j.end() && p->is_array()) {
      for (std::size_t i = 0; i < p->size(); ++i) a.path.push_back(pose((*p)[i], "/path/" + std::to_string(i)));
    }
    if (auto p = j.find("human_prediction"); p != j.end() && p->is_array()) {
      for (std::size_t i = 0; i < p->size(); ++i) {
        a.human_prediction.push_back(timedPose((*p)[i], "/human_prediction/" + std::to_string(i)));
      }
    }
    if (auto t = j.find("tree"); t != j.end() && t->is_object()) {
      if (auto n = t->find("nodes"); n != t->end() && n->is_array()) {
        a.tree.reserve(n->size());
        for (std::size_t i = 0; i < n->size(); ++i) {
          const json& e = (*n)[i];
          const std::string where = "/tree/nodes/" + std::to_string(i);
          if (!e.is_object()) throw FieldProblem(where + ": not an object");
          TreeNode node;
          node.id = static_cast<int>(number(e, "id", where));
          auto parent = e.find("parent");
          node.parent = (parent != e.end() && parent->is_number()) ? parent->get<int>() : -1;
          node.depth = static_cast<int>(numberOr(e, "depth", 0));
          if (auto act = e.find("action"); act != e.end() && act->is_number()) node.action = act->get<double>();
          node.robot = pose(object(e, "robot", where), where + "/robot");
          if (auto h = e.find("human"); h != e.end() && h->is_object()) node.human = timedPose(*h, where + "/human");
          node.visits = static_cast<int>(numberOr(e, "visits", 0));
          node.value = numberOr(e, "value", 0.0);
          const std::string s = stringOr(e, "status", "ok");
          node.status = s == "collision" ? NodeStatus::Collision
                        : s == "occluded" ? NodeStatus::Occluded
                                          : NodeStatus::Ok;
          a.tree.push_back(node);
        }
      }
    }
    if (auto s = j.find("stats"); s != j.end() && s->is_object()) {
      a.stats.expansions = static_cast<int>(numberOr(*s, "expansions", 0));
      a.stats.nodes = static_cast<int>(numberOr(*s, "nodes", 0));
      a.stats.collisions = static_cast<int>(numberOr(*s, "collisions", 0));
      a.stats.occlusions = static_cast<int>(numberOr(*s, "occlusions", 0));
      a.stats.plan_ms = numberOr(*s, "plan_ms", 0.0);
      a.stats.map_cache = stringOr(*s, "map_cache");
    }
    if (auto m = j.find("map"); m != j.end() && m->is_object()) {
      a.map = MapRef{stringOr(*m, "id"), static_cast<std::int64_t>(numberOr(*m, "version", 0))};
    }
    return a;
  } catch (const std::exception& e) {  // FieldProblem, or a json type error on an odd document
    return protocol(e.what());
  }
}

Result<MapInfo> parseMapInfo(const json& j) {
  try {
    if (!j.is_object()) throw FieldProblem("map: not an object");
    MapInfo m;
    m.id = stringOr(j, "id");
    if (m.id.empty()) throw FieldProblem("/id: missing");
    m.kind = stringOr(j, "kind");
    m.resolution = numberOr(j, "resolution", 0.0);
    m.width = static_cast<int>(numberOr(j, "width", 0));
    m.height = static_cast<int>(numberOr(j, "height", 0));
    if (auto o = j.find("origin"); o != j.end() && o->is_object()) m.origin = pose(*o, "/origin");
    m.bytes = static_cast<std::int64_t>(numberOr(j, "bytes", 0));
    m.version = static_cast<std::int64_t>(numberOr(j, "version", 0));
    if (auto l = j.find("loaded"); l != j.end() && l->is_boolean()) m.loaded = l->get<bool>();
    return m;
  } catch (const std::exception& e) {
    return protocol(e.what());
  }
}

Result<std::vector<MapInfo>> parseMapList(const json& j) {
  // Accept a bare array or {"maps": [...]}.
  const json* list = &j;
  if (j.is_object()) {
    auto it = j.find("maps");
    if (it == j.end()) return protocol("/maps: missing");
    list = &*it;
  }
  if (!list->is_array()) return protocol("/maps: not an array");
  std::vector<MapInfo> out;
  for (const auto& e : *list) {
    auto m = parseMapInfo(e);
    if (!m) return m.error();
    out.push_back(std::move(*m));
  }
  return out;
}

void readProblem(const json& j, Error& error) {
  if (!j.is_object()) return;
  error.type = stringOr(j, "type");
  error.title = stringOr(j, "title");
  error.detail = stringOr(j, "detail");
  if (auto rid = j.find("request_id"); rid != j.end() && rid->is_string() && error.request_id.empty()) {
    error.request_id = rid->get<std::string>();
  }
  if (auto errs = j.find("errors"); errs != j.end() && errs->is_array()) {
    for (const auto& e : *errs) {
      if (!e.is_object()) continue;
      error.errors.push_back({stringOr(e, "pointer"), stringOr(e, "message")});
    }
  }
}

}  // namespace followahead::client
