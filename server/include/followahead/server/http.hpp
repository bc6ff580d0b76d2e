#pragma once

#include <chrono>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

// HTTP messages as the routes see them: plain data, no sockets (server/src/transport.cpp reads and writes
// them).
namespace followahead::server {

using Clock = std::chrono::steady_clock;

/// One request, complete (headers and body). Header names are lower case; the path is percent-decoded and
/// has no query; the query's names and values are decoded too ('+' is a space).
struct Request {
  std::string method;  ///< "GET", "POST", ... as sent (methods are case-sensitive)
  std::string target;  ///< as sent: path and query, not decoded
  std::string path;
  std::vector<std::pair<std::string, std::string>> query;
  std::vector<std::pair<std::string, std::string>> headers;
  std::string body;
  std::string remote;            ///< the peer, "ip:port" (access log)
  Clock::time_point received{};  ///< when the last byte of the request arrived

  // Set while the request is routed.
  std::string request_id;           ///< X-Request-ID of the answer
  std::string route;                ///< the matched pattern ("/v1/maps/{id}"), "other" when none matched
  std::vector<std::string> params;  ///< the pattern's {parameters}, in order

  /// The first header of that (lower-case) name, or nullptr.
  const std::string* header(std::string_view name) const;
  /// The first query parameter of that name.
  std::optional<std::string> param(std::string_view name) const;
  bool hasParam(std::string_view name) const { return param(name).has_value(); }
  /// Content-Type without parameters, lower case, compared to `type` ("application/json").
  bool mediaTypeIs(std::string_view type) const;
};

/// One answer. `close` asks the transport to close the connection after writing it.
struct Response {
  int status = 200;
  std::string content_type;
  std::string body;
  std::vector<std::pair<std::string, std::string>> headers;
  bool close = false;

  Response& header(std::string name, std::string value) {
    headers.emplace_back(std::move(name), std::move(value));
    return *this;
  }
  /// The value of a header set on this answer, or nullptr.
  const std::string* findHeader(std::string_view name) const;

  static Response json(int status, std::string body) {
    return {status, "application/json", std::move(body), {}, false};
  }
  static Response empty(int status) { return {status, {}, {}, {}, false}; }
};

/// Splits a request target into its percent-decoded path and query parameters. False for a target that is not
/// an origin-form path ("/..."), or whose escapes are broken.
bool parseTarget(std::string_view target, std::string& path,
                 std::vector<std::pair<std::string, std::string>>& query);

}  // namespace followahead::server
