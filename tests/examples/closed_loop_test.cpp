// The parts of fa-sim that make the closed loop realistic: the navigation-stack model, the tracker, the
// baseline, the walks planned on maps, the metrics, and the closed-loop suite's definition.
#include <cmath>
#include <filesystem>
#include <functional>
#include <map>
#include <numbers>
#include <set>

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include "followahead/bridge/bridge_core.hpp"
#include "followahead/io/map_io.hpp"
#include "followahead/occupancy_grid.hpp"
#include "followahead/sim/bound.hpp"
#include "followahead/sim/closed_loop.hpp"
#include "followahead/sim/nav_stack.hpp"
#include "followahead/sim/predictor_bench.hpp"
#include "followahead/sim/scenario.hpp"
#include "followahead/sim/simulator.hpp"
#include "followahead/sim/tracker.hpp"

namespace fs = std::filesystem;
using namespace followahead;
using namespace followahead::sim;

namespace {

const fs::path kReal = fs::path(FA_SOURCE_DIR) / "examples/scenarios/real";

// `w` x `h` m at 5 cm, origin (x0, y0), free but for the boxes.
OccupancyGrid grid(double w, double h, double x0, double y0,
                   const std::vector<std::array<double, 4>>& boxes) {
  GridInfo info;
  info.resolution = 0.05;
  info.width = static_cast<int>(std::lround(w / 0.05));
  info.height = static_cast<int>(std::lround(h / 0.05));
  info.origin = {x0, y0, 0.0};
  std::vector<CellState> cells(static_cast<std::size_t>(info.width * info.height), CellState::Free);
  for (int cy = 0; cy < info.height; ++cy)
    for (int cx = 0; cx < info.width; ++cx) {
      const double x = x0 + (cx + 0.5) * 0.05, y = y0 + (cy + 0.5) * 0.05;
      for (const auto& b : boxes)
        if (x >= b[0] && x <= b[2] && y >= b[1] && y <= b[3])
          cells[static_cast<std::size_t>(cy * info.width + cx)] = CellState::Occupied;
    }
  return OccupancyGrid(info, cells);
}

// A walk of `samples` (t, x, y, heading) scored every 0.5 s, the robot (radius 0.25) starting at `start`.
Scenario walk(std::vector<TimedPose> samples, Pose2D start) {
  Scenario sc;
  sc.person = PersonTrajectory(std::move(samples));
  sc.duration = sc.person.duration();
  sc.robot.start = start;
  sc.robot.radius = 0.25;
  return sc;
}

}  // namespace

TEST(SimNavStack, DrivesRoundAWallWithinItsLimitsAndStopsAtTheGoal) {
  // A wall between start and goal, open at its north end.
  const OccupancyGrid map = grid(8, 8, 0, 0, {{{3.9, 0.0, 4.1, 5.5}}});
  const NavStackConfig cfg;
  auto costmap = std::make_shared<NavCostmap>(map, 0.25, cfg);
  NavStack nav(costmap);
  Pose2D robot{2.0, 2.0, 0.0};
  ASSERT_TRUE(nav.setGoal(robot, {6.0, 2.0, 0.0}));
  UnicycleCommand cmd;
  const double h = 0.05;
  double max_v = 0.0;
  for (int i = 0;
       i < 40 * 20 && (std::hypot(robot.x - 6.0, robot.y - 2.0) > cfg.xy_goal_tolerance || cmd.v > 1e-9);
       ++i) {
    const UnicycleCommand next = nav.command(robot, cmd, h);
    ASSERT_LE(next.v, cfg.max_speed + 1e-9);
    ASSERT_LE(std::abs(next.omega), cfg.max_turn_rate + 1e-9);
    ASSERT_LE(std::abs(next.v - cmd.v), cfg.accel * h + 1e-9);
    ASSERT_LE(std::abs(next.omega - cmd.omega), cfg.turn_accel * h + 1e-9);
    cmd = next;
    robot = integrateUnicycle(robot, cmd, h);
    ASSERT_GE(map.exactClearance(robot.x, robot.y, 1.0), 0.25) << "at " << robot.x << ", " << robot.y;
    max_v = std::max(max_v, cmd.v);
  }
  EXPECT_LT(std::hypot(robot.x - 6.0, robot.y - 2.0), cfg.xy_goal_tolerance + 0.05);
  EXPECT_NEAR(max_v, cfg.max_speed, 1e-9);  // it reached its top speed on the way
  EXPECT_LT(cmd.v, 1e-9);                   // and stands at the goal
}

// The --nav-sees-person what-if: a person between the robot and its goal is planned round, on a map and in
// free space, and a robot driving at a standing person stops short of them.
TEST(SimNavStack, ACostmapThatSeesThePersonPlansRoundThemAndStopsShortOfThem) {
  const OccupancyGrid map = grid(8, 8, 0, 0, {});
  NavStackConfig cfg;
  cfg.sees_person = true;
  const PersonObstacle person{{4.0, 4.0}, 0.25};
  const double touch = 0.25 + person.radius;
  auto nearest = [&](const std::vector<Eigen::Vector2d>& path) {
    double d = 1e9;
    for (std::size_t i = 1; i < path.size(); ++i) {
      const Eigen::Vector2d a = path[i - 1], v = path[i] - a;
      const double f = std::clamp((person.at - a).dot(v) / std::max(1e-12, v.squaredNorm()), 0.0, 1.0);
      d = std::min(d, (a + f * v - person.at).norm());
    }
    return d;
  };
  FreeSpace open;
  for (const World* world : {static_cast<const World*>(&map), static_cast<const World*>(&open)}) {
    const NavCostmap costmap(*world, 0.25, cfg);
    EXPECT_LT(nearest(costmap.plan({1.0, 4.02}, {7.0, 4.02})), 0.1)
        << "the straight line passes through them";
    EXPECT_GE(nearest(costmap.plan({1.0, 4.02}, {7.0, 4.02}, &person)), touch);
  }
  auto costmap = std::make_shared<NavCostmap>(map, 0.25, cfg);
  NavStack nav(costmap);
  Pose2D robot{1.0, 4.0, 0.0};
  ASSERT_TRUE(nav.setGoal(robot, {7.0, 4.0, 0.0}));  // planned before it saw the person: straight through
  nav.seePerson(person);
  UnicycleCommand cmd;
  double closest = 1e9;
  for (int i = 0; i < 10 * 20; ++i) {
    cmd = nav.command(robot, cmd, 0.05);
    robot = integrateUnicycle(robot, cmd, 0.05);
    closest = std::min(closest, std::hypot(robot.x - person.at.x(), robot.y - person.at.y()));
  }
  EXPECT_GE(closest, touch) << "it drove into the person";
  EXPECT_GT(robot.x, person.at.x()) << "the replan took it round them to the goal";
}

