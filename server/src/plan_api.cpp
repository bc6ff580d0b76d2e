#include "followahead/server/plan_api.hpp"

#include <nlohmann/json.hpp>

#include "followahead/api/codec.hpp"
#include "followahead/server/schema_validator.hpp"

namespace followahead::server {
namespace {

Problem unprocessable(std::string pointer, std::string detail) {
  return {ProblemKind::Unprocessable, detail, {{std::move(pointer), detail}}, {}};
}

Problem schemaProblem(std::vector<FieldError> errors) {
  Problem p{ProblemKind::SchemaViolation, "", std::move(errors), {}};
  p.detail = "at '" + p.errors.front().pointer + "': " + p.errors.front().detail;
  return p;
}

Pose2D pose(const api::Pose& p) { return {p.x, p.y, p.theta}; }
api::Pose pose(const Pose2D& p) { return {p.x, p.y, p.theta}; }

api::NodeStatus statusOf(NodeStatus s) {
  switch (s) {
    case NodeStatus::Collision:
      return api::NodeStatus::Collision;
    case NodeStatus::Occluded:
      return api::NodeStatus::Occluded;
    default:
      return api::NodeStatus::Ok;
  }
}

void node(const SearchTree& tree, std::int32_t index, api::TreeNode& out) {
  const Node& n = tree[static_cast<std::size_t>(index)];
  out.id = index;
  out.parent = n.parent;
  out.depth = static_cast<int>(n.depth);
  out.action = n.action < 0 ? std::nullopt : std::optional<int>(n.action);
  out.robot = pose(n.robot);
  out.human = pose(n.human);
  out.visits = static_cast<int>(n.visits);
  out.value = n.visits > 0 ? n.value / n.visits : n.own_value;
  out.status = statusOf(n.status);
}

}  // namespace

std::optional<Problem> parseJsonBody(const std::string& body, nlohmann::json& doc) {
  try {
    doc = nlohmann::json::parse(body);
  } catch (...) {
    return problemFor(std::current_exception());
  }
  return std::nullopt;
}

std::optional<Problem> planQueryFrom(const api::PlanRequest& r, int max_expansions, PlanQuery& out) {
  if (auto errors = api::checkPlanRequest(r); !errors.empty()) {
    Problem p = unprocessable(errors.front().pointer, errors.front().detail);
    p.errors = std::move(errors);
    return p;
  }
  out = PlanQuery{};
  out.request.robot = pose(r.robot);
  out.request.history.reserve(r.history.size());
  for (const auto& s : r.history) out.request.history.push_back({s.t, s.x, s.y, s.theta});
  out.request.prediction.reserve(r.prediction.size());
  for (const auto& s : r.prediction) out.request.prediction.push_back({s.t, s.x, s.y, s.theta});
  out.request.people.reserve(r.people.size());
  for (const auto& q : r.people)
    out.request.people.push_back(
        {q.x, q.y, q.radius.value_or(PersonDisc{}.radius), q.vx.value_or(0.0), q.vy.value_or(0.0)});
  out.map_id = r.map_id;
  if (r.now) {
    if (!r.history.empty() && *r.now > r.history.back().t + kMaxHistoryAge)
      return unprocessable("/now", "the newest history sample is more than " +
                                       std::to_string(static_cast<int>(kMaxHistoryAge)) +
                                       " s older than now: the person's track is stale");
    out.request.now = *r.now;
  }

  const api::PlanOptions& o = r.options;
  SearchConfig& c = out.config;
  c = SearchConfig::lead();
  if (o.method && !parseSearchMethod(*o.method, c.method))
    return unprocessable("/options/method", "no method '" + *o.method + "' (GET /v1/info lists them)");
  // The paper's methods keep the paper's predictor unless one is asked for.
  if (c.method != SearchMethod::Lead) c.predictor = PredictorKind::Linear;
  if (o.predictor && !parsePredictorKind(*o.predictor, c.predictor))
    return unprocessable("/options/predictor", "no predictor '" + *o.predictor + "'");
  if (o.expansions) {
    if (*o.expansions > max_expansions)
      return unprocessable("/options/expansions",
                           "expansions above this server's cap of " + std::to_string(max_expansions));
    if (*o.expansions < 1) return unprocessable("/options/expansions", "expansions must be at least 1");
    out.expansions = *o.expansions;
  }
  out.deadline_ms = o.deadline_ms;
  if (o.depth) c.max_depth = *o.depth;
  if (o.exploration) c.exploration = *o.exploration;
  if (o.time_step) c.time_step = *o.time_step;
  if (o.step_length) c.step_length = *o.step_length;
  if (o.robot_radius) c.robot_radius = *o.robot_radius;
  if (o.safety_margin) c.safety_margin = *o.safety_margin;
  if (o.seed) c.seed = *o.seed;
  if (o.max_speed) c.max_speed = *o.max_speed;
  if (o.acceleration) c.acceleration = *o.acceleration;
  if (o.lead_distance) c.lead_distance = *o.lead_distance;
  if (o.map_aware_prediction) c.map_aware_prediction = *o.map_aware_prediction;
  if (o.person_spread) c.person_spread = *o.person_spread;
  if (o.person_spread_rate) c.person_spread_rate = *o.person_spread_rate;
  if (o.reward_floor) c.reward_floor = *o.reward_floor;
  if (o.keep_pace) c.keep_pace = *o.keep_pace;
  if (o.follow_behind) c.follow_behind = *o.follow_behind;
  if (o.formation_tail) c.formation_tail = *o.formation_tail;
  if (o.person_radius) c.person_radius = *o.person_radius;
  if (o.occlusion_penalty) c.occlusion_penalty = *o.occlusion_penalty;
  if (o.person_margin_cost) c.person_margin_cost = *o.person_margin_cost;
  if (o.heading_hold) c.heading_hold = *o.heading_hold;
  if (o.leaf_near_obstacles) c.leaf_near_obstacles = *o.leaf_near_obstacles;
  if (o.leaf && !parseLeafValue(*o.leaf, c.leaf))
    return unprocessable("/options/leaf", "leaf is one of net, zero, rollout");
  if (o.tree) {
    if (*o.tree == "none") {
      out.tree = TreeOutput::None;
    } else if (*o.tree == "path") {
      out.tree = TreeOutput::Path;
    } else if (*o.tree == "full") {
      out.tree = TreeOutput::Full;
    } else {
      return unprocessable("/options/tree", "tree is one of full, path, none");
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
  if (auto errors = validator.validate("plan-request.schema.json", doc); !errors.empty())
    return schemaProblem(std::move(errors));
  // The schema has passed, so the codec finds nothing; if it does, the two disagree: still a 400, never a
  // crash.
  auto decoded = api::planRequestFromJson(doc);
  if (!decoded) return schemaProblem(decoded.errors());
  return planQueryFrom(decoded.value(), max_expansions, out);
}

void toAnswer(const PlanResult& r, TreeOutput tree, const PlanMapInfo& map, double plan_ms,
              api::PlanAnswer& a) {
  a.ok = r.status == PlanStatus::Ok;
  a.reason = a.ok ? std::string() : r.reason;
  a.goal = a.ok ? std::optional<api::Pose>(pose(r.goal)) : std::nullopt;
  a.value = r.value;
  a.path.resize(r.path.size());
  for (std::size_t i = 0; i < r.path.size(); ++i) a.path[i] = pose(r.path[i]);
  a.human_prediction.resize(r.human_prediction.size());
  for (std::size_t i = 0; i < r.human_prediction.size(); ++i) {
    const TimedPose& p = r.human_prediction[i];
    a.human_prediction[i] = {p.t, p.x, p.y, p.theta};
  }
  a.has_tree = tree != TreeOutput::None;
  a.tree.clear();
  if (tree == TreeOutput::Full) {
    a.tree.resize(r.tree.size());
    for (std::size_t i = 0; i < r.tree.size(); ++i) node(r.tree, static_cast<std::int32_t>(i), a.tree[i]);
  } else if (tree == TreeOutput::Path && !r.tree.empty()) {
    thread_local std::vector<std::int32_t> ids;
    r.tree.pathTo(r.goal_node >= 0 ? r.goal_node : 0, ids);
    a.tree.resize(ids.size());
    for (std::size_t i = 0; i < ids.size(); ++i) node(r.tree, ids[i], a.tree[i]);
  }
  a.stats.expansions = r.stats.expansions;
  a.stats.nodes = r.stats.nodes;
  a.stats.collisions = r.stats.collisions;
  a.stats.occlusions = r.stats.occlusions;
  a.stats.plan_ms = plan_ms;
  a.stats.stopped_by_deadline = r.stats.stopped_by_deadline;
  a.stats.map_cache = map.cache;
  a.map = map.id.empty()
              ? std::nullopt
              : std::optional<api::MapRef>(api::MapRef{map.id, static_cast<std::int64_t>(map.version)});
}

std::string planResponseJson(const PlanResult& result, TreeOutput tree, const PlanMapInfo& map,
                             double plan_ms) {
  thread_local api::PlanAnswer answer;
  toAnswer(result, tree, map, plan_ms, answer);
  return api::planAnswerJson(answer);
}

}  // namespace followahead::server
