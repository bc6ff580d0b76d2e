#include <cmath>
#include <filesystem>
#include <random>
#include <string>

#include <gtest/gtest.h>

#include "followahead/io/weights_io.hpp"
#include "followahead/sim/figure.hpp"
#include "followahead/sim/scenario.hpp"
#include "followahead/sim/simulator.hpp"
#include "followahead/sim/synthetic_maps.hpp"

namespace fs = std::filesystem;
using namespace followahead;
using namespace followahead::sim;

namespace {

const fs::path kScenarios = fs::path(FA_SOURCE_DIR) / "examples/scenarios";

Scenario parse(const std::string& text) { return parseScenario(text, kScenarios / "inline_test.yaml"); }

// Expects parsing to fail with a message that names `field` and contains `words`.
void expectError(const std::string& text, const std::string& field, const std::string& words) {
  try {
    parse(text);
    ADD_FAILURE() << "no error for field " << field;
  } catch (const ScenarioError& e) {
    EXPECT_EQ(e.field(), field) << e.what();
    EXPECT_NE(std::string(e.what()).find(words), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("inline_test.yaml"), std::string::npos) << e.what();
  }
}

const char* kStraight = R"(
map: free
person:
  start: {x: 0, y: 0, theta_deg: 0}
  speed: 0.4
  path: [{straight: 4.0}]
robot:
  start: {x: 3.05, y: 0.0, theta_deg: 180}
duration: 11
)";

// Eq. 1 written out again here, independently of the library's reward.cpp.
double eq1(double d, double alpha_deg) {
  double rd = -1.0;
  if (d > 0.5 && d < 1.0)
    rd = -(1.0 - d);
  else if (d >= 1.0 && d <= 2.0)
    rd = 0.0;
  else if (d > 2.0 && d < 5.0)
    rd = -0.25 * (d - 1.0);
  return std::max(rd + (45.0 - alpha_deg) / 45.0, -1.0);
}

// The bundled Q-net, or null before one is committed.
std::shared_ptr<const QNet> bundledNet() {
  const fs::path weights = fs::path(FA_SOURCE_DIR) / "models/qnet-default.json";
  if (!fs::exists(weights)) return nullptr;
  return std::make_shared<const QNet>(io::readWeightsFile(weights));
}

// The method of that name; a test failure (and the default spec) for an unknown one.
MethodSpec method(const std::string& name) {
  MethodSpec m;
  EXPECT_TRUE(findMethod(name, m)) << "no method " << name;
  return m;
}

}  // namespace

// kStraight's person walks through the standing robot: centres closer than 0.3 + 0.25 m from x = 2.5 (t =
// 6.25 s) to x = 3.6 (t = 9 s). One metre to the side it never touches.
TEST(SimScoring, APersonWalkingThroughTheRobotTouchesItOnce) {
  Scenario sc = parse(kStraight);
  FreeSpace world;
  const MethodSpec stand = method("stand");
  const RunResult through = simulate(sc, world, nullptr, stand, SimOptions{});
  EXPECT_EQ(through.metrics.person_touches, 1);
  EXPECT_NEAR(through.metrics.person_touch_time, 2.75, 0.06);
  sc.robot.start.y = 1.0;
  const RunResult beside = simulate(sc, world, nullptr, stand, SimOptions{});
  EXPECT_EQ(beside.metrics.person_touches, 0);
  EXPECT_EQ(beside.metrics.person_touch_time, 0.0);
}

TEST(SimScoring, RobotStandingStillScoresEq1) {
  const Scenario sc = parse(kStraight);
  FreeSpace world;
  const MethodSpec stand = method("stand");
  const RunResult run = simulate(sc, world, nullptr, stand, SimOptions{});
  ASSERT_EQ(run.steps.size(), 23u);  // t = 0 .. 11 s every 0.5 s
  double expected = 0.0;
  for (int k = 1; k <= 22; ++k) {
    const double xp = std::min(0.2 * k, 4.0);  // 0.4 m/s for 10 s, then standing at x = 4
    const double d = std::abs(3.05 - xp);
    const double alpha = xp < 3.05 ? 0.0 : 180.0;  // the person walks towards +x; the robot is at x = 3.05
    expected += eq1(d, alpha);
    EXPECT_NEAR(run.steps[k].robot.x, 3.05, 1e-12);
    EXPECT_NEAR(run.steps[k].distance, d, 1e-9) << "step " << k;
  }
  EXPECT_NEAR(run.metrics.reward_sum, expected, 1e-9);
  EXPECT_EQ(run.metrics.steps, 22);
  EXPECT_EQ(run.metrics.collisions, 0);
  // 10 of the 22 scored distances lie in [1, 2] m: 1.85, 1.65, 1.45, 1.25, 1.05 while approaching...
  int in_band = 0;
  for (int k = 1; k <= 22; ++k)
    in_band +=
        std::abs(3.05 - std::min(0.2 * k, 4.0)) >= 1.0 && std::abs(3.05 - std::min(0.2 * k, 4.0)) <= 2.0;
  EXPECT_NEAR(run.metrics.share_in_band, in_band / 22.0, 1e-12);
}