// A person who has walked into the robot does not switch off the check against the walls: a robot driving at
// a wall 2 cm off, with its goal behind it, stops rather than braking into the wall (until stop 31 it did
// not, and drove into a pillar of turtlebot3_world on seeds 160 and 163 of tb3_ring).
TEST(SimNavStack, ARobotThePersonTouchesStillStopsShortOfAWall) {
  const OccupancyGrid map = grid(8, 8, 0, 0, {{{4.0, 0.0, 4.2, 8.0}}});
  NavStackConfig cfg;
  cfg.sees_person = true;
  const double radius = 0.25;
  const Pose2D robot{4.0 - radius - 0.02, 4.0, 0.0};
  ASSERT_GE(map.exactClearance(robot.x, robot.y, 1.0), radius);
  auto costmap = std::make_shared<NavCostmap>(map, radius, cfg);
  NavStack nav(costmap);
  ASSERT_TRUE(nav.setGoal(robot, {2.0, 4.0, 0.0}));
  for (const bool touched : {false, true}) {
    const PersonObstacle person{{robot.x - (touched ? 0.45 : 1.5), robot.y}, 0.25};
    ASSERT_EQ(std::hypot(robot.x - person.at.x(), robot.y - person.at.y()) < radius + person.radius + 0.02,
              touched);
    nav.seePerson(person);
    const UnicycleCommand cmd = nav.command(robot, {cfg.max_speed, 0.0}, 0.05);
    const Pose2D next = integrateUnicycle(robot, cmd, 0.05);
    EXPECT_GE(map.exactClearance(next.x, next.y, 1.0), radius) << "touched by the person: " << touched;
    EXPECT_EQ(cmd.v, 0.0) << "touched by the person: " << touched;
  }
}

TEST(SimNavStack, AGoalInAnObstacleMovesToTheNearestFreeCellAndAnEnclosedOneHasNoPath) {
  const OccupancyGrid map = grid(8, 8, 0, 0,
                                 {{{5.0, 3.0, 6.0, 4.0}},
                                  {{1.0, 6.0, 3.0, 6.1}},
                                  {{1.0, 7.5, 3.0, 7.6}},
                                  {{1.0, 6.0, 1.1, 7.6}},
                                  {{2.9, 6.0, 3.0, 7.6}}});
  NavStack nav(std::make_shared<NavCostmap>(map, 0.25, NavStackConfig{}));
  ASSERT_TRUE(nav.setGoal({1.0, 1.0, 0.0}, {5.5, 3.5, 0.0}));  // inside the box
  EXPECT_GE(map.exactClearance(nav.goal().x, nav.goal().y, 1.0), 0.25 + 0.15 - 0.08);
  EXPECT_LE(std::hypot(nav.goal().x - 5.5, nav.goal().y - 3.5), 1.0 + 1e-9);
  EXPECT_FALSE(nav.setGoal({1.0, 1.0, 0.0}, {2.0, 6.8, 0.0}));  // in the closed room
  EXPECT_FALSE(nav.active());
}

TEST(SimTracker, ReportsAreNoisyAtTheirRateDroppedAndHiddenByWalls) {
  ObservationSpec spec;  // the defaults: 10 Hz, 0.05 m, 10 % dropped, 8 m, line of sight
  const PersonTrajectory person = trajectoryFromPolyline({{0, 0, 0}, {100, 0, 0}}, {0.5});
  const FreeSpace open;
  Tracker tracker(spec, 4);
  int reports = 0;
  double sum = 0.0, sum2 = 0.0;
  std::vector<HumanSample> h;
  for (int i = 0; i < 2000; ++i) {
    const double t = i / spec.rate;
    const Pose2D robot{0.5 * t + 1.5, 0.0, 0.0};
    tracker.observe(t, robot, person, open);
    tracker.history(t, h);
    if (!h.empty() && h.back().t == t) {
      ++reports;
      const double e = h.back().y;  // the true y is 0
      sum += e;
      sum2 += e * e;
      EXPECT_FALSE(h.back().theta.has_value());
    }
  }
  EXPECT_NEAR(reports / 2000.0, 0.9, 0.03);
  EXPECT_NEAR(sum / reports, 0.0, 0.01);
  EXPECT_NEAR(std::sqrt(sum2 / reports), 0.05, 0.005);
  // A wall between robot and person: nothing; beyond 8 m: nothing.
  const OccupancyGrid wall = grid(10, 10, -5, -5, {{{-0.1, -5, 0.1, 5}}});
  Tracker hidden(spec, 1);
  const PersonTrajectory standing = trajectoryFromPolyline({{1, 0, 0}, {1.001, 0, 0}}, {0.5});
  for (int i = 0; i < 100; ++i) {
    hidden.observe(i / spec.rate, {-1.0, 0.0, 0.0}, standing, wall);
    hidden.observe(i / spec.rate + 0.01, {-20.0, 0.0, 0.0}, standing, open);
  }
  EXPECT_TRUE(std::isinf(hidden.lastSeen()));
}

