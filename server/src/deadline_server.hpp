#pragma once

#include <chrono>
#include <cstddef>

#include <httplib.h>

namespace followahead::server {

/// cpp-httplib's Server with a slow-client guard. httplib's read timeout applies to each recv() alone, so a
/// client that sends one byte every few seconds keeps a connection thread forever (slowloris) and, with enough
/// such connections, starves every plan. This server reads each request under a budget: `grace` plus one
/// second per `min_rate` bytes received so far. A request that falls behind is dropped (the connection is
/// closed without an answer); a legitimate upload, even over slow Wi-Fi, stays far above the rate.
/// A connection's first budget starts when it was accepted, not when a connection thread got free, so
/// tricklers queued behind busy threads are dropped as soon as they are picked up.
/// The keep-alive loop otherwise matches httplib 0.11's (keep-alive timeout and count, stop()).
class DeadlineServer : public httplib::Server {
 public:
  DeadlineServer(std::chrono::milliseconds grace, std::size_t min_rate_bytes_per_s)
      : grace_(grace), min_rate_(min_rate_bytes_per_s) {}

  /// Serves connections on `threads` threads (httplib's ThreadPool) that know each connection's accept time.
  /// Call before listening; replaces new_task_queue.
  void setConnectionThreads(std::size_t threads);

 private:
  bool process_and_close_socket(socket_t sock) override;

  std::chrono::milliseconds grace_;
  std::size_t min_rate_;
};

}  // namespace followahead::server
