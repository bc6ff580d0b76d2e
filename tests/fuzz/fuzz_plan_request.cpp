// Fuzzes POST /v1/plan below HTTP with the server library's own functions: decodePlanRequest (JSON parse,
// plan-request schema, semantic checks), then Planner::plan with a small budget in free space or, when the
// request names a map, on a real example map, then planResponseJson.
// Properties: decodePlanRequest never throws; an accepted query plans without std::invalid_argument (the
// server would answer 422 for a request it had already accepted); every 200 answer is valid JSON that
// satisfies schemas/plan-response.schema.json; a problem is a 400 or 422 with at least a detail.
#include <cstdio>
#include <cstdlib>
#include <memory>

#include <nlohmann/json.hpp>

#include "followahead/io/map_io.hpp"
#include "followahead/mcts.hpp"
#include "followahead/server/plan_api.hpp"
#include "followahead/server/problem.hpp"
#include "followahead/server/schema_validator.hpp"
#include "fuzz_common.hpp"

using namespace followahead;
using namespace followahead::server;

namespace {
constexpr int kMaxExpansions = 20000;  // fa-server's default cap
constexpr int kFuzzExpansions = 40;    // the plan itself is bounded much lower to keep executions fast

struct Fixture {
  SchemaValidator validator;
  std::shared_ptr<const QNet> qnet = std::make_shared<const QNet>(fuzz::smallWeights());
  Planner planner{qnet};
  PlanResult result;
  FreeSpace free_space;
  std::unique_ptr<OccupancyGrid> map;
};
Fixture* g = nullptr;

[[noreturn]] void fail(const char* what, const std::string& detail) {
  std::fprintf(stderr, "fuzz_plan_request: %s: %s\n", what, detail.c_str());
  std::abort();
}
}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  g = new Fixture;
  g->map = std::make_unique<OccupancyGrid>(
      io::loadMapServerMap(std::string(FA_SOURCE_DIR) + "/examples/maps/turtlebot3_world.yaml"));
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  PlanQuery query;
  std::optional<Problem> problem;
  try {
    problem = decodePlanRequest(fuzz::bytes(data, size), g->validator, kMaxExpansions, query);
  } catch (const std::exception& e) {
    fail("decodePlanRequest threw", e.what());
  }
  if (problem) {
    const int status = httpStatus(problem->kind);
    if (status != 400 && status != 422) fail("unexpected problem status", std::to_string(status));
    if (problem->detail.empty()) fail("problem without detail", problemTitle(problem->kind));
    return 0;
  }
  const World& world = query.map_id ? static_cast<const World&>(*g->map) : g->free_space;
  StopCondition stop;
  stop.max_expansions = std::min(query.expansions, kFuzzExpansions);
  PlanStatus status{};
  try {
    status = g->planner.plan(query.request, world, query.config, stop, g->result);
  } catch (const std::invalid_argument& e) {
    fail("an accepted request failed SearchConfig::validate", e.what());
  }
  if (problemFor(status)) return 0;  // InvalidRequest: the server answers a problem with the reason
  PlanMapInfo info;
  if (query.map_id) info = {*query.map_id, 1, "hit"};
  const std::string body = planResponseJson(g->result, query.tree, info, 1.0);
  nlohmann::json doc;
  if (auto p = parseJsonBody(body, doc)) fail("the 200 answer is not JSON", p->detail + "\n" + body);
  const auto errors = g->validator.validate("plan-response.schema.json", doc);
  if (!errors.empty())
    fail("the 200 answer breaks the schema",
         errors.front().pointer + ": " + errors.front().detail + "\n" + body);
  return 0;
}