TEST(SimBaseline, TheGoalIs15mAheadAlongTheLastSecondsDisplacement) {
  AheadBaseline ahead(0.0);
  std::vector<HumanSample> h;
  for (int i = 0; i <= 30; ++i) h.push_back({0.1 * i, 0.0, 0.05 * i, std::nullopt});  // north at 0.5 m/s
  const Pose2D g = ahead.goal(h);
  EXPECT_NEAR(g.x, 0.0, 1e-9);
  EXPECT_NEAR(g.y, 1.5 + 1.5, 1e-9);
  EXPECT_NEAR(g.theta, std::numbers::pi / 2, 1e-9);
  // Standing (less than 0.15 m in the last second): the heading is kept.
  std::vector<HumanSample> still;
  for (int i = 0; i <= 30; ++i) still.push_back({0.1 * i, 2.0 + 0.001 * i, 0.0, std::nullopt});
  const Pose2D s = ahead.goal(still);
  EXPECT_NEAR(s.theta, std::numbers::pi / 2, 1e-9);
  EXPECT_NEAR(s.y, 1.5, 1e-9);
}

namespace {

// The person walks from the origin along x at 1 m/s for 20 m; the robot starts 1.5 m ahead of them.
Scenario walkAway() {
  return parseScenario(R"(
map: free
person: {start: {x: 0, y: 0}, speed: 1.0, path: [{straight: 20}]}
robot: {start: {x: 1.5, y: 0}}
)",
                       kReal / "inline.yaml");
}

}  // namespace

TEST(SimMetrics, LostEventsLoopsAndReversalsAreCounted) {
  // The person walks away at 1 m/s (faster than the robot: not keepable) while the robot turns on the spot a
  // full turn in 4 s, then wiggles.
  const Scenario sc = walkAway();
  RunResult run;
  const double h = 0.05;
  for (int i = 0; i <= 20 * 12; ++i) {
    const double t = i * h;
    const double theta =
        t < 4.0 ? wrapAngle(2.0 * std::numbers::pi * t / 4.0) : (static_cast<int>(t / 0.5) % 2 ? 0.3 : -0.3);
    run.robot_trace.push_back({t, 1.5, 0.0, theta});
    run.speed_trace.push_back(0.0);
    if (i % 10 == 0) {
      StepRecord s;
      s.t = t;
      s.robot = {1.5, 0.0, theta};
      const TimedPose p = sc.person.poseAt(t);
      s.person = {p.x, p.y, p.theta};
      s.distance = std::abs(p.x - 1.5);
      run.steps.push_back(s);
    }
  }
  finishMetrics(run, sc, 0.65, h);
  EXPECT_EQ(run.metrics.lost, 1);           // 4 m away at t = 5.5 s, and it stays so
  EXPECT_EQ(run.metrics.lost_keepable, 0);  // at 1 m/s a 0.65 m/s robot could not keep up
  EXPECT_EQ(run.metrics.loops, 1);
  EXPECT_GE(run.metrics.reversals, 10);  // 0.6 rad one way, then back, every 0.5 s from t = 4 s
}

namespace {

// The metrics of `steps` plan steps of 0.5 s of walkAway()'s person, the robot driving drive_per_step along x
// a step from its start; `step` sets the rest of each step's record (its index given).
RunMetrics walkAwayMetrics(double drive_per_step, int steps,
                           const std::function<void(StepRecord&, int)>& step = nullptr) {
  const Scenario sc = walkAway();
  RunResult run;
  for (int k = 0; k <= steps; ++k) {
    const double t = 0.5 * k;
    StepRecord s;
    s.t = t;
    s.robot = {1.5 + drive_per_step * k, 0.0, 0.0};
    const TimedPose p = sc.person.poseAt(t);
    s.person = {p.x, p.y, p.theta};
    s.distance = std::hypot(p.x - s.robot.x, p.y - s.robot.y);
    if (step) step(s, k);
    run.steps.push_back(s);
    run.robot_trace.push_back({t, s.robot.x, 0.0, 0.0});
    run.speed_trace.push_back(0.0);
  }
  finishMetrics(run, sc, 0.65, 0.5);
  return run.metrics;
}

}  // namespace

TEST(SimMetrics, ARobotThatStandsWhileThePersonIsLostIsStrandedOnce) {
  // The person walks away at 1 m/s for 16 s; the robot stands at the start: more than 4 m off from t = 5.5 s.
  const RunMetrics standing = walkAwayMetrics(0.0, 32);
  EXPECT_EQ(standing.lost, 1);
  EXPECT_EQ(standing.strandings, 1);  // 8 s after t = 5.5 s, and once however long it stands after that
  // Driving 0.1 m a step after them (still falling behind, more than 4 m off): lost, never stranded.
  const RunMetrics driving = walkAwayMetrics(0.1, 32);
  EXPECT_EQ(driving.lost, 1);
  EXPECT_EQ(driving.strandings, 0);
  // Standing lost for 7.5 s (the run ends at 13 s): not yet stranded.
  const RunMetrics brief = walkAwayMetrics(0.0, 26);
  EXPECT_EQ(brief.lost, 1);
  EXPECT_EQ(brief.strandings, 0);
}

TEST(SimMetrics, ARobotTurningBetweenFlippingGoalsWhileThePersonWalksDithers) {
  // The person walks past the robot at 1 m/s (within 4 m of it until t = 5.5 s); the robot stands, or drives,
  // with goals 2 m apart every step, or the same goal throughout.
  const auto runWith = [](double drive_per_step, bool flip, bool occluded) {
    return walkAwayMetrics(drive_per_step, 16, [&](StepRecord& s, int k) {
      s.occluded = occluded;
      s.has_goal = true;
      s.goal = {3.0, flip && k % 2 ? -1.0 : 1.0, 0.0};
    });
  };
  // Steps 3 to 11 (t = 1.5 to 5.5 s): a second of standing behind each, flipped goals, the person within 4 m.
  EXPECT_EQ(runWith(0.0, true, false).dithering_steps, 9);
  EXPECT_EQ(runWith(0.0, false, false).dithering_steps, 0) << "standing for one goal is waiting";
  EXPECT_EQ(runWith(0.1, true, false).dithering_steps, 0) << "0.2 m a second is driving";
  EXPECT_EQ(runWith(0.0, true, true).dithering_steps, 0) << "out of sight it is a search";
}

