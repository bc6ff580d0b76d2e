#include "deadline_server.hpp"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cstring>
#include <string>

namespace followahead::server {
namespace {

using Clock = std::chrono::steady_clock;

// Accept time of the connection the current connection thread serves (set by StampingQueue).
thread_local Clock::time_point t_accepted{};

// httplib's ThreadPool; enqueue() runs on the accept thread right after accept(), so it stamps the time.
class StampingQueue final : public httplib::TaskQueue {
 public:
  explicit StampingQueue(std::size_t threads) : pool_(threads) {}
  void enqueue(std::function<void()> fn) override {
    pool_.enqueue([fn = std::move(fn), accepted = Clock::now()] {
      t_accepted = accepted;
      fn();
      t_accepted = {};
    });
  }
  void shutdown() override { pool_.shutdown(); }

 private:
  httplib::ThreadPool pool_;
};

// Waits up to `timeout` for `events` on `sock`: > 0 ready, 0 timed out, < 0 error. Retries on EINTR.
int waitFor(socket_t sock, short events, std::chrono::milliseconds timeout) {
  pollfd p{sock, events, 0};
  const auto end = Clock::now() + timeout;
  while (true) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(end - Clock::now()).count();
    const int r = ::poll(&p, 1, static_cast<int>(std::max<long long>(0, left)));
    if (r < 0 && errno == EINTR) continue;
    if (r > 0 && (p.revents & (POLLERR | POLLNVAL))) return -1;
    return r;
  }
}

void addressOf(bool peer, socket_t sock, std::string& ip, int& port) {
  sockaddr_storage addr{};
  socklen_t len = sizeof addr;
  const int r = peer ? ::getpeername(sock, reinterpret_cast<sockaddr*>(&addr), &len)
                     : ::getsockname(sock, reinterpret_cast<sockaddr*>(&addr), &len);
  if (r != 0) return;
  std::array<char, INET6_ADDRSTRLEN> buf{};
  if (addr.ss_family == AF_INET) {
    const auto* a = reinterpret_cast<const sockaddr_in*>(&addr);
    ::inet_ntop(AF_INET, &a->sin_addr, buf.data(), buf.size());
    port = ntohs(a->sin_port);
  } else if (addr.ss_family == AF_INET6) {
    const auto* a = reinterpret_cast<const sockaddr_in6*>(&addr);
    ::inet_ntop(AF_INET6, &a->sin6_addr, buf.data(), buf.size());
    port = ntohs(a->sin6_port);
  }
  ip = buf.data();
}

// A socket stream whose reads run under the request's byte-rate budget (see DeadlineServer). Buffered like
// httplib's SocketStream, since httplib reads request lines a byte at a time. One request at a time:
// startRequest() resets the budget. Not thread-safe (one connection thread owns it).
class BudgetStream final : public httplib::Stream {
 public:
  BudgetStream(socket_t sock, std::chrono::milliseconds read_timeout, std::chrono::milliseconds write_timeout,
               std::chrono::milliseconds grace, std::size_t min_rate)
      : sock_(sock), read_timeout_(read_timeout), write_timeout_(write_timeout), grace_(grace),
        min_rate_(std::max<std::size_t>(1, min_rate)) {}

  /// True when bytes of a next (pipelined) request are already buffered.
  bool buffered() const { return offset_ < filled_; }

  void startRequest(Clock::time_point start) {
    start_ = start;
    received_ = 0;
  }

  bool is_readable() const override { return waitFor(sock_, POLLIN, readWait()) > 0; }
  bool is_writable() const override { return waitFor(sock_, POLLOUT, write_timeout_) > 0; }

  ssize_t read(char* ptr, size_t size) override {
    if (offset_ < filled_) {
      const size_t n = std::min(size, filled_ - offset_);
      std::memcpy(ptr, buffer_.data() + offset_, n);
      offset_ += n;
      return static_cast<ssize_t>(n);
    }
    // Bytes already there are always read (a request that waited in the queue is served); waiting for more
    // is allowed only within the budget and the per-read timeout.
    if (!is_readable()) return -1;
    ssize_t n;
    do {
      n = ::recv(sock_, buffer_.data(), buffer_.size(), 0);
    } while (n < 0 && errno == EINTR);
    if (n <= 0) return n;
    received_ += static_cast<std::size_t>(n);
    filled_ = static_cast<size_t>(n);
    offset_ = std::min(size, filled_);
    std::memcpy(ptr, buffer_.data(), offset_);
    return static_cast<ssize_t>(offset_);
  }

  ssize_t write(const char* ptr, size_t size) override {
    if (!is_writable()) return -1;
    ssize_t n;
    do {
      n = ::send(sock_, ptr, size, MSG_NOSIGNAL);
    } while (n < 0 && errno == EINTR);
    return n;
  }

  void get_remote_ip_and_port(std::string& ip, int& port) const override { addressOf(true, sock_, ip, port); }
  void get_local_ip_and_port(std::string& ip, int& port) const override { addressOf(false, sock_, ip, port); }
  socket_t socket() const override { return sock_; }

 private:
  // How long the next read may wait: the per-read timeout, capped by what is left of the request's budget
  // (0 once behind it: then only bytes already received are read).
  std::chrono::milliseconds readWait() const {
    const auto budget = grace_ + std::chrono::milliseconds(received_ * 1000 / min_rate_);
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(start_ + budget - Clock::now());
    return std::max(std::chrono::milliseconds(0), std::min(read_timeout_, left));
  }

  socket_t sock_;
  std::chrono::milliseconds read_timeout_, write_timeout_, grace_;
  std::size_t min_rate_;
  Clock::time_point start_ = Clock::now();
  std::size_t received_ = 0;
  std::array<char, 4096> buffer_{};
  size_t offset_ = 0, filled_ = 0;
};

// httplib's keep-alive wait: true when the next request's first bytes are there within `timeout`.
bool nextRequestArrives(const std::atomic<socket_t>& listening, socket_t sock, std::chrono::seconds timeout) {
  const auto end = Clock::now() + timeout;
  while (listening != INVALID_SOCKET) {
    const int r = waitFor(sock, POLLIN, std::chrono::milliseconds(100));
    if (r < 0) return false;
    if (r > 0) return true;
    if (Clock::now() >= end) return false;
  }
  return false;
}

}  // namespace

void DeadlineServer::setConnectionThreads(std::size_t threads) {
  new_task_queue = [threads] { return new StampingQueue(threads); };
}

bool DeadlineServer::process_and_close_socket(socket_t sock) {
  using std::chrono::milliseconds;
  using std::chrono::seconds;
  BudgetStream stream(sock, milliseconds(read_timeout_sec_ * 1000 + read_timeout_usec_ / 1000),
                      milliseconds(write_timeout_sec_ * 1000 + write_timeout_usec_ / 1000), grace_, min_rate_);
  bool ok = false;
  for (std::size_t count = keep_alive_max_count_; count > 0; --count) {
    if (!stream.buffered() && !nextRequestArrives(svr_sock_, sock, seconds(keep_alive_timeout_sec_))) break;
    // The first request's budget runs from accept(); later ones from the end of the previous answer.
    stream.startRequest(count == keep_alive_max_count_ && t_accepted != Clock::time_point{} ? t_accepted
                                                                                             : Clock::now());
    bool closed = false;
    ok = process_request(stream, count == 1, closed, nullptr);
    if (!ok || closed) break;
  }
  ::shutdown(sock, SHUT_RDWR);
  ::close(sock);
  return ok;
}

}  // namespace followahead::server
