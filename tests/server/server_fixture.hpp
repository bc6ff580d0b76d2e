#pragma once

// The fixture of the server's integration tests: the real build/server/fa-server on a free loopback port
// (tests/common/fa_server.hpp, with a write token), real HTTP (cpp-httplib client), a scratch map folder,
// every answer checked against schemas/ with the same valijson schemas the server embeds.
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <signal.h>
#include <sys/socket.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <map>
#include <random>
#include <regex>
#include <sstream>
#include <thread>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

// Before httplib.h: it pulls in <resolv.h>, whose `_res` macro breaks Eigen's headers.
#include "../common/fa_server.hpp"
#include "followahead/io/weights_io.hpp"
#include "followahead/server/schema_validator.hpp"

#include <httplib.h>

namespace server_test {

namespace fs = std::filesystem;
using nlohmann::json;
using namespace std::chrono_literals;

inline std::string readFile(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

inline const followahead::server::SchemaValidator& schemas() {
  static const followahead::server::SchemaValidator v;
  return v;
}

inline void expectValid(const std::string& schema, const json& doc) {
  const auto errors = schemas().validate(schema, doc);
  for (const auto& e : errors) ADD_FAILURE() << schema << ": " << e.pointer << ": " << e.detail;
}

// A small, valid, seeded random Q-net (until the bundled models/qnet-default.json exists on this branch).
inline fs::path makeWeights(const fs::path& dir) {
  followahead::QNetWeights w;
  w.observation = followahead::ObservationKind::RobotFramePoseSinCos;
  w.input_mean = Eigen::VectorXf::Zero(4);
  w.input_scale = Eigen::VectorXf::Ones(4);
  w.action_turns = {-std::numbers::pi / 4, 0.0, std::numbers::pi / 4};
  std::mt19937 gen(42);
  std::normal_distribution<float> n(0.0f, 0.3f);
  auto layer = [&](int out, int in, followahead::Activation a) {
    followahead::DenseLayer l;
    l.weight = Eigen::MatrixXf::NullaryExpr(out, in, [&] { return n(gen); });
    l.bias = Eigen::VectorXf::NullaryExpr(out, [&] { return n(gen); });
    l.activation = a;
    return l;
  };
  w.layers = {layer(16, 4, followahead::Activation::Tanh), layer(3, 16, followahead::Activation::Identity)};
  const fs::path p = dir / "weights.json";
  followahead::io::writeWeightsFile(w, p);
  return p;
}

// fa-server (tests/common/fa_server.hpp: started with a write token) and an HTTP client that presents it.
class ServerProcess : public fa_test::FaServer {
 public:
  using fa_test::FaServer::FaServer;
  httplib::Client client() const {
    httplib::Client c("127.0.0.1", port());
    c.set_tcp_nodelay(true);
    c.set_read_timeout(30, 0);
    if (!token().empty()) c.set_bearer_token_auth(token());
    return c;
  }
  int signalAndWait(int sig, std::chrono::milliseconds timeout, std::chrono::milliseconds* took = nullptr) {
    return stop(sig, timeout, took);
  }
};

class ServerTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("fa_server_test_" + std::to_string(getpid()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_ / "maps");
    for (const char* f : {"aws_small_house.yaml", "aws_small_house.pgm", "aws_bookstore.yaml",
                          "aws_bookstore.pgm", "willow_garage.yaml", "willow_garage.pgm", "geb079.bt"})
      fs::copy_file(fs::path(FA_SOURCE_DIR) / "examples/maps" / f, dir_ / "maps" / f);
    weights_ = makeWeights(dir_);
  }
  void TearDown() override {
    server_.reset();
    fs::remove_all(dir_);
  }
  ServerProcess& start(std::vector<std::string> extra = {}) {
    server_ = std::make_unique<ServerProcess>(dir_, options(std::move(extra)));
    EXPECT_GT(server_->port(), 0) << server_->log();
    // A server that exited or never answered /readyz fails here with its log, not later with a bare "no
    // answer" (CI saw GET /livez fail right after a start once, under ASan).
    EXPECT_TRUE(server_->ready()) << "fa-server not ready on port " << server_->port() << "\n"
                                  << server_->log();
    return *server_;
  }
  fa_test::FaServerOptions options(std::vector<std::string> extra = {}) const {
    fa_test::FaServerOptions o;
    o.weights = weights_;
    o.maps = dir_ / "maps";
    o.args = std::move(extra);
    return o;
  }
  static json request(const char* name) {
    return json::parse(readFile(fs::path(FA_SOURCE_DIR) / "examples/requests" / name));
  }
  static httplib::Result post(httplib::Client& c, const json& body, const char* path = "/v1/plan") {
    return c.Post(path, body.dump(), "application/json");
  }
  // Checks a problem+json answer: status, content type, schema, request id, and (optionally) the pointer.
  static json expectProblem(const httplib::Result& r, int status, const std::string& pointer = "\x01") {
    EXPECT_TRUE(r);
    if (!r) return {};
    EXPECT_EQ(r->status, status) << r->body.substr(0, 400);
    EXPECT_EQ(r->get_header_value("Content-Type"), "application/problem+json");
    const json body = json::parse(r->body);
    expectValid("problem.schema.json", body);
    EXPECT_EQ(body["status"], status);
    EXPECT_EQ(body["request_id"], r->get_header_value("X-Request-ID"));
    EXPECT_FALSE(r->get_header_value("X-Request-ID").empty());
    if (pointer != "\x01") {
      bool found = false;
      for (const auto& e : body.value("errors", json::array()))
        if (e["pointer"] == pointer) found = true;
      EXPECT_TRUE(found) << "no error at " << pointer << " in " << body.dump();
    }
    return body;
  }
  static double metric(httplib::Client& c, const std::string& line_prefix) {
    auto r = c.Get("/metrics");
    EXPECT_TRUE(r);
    std::istringstream in(r->body);
    std::string line;
    while (std::getline(in, line))
      if (line.rfind(line_prefix + " ", 0) == 0) return std::stod(line.substr(line_prefix.size() + 1));
    return 0.0;
  }

  fs::path dir_;
  fs::path weights_;
  std::unique_ptr<ServerProcess> server_;
};

/// A raw TCP connection to the server, for what an HTTP client library will not do: trickle, stall, pipeline,
/// hold a connection idle. Blocking with timeouts; closed on destruction.
class RawConnection {
 public:
  explicit RawConnection(int port) {
    fd_ = ::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    a.sin_port = htons(static_cast<std::uint16_t>(port));
    if (fd_ < 0 || ::connect(fd_, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0) {
      if (fd_ >= 0) ::close(fd_);
      fd_ = -1;
    }
    const int one = 1;
    if (fd_ >= 0) ::setsockopt(fd_, IPPROTO_TCP, TCP_NODELAY, &one, sizeof one);
  }
  ~RawConnection() {
    if (fd_ >= 0) ::close(fd_);
  }
  RawConnection(const RawConnection&) = delete;
  RawConnection& operator=(const RawConnection&) = delete;
  bool connected() const { return fd_ >= 0; }

  /// False when the server has closed (or reset) the connection.
  bool send(const std::string& bytes) {
    std::size_t done = 0;
    while (done < bytes.size()) {
      const ssize_t n = ::send(fd_, bytes.data() + done, bytes.size() - done, MSG_NOSIGNAL);
      if (n <= 0) return false;
      done += static_cast<std::size_t>(n);
    }
    return true;
  }
  /// Reads until `until` has arrived (or EOF / timeout); returns everything read so far.
  std::string readUntil(const std::string& until, std::chrono::milliseconds timeout = 10s) {
    const auto end = std::chrono::steady_clock::now() + timeout;
    while (buffer_.find(until) == std::string::npos) {
      const auto left =
          std::chrono::duration_cast<std::chrono::milliseconds>(end - std::chrono::steady_clock::now());
      if (left.count() <= 0 || !readSome(left)) break;
    }
    return buffer_;
  }
  /// One whole answer (headers and a Content-Length body); "" on EOF or timeout. Consumed from the buffer.
  std::string readAnswer(std::chrono::milliseconds timeout = 10s) {
    readUntil("\r\n\r\n", timeout);
    const auto head_end = buffer_.find("\r\n\r\n");
    if (head_end == std::string::npos) return {};
    std::size_t length = 0;
    std::smatch m;
    const std::string head = buffer_.substr(0, head_end);
    if (std::regex_search(head, m, std::regex("[Cc]ontent-[Ll]ength: *([0-9]+)"))) length = std::stoul(m[1]);
    const bool head_only = head.rfind("HTTP/1.1 1", 0) == 0 || head.rfind("HTTP/1.1 204", 0) == 0;
    const std::size_t total = head_end + 4 + (head_only ? 0 : length);
    const auto end = std::chrono::steady_clock::now() + timeout;
    while (buffer_.size() < total) {
      const auto left =
          std::chrono::duration_cast<std::chrono::milliseconds>(end - std::chrono::steady_clock::now());
      if (left.count() <= 0 || !readSome(left)) return {};
    }
    std::string answer = buffer_.substr(0, total);
    buffer_.erase(0, total);
    return answer;
  }
  /// True when the server closes the connection within `timeout` (EOF or reset), reading what comes first.
  bool closedWithin(std::chrono::milliseconds timeout) {
    const auto end = std::chrono::steady_clock::now() + timeout;
    while (true) {
      const auto left =
          std::chrono::duration_cast<std::chrono::milliseconds>(end - std::chrono::steady_clock::now());
      if (left.count() <= 0) return false;
      pollfd p{fd_, POLLIN, 0};
      if (::poll(&p, 1, static_cast<int>(left.count())) <= 0) continue;
      char tmp[4096];
      const ssize_t n = ::recv(fd_, tmp, sizeof tmp, 0);
      if (n <= 0) return true;
      buffer_.append(tmp, static_cast<std::size_t>(n));
    }
  }
  const std::string& received() const { return buffer_; }

 private:
  bool readSome(std::chrono::milliseconds timeout) {
    pollfd p{fd_, POLLIN, 0};
    if (::poll(&p, 1, static_cast<int>(timeout.count())) <= 0) return false;
    char tmp[65536];
    const ssize_t n = ::recv(fd_, tmp, sizeof tmp, 0);
    if (n <= 0) return false;
    buffer_.append(tmp, static_cast<std::size_t>(n));
    return true;
  }

  int fd_ = -1;
  std::string buffer_;
};

/// The status code of a raw answer ("HTTP/1.1 408 ..." -> 408), 0 when there is none.
inline int statusOf(const std::string& answer) {
  if (answer.size() < 12 || answer.rfind("HTTP/1.", 0) != 0) return 0;
  return std::atoi(answer.c_str() + 9);
}
/// The body of a raw answer.
inline std::string bodyOf(const std::string& answer) {
  const auto p = answer.find("\r\n\r\n");
  return p == std::string::npos ? std::string() : answer.substr(p + 4);
}

}  // namespace server_test
