#pragma once

#include <condition_variable>
#include <deque>
#include <functional>
#include <memory>
#include <mutex>
#include <thread>
#include <vector>

#include "followahead/mcts.hpp"
#include "followahead/qnet.hpp"

namespace followahead::server {

/// A fixed set of threads and a bounded queue: at most `threads` tasks run at once and at most `queue` more
/// wait; tryPost() refuses beyond that (the caller answers 503). Tasks get the index of the worker that runs
/// them and return what to do once their place is free again (e.g. send the answer: a client that gets it and
/// asks again at once must find the place free). Thread-safe. The destructor finishes the queued tasks, then
/// joins.
class WorkPool {
 public:
  using Then = std::function<void()>;
  using Task = std::function<Then(int worker)>;
  WorkPool(int threads, int queue);
  ~WorkPool();
  WorkPool(const WorkPool&) = delete;
  WorkPool& operator=(const WorkPool&) = delete;

  /// False when `threads` tasks run and `queue` wait already.
  bool tryPost(Task task);
  int running() const;
  int queued() const;
  int threads() const { return static_cast<int>(workers_.size()); }
  int queueLimit() const { return queue_limit_; }

 private:
  void work(int index);

  int queue_limit_;
  mutable std::mutex mutex_;
  std::condition_variable cv_;
  std::deque<Task> tasks_;
  int running_ = 0;
  bool stopping_ = false;
  std::vector<std::thread> workers_;
};

/// One planner and its reusable result per planner thread: a plan allocates next to nothing.
struct PlannerSlot {
  Planner planner;
  PlanResult result;
  PlannerSlot(std::shared_ptr<const QNet> qnet, std::shared_ptr<const QNet> lead_qnet)
      : planner(std::move(qnet), std::move(lead_qnet)) {}
};

}  // namespace followahead::server
