#pragma once

#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include <nlohmann/json.hpp>

#include "followahead/api/types.hpp"

// The one codec of the API: every document of schemas/ to its struct (types.hpp) and back, for fa-server and
// the client library alike. Writers produce exactly what the schema allows, members in the schema's order
// (ordered_json); readers never throw: a document
// that does not match gives the field errors, each with the RFC 6901 pointer of the offending value.
// Readers check types and the rules of the schema that the structs rely on; fa-server validates the schema in
// full (valijson) before it reads a request, and checks the API's rules (checkPlanRequest) after.
namespace followahead::api {

/// A decoded document or what is wrong with it (at least one error).
template <class T>
class Decoded {
 public:
  Decoded(T value) : v_(std::move(value)) {}                          // NOLINT: implicit on purpose
  Decoded(std::vector<FieldError> errors) : v_(std::move(errors)) {}  // NOLINT
  explicit operator bool() const { return v_.index() == 0; }
  T& value() { return std::get<0>(v_); }
  const T& value() const { return std::get<0>(v_); }
  T* operator->() { return &value(); }
  T& operator*() { return value(); }
  const std::vector<FieldError>& errors() const { return std::get<1>(v_); }

 private:
  std::variant<T, std::vector<FieldError>> v_;
};

// --- POST /v1/plan
// -------------------------------------------------------------------------------------------
nlohmann::ordered_json toJson(const PlanRequest& request);
Decoded<PlanRequest> planRequestFromJson(const nlohmann::json& doc);

/// The API's rules a schema cannot state (the server answers 422 for each; the client refuses to send):
/// finite numbers, history strictly increasing in t and samples at least 1 ms apart, at least 2 samples
/// without a prediction, prediction increasing, positions within 1e6 m of the map origin, a valid map id.
/// Empty when the request is fine.
std::vector<FieldError> checkPlanRequest(const PlanRequest& request);

/// The 200 answer, written by hand into one buffer (fixed-point numbers with at most 6 decimals, memcpy of
/// constant fragments): a full tree of 1000 nodes is 180 KB, and a general JSON writer cost about as much as
/// the plan itself. Non-finite numbers are written as null (the schema then rejects them). Appends to `out`.
void writePlanAnswer(const PlanAnswer& answer, std::string& out);
std::string planAnswerJson(const PlanAnswer& answer);
Decoded<PlanAnswer> planAnswerFromJson(const nlohmann::json& doc);

// --- maps
// ----------------------------------------------------------------------------------------------------
nlohmann::ordered_json toJson(const OccupancyGridMap& map);
/// Also checks that data has width * height values (pointer /data).
Decoded<OccupancyGridMap> occupancyGridFromJson(const nlohmann::json& doc);
nlohmann::ordered_json toJson(const MapInfo& map);
Decoded<MapInfo> mapInfoFromJson(const nlohmann::json& doc);
nlohmann::ordered_json mapListJson(const std::vector<MapInfo>& maps);
/// {"maps": [...]} (a bare array is accepted too).
Decoded<std::vector<MapInfo>> mapListFromJson(const nlohmann::json& doc);

// --- problems and info
// ---------------------------------------------------------------------------------------
/// Invalid UTF-8 (echoed from a bad request) is replaced, never thrown.
std::string problemJson(const Problem& problem);
Decoded<Problem> problemFromJson(const nlohmann::json& doc);
nlohmann::ordered_json toJson(const Info& info);
Decoded<Info> infoFromJson(const nlohmann::json& doc);

// --- names
// ---------------------------------------------------------------------------------------------------
const char* toString(NodeStatus status);
/// True when `id` matches ^[A-Za-z0-9][A-Za-z0-9._-]{0,63}$ (so it is never a path).
bool validMapId(std::string_view id);
/// An RFC 6901 reference token: "~" -> "~0", "/" -> "~1".
std::string pointerToken(std::string_view key);

}  // namespace followahead::api
