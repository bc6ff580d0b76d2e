#pragma once

#include <optional>
#include <string>
#include <vector>

namespace followahead::server {

/// One error inside a request body: an RFC 6901 pointer ("" = the whole body) and what is wrong there.
struct FieldError {
  std::string pointer;
  std::string message;
};

/// Every failure class the API can answer. The HTTP status of each is decided in httpStatus() alone.
enum class ProblemKind {
  MalformedJson,         ///< 400
  SchemaViolation,       ///< 400
  BadParameter,          ///< 400: a bad query parameter or map id
  NotFound,              ///< 404: unknown map or route
  MethodNotAllowed,      ///< 405
  PayloadTooLarge,       ///< 413
  UnsupportedMediaType,  ///< 415
  Unprocessable,         ///< 422: well-formed but impossible
  Overloaded,            ///< 503 with Retry-After
  ShuttingDown,          ///< 503
  Internal,              ///< 500: a bug; never expected
};

int httpStatus(ProblemKind kind);
const char* problemTitle(ProblemKind kind);
/// The `type` URI of a problem class (a stable, documented slug; not dereferenceable).
std::string problemType(ProblemKind kind);

/// A failure on its way to becoming an application/problem+json answer.
struct Problem {
  ProblemKind kind = ProblemKind::Internal;
  std::string detail;
  std::vector<FieldError> errors;
};

/// The RFC 9457 body: type, title, status, detail, instance (the request path), request_id, errors.
std::string problemJson(const Problem& problem, const std::string& instance, const std::string& request_id);

}  // namespace followahead::server

#include "followahead/plan.hpp"

namespace followahead::server {

/// The planner's outcome as an API outcome: nullopt = 200 (Ok and NoGoal), else the problem class.
std::optional<ProblemKind> problemFor(PlanStatus status);

}  // namespace followahead::server
