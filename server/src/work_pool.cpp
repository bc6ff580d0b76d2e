#include "followahead/server/work_pool.hpp"

namespace followahead::server {

WorkPool::WorkPool(int threads, int queue) : queue_limit_(queue) {
  for (int i = 0; i < threads; ++i) workers_.emplace_back([this, i] { work(i); });
}

WorkPool::~WorkPool() {
  {
    std::lock_guard lock(mutex_);
    stopping_ = true;
  }
  cv_.notify_all();
  for (auto& w : workers_) w.join();
}

bool WorkPool::tryPost(Task task) {
  {
    std::lock_guard lock(mutex_);
    if (running_ + static_cast<int>(tasks_.size()) >= static_cast<int>(workers_.size()) + queue_limit_)
      return false;
    tasks_.push_back(std::move(task));
  }
  cv_.notify_one();
  return true;
}

int WorkPool::running() const {
  std::lock_guard lock(mutex_);
  return running_;
}

int WorkPool::queued() const {
  std::lock_guard lock(mutex_);
  return static_cast<int>(tasks_.size());
}

void WorkPool::work(int index) {
  std::unique_lock lock(mutex_);
  while (true) {
    cv_.wait(lock, [this] { return stopping_ || !tasks_.empty(); });
    if (tasks_.empty()) return;  // stopping, and nothing left to do
    Task task = std::move(tasks_.front());
    tasks_.pop_front();
    ++running_;
    lock.unlock();
    Then then = task(index);
    task = nullptr;  // release what it captured outside the lock
    lock.lock();
    --running_;
    if (then) {
      lock.unlock();
      then();
      then = nullptr;
      lock.lock();
    }
  }
}

}  // namespace followahead::server
