// fa-bridge's --write-token-file (and FA_BRIDGE_WRITE_TOKEN_FILE): the token reaches the server as
// "Authorization: Bearer <token>". Today's fa-server asks for no credential, so a cpp-httplib server in this
// process stands in and records the header; a missing token file stops fa-bridge at start with a message.
#include <gtest/gtest.h>

#include <mutex>

#include <httplib.h>
#include <nlohmann/json.hpp>

#include "../process.hpp"

namespace {

using namespace std::chrono_literals;

struct RecordingServer {
  httplib::Server http;
  std::thread thread;
  int port = 0;
  std::mutex m;
  std::vector<std::string> auth;
  RecordingServer() {
    http.Post("/v1/plan", [this](const httplib::Request& req, httplib::Response& res) {
      {
        std::lock_guard l(m);
        auth.push_back(req.get_header_value("Authorization"));
      }
      res.set_content(R"({"status":"ok","goal":{"x":1,"y":0,"theta":0},"value":0.5,"path":[],
                          "human_prediction":[],"tree":null,"stats":{"expansions":1,"nodes":1,"collisions":0,
                          "occlusions":0,"plan_ms":0.1,"map_cache":"none"},"map":null})",
                      "application/json");
    });
    port = http.bind_to_any_port("127.0.0.1");
    thread = std::thread([this] { http.listen_after_bind(); });
    while (!http.is_running()) std::this_thread::sleep_for(1ms);
  }
  ~RecordingServer() {
    http.stop();
    thread.join();
  }
};

std::vector<std::string> runBridge(const std::filesystem::path& dir, const std::vector<std::string>& extra,
                                   const std::vector<std::pair<std::string, std::string>>& env,
                                   RecordingServer& s) {
  fa_test::Child bridge;
  std::vector<std::string> argv = {std::string(FA_BINARY_DIR) + "/clients/fa-bridge", "--adapter", "ndjson",
                                   "--server", "http://127.0.0.1:" + std::to_string(s.port)};
  argv.insert(argv.end(), extra.begin(), extra.end());
  bridge.start(argv, dir / "bridge.err", /*pipes=*/true, env);
  for (int k = 0; k <= 6; ++k) {
    const double t = 0.1 * k;
    bridge.writeLine(nlohmann::json{{"type", "person"}, {"t", t}, {"x", -1.2 + 0.05 * k}, {"y", 0}}.dump());
    bridge.writeLine(nlohmann::json{{"type", "odom"}, {"t", t}, {"x", 0}, {"y", 0}, {"theta", 0}}.dump());
  }
  bridge.writeLine(R"({"type":"sync","id":1})");
  while (auto l = bridge.readLine(10s)) {
    if (l->find("\"sync\"") != std::string::npos) break;
  }
  bridge.closeStdin();
  bridge.stop(SIGCONT, 5000ms);
  std::lock_guard l(s.m);
  return s.auth;
}

TEST(BridgeToken, TheTokenFileIsSentAsABearerToken) {
  const auto dir = fa_test::tempDir("bridge-token");
  std::ofstream(dir / "token") << "tok-123\n";
  {
    RecordingServer s;
    auto auth = runBridge(dir, {"--write-token-file", (dir / "token").string()}, {}, s);
    ASSERT_FALSE(auth.empty()) << fa_test::readFile(dir / "bridge.err");
    for (const auto& a : auth) EXPECT_EQ(a, "Bearer tok-123");
  }
  {
    RecordingServer s;
    auto auth = runBridge(dir, {}, {{"FA_BRIDGE_WRITE_TOKEN_FILE", (dir / "token").string()}}, s);
    ASSERT_FALSE(auth.empty());
    EXPECT_EQ(auth.front(), "Bearer tok-123") << "from the environment variable";
  }
  {
    RecordingServer s;
    auto auth = runBridge(dir, {}, {}, s);
    ASSERT_FALSE(auth.empty());
    EXPECT_EQ(auth.front(), "") << "no token, no header";
  }
  fa_test::Child bad;
  bad.start(
      {std::string(FA_BINARY_DIR) + "/clients/fa-bridge", "--write-token-file", (dir / "missing").string()},
      dir / "bad.err");
  auto status = bad.stop(SIGCONT, 5000ms);
  ASSERT_TRUE(status);
  EXPECT_TRUE(WIFEXITED(*status) && WEXITSTATUS(*status) == 2);
  EXPECT_NE(fa_test::readFile(dir / "bad.err").find("cannot read"), std::string::npos);
  std::filesystem::remove_all(dir);
}

}  // namespace