namespace {

// A run of `steps` scored steps, the first `in_band` of them at 1.5 m and the rest at 3 m.
RunResult pairedRun(int steps, int in_band, double alpha, int lost_keepable) {
  RunResult run;
  run.steps.resize(static_cast<std::size_t>(steps) + 1);
  for (int k = 1; k <= steps; ++k) {
    StepRecord& s = run.steps[static_cast<std::size_t>(k)];
    s.t = 0.5 * k;
    s.distance = k <= in_band ? 1.5 : 3.0;
    s.alpha_deg = alpha;
    s.reward = s.distance < 2.0 ? 1.0 : -0.5;
  }
  run.metrics.steps = steps;
  run.metrics.lost_keepable = lost_keepable;
  return run;
}

// Four walks of two seeds; `better(w)`: how many more steps of ten method "a" has in the band than "b" on
// walk w.
ClosedLoopResult pairedResult(const std::function<int(int)>& better) {
  ClosedLoopResult r;
  for (int w = 0; w < 4; ++w) {
    const std::string file = "walk" + std::to_string(w) + ".yaml";
    r.family_of[file] = w < 3 ? "maps" : "tracks";
    for (int seed = 0; seed < 2; ++seed) {
      // The walks differ a lot (2 to 8 steps of 10 in the band) and the methods on a walk by better(w):
      // resampled unpaired, the walks' own spread would widen the interval.
      r.runs[file]["b"].push_back(pairedRun(10, 2 + 2 * w, 40.0, 1));
      r.runs[file]["a"].push_back(pairedRun(10, 2 + 2 * w + better(w), 30.0, 0));
    }
  }
  return r;
}

}  // namespace

TEST(SimPaired, TheSameRunsDifferByNothingWithNoSpread) {
  const ClosedLoopResult r = pairedResult([](int) { return 0; });
  const PairedDifferences d = pairedDifferences(r, "", "b", "b");
  EXPECT_EQ(d.walks, 4);
  EXPECT_EQ(d.runs, 8);
  for (const PairedDifference* f :
       {&d.share_in_band, &d.alpha_mean, &d.share_occluded, &d.lost_keepable, &d.reward_per_step}) {
    EXPECT_EQ(f->value, 0.0);
    EXPECT_EQ(f->low, 0.0);
    EXPECT_EQ(f->high, 0.0);
  }
}

TEST(SimPaired, AGainOnEveryWalkHasANarrowIntervalAndMixedOnesSpanZero) {
  // Two more steps of ten in the band on every walk: +20 points whichever walks are drawn, paired.
  const PairedDifferences same = pairedDifferences(pairedResult([](int) { return 2; }), "", "a", "b");
  EXPECT_NEAR(same.share_in_band.value, 0.2, 1e-12);
  EXPECT_NEAR(same.share_in_band.low, 0.2, 1e-12);
  EXPECT_NEAR(same.share_in_band.high, 0.2, 1e-12);
  EXPECT_NEAR(same.alpha_mean.value, -10.0, 1e-12);
  EXPECT_NEAR(same.lost_keepable.value, -8.0, 1e-12);  // one event fewer on each of the 8 runs
  EXPECT_NEAR(same.reward_per_step.value, 0.2 * 1.5, 1e-12);
  // Better on two walks, worse by as much on the two others: nothing on the whole, and either sign possible.
  const PairedDifferences mixed =
      pairedDifferences(pairedResult([](int w) { return w % 2 ? -2 : 2; }), "", "a", "b");
  EXPECT_NEAR(mixed.share_in_band.value, 0.0, 1e-12);
  EXPECT_LT(mixed.share_in_band.low, 0.0);
  EXPECT_GT(mixed.share_in_band.high, 0.0);
  // A family takes its own walks only; an unknown method has none.
  EXPECT_EQ(pairedDifferences(pairedResult([](int) { return 2; }), "tracks", "a", "b").walks, 1);
  EXPECT_EQ(pairedDifferences(pairedResult([](int) { return 2; }), "", "c", "b").walks, 0);
}

TEST(SimRoute, APlannedWalkGoesRoundObstaclesKeepsItsClearanceAndWaits) {
  const OccupancyGrid map = grid(10, 6, 0, 0, {{{4.8, 0.0, 5.2, 4.0}}});
  const std::vector<RouteWaypoint> route{{1.0, 1.0, 0.0}, {8.0, 1.0, 2.0}, {8.0, 4.5, 0.0}};
  const PersonTrajectory walk = trajectoryFromRoute(map, route, 0.5, 0.4);
  double max_speed = 0.0, min_clearance = 1e9, stood = 0.0;
  const auto& s = walk.samples();
  for (std::size_t i = 1; i < s.size(); ++i) {
    const double v = std::hypot(s[i].x - s[i - 1].x, s[i].y - s[i - 1].y) / (s[i].t - s[i - 1].t);
    max_speed = std::max(max_speed, v);
    if (v < 1e-9) stood += s[i].t - s[i - 1].t;
    min_clearance = std::min(min_clearance, map.exactClearance(s[i].x, s[i].y, 2.0));
  }
  EXPECT_LE(max_speed, 0.5 + 1e-9);
  EXPECT_GE(min_clearance, 0.4 - 0.1);  // the walker rounds corners a little inside the planned clearance
  EXPECT_NEAR(stood, 2.0, 0.1);
  // It went round the wall's north end (y > 4), not through it.
  double max_y_near_wall = 0.0;
  for (const TimedPose& p : s)
    if (std::abs(p.x - 5.0) < 0.3) max_y_near_wall = std::max(max_y_near_wall, p.y);
  EXPECT_GT(max_y_near_wall, 4.0);
  EXPECT_LT(std::hypot(s.back().x - 8.0, s.back().y - 4.5), 0.15);
  EXPECT_THROW(trajectoryFromRoute(map, {{1.0, 1.0, 0.0}, {5.0, 2.0, 0.0}}, 0.5, 0.4), std::invalid_argument);
}