TEST(SimUnicycle, CommandsStayWithinThePaperLimits) {
  UnicycleLimits lim;
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-3.0, 3.0), a(-M_PI, M_PI);
  for (int i = 0; i < 5000; ++i) {
    const Pose2D robot{u(rng), u(rng), a(rng)};
    std::vector<Pose2D> path{robot};
    for (int k = 0; k < 1 + i % 6; ++k) path.push_back({u(rng), u(rng), 0.0});
    const UnicycleCommand c = trackPath(robot, path, 0.05 * (i % 10), 0.5, lim);
    EXPECT_LE(std::abs(c.omega), lim.omega_max + 1e-12);
    EXPECT_TRUE(c.v == 0.0 || (c.v >= lim.v_min - 1e-12 && c.v <= lim.v_max + 1e-12)) << c.v;
    if (std::hypot(path.back().x - robot.x, path.back().y - robot.y) >= lim.goal_tolerance) {
      EXPECT_GE(c.v, lim.v_min - 1e-12);
    }
  }
}

TEST(SimUnicycle, ClosedLoopTraceRespectsSpeedAndTurnRate) {
  const Scenario sc = parse(R"(
map: free
person:
  start: {x: 0, y: 0, theta_deg: 0}
  speed: 0.3
  turn_rate: 0.3
  path: [{straight: 1.0}, {turn_deg: 90}]
robot:
  start_relative: {ahead: -1.0, left: 1.0, theta_deg: 90}
  drive: direct
observation: ideal
expansions: 60
)");
  FreeSpace world;
  const MethodSpec mcts = method("mcts");
  LocalBackend backend(nullptr, std::make_shared<FreeSpace>());
  const RunResult run = simulate(sc, world, &backend, mcts, SimOptions{});
  const UnicycleLimits lim;
  const double h = 1.0 / lim.rate;
  int moving = 0;
  for (std::size_t i = 1; i < run.robot_trace.size(); ++i) {
    const TimedPose& p = run.robot_trace[i - 1];
    const TimedPose& q = run.robot_trace[i];
    const double step = std::hypot(q.x - p.x, q.y - p.y);
    EXPECT_LE(step, lim.v_max * h + 1e-9);
    EXPECT_LE(std::abs(wrapAngle(q.theta - p.theta)), lim.omega_max * h + 1e-9);
    EXPECT_TRUE(step < 1e-12 ||
                step >= 0.99 * lim.v_min * h * std::sin(lim.omega_max * h / 2) / (lim.omega_max * h / 2))
        << "chord " << step << " at tick " << i;
    moving += step > 1e-12;
  }
  EXPECT_GT(moving, 50);  // it really drove
}

TEST(SimScenario, ErrorsNameTheField) {
  expectError(R"(
map: maps/no_such_map.yaml
person: {start: {x: 0, y: 0}, path: [{straight: 1}]}
robot: {start: {x: 1, y: 0}}
)",
              "map", "not found");
  expectError(R"(
person: {start: {x: 0, y: 0}, path: []}
robot: {start: {x: 1, y: 0}}
)",
              "person.path", "empty");
  expectError(R"(
person: {start: {x: 0, y: 0}, speed: -0.3, path: [{straight: 1}]}
robot: {start: {x: 1, y: 0}}
)",
              "person.speed", "must be > 0");
  expectError(R"(
person: {start: {x: 0, y: 0}, path: [{straight: 1}, {turn_deg: 90, speed: -1}]}
robot: {start: {x: 1, y: 0}}
)",
              "person.path[1].speed", "must be > 0");
  expectError(R"(
person: {path: {waypoints: [[0, 0], [1, 0], [1, 1]], speeds: [0.5, -0.2]}}
robot: {start: {x: 1, y: 0}}
)",
              "person.path.speeds[1]", "must be > 0");
  expectError(R"(
person: {start: {x: 0, y: 0}, path: [{straight: 1}]}
robto: {start: {x: 1, y: 0}}
)",
              "robot", "is required");
  expectError(R"(
person: {start: {x: 0, y: 0}, path: [{straight: 1}]}
robot: {start: {x: 1, y: 0}, radius: 0.3, raduis: 0.2}
)",
              "robot.raduis", "unknown field");
  expectError(R"(
person: {start: {x: 0, y: zero}, path: [{straight: 1}]}
robot: {start: {x: 1, y: 0}}
)",
              "person.start.y", "must be a number");
  expectError("person: [unclosed", "line 1", "not valid YAML");
}

