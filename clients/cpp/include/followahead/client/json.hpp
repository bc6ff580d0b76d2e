#pragma once

#include <string>

#include <nlohmann/json.hpp>

#include "followahead/client/result.hpp"
#include "followahead/client/types.hpp"

// Requests are written with api::toJson. The client's side of the API codec (followahead/api/codec.hpp, the
// one codec fa-server uses too), with its errors as the client's Error. Parsers never throw: a document that
// does not match the API gives an Error of kind Protocol naming the field's JSON pointer.
namespace followahead::client {

/// Empty when the request can be sent, else why not (the API's rules: api::checkPlanRequest).
std::string checkRequest(const PlanRequest& request);

Result<PlanAnswer> parsePlanAnswer(const nlohmann::json& j);
Result<MapInfo> parseMapInfo(const nlohmann::json& j);
Result<std::vector<MapInfo>> parseMapList(const nlohmann::json& j);

/// Fills type/title/detail/errors from an RFC 9457 problem+json body (fields that are missing stay empty).
void readProblem(const nlohmann::json& j, Error& error);

}  // namespace followahead::client