TEST(SimSuite, TheTracksAreTheRulesPick) {
  const ClosedLoopSpec spec = readClosedLoopSpec(kReal / "suite.yaml");
  std::set<std::string> picked;
  for (const char* scene :
       {"eth", "hotel", "zara01", "zara02", "students001", "students003", "uni_examples"}) {
    const fs::path csv = fs::path(FA_DATA_DIR) / "trajectories" / (std::string(scene) + ".csv");
    ASSERT_TRUE(fs::exists(csv)) << csv;
    for (int id : pickTracks(csv)) picked.insert(std::string(scene) + " " + std::to_string(id));
  }
  EXPECT_EQ(picked, std::set<std::string>(spec.track_pick.begin(), spec.track_pick.end()));
  // Every picked track has its scenario in the tracks family, and the family holds nothing else.
  std::set<std::string> files;
  for (const ClosedLoopFamily& f : spec.families)
    if (f.id == "tracks") files.insert(f.scenarios.begin(), f.scenarios.end());
  std::set<std::string> expected;
  for (const std::string& p : picked) {
    std::string name = "track_" + p + ".yaml";
    std::replace(name.begin(), name.end(), ' ', '_');
    expected.insert(name);
    const YAML::Node n = YAML::LoadFile((kReal / name).string());
    EXPECT_EQ(n["person"]["path"]["id"].as<int>(), std::stoi(p.substr(p.find(' ') + 1))) << name;
  }
  EXPECT_EQ(files, expected);
}

TEST(SimSuite, EveryWalkLoadsAndKeepsOffItsMap) {
  const ClosedLoopSpec spec = readClosedLoopSpec(kReal / "suite.yaml");
  int maps = 0;
  for (const ClosedLoopFamily& f : spec.families)
    for (const std::string& file : f.scenarios) {
      const Scenario sc = loadScenario(kReal / file);
      checkAgainstWorld(sc, *loadWorld(sc));
      maps += !sc.map.file.empty();
      EXPECT_EQ(sc.robot.drive, DriveMode::NavStack) << file;
      EXPECT_GT(sc.observation.noise_std, 0.0) << file;
    }
  EXPECT_GE(maps, 20);
  EXPECT_FALSE(spec.checks.gate.empty());
  EXPECT_EQ(spec.methods.front(), spec.baseline);
}

TEST(SimSuite, AFasterBaseIsAWhatIfTheSuiteNeverSets) {
  ClosedLoopSpec spec = readClosedLoopSpec(kReal / "suite.yaml");
  EXPECT_FALSE(spec.max_speed) << "a suite file sets the base's speed";
  // One straight track, the baseline alone (no planner): the nav stack's top speed is the base's.
  for (ClosedLoopFamily& f : spec.families)
    f.scenarios.erase(f.scenarios.begin() + (f.id == "tracks"), f.scenarios.end());
  std::erase_if(spec.families, [](const ClosedLoopFamily& f) { return f.scenarios.empty(); });
  ASSERT_EQ(spec.families.size(), 1u);
  spec.methods = {spec.baseline};
  spec.seeds = 1;
  const BackendFactory none = [](const Scenario&, std::shared_ptr<const World>) {
    return std::unique_ptr<PlanBackend>();
  };
  auto topSpeed = [&](const ClosedLoopSpec& s) {
    const ClosedLoopResult r = runClosedLoop(s, none, 1);
    const RunResult& run = r.runs.begin()->second.at(s.baseline).front();
    return *std::max_element(run.speed_trace.begin(), run.speed_trace.end());
  };
  EXPECT_LE(topSpeed(spec), NavStackConfig{}.max_speed + 1e-9);
  spec.max_speed = 1.0;
  const double fast = topSpeed(spec);
  EXPECT_GT(fast, NavStackConfig{}.max_speed + 0.05) << "the base never drove faster";
  EXPECT_LE(fast, 1.0 + 1e-9);
  spec.max_speed = -1.0;
  EXPECT_THROW(runClosedLoop(spec, none, 1), std::invalid_argument);
}

TEST(SimSuite, TheBridgesGoalHysteresisIsAWhatIfTheSuiteNeverSets) {
  ClosedLoopSpec spec = readClosedLoopSpec(kReal / "suite.yaml");
  EXPECT_FALSE(spec.goal_min_move || spec.goal_min_turn) << "a suite file sets the bridge's hysteresis";
  for (ClosedLoopFamily& f : spec.families)
    f.scenarios.erase(f.scenarios.begin() + (f.id == "tracks"), f.scenarios.end());
  std::erase_if(spec.families, [](const ClosedLoopFamily& f) { return f.scenarios.empty(); });
  spec.methods = {spec.baseline};
  spec.seeds = 1;
  const BackendFactory none = [](const Scenario&, std::shared_ptr<const World>) {
    return std::unique_ptr<PlanBackend>();
  };
  auto robotTrace = [&](const ClosedLoopSpec& s) {
    return runClosedLoop(s, none, 1).runs.begin()->second.at(s.baseline).front().robot_trace;
  };
  const std::vector<TimedPose> stock = robotTrace(spec);
  spec.goal_min_move = 0.0;  // every new goal re-sent: the stock 0.15 m has held some back
  spec.goal_min_turn = 0.0;
  const std::vector<TimedPose> eager = robotTrace(spec);
  ASSERT_EQ(stock.size(), eager.size());
  double apart = 0.0;
  for (std::size_t i = 0; i < stock.size(); ++i)
    apart = std::max(apart, std::hypot(stock[i].x - eager[i].x, stock[i].y - eager[i].y));
  EXPECT_GT(apart, 0.01) << "re-sending every goal drove the same way";
  spec.goal_min_move = -0.1;
  EXPECT_THROW(runClosedLoop(spec, none, 1), std::invalid_argument);
}