TEST(SimScenario, PersonPathThroughAnObstacleIsRejected) {
  const Scenario sc = parseScenario(R"(
map: maps/room_straight_obstacle.yaml
person: {start: {x: -2, y: -0.75, theta_deg: 0}, path: [{straight: 6}]}
robot: {start: {x: -4, y: 2}}
)",
                                    kScenarios / "inline_test.yaml");
  auto world = loadWorld(sc);
  try {
    checkAgainstWorld(sc, *world);
    ADD_FAILURE() << "the walk crosses the box";
  } catch (const ScenarioError& e) {
    EXPECT_EQ(e.field(), "person.path") << e.what();
  }
}

TEST(SimScenario, SegmentPathsHaveThePaperGeometry) {
  // A 360 deg turn at 0.3 m/s and 0.3 rad/s is a closed circle of radius 1 m taking 2 pi / 0.3 s.
  const PersonTrajectory c =
      trajectoryFromSegments({0, 0, 0}, {{PathSegment::Kind::Turn, 2 * M_PI, 0.3, 0.3}});
  EXPECT_NEAR(c.duration(), 2 * M_PI / 0.3, 1e-9);
  EXPECT_NEAR(c.length(), 2 * M_PI, 1e-3);
  // Between the 20 Hz samples the pose is interpolated on the chord: off the arc by < 1e-4 m.
  const TimedPose half = c.poseAt(M_PI / 0.3);
  EXPECT_NEAR(half.x, 0.0, 1e-4);
  EXPECT_NEAR(half.y, 2.0, 1e-4);
  EXPECT_NEAR(std::abs(half.theta), M_PI, 1e-4);
  const TimedPose end = c.poseAt(c.duration());
  EXPECT_NEAR(end.x, 0.0, 1e-9);
  EXPECT_NEAR(end.y, 0.0, 1e-9);
  // Before t = 0 the person walked in along its initial heading.
  const TimedPose before = c.poseAt(-1.0);
  EXPECT_NEAR(before.x, -0.3, 0.01);  // the initial velocity is the chord of the first 0.5 s of arc
}

TEST(SimScenario, ReplayedTrackIsRigidlyPlaced) {
  const fs::path csv = fs::path(FA_DATA_DIR) / "trajectories/students001.csv";
  ASSERT_TRUE(fs::exists(csv)) << "the tracks are part of the repository: " << csv;
  const auto tracks = listTracks(csv);
  ASSERT_FALSE(tracks.empty());
  const TrackInfo& t = tracks.front();
  const Pose2D place{5.0, -2.0, 1.0};
  const PersonTrajectory a = trajectoryFromTrack(csv, t.id, 0, -1, place);
  const PersonTrajectory b = trajectoryFromTrack(csv, t.id, 0, -1, Pose2D{0, 0, 0});
  EXPECT_NEAR(a.samples().front().x, 5.0, 1e-9);
  EXPECT_NEAR(a.samples().front().y, -2.0, 1e-9);
  EXPECT_NEAR(a.length(), t.length, 1e-6);  // a rigid motion keeps lengths
  ASSERT_EQ(a.samples().size(), b.samples().size());
  for (std::size_t i = 1; i < a.samples().size(); ++i) {
    const double da = std::hypot(a.samples()[i].x - a.samples()[0].x, a.samples()[i].y - a.samples()[0].y);
    const double db = std::hypot(b.samples()[i].x, b.samples()[i].y);
    EXPECT_NEAR(da, db, 1e-9);
  }
}

