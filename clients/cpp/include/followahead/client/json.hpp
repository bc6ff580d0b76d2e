#pragma once

#include <string>

#include <nlohmann/json.hpp>

#include "followahead/client/result.hpp"
#include "followahead/client/types.hpp"

// JSON <-> the client's structs, in one place. Parsers never throw: a document that does not match the API
// gives an Error of kind Protocol saying which field is wrong.
namespace followahead::client {

/// Empty when the request can be sent, else why not (non-finite numbers, bad map id).
std::string checkRequest(const PlanRequest& request);

nlohmann::json toJson(const PlanRequest& request);
nlohmann::json toJson(const OccupancyGridMap& map);

Result<PlanAnswer> parsePlanAnswer(const nlohmann::json& j);
Result<MapInfo> parseMapInfo(const nlohmann::json& j);
Result<std::vector<MapInfo>> parseMapList(const nlohmann::json& j);

/// Fills type/title/detail/errors from an RFC 9457 problem+json body (fields that are missing stay empty).
void readProblem(const nlohmann::json& j, Error& error);

}  // namespace followahead::client
