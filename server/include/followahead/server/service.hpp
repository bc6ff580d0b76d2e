#pragma once

#include <atomic>
#include <condition_variable>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "followahead/mcts.hpp"
#include "followahead/qnet.hpp"
#include "followahead/server/map_cache.hpp"
#include "followahead/server/metrics.hpp"
#include "followahead/server/plan_api.hpp"
#include "followahead/server/schema_validator.hpp"
#include "followahead/server/server_config.hpp"

namespace httplib {
class Server;
}

namespace followahead::server {

/// Thrown at start-up for a missing or malformed weights file, an unusable map folder or a port in use.
class StartupError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Bounded admission of plans: at most `planners` run at once (each on its own Planner and PlanResult, reused
/// across requests so a plan allocates next to nothing), at most `queue` more wait; beyond that acquire()
/// refuses (503). Thread-safe.
class PlannerPool {
 public:
  PlannerPool(std::shared_ptr<const QNet> qnet, int planners, int queue);

  struct Slot {
    Planner planner;
    PlanResult result;
    explicit Slot(std::shared_ptr<const QNet> qnet) : planner(std::move(qnet)) {}
  };
  /// Returns nullptr when `queue` requests are already waiting; otherwise blocks until a planner is free.
  Slot* acquire();
  void release(Slot* slot);
  int running() const;
  int queued() const;
  int planners() const { return static_cast<int>(slots_.size()); }
  int queueLimit() const { return queue_limit_; }

 private:
  std::vector<std::unique_ptr<Slot>> slots_;
  std::vector<Slot*> free_;
  int queue_limit_;
  int waiting_ = 0;
  mutable std::mutex mutex_;
  std::condition_variable cv_;
};

/// fa-server: the HTTP routes over the planner, the map cache and the metrics. Construct (loads the weights,
/// checks the map folder), bind(), then run() blocks until stop() (safe from any thread, e.g. a signal
/// watcher). stop() stops accepting; requests in flight finish and are answered before run() returns.
class Service {
 public:
  explicit Service(ServerConfig config);  ///< throws StartupError
  ~Service();

  /// Binds the listening socket; returns the port (the real one when config.port is 0). Throws StartupError.
  int bind();
  /// Serves until stop(). Returns true on a clean stop.
  bool run();
  void stop();
  bool ready() const { return ready_.load(); }

  const std::string& weightsSha256() const { return weights_sha256_; }

 private:
  void routes();
  std::string infoJson() const;

  ServerConfig config_;
  std::string weights_sha256_;  ///< declared before qnet_: loadWeights() fills it while qnet_ is initialised
  std::shared_ptr<const QNet> qnet_;
  SchemaValidator validator_;
  MapCache maps_;
  Metrics metrics_;
  PlannerPool pool_;
  std::unique_ptr<httplib::Server> http_;
  std::atomic<bool> ready_{false};
  std::atomic<bool> stopping_{false};
  std::atomic<std::uint64_t> request_counter_{0};
  int port_ = -1;
};

}  // namespace followahead::server
