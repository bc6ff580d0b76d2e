#pragma once

// Child processes for the clients' integration tests: real binaries on loopback, each killed by its saved PID
// (never by name) and reaped with a timeout.
#include <fcntl.h>
#include <netinet/in.h>
#include <poll.h>
#include <signal.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "../common/fa_server.hpp"
#include "../common/free_port.hpp"
#include "followahead/client/client.hpp"

namespace fa_test {

inline std::filesystem::path tempDir(const std::string& tag) {
  std::string tmpl = (std::filesystem::temp_directory_path() / ("fa-" + tag + "-XXXXXX")).string();
  if (!::mkdtemp(tmpl.data())) throw std::runtime_error("mkdtemp failed");
  return tmpl;
}

/// fork + exec with optional pipes to the child's stdin/stdout; stderr goes to a file.
class Child {
 public:
  Child() = default;
  Child(const Child&) = delete;
  Child& operator=(const Child&) = delete;
  ~Child() { stop(SIGKILL, std::chrono::milliseconds(2000)); }

  void start(const std::vector<std::string>& argv, const std::filesystem::path& stderr_file,
             bool pipes = false, const std::vector<std::pair<std::string, std::string>>& env = {}) {
    int in[2] = {-1, -1}, out[2] = {-1, -1};
    if (pipes && (::pipe2(in, O_CLOEXEC) != 0 || ::pipe2(out, O_CLOEXEC) != 0))
      throw std::runtime_error("pipe");
    pid_ = ::fork();
    if (pid_ < 0) throw std::runtime_error("fork");
    if (pid_ == 0) {
      if (pipes) {
        ::dup2(in[0], 0);
        ::dup2(out[1], 1);
      } else {
        const int devnull = ::open("/dev/null", O_RDWR);
        ::dup2(devnull, 0);
        ::dup2(devnull, 1);
      }
      const int err = ::open(stderr_file.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
      ::dup2(err, 2);
      for (const auto& [k, v] : env) ::setenv(k.c_str(), v.c_str(), 1);
      std::vector<char*> args;
      for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
      args.push_back(nullptr);
      // As a shell starts it: without the test's own descriptors (its DDS sockets, other children's pipes).
      ::close_range(3, ~0U, 0);
      ::execv(args[0], args.data());
      ::_exit(127);
    }
    if (pipes) {
      ::close(in[0]);
      ::close(out[1]);
      to_child_ = in[1];
      from_child_ = out[0];
    }
  }

  pid_t pid() const { return pid_; }
  bool running() {
    if (pid_ <= 0) return false;
    int status = 0;
    const pid_t r = ::waitpid(pid_, &status, WNOHANG);
    if (r == pid_) {
      exit_status_ = status;
      pid_ = -1;
      return false;
    }
    return true;
  }

  /// Sends `sig` to the saved PID and reaps it; escalates to SIGKILL after `grace`. Returns the wait status.
  std::optional<int> stop(int sig = SIGTERM,
                          std::chrono::milliseconds grace = std::chrono::milliseconds(5000)) {
    closePipes();
    if (pid_ <= 0) return exit_status_;
    ::kill(pid_, sig);
    const auto until = std::chrono::steady_clock::now() + grace;
    while (std::chrono::steady_clock::now() < until) {
      if (!running()) return exit_status_;
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    ::kill(pid_, SIGKILL);
    int status = 0;
    ::waitpid(pid_, &status, 0);
    pid_ = -1;
    exit_status_ = status;
    return exit_status_;
  }

  void writeLine(const std::string& line) {
    std::string s = line + "\n";
    const char* p = s.data();
    std::size_t left = s.size();
    while (left > 0) {
      const ssize_t n = ::write(to_child_, p, left);
      if (n <= 0) throw std::runtime_error("write to child failed");
      p += n;
      left -= static_cast<std::size_t>(n);
    }
  }

  /// Reads one line from the child's stdout; nullopt at EOF or after `timeout`.
  std::optional<std::string> readLine(std::chrono::milliseconds timeout) {
    const auto until = std::chrono::steady_clock::now() + timeout;
    for (;;) {
      if (auto nl = buf_.find('\n'); nl != std::string::npos) {
        std::string line = buf_.substr(0, nl);
        buf_.erase(0, nl + 1);
        return line;
      }
      const auto left =
          std::chrono::duration_cast<std::chrono::milliseconds>(until - std::chrono::steady_clock::now());
      if (left.count() <= 0) return std::nullopt;
      pollfd p{from_child_, POLLIN, 0};
      if (::poll(&p, 1, static_cast<int>(left.count())) <= 0) continue;
      char tmp[4096];
      const ssize_t n = ::read(from_child_, tmp, sizeof tmp);
      if (n <= 0) return std::nullopt;
      buf_.append(tmp, static_cast<std::size_t>(n));
    }
  }

  void closeStdin() {
    if (to_child_ >= 0) ::close(to_child_);
    to_child_ = -1;
  }

 private:
  void closePipes() {
    closeStdin();
    if (from_child_ >= 0) ::close(from_child_);
    from_child_ = -1;
  }

  pid_t pid_ = -1;
  std::optional<int> exit_status_;
  int to_child_ = -1;
  int from_child_ = -1;
  std::string buf_;
};

inline std::string readFile(const std::filesystem::path& p) {
  std::ifstream f(p);
  return {std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>()};
}

/// The Q-net weights for the test server: the bundled models/qnet-default.json. Defined in test_weights.cpp
/// so this header stays C++17 for the ROS test.
std::filesystem::path testWeights(const std::filesystem::path& dir);

/// The real fa-server (tests/common/fa_server.hpp) on a free loopback port with the example maps and a write
/// token (token()); start() waits for /readyz. start(port) restarts it on the same port.
class Server {
 public:
  explicit Server(std::filesystem::path dir) : dir_(std::move(dir)), weights_(testWeights(dir_)) {}

  /// `maps`: the maps folder (default: the example maps; a test that uploads maps gives its own temp folder);
  /// `extra`: more fa-server flags (limits).
  void start(int port = 0, const std::string& maps = {}, const std::vector<std::string>& extra = {}) {
    FaServerOptions o;
    o.weights = weights_;
    o.maps = maps.empty() ? std::string(FA_SOURCE_DIR) + "/examples/maps" : maps;
    o.port = port ? port : freePort();
    o.args = {"--threads", "1", "--log-level", "warn"};
    o.args.insert(o.args.end(), extra.begin(), extra.end());
    server_ = std::make_unique<FaServer>(dir_, o);
    if (!server_->ready()) throw std::runtime_error("fa-server did not become ready: " + server_->log());
  }
  void kill() {
    if (server_) server_->kill();
  }
  /// SIGTERM; the exit code (-1 if it did not stop within 5 s).
  std::optional<int> stop() {
    if (!server_) return std::nullopt;
    return server_->stop();
  }
  int port() const { return server_ ? server_->port() : 0; }
  std::string url() const { return "http://127.0.0.1:" + std::to_string(port()); }
  /// The server's write token (ClientConfig::bearer_token for map uploads) and the file that holds it
  /// (fa-bridge --write-token-file).
  std::string token() const { return server_ ? server_->token() : std::string(); }
  std::string tokenFile() const { return server_ ? server_->tokenFile().string() : std::string(); }

 private:
  std::filesystem::path dir_;
  std::filesystem::path weights_;
  std::unique_ptr<FaServer> server_;
};

}  // namespace fa_test
