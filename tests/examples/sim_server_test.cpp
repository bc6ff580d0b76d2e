// fa-sim's --server mode against the real fa-server binary on a loopback port: the scenario's map is uploaded
// (PUT /v1/maps/{id}), every plan is a real POST /v1/plan, and the deterministic methods must score what the
// library scores in-process (same weights, same scenario).
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>

#include <gtest/gtest.h>

#include "../common/fa_server.hpp"
#include "followahead/io/weights_io.hpp"
#include "followahead/sim/scenario.hpp"
#include "followahead/sim/simulator.hpp"

#ifndef FA_SERVER_BIN
#define FA_SERVER_BIN ""  // a build without the server: the test skips
#endif

namespace fs = std::filesystem;
using namespace followahead;
using namespace followahead::sim;

namespace {

// fa-server (tests/common/fa_server.hpp) with the bundled weights, a private, empty map folder and a write
// token, which HttpBackend reads from FA_WRITE_TOKEN_FILE as fa-sim does.
class FaServer {
 public:
  FaServer(const fs::path& weights, const fs::path& maps) {
    fs::create_directories(maps);
    fa_test::FaServerOptions o;
    o.binary = FA_SERVER_BIN;
    o.weights = weights;
    o.maps = maps;
    o.args = {"--threads", "1", "--log-level", "warn"};
    server_ = std::make_unique<fa_test::FaServer>(maps.parent_path(), o);
    if (!server_->ready()) throw std::runtime_error("fa-server did not become ready: " + server_->log());
    token_file_ = maps.parent_path() / "sim-write-token";
    std::ofstream(token_file_) << server_->token() << "\n";
    ::setenv("FA_WRITE_TOKEN_FILE", token_file_.c_str(), 1);
  }
  ~FaServer() { ::unsetenv("FA_WRITE_TOKEN_FILE"); }
  std::string url() const { return server_->url(); }

 private:
  std::unique_ptr<fa_test::FaServer> server_;
  fs::path token_file_;
};

TEST(SimServerMode, TheRealServerScoresWhatTheLibraryScores) {
  if (std::string(FA_SERVER_BIN).empty()) GTEST_SKIP() << "built without fa-server";
  const fs::path weights = fs::path(FA_SOURCE_DIR) / "models/qnet-default.json";
  const fs::path dir = fs::temp_directory_path() / ("fa-sim-server-" + std::to_string(getpid()));
  fs::remove_all(dir);
  FaServer server(weights, dir / "maps");
  auto qnet = std::make_shared<const QNet>(io::readWeightsFile(weights));
  // The server's default lead net, the bundled one.
  auto lead_qnet =
      std::make_shared<const QNet>(io::readWeightsFile(fs::path(FA_SOURCE_DIR) / "models/qnet-lead.json"));

  // A walk past a box in the walled room: the map must reach the server, or the runs differ.
  Scenario sc = loadScenario(fs::path(FA_SOURCE_DIR) / "examples/scenarios/room_straight_obstacle.yaml");
  sc.duration = 8.0;
  auto world = loadWorld(sc);
  // mcts_drl_oracle sends the person's true future as the request's prediction, and the server must use it;
  // drl (the paper's baseline) leaves the map out of its requests, drl_masked sends it; lead (the default)
  // sends its own options and the request's time.
  for (const char* name : {"drl", "drl_masked", "mcts_drl", "mcts_drl_oracle", "lead", "lead_rollout"}) {
    SCOPED_TRACE(name);
    MethodSpec m;
    ASSERT_TRUE(findMethod(name, m));
    LocalBackend local(qnet, world, lead_qnet);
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

// Among other people: the bridge model sends them with each plan (`lead`) or not (`lead_no_people`), and
// through the server they must reach the planner as they do in-process.
TEST(SimServerMode, ThePeopleInViewReachTheServersPlanner) {
  if (std::string(FA_SERVER_BIN).empty()) GTEST_SKIP() << "built without fa-server";
  const fs::path weights = fs::path(FA_SOURCE_DIR) / "models/qnet-default.json";
  const fs::path dir = fs::temp_directory_path() / ("fa-sim-server-people-" + std::to_string(getpid()));
  fs::remove_all(dir);
  FaServer server(weights, dir / "maps");
  auto qnet = std::make_shared<const QNet>(io::readWeightsFile(weights));
  auto lead_qnet =
      std::make_shared<const QNet>(io::readWeightsFile(fs::path(FA_SOURCE_DIR) / "models/qnet-lead.json"));
  Scenario sc =
      loadScenario(fs::path(FA_SOURCE_DIR) / "examples/scenarios/real/track_students001_209_crowd.yaml");
  ASSERT_FALSE(sc.crowd.empty());
  sc.duration = 20.0;
  auto world = loadWorld(sc);
  std::vector<RunResult> local_runs;
  for (const char* name : {"lead", "lead_no_people"}) {
    SCOPED_TRACE(name);
    MethodSpec m;
    ASSERT_TRUE(findMethod(name, m));
    LocalBackend local(qnet, world, lead_qnet);
    HttpBackend remote(server.url(), "", nullptr);
    const RunResult a = simulate(sc, *world, &local, m, SimOptions{});
    const RunResult b = simulate(sc, *world, &remote, m, SimOptions{});
    ASSERT_EQ(b.metrics.steps, a.metrics.steps);
    for (std::size_t i = 1; i < a.steps.size(); ++i) {
      ASSERT_EQ(b.steps[i].has_goal, a.steps[i].has_goal) << "step " << i;
      EXPECT_NEAR(b.steps[i].goal.x, a.steps[i].goal.x, 1e-3) << "step " << i;
      EXPECT_NEAR(b.steps[i].goal.y, a.steps[i].goal.y, 1e-3) << "step " << i;
    }
    local_runs.push_back(a);
  }
  // The people changed the plans: somewhere the two methods' goals differ.
  double most = 0.0;
  for (std::size_t i = 1; i < local_runs[0].steps.size(); ++i)
    most = std::max(most, std::hypot(local_runs[0].steps[i].goal.x - local_runs[1].steps[i].goal.x,
                                     local_runs[0].steps[i].goal.y - local_runs[1].steps[i].goal.y));
  EXPECT_GT(most, 0.1);
  fs::remove_all(dir);
}

}  // namespace
