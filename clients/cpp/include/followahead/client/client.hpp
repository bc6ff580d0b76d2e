#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "followahead/client/result.hpp"
#include "followahead/client/types.hpp"

namespace followahead::client {

struct ClientConfig {
  std::string base_url = "http://127.0.0.1:8080";  ///< scheme://host:port, no path
  double connect_timeout = 0.5;                    ///< s, per attempt
  double read_timeout = 2.0;      ///< s, per attempt (shortened to what is left of a call's deadline)
  double write_timeout = 2.0;     ///< s
  int max_attempts = 3;           ///< sends per call, counting the first; >= 1
  double backoff_initial = 0.05;  ///< s, before the 2nd attempt; doubled each time, up to backoff_max
  double backoff_max = 1.0;       ///< s
  double max_retry_after = 5.0;   ///< s: a 503's Retry-After above this (or above the deadline) is not waited
  std::uint64_t seed = 0;         ///< seeds the backoff jitter (full jitter in [backoff/2, backoff])
  std::string user_agent = "followahead-client/0.1";
  /// Sent as `Authorization: Bearer <token>` on every request when not empty: the server's write token
  /// (fa-server --write-token-file), which PUT and DELETE on /v1/maps need. Plans and reads need none.
  std::string bearer_token;
  void validate() const;  ///< throws std::invalid_argument
};

/// Per call: an overall budget (retries and backoff included) and an optional X-Request-ID.
struct CallOptions {
  std::optional<double> deadline;  ///< s from the call's start; unset = only the per-attempt timeouts
  std::string request_id;
};

/// A keep-alive HTTP client of fa-server's API v1. Retries connection errors and 503 (honouring Retry-After)
/// with jittered exponential backoff; 4xx answers are never retried. TCP_NODELAY is on (without it every
/// keep-alive answer waits ~40 ms for a delayed ACK). Not thread-safe: one Client per thread (the connection
/// is reused between calls).
class Client {
 public:
  explicit Client(ClientConfig config = {});  ///< throws std::invalid_argument on a bad config
  ~Client();
  Client(Client&&) noexcept;
  Client& operator=(Client&&) noexcept;

  Result<PlanAnswer> plan(const PlanRequest& request, const CallOptions& call = {});

  Result<std::vector<MapInfo>> listMaps(const CallOptions& call = {});
  Result<MapInfo> getMap(const std::string& id, const CallOptions& call = {});
  Result<MapInfo> putMap(const std::string& id, const OccupancyGridMap& map, const CallOptions& call = {});
  Result<Done> deleteMap(const std::string& id, const CallOptions& call = {});

  /// GET /readyz: Done when the server answers 200.
  Result<Done> ready(const CallOptions& call = {});

  const ClientConfig& config() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// True when `id` matches the server's map id rule ^[A-Za-z0-9][A-Za-z0-9._-]{0,63}$.
bool isValidMapId(const std::string& id);

}  // namespace followahead::client
