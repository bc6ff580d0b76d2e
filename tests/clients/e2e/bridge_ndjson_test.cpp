// End-to-end: the real fa-server on a free loopback port, the real fa-bridge with the NDJSON adapter, and a
// simulated base (unicycle driving to the goal, v <= 0.65 m/s, |omega| <= 2 rad/s) and person walking in free
// space, stepped by this driver at 10 Hz for 60 simulated seconds. Stamps drive the bridge
// (ClockMode::Stamps), so the run is faster than real time; a sync line after each step makes it lock-step.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include <nlohmann/json.hpp>

#include "../process.hpp"

namespace {

using nlohmann::json;
using namespace std::chrono_literals;

double wrap(double a) {
  a = std::remainder(a, 2.0 * std::numbers::pi);
  return a <= -std::numbers::pi ? a + 2.0 * std::numbers::pi : a;
}

struct Pose {
  double x = 0, y = 0, theta = 0;
};

// Drives toward the goal at distance / 2 s (capped at 0.65 m/s): the goal ends a 6 x 0.3 m path planned for
// 3 s, whose straight-line distance is shorter than the 1.8 m path, so this is about the planned 0.6 m/s.
void stepBase(Pose& r, const std::optional<Pose>& goal, double dt) {
  constexpr double kVmax = 0.65, kWmax = 2.0, kHorizon = 2.0;
  if (!goal) return;
  const double dx = goal->x - r.x, dy = goal->y - r.y;
  const double dist = std::hypot(dx, dy);
  double v = 0, w = 0;
  if (dist > 0.05) {
    const double e = wrap(std::atan2(dy, dx) - r.theta);
    w = std::clamp(3.0 * e, -kWmax, kWmax);
    v = std::clamp(dist / kHorizon, 0.0, kVmax) * std::max(0.0, std::cos(e));
  } else {
    w = std::clamp(3.0 * wrap(goal->theta - r.theta), -kWmax, kWmax);
  }
  r.theta = wrap(r.theta + w * dt);
  r.x += v * std::cos(r.theta) * dt;
  r.y += v * std::sin(r.theta) * dt;
}

// A gentle S-walk at 0.45 m/s.
void stepPerson(Pose& p, double t, double dt) {
  p.theta = wrap(p.theta + 0.12 * std::sin(2.0 * std::numbers::pi * t / 24.0) * dt);
  p.x += 0.45 * std::cos(p.theta) * dt;
  p.y += 0.45 * std::sin(p.theta) * dt;
}

class BridgeNdjson : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fa_test::tempDir("bridge-ndjson");
    server_ = std::make_unique<fa_test::Server>(dir_);
    server_->start();
  }
  void TearDown() override {
    bridge_.stop(SIGTERM);
    server_->stop();
    if (!HasFailure()) std::filesystem::remove_all(dir_);
  }
  void startBridge(std::vector<std::string> extra = {}) {
    std::vector<std::string> argv = {std::string(FA_BINARY_DIR) + "/clients/fa-bridge",
                                     "--adapter",
                                     "ndjson",
                                     "--server",
                                     server_->url(),
                                     "--write-token-file",
                                     server_->tokenFile(),
                                     "--attempts",
                                     "2"};
    argv.insert(argv.end(), extra.begin(), extra.end());
    bridge_.start(argv, dir_ / "bridge.err", /*pipes=*/true);
  }
  // Sends a sync and returns every line the bridge wrote before echoing it.
  std::vector<json> sync() {
    const int id = ++sync_id_;
    bridge_.writeLine(json{{"type", "sync"}, {"id", id}}.dump());
    std::vector<json> out;
    for (;;) {
      auto line = bridge_.readLine(10s);
      if (!line) {
        ADD_FAILURE() << "no sync answer from fa-bridge; its stderr:\n"
                      << fa_test::readFile(dir_ / "bridge.err");
        return out;
      }
      json j = json::parse(*line, nullptr, false);
      EXPECT_FALSE(j.is_discarded()) << "fa-bridge wrote a line that is not JSON: " << *line;
      if (j.is_discarded()) continue;
      if (j["type"] == "sync" && j["id"] == id) return out;
      out.push_back(std::move(j));
    }
  }

  std::filesystem::path dir_;
  std::unique_ptr<fa_test::Server> server_;
  fa_test::Child bridge_;
  int sync_id_ = 0;
};

