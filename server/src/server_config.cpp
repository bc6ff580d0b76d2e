#include "followahead/server/server_config.hpp"

#include <algorithm>
#include <stdexcept>
#include <thread>

namespace followahead::server {

void ServerConfig::validate() const {
  auto fail = [](const std::string& what) { throw std::invalid_argument(what); };
  if (host.empty()) fail("host: empty");
  if (port < 0 || port > 65535) fail("port: must be 0..65535");
  if (weights.empty()) fail("weights: no file given");
  if (maps.empty()) fail("maps: no folder given");
  if (map_cache_mb < 1) fail("map-cache-mb: must be at least 1");
  if (threads < 0 || threads > 256) fail("threads: must be 0..256");
  if (queue < -1 || queue > 100000) fail("queue: must be -1..100000");
  if (http_threads < 0 || http_threads > 4096) fail("http-threads: must be 0..4096");
  if (max_body_kb < 1) fail("max-body-kb: must be at least 1");
  if (max_map_pixels < 1 || max_map_pixels > (1LL << 30)) fail("max-map-pixels: must be in [1, 2^30]");
  // The planner refuses more than 100000 expansions a plan (its node pool is sized from the budget).
  if (max_expansions < 1 || max_expansions > 100000) fail("max-expansions: must be 1..100000");
  static const char* levels[] = {"trace", "debug", "info", "warn", "error", "critical", "off"};
  if (std::find(std::begin(levels), std::end(levels), log_level) == std::end(levels))
    fail("log-level: one of trace, debug, info, warn, error, critical, off");
}

int ServerConfig::effectiveThreads() const {
  if (threads > 0) return threads;
  return std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
}

int ServerConfig::effectiveQueue() const { return queue >= 0 ? queue : 4 * effectiveThreads(); }

int ServerConfig::effectiveHttpThreads() const {
  // cpp-httplib keeps a keep-alive connection on one pool thread for its whole life, so the pool must exceed
  // the plans admitted (running + queued) or the 503 of a full queue could never be answered.
  return http_threads > 0 ? http_threads : effectiveThreads() + effectiveQueue() + 16;
}

}  // namespace followahead::server
