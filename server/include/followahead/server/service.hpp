#pragma once

#include <atomic>
#include <functional>
#include <memory>
#include <stdexcept>
#include <string>

#include "followahead/qnet.hpp"
#include "followahead/server/map_cache.hpp"
#include "followahead/server/metrics.hpp"
#include "followahead/server/router.hpp"
#include "followahead/server/schema_validator.hpp"
#include "followahead/server/server_config.hpp"
#include "followahead/server/work_pool.hpp"
#include "followahead/server/write_auth.hpp"

namespace followahead::server {

class HttpTransport;
class Dispatcher;

/// Thrown at start-up for a missing or malformed weights file, an unusable map folder, token or TLS file, or
/// a port in use.
class StartupError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// What the routes share: everything but the transport. Thread-safe (each member is).
struct ServiceState {
  ServerConfig config;
  std::string weights_sha256;
  std::shared_ptr<const QNet> qnet;
  std::string lead_weights_sha256;        ///< empty without lead weights
  std::shared_ptr<const QNet> lead_qnet;  ///< null without lead weights
  SchemaValidator validator;
  MapCache maps;
  Metrics metrics;
  WriteAuth auth;
  std::atomic<bool> ready{false};
  /// The planners, one per planner thread (WorkPool worker index).
  std::vector<std::unique_ptr<PlannerSlot>> planners;
  /// (running, queued) plans now, for the gauges; set once the pool exists.
  std::function<std::pair<int, int>()> planner_load;

  explicit ServiceState(ServerConfig config);  ///< throws StartupError
};

/// fa-server: the routes over the planner, the map cache and the metrics, served by the event-driven
/// transport. Construct (loads the weights, checks the map folder and credentials), bind(), then run() blocks
/// until stop() (safe from any thread, e.g. a signal watcher). stop() stops accepting, closes idle
/// connections and answers the requests in flight before run() returns.
class Service {
 public:
  explicit Service(ServerConfig config);  ///< throws StartupError
  ~Service();

  /// Binds the listening socket; returns the port (the real one when config.port is 0). Throws StartupError.
  int bind();
  /// Serves until stop(). Returns true on a clean stop.
  bool run();
  void stop();
  bool ready() const { return state_->ready.load(); }

  const std::string& weightsSha256() const { return state_->weights_sha256; }
  const std::string& leadWeightsSha256() const { return state_->lead_weights_sha256; }

 private:
  std::unique_ptr<ServiceState> state_;
  Router router_;
  std::unique_ptr<WorkPool> planner_pool_;
  std::unique_ptr<WorkPool> map_pool_;
  std::unique_ptr<Dispatcher> dispatcher_;
  std::unique_ptr<HttpTransport> transport_;
  int port_ = -1;
  std::atomic<bool> stopping_{false};
};

}  // namespace followahead::server
