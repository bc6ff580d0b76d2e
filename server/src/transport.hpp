#pragma once

#include <chrono>
#include <cstddef>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <string>

#include "followahead/server/http.hpp"

namespace followahead::server {

/// What a connection may cost the server. Every connection reads each request under a deadline: the headers
/// and body must arrive within `read_deadline` plus one second per `min_rate` bytes received, counted from
/// the request's first byte (the first request: from accept). A slow trickle is answered 408 and closed; a
/// legitimate upload, even over a bad Wi-Fi link, stays far above the rate. Idle keep-alive connections wait
/// for their next request without a thread, for `keep_alive` at most.
struct TransportLimits {
  std::chrono::milliseconds read_deadline{10000};
  std::size_t min_rate = 16 * 1024;  ///< bytes per second
  std::chrono::milliseconds keep_alive{60000};
  /// The answer: this plus one second per `min_rate` bytes of it.
  std::chrono::milliseconds write_deadline{10000};
  /// Open connections at most. At the cap an idle keep-alive connection is closed to make room; when none is
  /// idle the new one is answered 503 with Retry-After and closed.
  std::size_t max_connections = 10000;
  std::size_t max_header_bytes = 8 * 1024;       ///< 431 above
  std::size_t max_body_bytes = 4 * 1024 * 1024;  ///< 413 above
  /// stop(): connections still busy after this are closed.
  std::chrono::milliseconds drain_timeout{20000};
  int io_threads = 1;
};

/// Files of the optional TLS listener (PEM).
struct TlsFiles {
  std::filesystem::path certificate_chain;
  std::filesystem::path private_key;
};

/// The answers the transport gives itself, before a request reaches the routes.
enum class TransportProblem {
  Timeout,             ///< 408: the request did not arrive within its deadline
  HeadersTooLarge,     ///< 431
  BodyTooLarge,        ///< 413
  Malformed,           ///< 400: not HTTP/1.x, or a broken target
  TooManyConnections,  ///< 503 + Retry-After: at the connection cap with no idle connection to close
};

/// The application behind the transport. Called on the I/O threads; must be thread-safe and must not block
/// (onRequest hands slow work to other threads and answers through `reply` from any thread).
class HttpHandler {
 public:
  virtual ~HttpHandler() = default;
  /// The headers are in, the body is not read yet. An answer returned here is sent at once and the connection
  /// closed without reading the body (e.g. 401 before a large upload, 413 from Content-Length).
  virtual std::optional<Response> onHeaders(Request& request) = 0;
  /// A complete request. Call `reply` exactly once, from any thread.
  virtual void onRequest(Request request, std::function<void(Response)> reply) = 0;
  /// The answer to a problem the transport found; `request` holds what was read of the request, if anything.
  virtual Response transportProblem(TransportProblem problem, const Request& request) = 0;
  /// After an answer was written (or its connection broke): metrics and the access log. `request` holds its
  /// line, route and id (not its body); `took`: from the request's last byte to the answer's.
  virtual void onAnswered(const Request& request, int status, std::size_t body_bytes,
                          Clock::duration took) = 0;
  /// Open connections changed (a gauge).
  virtual void onConnections(std::size_t open) = 0;
};

/// An event-driven HTTP/1.1 server (Boost.Beast on Asio): `io_threads` threads serve every connection; none
/// is held by a connection. Keep-alive, TCP_NODELAY, optional TLS. bind(), then run() blocks until stop()
/// (from any thread) has drained: the listener closes, idle connections are closed, requests in flight are
/// answered (with Connection: close), then run() returns.
class HttpTransport {
 public:
  /// Throws std::runtime_error when the TLS files cannot be used.
  HttpTransport(TransportLimits limits, HttpHandler& handler, std::optional<TlsFiles> tls = std::nullopt);
  ~HttpTransport();
  HttpTransport(const HttpTransport&) = delete;
  HttpTransport& operator=(const HttpTransport&) = delete;

  /// Listens on host:port (0 = any free port); returns the port. Throws std::runtime_error.
  int bind(const std::string& host, int port);
  void run();
  void stop();
  bool tls() const;

  struct Impl;  ///< opaque: the sessions of transport.cpp use it

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace followahead::server