// The others of a replayed track's scene move with it: the same rigid motion and clock, so every distance
// between the walker and someone else at the same moment is the recorded one, and each is there only while
// tracked.
TEST(SimScenario, TheCrowdMovesWithTheReplayedWalker) {
  const fs::path csv = fs::path(FA_DATA_DIR) / "trajectories/zara01.csv";
  ASSERT_TRUE(fs::exists(csv)) << csv;
  const PersonTrajectory a = trajectoryFromTrack(csv, 76, 0, 60, Pose2D{0, 0, 0});
  const std::vector<CrowdWalker> ca = crowdFromTrack(csv, 76, 0, 60, Pose2D{0, 0, 0});
  const std::vector<CrowdWalker> cb = crowdFromTrack(csv, 76, 0, 60, Pose2D{5.0, -2.0, 1.0});
  const PersonTrajectory b = trajectoryFromTrack(csv, 76, 0, 60, Pose2D{5.0, -2.0, 1.0});
  ASSERT_GT(ca.size(), 3u) << "zara01 has people round track 76";
  ASSERT_EQ(ca.size(), cb.size());
  int compared = 0;
  for (std::size_t i = 0; i < ca.size(); ++i) {
    EXPECT_NE(ca[i].id, 76);
    EXPECT_GE(ca[i].samples.front().t, -1e-9);
    EXPECT_LE(ca[i].samples.back().t, a.duration() + 1e-9);
    double x = 0, y = 0;
    EXPECT_FALSE(ca[i].at(ca[i].samples.front().t - 0.1, x, y)) << "not there before their first sample";
    EXPECT_FALSE(ca[i].at(ca[i].samples.back().t + 0.1, x, y)) << "nor after their last";
    for (double t = ca[i].samples.front().t; t <= ca[i].samples.back().t; t += 1.7) {
      double xa = 0, ya = 0, xb = 0, yb = 0;
      ASSERT_TRUE(ca[i].at(t, xa, ya));
      ASSERT_TRUE(cb[i].at(t, xb, yb));
      const TimedPose pa = a.poseAt(t), pb = b.poseAt(t);
      EXPECT_NEAR(std::hypot(xa - pa.x, ya - pa.y), std::hypot(xb - pb.x, yb - pb.y), 1e-9);
      ++compared;
    }
  }
  EXPECT_GT(compared, 10);
  // The key turns the crowd on; without it a track is replayed alone.
  const std::string text = "map: free\nperson:\n  path:\n    track: \"" + csv.string() +
                           "\"\n    id: 76\n    to: 60\n    place: {x: 0, y: 0, theta_deg: 0}\n";
  EXPECT_TRUE(parse(text + "robot:\n  start: {x: 1.5, y: 0, theta_deg: 0}\n").crowd.empty());
  EXPECT_EQ(parse(text + "    crowd: true\nrobot:\n  start: {x: 1.5, y: 0, theta_deg: 0}\n").crowd.size(),
            ca.size());
}

// kStraight with the robot standing at x = 3.05: someone standing at x = 2.0 hides the person walking up to
// them while the person is farther than their body (x < 1.7), and someone crossing the robot's spot walks
// into it (a touch the robot did not drive into).
TEST(SimScoring, OthersHideThePersonAndTheirTouchesAreCounted) {
  Scenario sc = parse(kStraight);
  FreeSpace world;
  const MethodSpec stand = method("stand");
  const RunResult alone = simulate(sc, world, nullptr, stand, SimOptions{});
  EXPECT_EQ(alone.metrics.share_occluded, 0.0);
  EXPECT_FALSE(alone.metrics.crowd);
  CrowdWalker stander{1, {{0.0, 2.0, 0.05, 0.0}, {11.0, 2.0, 0.05, 0.0}}};
  CrowdWalker crosser{2, {{2.0, 3.05, -3.0, 0.0}, {8.0, 3.05, 3.0, 0.0}}};  // 1 m/s across, at y = 0 at t = 5
  sc.crowd = {stander, crosser};
  const RunResult among = simulate(sc, world, nullptr, stand, SimOptions{});
  EXPECT_TRUE(among.metrics.crowd);
  int hidden = 0;
  for (std::size_t k = 1; k < among.steps.size(); ++k) {
    const double xp = among.steps[k].person.x;
    // Out of sight while the stander's disc (0.25 m) cuts the ray, short of the person's own 0.3 m.
    if (xp < 2.0 - 0.3 - 0.3) {
      EXPECT_TRUE(among.steps[k].occluded) << "t=" << among.steps[k].t;
    }
    if (xp > 2.0 + 0.3) {
      EXPECT_FALSE(among.steps[k].occluded) << "t=" << among.steps[k].t;
    }
    hidden += among.steps[k].occluded;
  }
  EXPECT_GT(hidden, 3);
  EXPECT_EQ(among.metrics.others_touches, 1);
  EXPECT_EQ(among.metrics.others_driven_into, 0) << "the robot stood still";
  // At 1 m/s the crosser's centre is within 0.3 + 0.25 m of the robot's for 1.1 s.
  EXPECT_NEAR(among.metrics.others_touch_time, 1.1, 0.06);
}

