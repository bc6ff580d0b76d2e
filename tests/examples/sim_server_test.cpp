// fa-sim's --server mode against the real fa-server binary on a loopback port: the scenario's map is uploaded
// (PUT /v1/maps/{id}), every plan is a real POST /v1/plan, and the deterministic methods must score what the
// library scores in-process (same weights, same scenario).
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "../common/free_port.hpp"
#include "followahead/io/weights_io.hpp"
#include "followahead/sim/scenario.hpp"
#include "followahead/sim/simulator.hpp"

// After Eigen (through the headers above): <resolv.h>, which httplib includes, defines a macro _res.
#include <httplib.h>

extern char** environ;

#ifndef FA_SERVER_BIN
#define FA_SERVER_BIN ""  // a build without the server: the test skips
#endif

namespace fs = std::filesystem;
using namespace followahead;
using namespace followahead::sim;

namespace {

// fa-server with the bundled weights and a private, empty map folder; stopped with SIGTERM, reaped.
class FaServer {
 public:
  FaServer(const fs::path& weights, const fs::path& maps) : port_(fa_test::freePort()) {
    fs::create_directories(maps);
    const std::vector<std::string> args{
        FA_SERVER_BIN, "--host",         "127.0.0.1", "--port",      std::to_string(port_),
        "--weights",   weights.string(), "--maps",    maps.string(), "--threads",
        "1",           "--log-level",    "warn"};
    std::vector<char*> argv;
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    if (posix_spawn(&pid_, FA_SERVER_BIN, nullptr, nullptr, argv.data(), environ) != 0)
      throw std::runtime_error("cannot start " + std::string(FA_SERVER_BIN));
    httplib::Client probe("127.0.0.1", port_);
    probe.set_connection_timeout(std::chrono::milliseconds(200));
    for (int i = 0; i < 400; ++i) {
      if (auto r = probe.Get("/readyz"); r && r->status == 200) return;
      std::this_thread::sleep_for(std::chrono::milliseconds(25));
    }
    stop();
    throw std::runtime_error("fa-server did not become ready");
  }
  ~FaServer() { stop(); }
  std::string url() const { return "http://127.0.0.1:" + std::to_string(port_); }

 private:
  void stop() {
    if (pid_ <= 0) return;
    ::kill(pid_, SIGTERM);
    int status = 0;
    for (int i = 0; i < 200 && waitpid(pid_, &status, WNOHANG) == 0; ++i)
      std::this_thread::sleep_for(std::chrono::milliseconds(25));
    if (waitpid(pid_, &status, WNOHANG) == 0) {
      ::kill(pid_, SIGKILL);
      waitpid(pid_, &status, 0);
    }
    pid_ = -1;
  }
  int port_;
  pid_t pid_ = -1;
};

TEST(SimServerMode, TheRealServerScoresWhatTheLibraryScores) {
  if (std::string(FA_SERVER_BIN).empty()) GTEST_SKIP() << "built without fa-server";
  const fs::path weights = fs::path(FA_SOURCE_DIR) / "models/qnet-default.json";
  const fs::path dir = fs::temp_directory_path() / ("fa-sim-server-" + std::to_string(getpid()));
  fs::remove_all(dir);
  FaServer server(weights, dir / "maps");
  auto qnet = std::make_shared<const QNet>(io::readWeightsFile(weights));

  // A walk past a box in the walled room: the map must reach the server, or the runs differ.
  Scenario sc = loadScenario(fs::path(FA_SOURCE_DIR) / "examples/scenarios/room_straight_obstacle.yaml");
  sc.duration = 8.0;
  auto world = loadWorld(sc);
  // mcts_drl_oracle sends the person's true future as the request's prediction, and the server must use it;
  // drl (the paper's baseline) leaves the map out of its requests, drl_masked sends it.
  for (const char* name : {"drl", "drl_masked", "mcts_drl", "mcts_drl_oracle"}) {
    SCOPED_TRACE(name);
    MethodSpec m;
    ASSERT_TRUE(findMethod(name, m));
    LocalBackend local(qnet, world);
    HttpBackend remote(server.url(), "sim_room", world.get());
    const RunResult a = simulate(sc, *world, &local, m, SimOptions{});
    const RunResult b = simulate(sc, *world, &remote, m, SimOptions{});
    ASSERT_EQ(a.metrics.steps, 16);
    ASSERT_EQ(b.metrics.steps, a.metrics.steps);
    EXPECT_EQ(b.metrics.no_goal, a.metrics.no_goal);
    EXPECT_EQ(b.metrics.collisions, a.metrics.collisions);
    // The answer's numbers have 6 decimals: the runs agree to well under a millimetre.
    EXPECT_NEAR(b.metrics.reward_sum, a.metrics.reward_sum, 1e-3);
    EXPECT_NEAR(b.metrics.distance_mean, a.metrics.distance_mean, 1e-3);
    for (std::size_t i = 1; i < a.steps.size(); ++i) {
      ASSERT_EQ(b.steps[i].has_goal, a.steps[i].has_goal) << "step " << i;
      EXPECT_NEAR(b.steps[i].goal.x, a.steps[i].goal.x, 1e-3) << "step " << i;
      EXPECT_NEAR(b.steps[i].goal.y, a.steps[i].goal.y, 1e-3) << "step " << i;
    }
  }
  EXPECT_TRUE(fs::exists(dir / "maps/sim_room.yaml")) << "the scenario's map was not uploaded";
  fs::remove_all(dir);
}

}  // namespace