// The suite's navigation stack sees the person, as a robot's laser marks them; the blind stack
// (`--nav-blind`) is a what-if the tables flag. The baseline, a goal 1.5 m ahead of a walker it cannot outrun
// by much, drives through the person's body when blind and less when it sees them (on the first walk: 2.35 s
// against 4.25 s; a person who walks into the stopped robot still touches it).
TEST(SimSuite, TheSuitesStackSeesThePersonAndABlindOneIsAWhatIf) {
  ClosedLoopSpec spec = readClosedLoopSpec(kReal / "suite.yaml");
  EXPECT_TRUE(spec.suite_nav_sees_person);
  EXPECT_TRUE(spec.nav_sees_person);
  for (ClosedLoopFamily& f : spec.families)
    f.scenarios.erase(f.scenarios.begin() + (f.id == "maps"), f.scenarios.end());
  std::erase_if(spec.families, [](const ClosedLoopFamily& f) { return f.scenarios.empty(); });
  ASSERT_EQ(spec.families.size(), 1u);
  spec.methods = {spec.baseline};
  spec.default_method = spec.baseline;
  spec.seeds = 1;
  spec.bound_cells_per_step = 0;
  const BackendFactory none = [](const Scenario&, std::shared_ptr<const World>) {
    return std::unique_ptr<PlanBackend>();
  };
  auto run = [&](const ClosedLoopSpec& s, std::string& md) {
    const ClosedLoopResult r = runClosedLoop(s, none, 1);
    int failed = 0;
    md = closedLoopMarkdown(s, r, failed);
    return r.runs.begin()->second.at(s.baseline).front().metrics.person_touch_time;
  };
  std::string seeing_md, blind_md;
  const double seeing = run(spec, seeing_md);
  spec.nav_sees_person = false;
  const double blind = run(spec, blind_md);
  EXPECT_GT(blind, 1.0) << "the blind stack's baseline never drove through the person";
  EXPECT_LT(seeing, blind - 1.0) << "the stack that sees the person drove through them as often";
  EXPECT_EQ(seeing_md.find("what-if"), std::string::npos);
  EXPECT_NE(blind_md.find("`--nav-blind`): a what-if"), std::string::npos);
  // mcts and drl did not run: the maps' reward is checked against the baseline alone, not against a 0.000 of
  // methods with no runs (stop 31).
  EXPECT_NE(seeing_md.find("mcts and drl (ahead "), std::string::npos) << seeing_md;
}

TEST(SimBridge, TheModelWaitsAndSendsAsFaBridgeDoesByDefault) {
  // The suite's figures are for a robot behind fa-bridge: its bridge model must hold, seek, re-acquire and
  // re-send goals on fa-bridge's own defaults (until stop 32 it held 0.5 s later than the bridge).
  const BridgeSpec model;
  const bridge::BridgeConfig real;
  EXPECT_DOUBLE_EQ(model.hold_after, real.occlusion_tolerance);
  EXPECT_DOUBLE_EQ(model.seek_for, real.seek_time);
  EXPECT_DOUBLE_EQ(model.reacquire_after, real.occlusion_after);
  EXPECT_DOUBLE_EQ(model.goal_min_move, real.goal_min_move);
  EXPECT_DOUBLE_EQ(model.goal_min_turn, real.goal_min_turn);
}

TEST(SimTotals, TheTimeSplitsByDistanceAndAlphaAndAddsUp) {
  // Scored steps (step 0 is the start, not scored) at: in front, on the front's edge (45 deg), beside, on
  // the side's edge (135 deg), behind, at the band's edges (1 m and 2 m), too close, 2-4 m, on 4 m, beyond.
  const std::vector<std::pair<double, double>> at = {{1.5, 10.0},  {1.5, 45.0},  {1.5, 90.0},  {1.5, 135.0},
                                                     {1.5, 170.0}, {1.0, 0.0},   {2.0, 150.0}, {0.5, 0.0},
                                                     {3.0, 0.0},   {4.0, 100.0}, {5.0, 0.0}};
  RunResult run;
  run.steps.resize(at.size() + 1);
  for (std::size_t k = 0; k < at.size(); ++k) {
    run.steps[k + 1].distance = at[k].first;
    run.steps[k + 1].alpha_deg = at[k].second;
  }
  run.metrics.steps = static_cast<int>(at.size());
  ClosedLoopResult r;
  r.family_of["w.yaml"] = "maps";
  r.runs["w.yaml"]["ahead"].push_back(run);
  r.formation_blocked["w.yaml"] = 0.0;
  const ClosedLoopTotals t = totals(r, "", "ahead");
  EXPECT_EQ(t.band_front, 3);   // 10 and 45 deg at 1.5 m, 0 deg at 1 m
  EXPECT_EQ(t.band_beside, 2);  // 90 and 135 deg
  EXPECT_EQ(t.band_behind, 2);  // 170 deg, and 150 deg at 2 m
  EXPECT_EQ(t.too_close, 1);
  EXPECT_EQ(t.too_far, 2);  // 3 m and 4 m
  EXPECT_EQ(t.far_off, 1);
  EXPECT_EQ(t.band_front + t.band_beside + t.band_behind, t.in_band);
  EXPECT_EQ(t.band_front + t.band_beside + t.band_behind + t.too_close + t.too_far + t.far_off, t.steps);

  ClosedLoopSpec spec;
  spec.methods = {"ahead"};
  spec.default_method = "ahead";
  spec.families.push_back({});
  spec.families.back().id = "maps";
  spec.families.back().title = "Maps";
  spec.families.back().scenarios = {"w.yaml"};
  int failed = 0;
  const std::string md = closedLoopMarkdown(spec, r, failed);
  EXPECT_NE(
      md.find("| the whole suite | baseline: `ahead` (default) | 27.3 % | 18.2 % | 18.2 % | 9.1 % | 18.2 % | "
              "9.1 % |"),
      std::string::npos)
      << md;
  EXPECT_NE(md.find("| maps | baseline: `ahead` (default) | 27.3 %"), std::string::npos) << md;
}

