#pragma once

#include <cstddef>
#include <deque>
#include <functional>
#include <string>
#include <utility>

namespace followahead::bridge {

/// Inputs waiting for something that usually comes a few milliseconds later: a person pose stamped at t
/// needs the transform at t, and tf's newest data is often a little older than the tracker's message. Each
/// entry waits until `deadline`; then it is given up with the reason its last try gave. Bounded: when full,
/// the oldest entry is given up. Times are the bridge clock (s). Not thread-safe.
template <class T>
class WaitQueue {
 public:
  enum class Try { Done, Wait };  ///< Done: used or refused by the callback; Wait: try again later

  explicit WaitQueue(std::size_t capacity) : capacity_(capacity) {}

  /// An input that could not be used yet; `reason`/`detail` say why if it is given up.
  void push(T item, double deadline, std::string reason, std::string detail,
            const std::function<void(T&, const std::string&, const std::string&)>& give_up) {
    if (entries_.size() >= capacity_) {
      Entry& old = entries_.front();
      give_up(old.item, old.reason, old.detail + " (queue full)");
      entries_.pop_front();
    }
    entries_.push_back({std::move(item), deadline, std::move(reason), std::move(detail)});
  }

  /// Tries every entry in arrival order. `attempt` returns Done, or Wait after updating the reason and
  /// detail; entries past their deadline that still wait are given up.
  void retry(double now, const std::function<Try(T&, std::string& reason, std::string& detail)>& attempt,
             const std::function<void(T&, const std::string&, const std::string&)>& give_up) {
    for (auto it = entries_.begin(); it != entries_.end();) {
      if (attempt(it->item, it->reason, it->detail) == Try::Done) {
        it = entries_.erase(it);
      } else if (now > it->deadline) {
        give_up(it->item, it->reason, it->detail);
        it = entries_.erase(it);
      } else {
        ++it;
      }
    }
  }

  std::size_t size() const { return entries_.size(); }
  void clear() { entries_.clear(); }

 private:
  struct Entry {
    T item;
    double deadline;
    std::string reason;
    std::string detail;
  };
  std::size_t capacity_;
  std::deque<Entry> entries_;
};

}  // namespace followahead::bridge