TEST_F(BridgeNdjson, StaysAheadSurvivesAServerRestartAndSkipsMalformedLines) {
  startBridge();
  constexpr double kDt = 0.1, kEnd = 60.0, kKill = 30.0, kRestart = 32.0, kGarbage = 10.0;
  Pose robot{0, 0, 0}, person{-1.2, 0, 0};
  std::optional<Pose> goal;
  std::vector<json> goals, holds, states, errors;
  double sum_d = 0, sum_alpha = 0;
  int samples = 0;
  double last_goal_stamp = -1;
  std::uint64_t last_seq = 0;
  bool killed = false, restarted = false;
  std::string state = "waiting";
  int garbage_lines = 0;

  for (int k = 0; k * kDt <= kEnd + 1e-9; ++k) {
    const double t = k * kDt;
    if (k > 0) {
      stepBase(robot, goal, kDt);
      stepPerson(person, t, kDt);
    }
    if (!killed && t >= kKill) {
      server_->kill();
      killed = true;
    }
    if (killed && !restarted && t >= kRestart) {
      server_->start(server_->port());  // the same URL; the bridge must find it again by itself
      restarted = true;
    }
    bridge_.writeLine(
        json{{"type", "person"}, {"t", t}, {"x", person.x}, {"y", person.y}, {"theta", person.theta}}.dump());
    bridge_.writeLine(
        json{{"type", "odom"}, {"t", t}, {"x", robot.x}, {"y", robot.y}, {"theta", robot.theta}}.dump());
    if (std::abs(t - kGarbage) < 1e-9) {
      const std::string lines[] = {
          "this is not json",
          R"({"type":"odom"})",
          R"({"type":"person","t":"x"})",
          R"({"type":"warp","t":10})",
          "[]",
          std::string((16u << 20) + 100, 'x'),
          json{{"type", "odom"}, {"t", t - 2.0}, {"x", 0}, {"y", 0}, {"theta", 0}}.dump()};
      for (const auto& l : lines) bridge_.writeLine(l);
      garbage_lines = static_cast<int>(std::size(lines));
    }
    for (auto& j : sync()) {
      const std::string type = j["type"];
      if (type == "goal") {
        const double stamp = j["t"];
        const std::uint64_t seq = j["seq"];
        EXPECT_GT(stamp, last_goal_stamp) << "a goal is never sent twice or from an older plan";
        EXPECT_EQ(seq, last_seq + 1);
        EXPECT_EQ(j["frame"], "map");
        EXPECT_LE(stamp, t + 1e-9);
        if (killed && !restarted) ADD_FAILURE() << "a goal while the server was down, at t=" << stamp;
        last_goal_stamp = stamp;
        last_seq = seq;
        goal = Pose{j["x"], j["y"], j["theta"]};
        goals.push_back(j);
      } else if (type == "hold") {
        goal.reset();  // the base stops
        holds.push_back(j);
      } else if (type == "state") {
        state = j["state"];
        states.push_back(j);
      } else if (type == "error") {
        errors.push_back(j);
      }
    }
    if (std::getenv("FA_E2E_TRACE") && k % 10 == 0) {
      std::cout << "t=" << t << " robot " << robot.x << "," << robot.y << "," << robot.theta << " person "
                << person.x << "," << person.y << "," << person.theta << " goal "
                << (goal ? std::to_string(goal->x) + "," + std::to_string(goal->y) : "-") << " " << state
                << '\n';
    }
    const bool outage = killed && (t < kRestart + 3.0);
    if (state == "following" && t >= 5.0 && !outage) {
      const double dx = robot.x - person.x, dy = robot.y - person.y;
      sum_d += std::hypot(dx, dy);
      sum_alpha += std::abs(wrap(std::atan2(dy, dx) - person.theta)) * 180.0 / std::numbers::pi;
      ++samples;
    }
  }

  // Following, ahead of the person.
  ASSERT_GT(samples, 300) << "following for most of the run";
  const double mean_d = sum_d / samples, mean_alpha = sum_alpha / samples;
  RecordProperty("mean_distance_m", std::to_string(mean_d));
  RecordProperty("mean_alpha_deg", std::to_string(mean_alpha));
  std::cout << "following samples " << samples << ", mean distance " << mean_d << " m, mean alpha "
            << mean_alpha << " deg, goals " << goals.size() << '\n';
  EXPECT_GE(mean_d, 1.0);
  EXPECT_LE(mean_d, 2.5);
  EXPECT_LT(mean_alpha, 30.0);
  EXPECT_GT(goals.size(), 40u);

  // The outage: a hold with the reason, then fresh goals after the restart.
  auto held = std::find_if(holds.begin(), holds.end(), [&](const json& h) {
    return h["reason"] == "service unreachable" && h["t"].get<double>() >= kKill &&
           h["t"].get<double>() <= kKill + 0.5 + 1e-9;
  });
  ASSERT_NE(held, holds.end()) << "no 'service unreachable' hold within one period of the kill";
  auto resumed = std::find_if(goals.begin(), goals.end(), [&](const json& g) { return g["t"] >= kRestart; });
  ASSERT_NE(resumed, goals.end()) << "no goal after the restart";
  EXPECT_LE((*resumed)["t"].get<double>(), kRestart + 1.0 + 1e-9) << "resumed within two periods";
  EXPECT_TRUE(std::any_of(states.begin(), states.end(), [&](const json& s) {
    return s["text"] == "following" && s["t"].get<double>() >= kRestart;
  }));

  // Malformed lines: each reported with its reason, none stopped the bridge.
  ASSERT_EQ(errors.size(), static_cast<std::size_t>(garbage_lines)) << "every malformed line reported once";
  EXPECT_EQ(errors[0]["message"], "not valid JSON");
  EXPECT_EQ(errors[1]["message"], "odom: missing \"t\"");
  EXPECT_EQ(errors[5]["message"], "line longer than 16 MiB");
  EXPECT_NE(errors[6]["message"].get<std::string>().find("s old"), std::string::npos) << errors[6];
  EXPECT_TRUE(bridge_.running());

  // End of input: the bridge exits cleanly.
  bridge_.closeStdin();
  auto status = bridge_.stop(SIGCONT, 5000ms);  // SIGCONT is harmless: this only waits for the exit
  ASSERT_TRUE(status);
  EXPECT_TRUE(WIFEXITED(*status) && WEXITSTATUS(*status) == 0) << *status;
}