TEST(SimBound, ARobotAlreadyInFormationWithAStandingPersonKeepsItEveryStep) {
  const Scenario sc = walk({{0.0, 0.0, 0.0, 0.0}, {10.0, 0.0, 0.0, 0.0}}, {1.5, 0.0, 0.0});
  const FollowBound b = followBound(sc, FreeSpace{});
  ASSERT_EQ(b.steps, 20);
  ASSERT_EQ(b.value.size(), b.alpha_weights.size());
  EXPECT_DOUBLE_EQ(b.value.front(), 20.0);
  FollowBoundTotals t;
  t.add(b);
  EXPECT_DOUBLE_EQ(t.maxShareInBand(), 1.0);
  EXPECT_LT(t.minAlphaAtShare(0.85), 1.0) << "straight ahead, within the grid's rounding";
}

TEST(SimBound, ABaseSlowerThanTheWalkerFallsOutOfTheBandAFasterOneNever) {
  // 10 s out along +x at 0.5 m/s and 10 s back.
  const Scenario sc = walk({{0.0, 0.0, 0.0, 0.0}, {10.0, 5.0, 0.0, 0.0}, {20.0, 0.0, 0.0, std::numbers::pi}},
                           {1.5, 0.0, 0.0});
  auto band = [&](double v) {
    FollowBoundConfig c;
    c.max_speed = v;
    return followBound(sc, FreeSpace{}, c).value.front();
  };
  EXPECT_DOUBLE_EQ(band(0.65), 40.0);
  EXPECT_DOUBLE_EQ(band(1.3), 40.0);
  EXPECT_LT(band(0.3), 40.0) << "a 0.3 m/s robot kept up with a 0.5 m/s walker";
  EXPECT_GT(band(0.3), 0.0);
}

TEST(SimBound, WallsRoundTheRobotKeepItFromAPersonOutside) {
  // The robot shut in a 2 m square room, the person standing 5 m away from it.
  const Scenario sc = walk({{0.0, 7.0, 7.0, 0.0}, {20.0, 7.0, 7.0, 0.0}}, {2.0, 2.0, 0.0});
  const OccupancyGrid open = grid(10, 10, 0, 0, {});
  const OccupancyGrid room =
      grid(10, 10, 0, 0,
           {{{1.0, 1.0, 3.0, 1.1}}, {{1.0, 2.9, 3.0, 3.0}}, {{1.0, 1.0, 1.1, 3.0}}, {{2.9, 1.0, 3.0, 3.0}}});
  EXPECT_GT(followBound(sc, open).value.front(), 10.0) << "5 m at 0.65 m/s takes 8 of the walk's 20 s";
  EXPECT_DOUBLE_EQ(followBound(sc, room).value.front(), 0.0) << "the bound went through a wall";
}

TEST(SimBound, PooledBoundsTradeTimeInTheBandAgainstAlpha) {
  FollowBoundTotals t;
  t.add(FollowBound{10, {0.0, 1.0}, {8.0, 6.0}});
  EXPECT_DOUBLE_EQ(t.maxShareInBand(), 0.8);
  // At least 70 % at 1-2 m: 0.7 - alpha / 180 <= 0.6, so alpha >= 18 deg.
  EXPECT_NEAR(t.minAlphaAtShare(0.7), 18.0, 1e-9);
  EXPECT_TRUE(std::isinf(t.minAlphaAtShare(0.9))) << "no path is at 1-2 m 90 % of the time";
  EXPECT_NEAR(t.maxShareAtAlpha(18.0), 0.7, 1e-9);
  EXPECT_NEAR(t.maxShareAtAlpha(90.0), 0.8, 1e-9);
  EXPECT_THROW(t.add(FollowBound{10, {0.0, 2.0}, {8.0, 6.0}}), std::invalid_argument);
  Scenario sc = walk({{0.0, 0.0, 0.0, 0.0}, {10.0, 0.0, 0.0, 0.0}}, {1.5, 0.0, 0.0});
  FollowBoundConfig bad;
  bad.cells_per_step = 0;
  EXPECT_THROW(followBound(sc, FreeSpace{}, bad), std::invalid_argument);
}

