#pragma once

// The one way the tests start the real fa-server: a child process on a loopback port, its output in a log
// file, killed by its saved PID (never by name) and reaped. C++17 and header-only, so every test folder (the
// ROS test, built as C++17, too) can use it; it needs no HTTP library (readiness is a raw GET /readyz).
#include <fcntl.h>
#include <netinet/in.h>
#include <poll.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <optional>
#include <regex>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "free_port.hpp"

namespace fa_test {

/// How to start fa-server. By default: --host 127.0.0.1, a free port, the given weights and maps, and a write
/// token in a private file (token()), so that tests exercise writes the way a deployment does.
struct FaServerOptions {
  std::filesystem::path
      binary;  ///< default: $FA_BINARY_DIR/server/fa-server, else FA_BINARY_DIR at build time
  std::filesystem::path weights;  ///< --weights (required unless `defaults` is false)
  std::filesystem::path maps;     ///< --maps (required unless `defaults` is false)
  std::vector<std::string> args;  ///< more flags, after the defaults
  int port = 0;                   ///< 0: a free one
  bool write_token = true;        ///< --write-token-file with a fresh token (token())
  /// false: none of the flags above; only `args` and `env` (e.g. a Deployment's environment).
  bool defaults = true;
  /// Variables for the child; with `clean_env` only these (plus PATH), else added to the test's own.
  std::vector<std::pair<std::string, std::string>> env;
  bool clean_env = false;
  bool wait_ready = true;  ///< wait for GET /readyz = 200 (plain HTTP)
  std::chrono::milliseconds ready_timeout{20000};
};

/// One fa-server process. The constructor returns once it is ready (or has exited: see exited()).
class FaServer {
 public:
  FaServer(const std::filesystem::path& workdir, FaServerOptions options) : options_(std::move(options)) {
    std::filesystem::create_directories(workdir);
    static int started = 0;
    const std::string n = std::to_string(::getpid()) + "-" + std::to_string(++started);
    log_ = workdir /
           ("fa-server-" + n + ".log");  // each start its own: a restart is never read from the old log
    std::vector<std::string> flags;
    if (options_.defaults) {
      flags = {"--host", "127.0.0.1",           "--weights", options_.weights.string(),
               "--maps", options_.maps.string()};
      if (options_.write_token) {
        token_ = "test-token-" + n + "-" +
                 std::to_string(std::chrono::steady_clock::now().time_since_epoch().count());
        token_file_ = workdir / ("write-token-" + n);
        std::ofstream(token_file_) << token_ << "\n";
        ::chmod(token_file_.c_str(), 0600);
        flags.insert(flags.end(), {"--write-token-file", token_file_.string()});
      }
    }
    flags.insert(flags.end(), options_.args.begin(), options_.args.end());
    if (!options_.defaults) {  // the port is the environment's or the flags' own: read it from the log
      spawn(withBinary(flags));
      readPort();
      if (options_.wait_ready && port_ > 0) waitReady();
      return;
    }
    // A port the kernel just handed out, tried; another one if something took it meanwhile (exit 2).
    for (int attempt = 0; attempt < 5; ++attempt) {
      port_ = options_.port > 0 ? options_.port : freePort();
      std::vector<std::string> argv = withBinary(flags);
      argv.insert(argv.end(), {"--port", std::to_string(port_)});
      spawn(argv);
      if (!options_.wait_ready) return;
      waitReady();
      if (ready_ || options_.port > 0 || running() || log().find("cannot listen") == std::string::npos)
        return;
    }
  }
  FaServer(const FaServer&) = delete;
  FaServer& operator=(const FaServer&) = delete;
  ~FaServer() { kill(); }

  int port() const { return port_; }
  std::string url() const { return "http://127.0.0.1:" + std::to_string(port_); }
  /// The write token the server was started with ("" without one).
  const std::string& token() const { return token_; }
  /// The file holding it (what a client such as fa-bridge --write-token-file reads); empty without one.
  const std::filesystem::path& tokenFile() const { return token_file_; }
  pid_t pid() const { return pid_; }
  std::string log() const {
    std::ifstream in(log_);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
  }

  bool running() {
    if (pid_ <= 0) return false;
    int status = 0;
    if (::waitpid(pid_, &status, WNOHANG) == pid_) {
      reaped(status);
      return false;
    }
    return true;
  }
  bool exited() { return !running(); }
  /// GET /readyz answered 200 before the constructor returned.
  bool ready() const { return ready_; }