TEST_F(BridgeNdjson, WaitsForAFarPersonAndHoldsOnStaleOdometry) {
  startBridge();
  // The person 4 m behind: waiting, no plan.
  for (int k = 0; k <= 10; ++k) {
    const double t = k * 0.1;
    bridge_.writeLine(json{{"type", "person"}, {"t", t}, {"x", -4.0 + 0.1 * k}, {"y", 0}}.dump());
    bridge_.writeLine(json{{"type", "odom"}, {"t", t}, {"x", 0}, {"y", 0}, {"theta", 0}}.dump());
  }
  auto out = sync();
  EXPECT_TRUE(std::any_of(out.begin(), out.end(),
                          [](const json& j) { return j["text"] == "waiting: person too far (1 in view)"; }));
  for (const auto& j : out) EXPECT_NE(j["type"], "goal");
  // Close enough now; then odometry stops while the person keeps coming.
  for (int k = 11; k <= 30; ++k) {
    const double t = k * 0.1;
    bridge_.writeLine(json{{"type", "person"}, {"t", t}, {"x", -1.5 + 0.05 * (k - 11)}, {"y", 0}}.dump());
    if (k <= 20) bridge_.writeLine(json{{"type", "odom"}, {"t", t}, {"x", 0}, {"y", 0}, {"theta", 0}}.dump());
  }
  out = sync();
  bool following = false, goal = false, stale = false;
  for (const auto& j : out) {
    if (j["type"] == "state" && j["text"] == "following") following = true;
    if (j["type"] == "goal") goal = true;
    if (j["type"] == "hold" && j["reason"] == "odometry stale") stale = true;
  }
  EXPECT_TRUE(following);
  EXPECT_TRUE(goal);
  EXPECT_TRUE(stale);
}

}  // namespace
