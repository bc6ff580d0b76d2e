#pragma once

// The routes of fa-server, one file per resource: plans.cpp, maps.cpp, operations.cpp, viewer.cpp. Each route
// is a short function from a Request to a Response; a problem is thrown (ProblemError, or anything
// problemFor maps) and answered by the dispatcher (service.cpp).
#include <optional>
#include <string>

#include "followahead/server/http.hpp"
#include "followahead/server/problem.hpp"
#include "followahead/server/router.hpp"
#include "followahead/server/service.hpp"
#include "followahead/server/viewer_routes.hpp"

namespace followahead::server::routes {

void addPlanRoutes(Router& router, ServiceState& state);
void addMapRoutes(Router& router, ServiceState& state);
void addOperationRoutes(Router& router, ServiceState& state);
void addViewerRoutes(Router& router, ServiceState& state, ViewerRoutesConfig config = {});

/// A 2xx answer with a JSON body.
inline Response jsonAnswer(Success outcome, std::string body) {
  return Response::json(httpStatus(outcome), std::move(body));
}

/// The {id} of a map route, checked against the map id rule (400 otherwise).
std::string mapIdOf(const Request& request);

/// A strictly parsed finite number from the query; `fallback` when absent (nullopt: required). Problems are
/// collected in `bad` (each with the parameter's name).
std::optional<double> numberParam(const Request& request, const char* name, std::optional<double> fallback,
                                  Problem& bad);

/// Throws `bad` (a BadParameter problem) when it holds errors.
void throwIfBad(Problem& bad);

/// Throws UnsupportedMediaType (415) unless the request's Content-Type is application/json; `what` names the
/// route in the message ("POST /v1/plan").
void requireJsonBody(const Request& request, const char* what);

}  // namespace followahead::server::routes
