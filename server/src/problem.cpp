#include "followahead/server/problem.hpp"

#include <nlohmann/json.hpp>

namespace followahead::server {

int httpStatus(ProblemKind kind) {
  switch (kind) {
    case ProblemKind::MalformedJson:
    case ProblemKind::SchemaViolation:
    case ProblemKind::BadParameter: return 400;
    case ProblemKind::NotFound: return 404;
    case ProblemKind::MethodNotAllowed: return 405;
    case ProblemKind::PayloadTooLarge: return 413;
    case ProblemKind::UnsupportedMediaType: return 415;
    case ProblemKind::Unprocessable: return 422;
    case ProblemKind::Overloaded:
    case ProblemKind::ShuttingDown: return 503;
    case ProblemKind::Internal: return 500;
  }
  return 500;
}

const char* problemTitle(ProblemKind kind) {
  switch (kind) {
    case ProblemKind::MalformedJson: return "Malformed JSON";
    case ProblemKind::SchemaViolation: return "Request does not match the schema";
    case ProblemKind::BadParameter: return "Bad parameter";
    case ProblemKind::NotFound: return "Not found";
    case ProblemKind::MethodNotAllowed: return "Method not allowed";
    case ProblemKind::PayloadTooLarge: return "Payload too large";
    case ProblemKind::UnsupportedMediaType: return "Unsupported media type";
    case ProblemKind::Unprocessable: return "Request cannot be planned";
    case ProblemKind::Overloaded: return "Too many requests in flight";
    case ProblemKind::ShuttingDown: return "Shutting down";
    case ProblemKind::Internal: return "Internal error";
  }
  return "Internal error";
}

std::string problemType(ProblemKind kind) {
  const char* slug = "internal";
  switch (kind) {
    case ProblemKind::MalformedJson: slug = "malformed-json"; break;
    case ProblemKind::SchemaViolation: slug = "schema-violation"; break;
    case ProblemKind::BadParameter: slug = "bad-parameter"; break;
    case ProblemKind::NotFound: slug = "not-found"; break;
    case ProblemKind::MethodNotAllowed: slug = "method-not-allowed"; break;
    case ProblemKind::PayloadTooLarge: slug = "payload-too-large"; break;
    case ProblemKind::UnsupportedMediaType: slug = "unsupported-media-type"; break;
    case ProblemKind::Unprocessable: slug = "unprocessable"; break;
    case ProblemKind::Overloaded: slug = "overloaded"; break;
    case ProblemKind::ShuttingDown: slug = "shutting-down"; break;
    case ProblemKind::Internal: slug = "internal"; break;
  }
  return std::string("https://followahead.dev/problems/") + slug;
}

std::string problemJson(const Problem& problem, const std::string& instance, const std::string& request_id) {
  nlohmann::ordered_json body;
  body["type"] = problemType(problem.kind);
  body["title"] = problemTitle(problem.kind);
  body["status"] = httpStatus(problem.kind);
  body["detail"] = problem.detail;
  body["instance"] = instance;
  body["request_id"] = request_id;
  if (!problem.errors.empty()) {
    auto& errors = body["errors"] = nlohmann::ordered_json::array();
    for (const auto& e : problem.errors)
      errors.push_back({{"pointer", e.pointer}, {"detail", e.message}, {"message", e.message}});  // message: deprecated
  }
  // Replace invalid UTF-8 (echoed from a bad body) instead of throwing.
  return body.dump(-1, ' ', false, nlohmann::ordered_json::error_handler_t::replace);
}

}  // namespace followahead::server

namespace followahead::server {

std::optional<ProblemKind> problemFor(PlanStatus status) {
  switch (status) {
    case PlanStatus::Ok:
    case PlanStatus::NoGoal: return std::nullopt;
    case PlanStatus::InvalidRequest: return ProblemKind::Unprocessable;
  }
  return ProblemKind::Internal;
}

}  // namespace followahead::server