TEST(SimScenario, FormationReachTimeIsTheStraightLineBound) {
  const auto walk = [](const std::string& robot) {
    return parse(
        "map: free\nperson:\n  start: {x: 0, y: 0, theta_deg: 0}\n  speed: 0.6\n  path: [{straight: 20.0}]\n"
        "robot:\n  start_relative: " +
        robot + "\n");
  };
  // Already 1.5 m in front: reachable at once.
  EXPECT_DOUBLE_EQ(formationReachTime(walk("{ahead: 1.5, left: 0}"), 0.65), 0.0);
  // 0.5 m ahead, 1 m left: |(1 + 0.6 t, -1)| = 0.65 t first holds at t = (1.2 + sqrt(1.94)) / 0.125 = 20.74
  // s.
  EXPECT_NEAR(formationReachTime(walk("{ahead: 0.5, left: 1.0}"), 0.65), 20.74, 0.05);
  // No faster than the walker: a robot behind never gets in front.
  EXPECT_TRUE(std::isinf(formationReachTime(walk("{ahead: -1.0, left: 0}"), 0.6)));
  // 2 m ahead and 1 m right: it only has to fall back and step across, about 1.8 s.
  EXPECT_NEAR(formationReachTime(walk("{ahead: 2.0, left: -1.0}"), 0.65), 1.8, 0.1);
}

TEST(SimFigure, RainbowRunsFromPurpleToRed) {
  const cv::Scalar p = rainbow(0.0), r = rainbow(1.0);
  EXPECT_GT(p[0], 200);  // blue high and red present: purple
  EXPECT_GT(p[2], 100);
  EXPECT_LT(p[1], 1);
  EXPECT_EQ(r, cv::Scalar(0, 0, 255));
  const Scenario sc = parse(kStraight);
  const MethodSpec stand = method("stand");
  FreeSpace world;
  const cv::Mat img = drawRun(simulate(sc, world, nullptr, stand, SimOptions{}), world, FigureOptions{});
  EXPECT_GT(img.cols, 100);
  EXPECT_GT(img.rows, 100);
}

TEST(SimClosedLoop, MctsDrlKeepsOffTheWallsAndTheBox) {
  const auto qnet = bundledNet();
  ASSERT_TRUE(qnet) << "the bundled weights are part of the repository";
  Scenario sc = loadScenario(kScenarios / "room_straight_obstacle.yaml");
  sc.duration = 12.0;
  auto world = loadWorld(sc);
  const MethodSpec m = method("mcts_drl");
  LocalBackend backend(qnet, world);
  const RunResult run = simulate(sc, *world, &backend, m, SimOptions{});
  EXPECT_EQ(run.metrics.collisions, 0);
  EXPECT_EQ(run.metrics.no_goal, 0);
  EXPECT_EQ(run.metrics.steps, 24);
  for (const TimedPose& p : run.robot_trace) EXPECT_GE(world->clearance(p.x, p.y), sc.robot.radius);
}

// Every action of the paper moves forward, so a robot facing a wall gets no goal; the simulator then turns it
// in place towards the person (a rotate recovery) instead of standing, which would repeat the same plan
// forever.
TEST(SimClosedLoop, ARobotFacingAWallTurnsInPlaceUntilItHasAGoal) {
  const auto qnet = bundledNet();
  ASSERT_TRUE(qnet) << "the bundled weights are part of the repository";
  const Scenario sc = parse(R"(
map: maps/l_corridor.yaml
person:
  start: {x: -1.0, y: 0, theta_deg: 0}
  speed: 0.3
  path: [{straight: 0.6}]
robot:
  start: {x: 0.6, y: 0.7, theta_deg: 0}
  drive: direct
observation: ideal
duration: 5
)");
  auto world = loadWorld(sc);
  const MethodSpec m = method("mcts_drl");
  LocalBackend backend(qnet, world);
  const RunResult run = simulate(sc, *world, &backend, m, SimOptions{});
  ASSERT_FALSE(run.steps[0].has_goal);  // the east wall ahead, the north wall to the left
  EXPECT_NEAR(run.steps[1].robot.x, 0.6, 1e-12);
  EXPECT_NEAR(run.steps[1].robot.y, 0.7, 1e-12);
  EXPECT_GT(std::abs(wrapAngle(run.steps[1].robot.theta)), 0.3);  // turned towards the person (west)
  int with_goal = 0;
  for (const StepRecord& s : run.steps) with_goal += s.has_goal;
  EXPECT_GT(with_goal, 3);
  EXPECT_GT(std::hypot(run.steps.back().robot.x - 0.6, run.steps.back().robot.y - 0.7),
            0.3);  // then it drove
  EXPECT_EQ(run.metrics.collisions, 0);
}