TEST(SimBound, ForesightPutsTheGoalAheadOfWhereTheWalkerWillBe) {
  // Straight along +x at 0.5 m/s; the robot 1.5 m ahead. With the truth known, the goal 1.5 s on is still
  // 1-2 m ahead of where the person will be then, on their line, facing their way.
  const Scenario sc = walk({{0.0, 0.0, 0.0, 0.0}, {20.0, 10.0, 0.0, 0.0}}, {1.5, 0.0, 0.0});
  auto open = [](double, double) { return true; };
  const Pose2D goal = foresightGoal(sc, sc.robot.start, 0.0, open);
  const TimedPose then = sc.person.poseAt(3 * sc.dt);
  EXPECT_GE(goal.x - then.x, 1.0 - 0.11);
  EXPECT_LE(goal.x - then.x, 2.0 + 0.11);
  EXPECT_LT(std::abs(goal.y), 0.25);
  EXPECT_NEAR(goal.theta, 0.0, 1e-9);
  // Nowhere to stand but the robot's own cell: the goal stays there.
  const Pose2D stuck = foresightGoal(sc, sc.robot.start, 2.0,
                                     [](double x, double y) { return std::hypot(x - 1.5, y) < 0.06; });
  EXPECT_LT(std::hypot(stuck.x - 1.5, stuck.y), 0.11);
  ForesightConfig bad;
  bad.carrot = bad.horizon + 1;
  EXPECT_THROW(foresightGoal(sc, sc.robot.start, 2.0, open, bad), std::invalid_argument);
  // Over given poses (dp_predicted's: the service's prediction): the walk's own poses give the same goal,
  // a person who stands gives a goal 1-2 m in front of them, and too few poses throw.
  std::vector<TimedPose> truth;
  for (int k = 0; k <= ForesightConfig{}.horizon; ++k) truth.push_back(sc.person.poseAt(k * sc.dt));
  const Pose2D same = foresightGoal(truth, sc.dt, sc.robot.start, open);
  EXPECT_DOUBLE_EQ(same.x, goal.x);
  EXPECT_DOUBLE_EQ(same.y, goal.y);
  const std::vector<TimedPose> standing(truth.size(), truth.front());
  const Pose2D stay = foresightGoal(standing, sc.dt, sc.robot.start, open);
  const TimedPose& p = standing.front();
  EXPECT_GE(std::hypot(stay.x - p.x, stay.y - p.y), 1.0 - 0.11);
  EXPECT_LE(std::hypot(stay.x - p.x, stay.y - p.y), 2.0 + 0.11);
  EXPECT_LT(std::abs(std::atan2(stay.y - p.y, stay.x - p.x)), 0.35) << "in front of the standing person";
  truth.pop_back();
  EXPECT_THROW(foresightGoal(truth, sc.dt, sc.robot.start, open), std::invalid_argument);
}

// dp_predicted: the same optimum over the service's own prediction; a closed loop with it runs and follows.
TEST(SimBound, ForesightOverThePredictionFollowsAStraightWalker) {
  const Scenario sc = walk({{0.0, 0.0, 0.0, 0.0}, {20.0, 10.0, 0.0, 0.0}}, {1.5, 0.0, 0.0});
  MethodSpec m;
  ASSERT_TRUE(findMethod("dp_predicted", m));
  EXPECT_FALSE(m.plans());
  const RunResult r = simulate(sc, FreeSpace{}, nullptr, m, SimOptions{});
  EXPECT_EQ(r.metrics.collisions, 0);
  EXPECT_GT(r.metrics.share_in_band, 0.6);
  EXPECT_LT(r.metrics.alpha_mean, 30.0);
}

// The predictions' error along the suite's walks: every plan time of every walk is scored, the trivial
// `stand` is the worst a couple of seconds on, the map-aware ways equal the constant velocity in free space
// (the tracks) and are nearer the truth than it on the maps 8 s on (they walk along the corridors, not
// through the walls), and the best pick among the ways is never farther than the likeliest. Headings, where
// the person walks: `stand` has none, and on the maps 4 s on the ways' heading is nearer the walker's.
TEST(SimPredictions, AlongTheSuitesWalksTheMapAwareWaysBeatConstantVelocityOnTheMaps) {
  const ClosedLoopSpec spec = readClosedLoopSpec(kReal / "suite.yaml");
  WalkPredictionOptions options;
  const std::vector<WalkPredictionScore> scores = scoreWalkPredictions(spec, options);
  std::map<std::string, const WalkPredictionScore*> at;
  for (const WalkPredictionScore& s : scores) at[s.family + "/" + s.predictor] = &s;
  ASSERT_EQ(scores.size(), 8u);
  for (const std::string fam : {"maps", "tracks"}) {
    const WalkPredictionScore& stand = *at.at(fam + "/stand");
    const WalkPredictionScore& cv = *at.at(fam + "/cv");
    const WalkPredictionScore& likeliest = *at.at(fam + "/map_likeliest");
    const WalkPredictionScore& best = *at.at(fam + "/map_best");
    EXPECT_GT(cv.predictions, 500) << fam;
    ASSERT_EQ(cv.error.size(), options.at_s.size());
    EXPECT_GT(stand.error[0], cv.error[0]) << fam;
    ASSERT_EQ(cv.heading_error.size(), options.at_s.size());
    for (std::size_t j = 0; j < options.at_s.size(); ++j) {
      EXPECT_LE(best.error[j], likeliest.error[j] + 1e-12) << fam;
      EXPECT_TRUE(std::isnan(stand.heading_error[j])) << "the newest report has no heading";
      EXPECT_GT(cv.heading_error[j], 0.0) << fam;
      EXPECT_LT(cv.heading_error[j], 180.0) << fam;
      if (fam == "tracks") {
        EXPECT_DOUBLE_EQ(likeliest.error[j], cv.error[j]);
        EXPECT_DOUBLE_EQ(likeliest.heading_error[j], cv.heading_error[j]);
      }
    }
    // A held heading drifts from the walker's as the lead time grows.
    EXPECT_LT(cv.heading_error.front(), cv.heading_error.back()) << fam;
  }
  EXPECT_LT(at.at("maps/map_likeliest")->error.back(), at.at("maps/cv")->error.back());
  // Along the corridors the ways turn with the walk: 4 s on their heading is nearer the walker's.
  ASSERT_DOUBLE_EQ(options.at_s[2], 4.0);
  EXPECT_LT(at.at("maps/map_likeliest")->heading_error[2], at.at("maps/cv")->heading_error[2]);
  options.at_s = {1.25};
  EXPECT_THROW(scoreWalkPredictions(spec, options), std::invalid_argument);
  const std::string table = walkPredictionTable(scores, WalkPredictionOptions{});
  EXPECT_NE(table.find("| maps | `map_likeliest` |"), std::string::npos);
  EXPECT_NE(table.find("heading error at 4.0 s (deg)"), std::string::npos);
  EXPECT_NE(table.find("| maps | `stand` | " + std::to_string(at.at("maps/stand")->predictions)),
            std::string::npos);
}
