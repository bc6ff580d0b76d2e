#include "followahead/server/server_config.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <thread>

namespace followahead::server {

void ServerConfig::validate() const {
  auto fail = [](const std::string& what) { throw std::invalid_argument(what); };
  auto positive = [&](double v, const char* name, double max) {
    if (!std::isfinite(v) || !(v > 0) || v > max)
      fail(std::string(name) + ": must be in (0, " + std::to_string(max) + "]");
  };
  if (host.empty()) fail("host: empty");
  if (port < 0 || port > 65535) fail("port: must be 0..65535");
  if (weights.empty()) fail("weights: no file given");
  if (maps.empty()) fail("maps: no folder given");
  if (map_cache_mb < 1) fail("map-cache-mb: must be at least 1");
  if (threads < 0 || threads > 256) fail("threads: must be 0..256");
  if (queue < -1 || queue > 100000) fail("queue: must be -1..100000");
  if (http_threads < 0 || http_threads > 64) fail("http-threads: must be 0..64");
  if (max_body_kb < 1 || max_body_kb > 1024 * 1024) fail("max-body-kb: must be 1..1048576");
  if (max_map_pixels < 1 || max_map_pixels > (1LL << 30)) fail("max-map-pixels: must be in [1, 2^30]");
  // The planner refuses more than 100000 expansions a plan (its node pool is sized from the budget).
  if (max_expansions < 1 || max_expansions > 100000) fail("max-expansions: must be 1..100000");
  static const char* levels[] = {"trace", "debug", "info", "warn", "error", "critical", "off"};
  if (std::find(std::begin(levels), std::end(levels), log_level) == std::end(levels))
    fail("log-level: one of trace, debug, info, warn, error, critical, off");
  if (max_connections < 1 || max_connections > 1000000) fail("max-connections: must be 1..1000000");
  positive(read_deadline_s, "read-deadline-s", 3600);
  positive(read_min_rate_kib, "read-min-rate-kib", 1e6);
  positive(keep_alive_s, "keep-alive-s", 86400);
  positive(drain_s, "drain-s", 3600);
  if (!write_token_file.empty() && allow_anonymous_writes)
    fail("allow-anonymous-writes: contradicts write-token-file (give one of them)");
  if (tls_cert.empty() != tls_key.empty()) fail("tls-cert and tls-key: give both or neither");
}

int ServerConfig::effectiveThreads() const {
  if (threads > 0) return threads;
  return std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
}

int ServerConfig::effectiveQueue() const { return queue >= 0 ? queue : 4 * effectiveThreads(); }

int ServerConfig::effectiveHttpThreads() const {
  // Connections cost no thread; the I/O threads only parse, route and write, so few are needed.
  if (http_threads > 0) return http_threads;
  return std::max(1, static_cast<int>(std::thread::hardware_concurrency()) / 4);
}

}  // namespace followahead::server
