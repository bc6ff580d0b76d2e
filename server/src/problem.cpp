#include "followahead/server/problem.hpp"

#include <new>

#include <nlohmann/json.hpp>

#include "followahead/server/map_cache.hpp"

namespace followahead::server {

int httpStatus(Success outcome) {
  switch (outcome) {
    case Success::Ok:
      return 200;
    case Success::Created:
      return 201;
    case Success::NoContent:
      return 204;
    case Success::Found:
      return 302;
  }
  return 200;
}

int httpStatus(ProblemKind kind) {
  switch (kind) {
    case ProblemKind::MalformedJson:
    case ProblemKind::SchemaViolation:
    case ProblemKind::BadParameter:
    case ProblemKind::MalformedRequest:
      return 400;
    case ProblemKind::Unauthorized:
      return 401;
    case ProblemKind::Forbidden:
      return 403;
    case ProblemKind::NotFound:
      return 404;
    case ProblemKind::MethodNotAllowed:
      return 405;
    case ProblemKind::RequestTimeout:
      return 408;
    case ProblemKind::PayloadTooLarge:
      return 413;
    case ProblemKind::UnsupportedMediaType:
      return 415;
    case ProblemKind::Unprocessable:
      return 422;
    case ProblemKind::HeadersTooLarge:
      return 431;
    case ProblemKind::Overloaded:
    case ProblemKind::TooManyConnections:
    case ProblemKind::ShuttingDown:
      return 503;
    case ProblemKind::Internal:
      return 500;
  }
  return 500;
}

const char* problemTitle(ProblemKind kind) {
  switch (kind) {
    case ProblemKind::MalformedJson:
      return "Malformed JSON";
    case ProblemKind::SchemaViolation:
      return "Request does not match the schema";
    case ProblemKind::BadParameter:
      return "Bad parameter";
    case ProblemKind::MalformedRequest:
      return "Malformed HTTP request";
    case ProblemKind::Unauthorized:
      return "Write token required";
    case ProblemKind::Forbidden:
      return "Writes are disabled";
    case ProblemKind::NotFound:
      return "Not found";
    case ProblemKind::MethodNotAllowed:
      return "Method not allowed";
    case ProblemKind::RequestTimeout:
      return "Request timeout";
    case ProblemKind::PayloadTooLarge:
      return "Payload too large";
    case ProblemKind::UnsupportedMediaType:
      return "Unsupported media type";
    case ProblemKind::Unprocessable:
      return "Request cannot be planned";
    case ProblemKind::HeadersTooLarge:
      return "Request headers too large";
    case ProblemKind::Overloaded:
      return "Too many requests in flight";
    case ProblemKind::TooManyConnections:
      return "Too many connections";
    case ProblemKind::ShuttingDown:
      return "Shutting down";
    case ProblemKind::Internal:
      return "Internal error";
  }
  return "Internal error";
}

std::string problemType(ProblemKind kind) {
  const char* slug = "internal";
  switch (kind) {
    case ProblemKind::MalformedJson:
      slug = "malformed-json";
      break;
    case ProblemKind::SchemaViolation:
      slug = "schema-violation";
      break;
    case ProblemKind::BadParameter:
      slug = "bad-parameter";
      break;
    case ProblemKind::MalformedRequest:
      slug = "malformed-request";
      break;
    case ProblemKind::Unauthorized:
      slug = "unauthorized";
      break;
    case ProblemKind::Forbidden:
      slug = "forbidden";
      break;
    case ProblemKind::NotFound:
      slug = "not-found";
      break;
    case ProblemKind::MethodNotAllowed:
      slug = "method-not-allowed";
      break;
    case ProblemKind::RequestTimeout:
      slug = "request-timeout";
      break;
    case ProblemKind::PayloadTooLarge:
      slug = "payload-too-large";
      break;
    case ProblemKind::UnsupportedMediaType:
      slug = "unsupported-media-type";
      break;
    case ProblemKind::Unprocessable:
      slug = "unprocessable";
      break;
    case ProblemKind::HeadersTooLarge:
      slug = "headers-too-large";
      break;
    case ProblemKind::Overloaded:
      slug = "overloaded";
      break;
    case ProblemKind::TooManyConnections:
      slug = "too-many-connections";
      break;
    case ProblemKind::ShuttingDown:
      slug = "shutting-down";
      break;
    case ProblemKind::Internal:
      slug = "internal";
      break;
  }
  return std::string("https://followahead.dev/problems/") + slug;
}

Problem problemFor(std::exception_ptr error) {
  try {
    if (error) std::rethrow_exception(error);
    return {ProblemKind::Internal, "no exception", {}, {}};
  } catch (const ProblemError& e) {
    return e.problem();
  } catch (const MapNotFound& e) {
    return {ProblemKind::NotFound, e.what(), {}, {}};
  } catch (const MapUnreadable& e) {
    return {ProblemKind::Unprocessable, e.what(), {{"", e.what()}}, {}};
  } catch (const nlohmann::json::parse_error& e) {
    return {ProblemKind::MalformedJson,
            std::string("the body is not valid JSON: ") + e.what(),
            {{"", "syntax error at byte " + std::to_string(e.byte)}},
            {}};
  } catch (const nlohmann::json::out_of_range& e) {
    // A number literal beyond double's range (1e999): valid JSON syntax, but not a finite number.
    return {ProblemKind::Unprocessable,
            std::string("a number is not finite: ") + e.what(),
            {{"", "number out of range"}},
            {}};
  } catch (const nlohmann::json::exception& e) {
    return {ProblemKind::MalformedJson, e.what(), {{"", e.what()}}, {}};
  } catch (const std::invalid_argument& e) {  // a planner or grid refusing what it was given
    return {ProblemKind::Unprocessable, e.what(), {{"", e.what()}}, {}};
  } catch (const std::bad_alloc&) {
    return {ProblemKind::Overloaded, "out of memory for this request; retry later", {}, {}};
  } catch (const std::exception& e) {
    return {ProblemKind::Internal, e.what(), {}, {}};
  } catch (...) {
    return {ProblemKind::Internal, "unknown exception", {}, {}};
  }
}

std::optional<ProblemKind> problemFor(PlanStatus status) {
  switch (status) {
    case PlanStatus::Ok:
    case PlanStatus::NoGoal:
      return std::nullopt;
    case PlanStatus::InvalidRequest:
      return ProblemKind::Unprocessable;
  }
  return ProblemKind::Internal;
}

api::Problem toApi(const Problem& problem, const std::string& instance, const std::string& request_id) {
  api::Problem p;
  p.type = problemType(problem.kind);
  p.title = problemTitle(problem.kind);
  p.status = httpStatus(problem.kind);
  p.detail = problem.detail;
  p.instance = instance;
  p.request_id = request_id;
  p.errors = problem.errors;
  return p;
}

}  // namespace followahead::server
