#pragma once

#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include "followahead/server/http.hpp"

namespace followahead::server {

struct PlannerSlot;

/// Where a route runs. The I/O threads must never wait: routes that touch the disk or plan run elsewhere.
enum class Work {
  Inline,   ///< on the I/O thread: constant-time answers (probes, metrics, info, the page's files)
  Maps,     ///< on the map threads: loads, listings, uploads (disk, fsync)
  Planner,  ///< on the bounded planner pool (--threads, --queue; 503 beyond)
};

/// What a running route gets besides its request.
struct RouteContext {
  PlannerSlot* planner = nullptr;  ///< Work::Planner: the planner of the thread it runs on
  Clock::time_point started{};     ///< when the route began (after any queue)
};

/// A route: a short function from request to answer. It answers problems by throwing ProblemError (or any
/// exception problemFor maps).
using RouteHandler = std::function<Response(const Request&, RouteContext&)>;

struct Route {
  std::string method;
  std::string pattern;  ///< "/v1/maps/{id}": {name} is one path segment; a last "{name...}" takes the rest
  std::string label;    ///< the metrics label: the pattern without "..."
  Work work = Work::Inline;
  bool writes = false;  ///< needs the write credential
  RouteHandler handler;
};

/// Paths to routes. Not thread-safe to add to; match() is const and thread-safe.
class Router {
 public:
  Router& add(std::string method, std::string pattern, Work work, RouteHandler handler, bool writes = false);

  struct Match {
    const Route* route = nullptr;     ///< null: no route for this method (see allow) or path
    std::vector<std::string> params;  ///< the pattern's parameters, in order
    std::string label = "other";      ///< of the path's pattern, whatever the method
    std::string allow;  ///< the methods the path takes ("GET, PUT, DELETE"); empty: unknown path
  };
  /// HEAD matches a GET route.
  Match match(std::string_view method, std::string_view path) const;

 private:
  std::vector<Route> routes_;
};

}  // namespace followahead::server