  /// Sends `sig` and waits up to `timeout` for the exit; returns the exit code (128 + signal for a signal),
  /// or -1 when it is still running then. `took`: how long it took.
  int stop(int sig = SIGTERM, std::chrono::milliseconds timeout = std::chrono::milliseconds(5000),
           std::chrono::milliseconds* took = nullptr) {
    if (!running()) return exit_code_;
    const auto start = std::chrono::steady_clock::now();
    ::kill(pid_, sig);
    while (std::chrono::steady_clock::now() - start < timeout) {
      if (!running()) {
        if (took)
          *took =
              std::chrono::duration_cast<std::chrono::milliseconds>(std::chrono::steady_clock::now() - start);
        return exit_code_;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    return -1;
  }
  /// SIGKILL, reaped.
  void kill() {
    if (!running()) return;
    ::kill(pid_, SIGKILL);
    int status = 0;
    ::waitpid(pid_, &status, 0);
    reaped(status);
  }
  /// For a server that should fail at start: waits for its exit code.
  int exitCode() {
    if (pid_ > 0) {
      int status = 0;
      ::waitpid(pid_, &status, 0);
      reaped(status);
    }
    return exit_code_;
  }

 private:
  std::filesystem::path binary() const {
    if (!options_.binary.empty()) return options_.binary;
    const char* env = std::getenv("FA_BINARY_DIR");
#ifdef FA_BINARY_DIR
    const std::filesystem::path dir = env ? std::filesystem::path(env) : std::filesystem::path(FA_BINARY_DIR);
#else
    const std::filesystem::path dir = env ? std::filesystem::path(env) : std::filesystem::path("build");
#endif
    return dir / "server" / "fa-server";
  }

  std::vector<std::string> withBinary(const std::vector<std::string>& flags) const {
    std::vector<std::string> argv{binary().string()};
    argv.insert(argv.end(), flags.begin(), flags.end());
    return argv;
  }

  void spawn(const std::vector<std::string>& argv) {
    std::vector<std::string> env_strings;
    if (options_.clean_env) env_strings.push_back("PATH=/usr/bin:/bin");
    for (const auto& [k, v] : options_.env) env_strings.push_back(k + "=" + v);
    std::fflush(stdout);  // else the child re-flushes the parent's buffered output
    std::fflush(stderr);
    pid_ = ::fork();
    if (pid_ < 0) throw std::runtime_error("fork failed");
    if (pid_ == 0) {
      ::prctl(PR_SET_PDEATHSIG, SIGKILL);  // never outlive the test process, even if it crashes
      const int out = ::open(log_.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      const int in = ::open("/dev/null", O_RDONLY);
      ::dup2(in, 0);
      ::dup2(out, 1);
      ::dup2(out, 2);
      if (options_.clean_env) ::clearenv();
      for (const auto& kv : env_strings) ::putenv(const_cast<char*>(kv.c_str()));
      std::vector<char*> args;
      for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
      args.push_back(nullptr);
      // As a shell starts it: without the test's own descriptors (its DDS sockets, other children's pipes).
      ::close_range(3, ~0U, 0);
      ::execv(args[0], args.data());
      ::_exit(127);
    }
  }

  void readPort() {
    const std::regex listening(R"(listening on https?://[^:]+:([0-9]+))");
    const auto until = std::chrono::steady_clock::now() + options_.ready_timeout;
    while (std::chrono::steady_clock::now() < until) {
      std::smatch m;
      const std::string text = log();
      if (std::regex_search(text, m, listening)) {
        port_ = std::stoi(m[1]);
        return;
      }
      if (!running()) return;
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
  }

  void waitReady() {
    const auto until = std::chrono::steady_clock::now() + options_.ready_timeout;
    while (std::chrono::steady_clock::now() < until && running()) {
      if ((ready_ = readyz())) return;
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
  }

  // GET /readyz over a fresh loopback connection: true on a 200 within half a second.
  bool readyz() const {
    const int fd = ::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
    if (fd < 0) return false;
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    a.sin_port = htons(static_cast<std::uint16_t>(port_));
    bool ok = false;
    if (::connect(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) == 0) {
      const char request[] = "GET /readyz HTTP/1.1\r\nHost: 127.0.0.1\r\nConnection: close\r\n\r\n";
      if (::send(fd, request, sizeof request - 1, MSG_NOSIGNAL) == static_cast<ssize_t>(sizeof request - 1)) {
        pollfd p{fd, POLLIN, 0};
        char buf[64] = {};
        if (::poll(&p, 1, 500) > 0 && ::recv(fd, buf, sizeof buf - 1, 0) > 12)
          ok = std::strncmp(buf, "HTTP/1.1 200", 12) == 0;
      }
    }
    ::close(fd);
    return ok;
  }

  void reaped(int status) {
    pid_ = -1;
    exit_code_ = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  }

  FaServerOptions options_;
  std::filesystem::path log_;
  std::string token_;
  std::filesystem::path token_file_;
  pid_t pid_ = -1;
  int port_ = -1;
  int exit_code_ = -1;
  bool ready_ = false;
};

}  // namespace fa_test
