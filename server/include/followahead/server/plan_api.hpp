#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include <nlohmann/json_fwd.hpp>

#include "followahead/api/types.hpp"
#include "followahead/config.hpp"
#include "followahead/plan.hpp"
#include "followahead/server/problem.hpp"

// POST /v1/plan between the API's types (followahead/api: the JSON codec) and the planner's structs. The
// only place where a plan request becomes planner structs and a plan result becomes an answer.
namespace followahead::server {

class SchemaValidator;

enum class TreeOutput { Full, Path, None };

/// A POST /v1/plan body as planner structs.
struct PlanQuery {
  PlanRequest request;
  SearchConfig config;
  int expansions = 300;
  std::optional<double> deadline_ms;  ///< milliseconds from the start of planning
  TreeOutput tree = TreeOutput::Full;
  std::optional<std::string> map_id;  ///< empty: plan in free space
};

/// Parses `body`, validates it against plan-request.schema.json, decodes it (api::planRequestFromJson) and
/// checks what the schema cannot (api::checkPlanRequest; expansions <= max_expansions; SearchConfig). Returns
/// the problem (400 or 422) or fills `out`. Never throws on any input.
std::optional<Problem> decodePlanRequest(const std::string& body, const SchemaValidator& validator,
                                         int max_expansions, PlanQuery& out);

/// The API's request as planner structs, with the same checks as decodePlanRequest after the schema.
std::optional<Problem> planQueryFrom(const api::PlanRequest& request, int max_expansions, PlanQuery& out);

/// What the answer says about the map the plan used.
struct PlanMapInfo {
  std::string id;  ///< empty: free space (the answer's "map" is null)
  std::uint64_t version = 0;
  const char* cache = "none";  ///< "hit" | "miss" | "none"
};

/// The 200 answer of a plan whose status is Ok or NoGoal, as the API's type. `answer` is reused: its vectors
/// keep their capacity (a planner thread keeps one).
void toAnswer(const PlanResult& result, TreeOutput tree, const PlanMapInfo& map, double plan_ms,
              api::PlanAnswer& answer);

/// toAnswer, written as JSON (api::writePlanAnswer).
std::string planResponseJson(const PlanResult& result, TreeOutput tree, const PlanMapInfo& map,
                             double plan_ms);

/// Parses a JSON body into `doc`; a syntax error becomes a MalformedJson problem with the byte offset, a
/// number beyond double's range an Unprocessable one.
std::optional<Problem> parseJsonBody(const std::string& body, nlohmann::json& doc);

}  // namespace followahead::server
