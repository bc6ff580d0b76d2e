#pragma once

#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <tuple>

#include "followahead/server/map_cache.hpp"

namespace prometheus {
class Counter;
class Gauge;
class Histogram;
class Registry;
template <typename T>
class Family;
}  // namespace prometheus

namespace followahead::server {

/// What followahead_build_info says.
struct BuildInfo {
  std::string version;
  std::string revision;  ///< git commit of the build, "unknown" outside a checkout
  std::string compiler;
  std::string build_type;
};
/// This binary's (generated at configure time: server/CMakeLists.txt).
BuildInfo buildInfo();

/// The service's metrics (names prefixed followahead_, base units), kept in a prometheus-cpp registry and
/// rendered with its text serializer: counters and sums are doubles. Thread-safe.
class Metrics {
 public:
  explicit Metrics(const BuildInfo& build = buildInfo());
  ~Metrics();

  /// One answered request; `route` is the route pattern ("/v1/plan", "/v1/maps/{id}", "other"), never an id.
  /// `seconds`: from the request's last byte to its answer's.
  void countRequest(const std::string& method, const std::string& route, int status, double seconds);
  void observePlan(double seconds, int nodes, const char* status);
  void countRejected();  ///< 503 for a full queue
  void setInFlight(int running, int queued);
  void setConnections(std::size_t open);

  /// The Prometheus text exposition (format 0.0.4), with the map cache's counters of now.
  std::string render(const MapCacheCounters& cache) const;

 private:
  std::shared_ptr<prometheus::Registry> registry_;
  prometheus::Family<prometheus::Counter>& requests_;
  prometheus::Family<prometheus::Histogram>& request_seconds_;
  prometheus::Family<prometheus::Counter>& plans_;
  prometheus::Histogram& plan_seconds_;
  prometheus::Histogram& plan_nodes_;
  prometheus::Counter& rejected_;
  prometheus::Gauge& running_;
  prometheus::Gauge& queued_;
  prometheus::Gauge& connections_;

  // Family::Add builds a metric before it looks the labels up: the ones already made are kept here.
  mutable std::mutex mutex_;
  std::map<std::tuple<std::string, std::string, int>, prometheus::Counter*> request_counters_;
  std::map<std::pair<std::string, std::string>, prometheus::Histogram*> request_histograms_;
  std::map<std::string, prometheus::Counter*> plan_counters_;
};

}  // namespace followahead::server
