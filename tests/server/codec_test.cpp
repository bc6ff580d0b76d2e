// The API's one codec (followahead/api/codec.hpp) as fa-server and the client use it: every document written
// by one side is read back by the other to the same values and satisfies its schema; readers name the bad
// field.
#include <cmath>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "followahead/api/codec.hpp"
#include "followahead/server/plan_api.hpp"
#include "followahead/server/schema_validator.hpp"

namespace {

using namespace followahead;
using nlohmann::json;

const server::SchemaValidator& schemas() {
  static const server::SchemaValidator v;
  return v;
}

void expectValid(const std::string& schema, const std::string& text) {
  for (const auto& e : schemas().validate(schema, json::parse(text)))
    ADD_FAILURE() << schema << ": " << e.pointer << ": " << e.detail;
}

bool hasPointer(const std::vector<api::FieldError>& errors, const std::string& pointer) {
  for (const auto& e : errors)
    if (e.pointer == pointer) return true;
  return false;
}

api::PlanRequest fullRequest() {
  api::PlanRequest r;
  r.robot = {1.5, -2.25, 0.5};
  r.history = {{10.0, 0.0, 0.0, std::nullopt}, {10.5, 0.3, 0.1, 0.2}};
  r.prediction = {{10.5, 0.3, 0.1, 0.2}, {11.0, 0.6, 0.2, 0.2}};
  r.map_id = "house_2.v1";
  r.people = {{3.0, -1.0, std::nullopt, std::nullopt, std::nullopt}, {4.5, 0.5, 0.4, 1.0, -0.5}};
  api::PlanOptions& o = r.options;
  o.method = "mcts";
  o.expansions = 250;
  o.deadline_ms = 40.5;
  o.depth = 5;
  o.exploration = 2.0;
  o.time_step = 0.4;
  o.step_length = 0.25;
  o.predictor = "ctrv";
  o.robot_radius = 0.35;
  o.safety_margin = 0.1;
  o.tree = "path";
  o.seed = 9223372036854775807ULL;  // the largest the schema takes (valijson reads integers as int64)
  return r;
}

// Method lead's options and the request's `now`, with everything else left to the server.
api::PlanRequest leadRequest() {
  api::PlanRequest r;
  r.robot = {0.0, 0.0, 0.0};
  r.history = {{10.0, 1.0, 0.0, std::nullopt}, {10.5, 1.3, 0.0, std::nullopt}};
  r.now = 11.25;
  api::PlanOptions& o = r.options;
  o.max_speed = 0.9;
  o.acceleration = 0.5;
  o.lead_distance = 1.2;
  o.leaf = "rollout";
  o.map_aware_prediction = false;
  o.person_spread = 0.2;
  o.person_spread_rate = 0.1;
  o.reward_floor = -3.0;
  o.keep_pace = false;
  o.follow_behind = false;
  o.formation_tail = false;     // not the default (true), so that a value ignored shows
  o.person_radius = 0.4;        // nor this (0.25)
  o.occlusion_penalty = 2.0;    // nor this (0)
  o.person_margin_cost = 30.0;  // nor this (20)
  o.heading_hold = 0.3;         // nor this (0.8)
  o.leaf_near_obstacles = 0.6;  // nor this (0.35)
  return r;
}

// What the client sends is what the server decodes: the same values, in the planner's structs.
TEST(Codec, APlanRequestTheClientWritesIsTheQueryTheServerPlans) {
  const api::PlanRequest sent = fullRequest();
  const std::string text = api::toJson(sent).dump();
  expectValid("plan-request.schema.json", text);
  server::PlanQuery q;
  ASSERT_FALSE(server::decodePlanRequest(text, schemas(), 20000, q));
  EXPECT_DOUBLE_EQ(q.request.robot.y, -2.25);
  ASSERT_EQ(q.request.history.size(), 2u);
  EXPECT_FALSE(q.request.history[0].theta);
  EXPECT_DOUBLE_EQ(*q.request.history[1].theta, 0.2);
  ASSERT_EQ(q.request.prediction.size(), 2u);
  EXPECT_DOUBLE_EQ(q.request.prediction[1].t, 11.0);
  EXPECT_EQ(q.map_id, std::optional<std::string>("house_2.v1"));
  ASSERT_EQ(q.request.people.size(), 2u);
  EXPECT_DOUBLE_EQ(q.request.people[0].radius, 0.25) << "unset: the default body";
  EXPECT_DOUBLE_EQ(q.request.people[1].x, 4.5);
  EXPECT_DOUBLE_EQ(q.request.people[1].radius, 0.4);
  EXPECT_DOUBLE_EQ(q.request.people[1].vx, 1.0);
  EXPECT_DOUBLE_EQ(q.request.people[1].vy, -0.5);
  EXPECT_DOUBLE_EQ(q.request.people[0].vx, 0.0) << "no velocity: standing";
  EXPECT_EQ(q.config.method, SearchMethod::Mcts);
  EXPECT_EQ(q.expansions, 250);
  EXPECT_DOUBLE_EQ(*q.deadline_ms, 40.5);
  EXPECT_EQ(q.config.max_depth, 5);
  EXPECT_DOUBLE_EQ(q.config.exploration, 2.0);
  EXPECT_DOUBLE_EQ(q.config.time_step, 0.4);
  EXPECT_DOUBLE_EQ(q.config.step_length, 0.25);
  EXPECT_EQ(q.config.predictor, PredictorKind::Ctrv);
  EXPECT_DOUBLE_EQ(q.config.robot_radius, 0.35);
  EXPECT_DOUBLE_EQ(q.config.safety_margin, 0.1);
  EXPECT_EQ(q.tree, server::TreeOutput::Path);
  EXPECT_EQ(q.config.seed, 9223372036854775807ULL);

  auto back = api::planRequestFromJson(json::parse(text));
  ASSERT_TRUE(back);
  EXPECT_EQ(api::toJson(*back).dump(), text) << "read and written again, the same document";
  // Unset options stay out of the request: the server's defaults apply.
  EXPECT_FALSE(api::toJson(api::PlanRequest{}).contains("options"));
}

// Without a method the server plans with lead and the cv predictor; the paper's methods keep its linear one.
TEST(Codec, LeadIsTheDefaultAndItsOptionsReachThePlanner) {
  const std::string text = api::toJson(leadRequest()).dump();
  expectValid("plan-request.schema.json", text);
  server::PlanQuery q;
  ASSERT_FALSE(server::decodePlanRequest(text, schemas(), 20000, q));
  EXPECT_EQ(q.config.method, SearchMethod::Lead);
  EXPECT_EQ(q.config.predictor, PredictorKind::Cv);
  EXPECT_DOUBLE_EQ(q.config.max_speed, 0.9);
  EXPECT_DOUBLE_EQ(q.config.acceleration, 0.5);
  EXPECT_DOUBLE_EQ(q.config.lead_distance, 1.2);
  EXPECT_EQ(q.config.leaf, LeafValue::Rollout);
  EXPECT_FALSE(q.config.map_aware_prediction);
  EXPECT_DOUBLE_EQ(q.config.person_spread, 0.2);
  EXPECT_DOUBLE_EQ(q.config.person_spread_rate, 0.1);
  EXPECT_DOUBLE_EQ(q.config.reward_floor, -3.0);
  EXPECT_FALSE(q.config.keep_pace);
  EXPECT_FALSE(q.config.follow_behind);
  EXPECT_FALSE(q.config.formation_tail);
  EXPECT_DOUBLE_EQ(q.config.person_radius, 0.4);
  EXPECT_DOUBLE_EQ(q.config.occlusion_penalty, 2.0);
  EXPECT_DOUBLE_EQ(q.config.person_margin_cost, 30.0);
  EXPECT_DOUBLE_EQ(q.config.heading_hold, 0.3);
  EXPECT_DOUBLE_EQ(q.config.leaf_near_obstacles, 0.6);
  EXPECT_EQ(q.request.now, std::optional<double>(11.25));
  auto back = api::planRequestFromJson(json::parse(text));
  ASSERT_TRUE(back);
  EXPECT_EQ(api::toJson(*back).dump(), text);

  api::PlanRequest paper = leadRequest();
  paper.options = {};
  paper.options.method = "mcts_drl";
  ASSERT_FALSE(server::decodePlanRequest(api::toJson(paper).dump(), schemas(), 20000, q));
  EXPECT_EQ(q.config.method, SearchMethod::MctsDrl);
  EXPECT_EQ(q.config.predictor, PredictorKind::Linear);
  paper.options.predictor = "cv";
  ASSERT_FALSE(server::decodePlanRequest(api::toJson(paper).dump(), schemas(), 20000, q));
  EXPECT_EQ(q.config.predictor, PredictorKind::Cv);

  // A track older than the planner takes answers 422 at /now; an unknown leaf is the schema's 400.
  api::PlanRequest stale = leadRequest();
  stale.now = 10.5 + kMaxHistoryAge + 1.0;
  auto problem = server::decodePlanRequest(api::toJson(stale).dump(), schemas(), 20000, q);
  ASSERT_TRUE(problem);
  EXPECT_EQ(problem->kind, server::ProblemKind::Unprocessable);
  EXPECT_EQ(problem->errors.at(0).pointer, "/now");
  json bad_leaf = api::toJson(leadRequest());
  bad_leaf["options"]["leaf"] = "oracle";
  problem = server::decodePlanRequest(bad_leaf.dump(), schemas(), 20000, q);
  ASSERT_TRUE(problem);
  EXPECT_EQ(problem->kind, server::ProblemKind::SchemaViolation);
  EXPECT_EQ(problem->errors.at(0).pointer, "/options/leaf");
  // Above eq. 1's own floor of -1 the search would value a step out of sight above a visible one.
  json high_floor = api::toJson(leadRequest());
  high_floor["options"]["reward_floor"] = -0.5;
  problem = server::decodePlanRequest(high_floor.dump(), schemas(), 20000, q);
  ASSERT_TRUE(problem);
  EXPECT_EQ(problem->errors.at(0).pointer, "/options/reward_floor");
  json big_body = api::toJson(leadRequest());
  big_body["options"]["person_radius"] = 1.5;
  problem = server::decodePlanRequest(big_body.dump(), schemas(), 20000, q);
  ASSERT_TRUE(problem);
  EXPECT_EQ(problem->kind, server::ProblemKind::SchemaViolation);
  EXPECT_EQ(problem->errors.at(0).pointer, "/options/person_radius");
  json negative_penalty = api::toJson(leadRequest());
  negative_penalty["options"]["occlusion_penalty"] = -1.0;
  problem = server::decodePlanRequest(negative_penalty.dump(), schemas(), 20000, q);
  ASSERT_TRUE(problem);
  EXPECT_EQ(problem->kind, server::ProblemKind::SchemaViolation);
  EXPECT_EQ(problem->errors.at(0).pointer, "/options/occlusion_penalty");
  json free_margin = api::toJson(leadRequest());
  free_margin["options"]["person_margin_cost"] = 0.5;  // below 1: cheaper than open floor
  problem = server::decodePlanRequest(free_margin.dump(), schemas(), 20000, q);
  ASSERT_TRUE(problem);
  EXPECT_EQ(problem->kind, server::ProblemKind::SchemaViolation);
  EXPECT_EQ(problem->errors.at(0).pointer, "/options/person_margin_cost");
  json hold_all = api::toJson(leadRequest());
  hold_all["options"]["heading_hold"] = 4.0;  // beyond pi: every walker would stand
  problem = server::decodePlanRequest(hold_all.dump(), schemas(), 20000, q);
  ASSERT_TRUE(problem);
  EXPECT_EQ(problem->kind, server::ProblemKind::SchemaViolation);
  EXPECT_EQ(problem->errors.at(0).pointer, "/options/heading_hold");
  json leaf_above = api::toJson(leadRequest());
  leaf_above["options"]["leaf_near_obstacles"] = 1.5;  // a share of the leaf: at most all of it
  problem = server::decodePlanRequest(leaf_above.dump(), schemas(), 20000, q);
  ASSERT_TRUE(problem);
  EXPECT_EQ(problem->kind, server::ProblemKind::SchemaViolation);
  EXPECT_EQ(problem->errors.at(0).pointer, "/options/leaf_near_obstacles");
}

TEST(Codec, TheApisRulesAreOnePlaceForBothSides) {
  api::PlanRequest r = fullRequest();
  EXPECT_TRUE(api::checkPlanRequest(r).empty());
  r.history[1].t = 10.0;
  EXPECT_TRUE(hasPointer(api::checkPlanRequest(r), "/human/history/1/t"));
  r = fullRequest();
  r.robot.x = std::nan("");
  EXPECT_TRUE(hasPointer(api::checkPlanRequest(r), "/robot"));
  r = fullRequest();
  r.prediction.clear();
  r.history.pop_back();
  EXPECT_TRUE(hasPointer(api::checkPlanRequest(r), "/human/history"));
  r = fullRequest();
  r.history[1].t = 1e308;  // found by fuzzing: the line fit overflowed to NaN positions
  EXPECT_TRUE(hasPointer(api::checkPlanRequest(r), "/human/history/1/t"));
  r = fullRequest();
  r.now = -2e12;
  EXPECT_TRUE(hasPointer(api::checkPlanRequest(r), "/now"));
  r = fullRequest();
  r.history[0].x = 2e6;
  EXPECT_TRUE(hasPointer(api::checkPlanRequest(r), "/human/history/0"));
  r = fullRequest();
  r.map_id = "../etc";
  EXPECT_TRUE(hasPointer(api::checkPlanRequest(r), "/map/id"));
  r = fullRequest();
  r.people[1].y = std::nan("");
  EXPECT_TRUE(hasPointer(api::checkPlanRequest(r), "/people/1"));
  r = fullRequest();
  r.people[0].x = -3e6;
  EXPECT_TRUE(hasPointer(api::checkPlanRequest(r), "/people/0"));
  for (double bad : {0.0, -0.1, 2.5}) {
    r = fullRequest();
    r.people[1].radius = bad;
    EXPECT_TRUE(hasPointer(api::checkPlanRequest(r), "/people/1/radius")) << bad;
  }
  r = fullRequest();
  r.people[1].vy.reset();
  EXPECT_TRUE(hasPointer(api::checkPlanRequest(r), "/people/1")) << "a velocity is both components";
  r = fullRequest();
  r.people[1].vx = std::nan("");
  EXPECT_TRUE(hasPointer(api::checkPlanRequest(r), "/people/1/vx"));
  // The server gives the same rules as 422 problems with the same pointer.
  r = fullRequest();
  r.history[1].t = 10.0;
  server::PlanQuery q;
  const auto p = server::decodePlanRequest(api::toJson(r).dump(), schemas(), 20000, q);
  ASSERT_TRUE(p);
  EXPECT_EQ(p->kind, server::ProblemKind::Unprocessable);
  EXPECT_TRUE(hasPointer(p->errors, "/human/history/1/t"));
}

// What the server writes for a plan, the client reads back to the same values (6 decimals).
TEST(Codec, APlanAnswerTheServerWritesIsWhatTheClientReads) {
  PlanResult r;
  r.status = PlanStatus::Ok;
  r.goal = {1.25, -0.5, 0.785398};
  r.goal_node = 2;
  r.value = 0.4321;
  r.path = {{0, 0, 0}, {0.3, 0, 0}, r.goal};
  r.human_prediction = {{10.0, 1.0, 2.0, 0.0}, {10.5, 1.3, 2.0, 0.1}};
  for (int i = 0; i < 3; ++i) {
    Node n;
    n.robot = r.path[static_cast<std::size_t>(i)];
    n.human = {1.0 + 0.3 * i, 2.0, 0.1};
    n.parent = i - 1;
    n.action = static_cast<std::int8_t>(i == 0 ? -1 : 1);
    n.depth = static_cast<std::uint8_t>(i);
    n.visits = static_cast<std::uint32_t>(3 - i);
    n.value = 0.9 * (3 - i);
    n.status = i == 1 ? NodeStatus::Occluded : NodeStatus::Ok;
    r.tree.add(n);
  }
  r.stats = {42, 3, 1, 1, 0, true, false};
  const std::string text = server::planResponseJson(r, server::TreeOutput::Full, {"house", 7, "hit"}, 0.625);
  expectValid("plan-response.schema.json", text);
  auto a = api::planAnswerFromJson(json::parse(text));
  ASSERT_TRUE(a) << a.errors().front().pointer << ": " << a.errors().front().detail;
  EXPECT_TRUE(a->ok);
  EXPECT_DOUBLE_EQ(a->goal->theta, 0.785398);
  EXPECT_NEAR(a->value, 0.4321, 1e-6);
  ASSERT_EQ(a->path.size(), 3u);
  ASSERT_EQ(a->human_prediction.size(), 2u);
  EXPECT_DOUBLE_EQ(a->human_prediction[1].t, 10.5);
  ASSERT_TRUE(a->has_tree);
  ASSERT_EQ(a->tree.size(), 3u);
  EXPECT_EQ(a->tree[0].parent, -1);
  EXPECT_FALSE(a->tree[0].action);
  EXPECT_EQ(a->tree[2].action, std::optional<int>(1));
  EXPECT_EQ(a->tree[1].status, api::NodeStatus::Occluded);
  EXPECT_NEAR(a->tree[1].value, 0.9, 1e-6);  // w / n
  EXPECT_DOUBLE_EQ(a->tree[2].human.x, 1.6);
  EXPECT_EQ(a->stats.expansions, 42);
  EXPECT_TRUE(a->stats.stopped_by_deadline);
  EXPECT_EQ(a->stats.map_cache, "hit");
  EXPECT_DOUBLE_EQ(a->stats.plan_ms, 0.625);
  ASSERT_TRUE(a->map);
  EXPECT_EQ(a->map->version, 7);
  EXPECT_EQ(api::planAnswerJson(*a), text) << "read and written again, the same bytes";

  const std::string none = server::planResponseJson(r, server::TreeOutput::None, {}, 0.0);
  auto b = api::planAnswerFromJson(json::parse(none));
  ASSERT_TRUE(b);
  EXPECT_FALSE(b->has_tree);
  EXPECT_FALSE(b->map);
}

TEST(Codec, MapsProblemsAndInfoRoundTrip) {
  api::MapInfo m{"room", "grid", "yaml", 0.05, 40, 30, api::Pose{-1, -2, 0.5}, 1234, 5678, 3, true};
  api::MapInfo octo{"tower",      "octomap", "bt",         0.1, std::nullopt, std::nullopt,
                    std::nullopt, 99,        std::nullopt, 1,   false};
  const std::string list = api::mapListJson({m, octo}).dump();
  expectValid("map-list.schema.json", list);
  EXPECT_EQ(list.rfind(R"({"maps":[{"id":"room","kind":"grid","format":"yaml")", 0), 0u)
      << "in the schema's order";
  auto back = api::mapListFromJson(json::parse(list));
  ASSERT_TRUE(back);
  ASSERT_EQ(back->size(), 2u);
  EXPECT_EQ((*back)[0].memory_bytes, std::optional<std::int64_t>(5678));
  EXPECT_EQ((*back)[0].origin->y, -2);
  EXPECT_FALSE((*back)[1].width);
  EXPECT_EQ(api::mapListJson(*back).dump(), list);

  api::OccupancyGridMap g{0.1, 3, 2, {0, 0, 0}, {0, 100, -1, 0, 0, 50}};
  const std::string grid = api::toJson(g).dump();
  expectValid("map-upload.schema.json", grid);
  auto gb = api::occupancyGridFromJson(json::parse(grid));
  ASSERT_TRUE(gb);
  EXPECT_EQ(gb->data, g.data);
  json wrong = json::parse(grid);
  wrong["width"] = 4;
  auto bad = api::occupancyGridFromJson(wrong);
  ASSERT_FALSE(bad);
  EXPECT_TRUE(hasPointer(bad.errors(), "/data"));

  const server::Problem problem{server::ProblemKind::Unprocessable,
                                "history not increasing",
                                {{"/human/history/1/t", "must be after /human/history/0/t"}},
                                {}};
  const std::string text = api::problemJson(server::toApi(problem, "/v1/plan", "r-1"));
  expectValid("problem.schema.json", text);
  const json doc = json::parse(text);
  EXPECT_EQ(doc["errors"][0]["detail"], "must be after /human/history/0/t");
  EXPECT_EQ(doc["errors"][0]["message"], doc["errors"][0]["detail"]) << "the deprecated copy";
  auto p = api::problemFromJson(doc);
  ASSERT_TRUE(p);
  EXPECT_EQ(p->status, 422);
  EXPECT_EQ(p->request_id, "r-1");
  EXPECT_EQ(p->errors[0].pointer, "/human/history/1/t");
  // A 0.1 server's problem (message, no detail) is still read.
  auto old =
      api::problemFromJson(json::parse(R"({"status":400,"errors":[{"pointer":"/x","message":"bad"}]})"));
  ASSERT_TRUE(old);
  EXPECT_EQ(old->errors[0].detail, "bad");

  api::Info info;
  info.version = "0.1.0";
  info.weights.sha256 = std::string(64, 'a');
  info.weights.layers = {{4, 64, "tanh"}, {64, 3, "identity"}};
  info.planner.method = "mcts_drl";
  info.planner.action_turns = {-0.5, 0, 0.5};
  info.limits.max_expansions = 20000;
  info.map_writes = true;
  const std::string info_text = api::toJson(info).dump();
  expectValid("info.schema.json", info_text);
  auto ib = api::infoFromJson(json::parse(info_text));
  ASSERT_TRUE(ib);
  EXPECT_EQ(ib->weights.layers[1].activation, "identity");
  EXPECT_EQ(ib->planner.action_turns.size(), 3u);
  EXPECT_TRUE(ib->map_writes);
}

TEST(Codec, ReadersNameTheBadFieldAndNeverThrow) {
  auto r =
      api::planRequestFromJson(json::parse(R"({"robot":{"x":"a","y":0},"human":{"history":[{"t":0}]}})"));
  ASSERT_FALSE(r);
  EXPECT_TRUE(hasPointer(r.errors(), "/robot/x"));
  EXPECT_TRUE(hasPointer(r.errors(), "/robot/theta"));
  EXPECT_TRUE(hasPointer(r.errors(), "/human/history/0/x"));
  for (const char* doc : {"null", "[]", "1", R"({"tree":5})", R"({"status":"ok","goal":[1]})",
                          R"({"status":"ok","goal":{"x":0,"y":0,"theta":0},"tree":{"nodes":[7]}})"}) {
    SCOPED_TRACE(doc);
    EXPECT_FALSE(api::planAnswerFromJson(json::parse(doc)));
  }
  EXPECT_FALSE(api::mapInfoFromJson(json::parse(R"({"id":3})")));
  EXPECT_FALSE(api::mapListFromJson(json::parse(R"({"maps":{}})")));
  EXPECT_FALSE(api::occupancyGridFromJson(json::parse(
      R"({"resolution":0.1,"width":1,"height":1,"origin":{"x":0,"y":0,"theta":0},"data":[101]})")));
  EXPECT_TRUE(api::validMapId("a.b-c_9"));
  EXPECT_FALSE(api::validMapId(".hidden"));
  EXPECT_EQ(api::pointerToken("a/b~c"), "a~1b~0c");
}

}  // namespace
