#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include <nlohmann/json_fwd.hpp>

#include "followahead/config.hpp"
#include "followahead/plan.hpp"
#include "followahead/server/problem.hpp"

namespace followahead::server {

class SchemaValidator;

enum class TreeOutput { Full, Path, None };

/// A POST /v1/plan body turned into planner structs: the one place where request JSON becomes structs.
struct PlanQuery {
  PlanRequest request;
  SearchConfig config;
  int expansions = 300;
  std::optional<double> deadline_ms;  ///< milliseconds from the start of planning
  TreeOutput tree = TreeOutput::Full;
  std::optional<std::string> map_id;  ///< empty: plan in free space
};

/// Parses `body`, validates it against plan-request.schema.json and checks what the schema cannot (finite
/// numbers, history strictly increasing, >= 2 samples without a prediction, expansions <= max_expansions).
/// Returns the problem (400 or 422) or fills `out`. Never throws on any input.
std::optional<Problem> decodePlanRequest(const std::string& body, const SchemaValidator& validator,
                                         int max_expansions, PlanQuery& out);

/// Same, from an already parsed and schema-valid document.
std::optional<Problem> planQueryFromJson(const nlohmann::json& doc, int max_expansions, PlanQuery& out);

/// What the answer says about the map the plan used.
struct PlanMapInfo {
  std::string id;          ///< empty: free space (the answer's "map" is null)
  std::uint64_t version = 0;
  const char* cache = "none";  ///< "hit" | "miss" | "none"
};

/// The 200 answer (plan-response.schema.json), written straight from the structs by a small hand-rolled writer.
/// `result.status` must be Ok or NoGoal. A non-finite number is written as null (the schema then rejects it).
std::string planResponseJson(const PlanResult& result, TreeOutput tree, const PlanMapInfo& map,
                             double plan_ms);

/// Parses a JSON body into `doc`; a syntax error becomes a MalformedJson problem with the byte offset.
std::optional<Problem> parseJsonBody(const std::string& body, nlohmann::json& doc);

}  // namespace followahead::server
