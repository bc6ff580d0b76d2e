#pragma once

#include <array>
#include <atomic>
#include <cstdint>
#include <map>
#include <mutex>
#include <string>
#include <vector>

#include "followahead/server/map_cache.hpp"

namespace followahead::server {

/// A Prometheus histogram with fixed upper bounds (base units). observe() is lock-free and thread-safe.
class Histogram {
 public:
  explicit Histogram(std::vector<double> bounds);
  void observe(double value);
  /// Appends the `_bucket`, `_sum` and `_count` lines of `name`.
  void write(std::string& out, const std::string& name, const std::string& help) const;

 private:
  std::vector<double> bounds_;
  std::vector<std::atomic<std::uint64_t>> counts_;  ///< per bucket (not cumulative), last = +Inf
  std::atomic<std::uint64_t> count_{0};
  std::atomic<std::uint64_t> sum_nanos_{0};  ///< sum in units of 1e-9 (so it stays an atomic integer)
};

/// The service's counters, rendered as Prometheus text (names prefixed followahead_). Thread-safe.
class Metrics {
 public:
  Metrics();

  /// One answered request; `route` is the route pattern ("/v1/plan", "/v1/maps/{id}", "other").
  void countRequest(const std::string& method, const std::string& route, int status);
  void observePlan(double seconds, int nodes, const char* status);
  void countRejected();  ///< 503 for a full queue

  void setInFlight(int running, int queued);

  std::string render(const MapCacheCounters& cache) const;

 private:
  mutable std::mutex mutex_;
  std::map<std::array<std::string, 3>, std::uint64_t> requests_;  ///< (method, route, status)
  std::map<std::string, std::uint64_t> plans_;                    ///< by outcome
  Histogram plan_seconds_;
  Histogram plan_nodes_;
  std::atomic<std::uint64_t> rejected_{0};
  std::atomic<int> running_{0}, queued_{0};
};

}  // namespace followahead::server
