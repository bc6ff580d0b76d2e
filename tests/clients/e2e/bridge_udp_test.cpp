// The UDP adapter over loopback, in real time (ClockMode::Live): the real fa-server, the real fa-bridge, and
// this test as the embedded base sending odom/person datagrams at 10 Hz and receiving goal/hold/state
// datagrams.
#include <gtest/gtest.h>

#include <arpa/inet.h>

#include <nlohmann/json.hpp>

#include "../process.hpp"

namespace {

using nlohmann::json;
using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;

class UdpPeer {
 public:
  UdpPeer() {
    fd_ = ::socket(AF_INET, SOCK_DGRAM, 0);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    ::bind(fd_, reinterpret_cast<sockaddr*>(&a), sizeof a);
    socklen_t len = sizeof a;
    ::getsockname(fd_, reinterpret_cast<sockaddr*>(&a), &len);
    port_ = ntohs(a.sin_port);
  }
  ~UdpPeer() { ::close(fd_); }
  int port() const { return port_; }
  void send(int port, const std::string& s) {
    sockaddr_in to{};
    to.sin_family = AF_INET;
    to.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    to.sin_port = htons(static_cast<std::uint16_t>(port));
    ::sendto(fd_, s.data(), s.size(), 0, reinterpret_cast<sockaddr*>(&to), sizeof to);
  }
  std::vector<json> drain(std::chrono::milliseconds wait) {
    std::vector<json> out;
    const auto until = Clock::now() + wait;
    char buf[65536];
    for (;;) {
      const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(until - Clock::now()).count();
      pollfd p{fd_, POLLIN, 0};
      if (::poll(&p, 1, static_cast<int>(std::max<long>(0, left))) <= 0) return out;
      const ssize_t n = ::recv(fd_, buf, sizeof buf, 0);
      if (n > 0) out.push_back(json::parse(std::string(buf, static_cast<std::size_t>(n)), nullptr, false));
    }
  }

 private:
  int fd_ = -1;
  int port_ = 0;
};

TEST(BridgeUdp, GoalsOverLoopbackAndHoldWhenTheBaseGoesQuiet) {
  const auto dir = fa_test::tempDir("bridge-udp");
  fa_test::Server server(dir);
  server.start();
  UdpPeer base;
  const int bridge_port = fa_test::freePort(SOCK_DGRAM);
  fa_test::Child bridge;
  bridge.start({std::string(FA_BINARY_DIR) + "/clients/fa-bridge", "--adapter", "udp", "--server",
                server.url(), "--udp-listen", "127.0.0.1:" + std::to_string(bridge_port), "--udp-send",
                "127.0.0.1:" + std::to_string(base.port())},
               dir / "bridge.err");
  // A malformed datagram until its error comes back: then the bridge is bound (a fixed sleep was too short
  // on a loaded machine, and the one datagram was lost).
  std::vector<json> got;
  const auto bound_by = Clock::now() + 10s;
  while (Clock::now() < bound_by && got.empty()) {
    base.send(bridge_port, "{ not json");
    got = base.drain(100ms);
  }

  // The base's own clock: an arbitrary epoch; the bridge needs no synchronised clock.
  const double epoch = 5000.0;
  const auto t0 = Clock::now();
  for (int k = 0; k < 25; ++k) {
    const double t = epoch + 0.1 * k;
    const double px = -1.2 + 0.04 * k;
    // Two messages in one datagram, newline-separated.
    base.send(bridge_port, json{{"type", "odom"}, {"t", t}, {"x", 0}, {"y", 0}, {"theta", 0}}.dump() + "\n" +
                               json{{"type", "person"}, {"t", t}, {"x", px}, {"y", 0}, {"theta", 0}}.dump());
    auto more = base.drain(std::chrono::duration_cast<std::chrono::milliseconds>(
        t0 + std::chrono::milliseconds(100 * (k + 1)) - Clock::now()));
    got.insert(got.end(), more.begin(), more.end());
  }
  // Then silence: within odom_timeout + one period the bridge holds.
  auto tail = base.drain(1500ms);
  got.insert(got.end(), tail.begin(), tail.end());
  bridge.stop(SIGTERM);
  server.stop();

  int goals = 0;
  bool error = false, following = false, stale = false;
  for (const auto& j : got) {
    ASSERT_FALSE(j.is_discarded());
    if (j["type"] == "goal") {
      ++goals;
      EXPECT_GE(j["t"].get<double>(), epoch);
      EXPECT_GT(j["x"].get<double>(), -3.0);
    }
    if (j["type"] == "error" && j["message"] == "not valid JSON") error = true;
    if (j["type"] == "state" && j["text"] == "following") following = true;
    if (j["type"] == "hold" && j["reason"] == "odometry stale") stale = true;
  }
  EXPECT_TRUE(error) << "the malformed datagram is reported back";
  EXPECT_TRUE(following);
  EXPECT_GE(goals, 1) << fa_test::readFile(dir / "bridge.err");
  EXPECT_TRUE(stale) << "silence means stale inputs: hold";
  if (!HasFailure()) std::filesystem::remove_all(dir);
}

}  // namespace