// The oracle diagnostic plans with the person's true future: on a walk that turns, its goals differ from the
// line fit's, and its plans' person poses are the scenario's.
TEST(SimClosedLoop, TheOracleDiagnosticPlansWithTheTrueFuture) {
  const auto qnet = bundledNet();
  ASSERT_TRUE(qnet) << "the bundled weights are part of the repository";
  Scenario sc = loadScenario(kScenarios / "free_u_ahead.yaml");
  sc.duration = 20.0;
  auto world = loadWorld(sc);
  const MethodSpec oracle = method("mcts_drl_oracle"), line = method("mcts_drl");
  EXPECT_TRUE(oracle.oracle);
  EXPECT_FALSE(line.oracle);
  LocalBackend backend(qnet, world);
  const RunResult a = simulate(sc, *world, &backend, oracle, SimOptions{});
  const RunResult b = simulate(sc, *world, &backend, line, SimOptions{});
  int differ = 0;
  for (std::size_t i = 0; i + 1 < a.steps.size(); ++i)
    differ += std::hypot(a.steps[i].goal.x - b.steps[i].goal.x, a.steps[i].goal.y - b.steps[i].goal.y) > 0.05;
  EXPECT_GT(differ, 5);
  // The planner saw the true pose 3 s ahead: ask it directly for one step.
  PlanRequest req;
  req.robot = a.steps[4].robot;
  for (int j = 0; j <= 6; ++j) req.prediction.push_back(sc.person.poseAt(2.0 + 0.5 * j));
  PlanResult r;
  SearchConfig config = SearchConfig::paper();
  config.robot_radius = sc.robot.radius;
  config.safety_margin = sc.robot.plan_margin;
  backend.plan(req, config, sc.expansions, true, r);
  ASSERT_EQ(r.status, PlanStatus::Ok);
  EXPECT_NEAR(r.goal.x, a.steps[4].goal.x, 1e-9);
  EXPECT_NEAR(r.goal.y, a.steps[4].goal.y, 1e-9);
}

// drl plans as if there were no obstacles (the paper's DRL baseline): its plans never see a collision, and
// the robot, which still meets the box, touches it; drl_masked (the service's drl given the map) does not.
TEST(SimClosedLoop, ThePapersDrlBaselinePlansWithoutTheMap) {
  const auto qnet = bundledNet();
  ASSERT_TRUE(qnet) << "the bundled weights are part of the repository";
  const Scenario sc = loadScenario(kScenarios / "table1_s_obstacles.yaml");
  auto world = loadWorld(sc);
  const MethodSpec blind = method("drl"), drl = method("drl_masked");
  EXPECT_TRUE(blind.blind);
  EXPECT_FALSE(drl.blind);
  EXPECT_EQ(blind.search, SearchMethod::Drl);
  EXPECT_EQ(drl.search, SearchMethod::Drl);
  LocalBackend backend(qnet, world);
  PlanRequest req;
  req.robot = {0.7, -0.2, 1.5708};  // facing the box, 0.5 m below it
  req.prediction = {{0.0, -1.0, 0.0, 0.0}, {0.5, -0.85, 0.0, 0.0}};
  SearchConfig config = SearchConfig::paper();
  config.method = SearchMethod::Drl;
  PlanResult with_map, without;
  backend.plan(req, config, sc.expansions, true, with_map);
  backend.plan(req, config, sc.expansions, false, without);
  EXPECT_GT(with_map.stats.collisions, 0);
  EXPECT_EQ(without.stats.collisions, 0);
  const RunResult b = simulate(sc, *world, &backend, blind, SimOptions{});
  const RunResult d = simulate(sc, *world, &backend, drl, SimOptions{});
  EXPECT_GT(b.metrics.collisions, 0);
  EXPECT_EQ(d.metrics.collisions, 0);
}
