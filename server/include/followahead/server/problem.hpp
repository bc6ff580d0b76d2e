#pragma once

#include <exception>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "followahead/api/types.hpp"
#include "followahead/plan.hpp"

// Every outcome class fa-server answers, and its HTTP status: decided here and nowhere else.
namespace followahead::server {

/// One error inside a request: an RFC 6901 pointer ("" = the whole body) and what is wrong there.
using FieldError = api::FieldError;

/// The successful outcomes.
enum class Success {
  Ok,         ///< 200
  Created,    ///< 201: a PUT made a new map
  NoContent,  ///< 204: a DELETE
  Found,      ///< 302: a redirect
};

/// Every failure class the API can answer (RFC 9457 problem+json).
enum class ProblemKind {
  MalformedJson,         ///< 400
  SchemaViolation,       ///< 400
  BadParameter,          ///< 400: a bad query parameter or map id
  MalformedRequest,      ///< 400: not HTTP/1.x, or a broken target
  Unauthorized,          ///< 401: a write without the write token, or with a wrong one
  Forbidden,             ///< 403: a write to a server that takes none
  NotFound,              ///< 404: unknown map or route
  MethodNotAllowed,      ///< 405
  RequestTimeout,        ///< 408: the request did not arrive within its read deadline
  PayloadTooLarge,       ///< 413
  UnsupportedMediaType,  ///< 415
  Unprocessable,         ///< 422: well-formed but impossible
  HeadersTooLarge,       ///< 431
  Overloaded,            ///< 503 + Retry-After: the planners' queue is full
  TooManyConnections,    ///< 503 + Retry-After: at the connection cap, none idle
  ShuttingDown,          ///< 503
  Internal,              ///< 500: a bug; never expected
};

int httpStatus(Success outcome);
int httpStatus(ProblemKind kind);
const char* problemTitle(ProblemKind kind);
/// The `type` URI of a problem class (a stable, documented slug; not dereferenceable).
std::string problemType(ProblemKind kind);

/// A failure on its way to becoming an application/problem+json answer. `headers`: extra answer headers
/// (Allow, WWW-Authenticate); a 503 gets Retry-After by itself.
struct Problem {
  ProblemKind kind = ProblemKind::Internal;
  std::string detail;
  std::vector<FieldError> errors;
  std::vector<std::pair<std::string, std::string>> headers;
};

/// A route's way to answer with a problem: thrown, caught by the dispatcher, mapped by problemFor.
class ProblemError : public std::runtime_error {
 public:
  explicit ProblemError(Problem problem) : std::runtime_error(problem.detail), problem_(std::move(problem)) {}
  ProblemError(ProblemKind kind, std::string detail, std::vector<FieldError> errors = {})
      : ProblemError(Problem{kind, std::move(detail), std::move(errors), {}}) {}
  const Problem& problem() const { return problem_; }

 private:
  Problem problem_;
};

/// THE map from exceptions to problems: ProblemError as it is; MapNotFound 404; MapUnreadable 422; a JSON
/// parse error 400 and a number out of range 422; std::invalid_argument 422; std::bad_alloc 503; anything
/// else 500 (a bug: `what` says what, for the log).
Problem problemFor(std::exception_ptr error);

/// The planner's outcome as an API outcome: nullopt = 200 (Ok and NoGoal), else the problem class.
std::optional<ProblemKind> problemFor(PlanStatus status);

/// The RFC 9457 document of a problem answered to `instance` (the request path).
api::Problem toApi(const Problem& problem, const std::string& instance, const std::string& request_id);

}  // namespace followahead::server
