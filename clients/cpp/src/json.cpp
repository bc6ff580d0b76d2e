#include "followahead/client/json.hpp"

#include "followahead/api/codec.hpp"

namespace followahead::client {
namespace {

// The first field error as a Protocol error: "<pointer>: <what>".
template <class T>
Result<T> protocolOr(api::Decoded<T> decoded) {
  if (decoded) return std::move(decoded.value());
  Error e;
  e.kind = ErrorKind::Protocol;
  const api::FieldError& first = decoded.errors().front();
  e.detail = (first.pointer.empty() ? std::string("answer") : first.pointer) + ": " + first.detail;
  for (const auto& f : decoded.errors()) e.errors.push_back({f.pointer, f.detail});
  return e;
}

}  // namespace

std::string checkRequest(const PlanRequest& request) {
  const auto errors = api::checkPlanRequest(request);
  if (errors.empty()) return {};
  return errors.front().pointer + ": " + errors.front().detail;
}

Result<PlanAnswer> parsePlanAnswer(const nlohmann::json& j) { return protocolOr(api::planAnswerFromJson(j)); }
Result<MapInfo> parseMapInfo(const nlohmann::json& j) { return protocolOr(api::mapInfoFromJson(j)); }
Result<std::vector<MapInfo>> parseMapList(const nlohmann::json& j) {
  return protocolOr(api::mapListFromJson(j));
}

void readProblem(const nlohmann::json& j, Error& error) {
  auto problem = api::problemFromJson(j);
  if (!problem) return;
  error.type = problem->type;
  error.title = problem->title;
  error.detail = problem->detail;
  if (error.request_id.empty()) error.request_id = problem->request_id;
  for (const auto& f : problem->errors) error.errors.push_back({f.pointer, f.detail});
}

}  // namespace followahead::client
