// Lead (SearchMethod::Lead) and the pieces it stands on: the local field and the map-aware prediction.
#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include <gtest/gtest.h>

#include "followahead/io/map_io.hpp"
#include "followahead/local_field.hpp"
#include "followahead/map_prediction.hpp"
#include "followahead/mcts.hpp"
#include "followahead/reward.hpp"
#include "planner_fixtures.hpp"

namespace followahead {
namespace {

// A constant-velocity prediction from (x, y) along `heading` at `speed`, `steps` steps of 0.5 s.
std::vector<TimedPose> straightPrediction(double x, double y, double heading, double speed, int steps) {
  std::vector<TimedPose> p;
  for (int k = 0; k <= steps; ++k) {
    const double t = 0.5 * k;
    p.push_back({t, x + speed * t * std::cos(heading), y + speed * t * std::sin(heading), heading});
  }
  return p;
}

TEST(LocalField, OpenGroundIsStraightAndAWallIsGoneRound) {
  const OccupancyGrid open = GridBuilder(10, 10, 0, 0).build();
  LocalField field;
  LocalField::Config fc;
  fc.body_radius = 0.25;
  field.compute(open, {2.0, 5.0}, open.bounds(), fc);
  const double straight = field.length(7.0, 5.0), diagonal = field.length(6.0, 8.0);
  EXPECT_NEAR(straight, 5.0, 0.2);
  EXPECT_GE(diagonal, 5.0 - 0.2);         // an 8-connected grid path is never shorter than the line ...
  EXPECT_LE(diagonal, 5.0 * 1.09 + 0.2);  // ... and at most about 8 % longer
  // A wall across x = 4.5 from y = 0 to y = 8: the path goes round its end at y = 8.
  const OccupancyGrid wall = GridBuilder(10, 10, 0, 0).box(4.4, 0.0, 4.6, 8.0).build();
  field.compute(wall, {2.0, 5.0}, wall.bounds(), fc);
  const double round = field.length(7.0, 5.0);
  const double lower = std::hypot(4.5 - 2.0, 8.25 - 5.0) + std::hypot(7.0 - 4.5, 8.25 - 5.0);
  EXPECT_GE(round, lower - 0.2);
  std::vector<Eigen::Vector2d> path;
  field.path(7.0, 5.0, path);
  ASSERT_GE(path.size(), 3u);
  EXPECT_EQ(path.front(), Eigen::Vector2d(2.0, 5.0));
  EXPECT_EQ(path.back(), Eigen::Vector2d(7.0, 5.0));
  for (const Eigen::Vector2d& p : path)
    EXPECT_GE(wall.exactClearance(p.x(), p.y(), 1.0), 0.25 - 1e-9) << p.transpose();
}

// The person's body, as a costmap that sees them has it: a disc the paths go round like any obstacle.
TEST(LocalField, ADiscIsGoneRoundLikeAnObstacle) {
  const OccupancyGrid open = GridBuilder(10, 10, 0, 0).build();
  LocalField field;
  LocalField::Config fc;
  fc.body_radius = 0.25;
  fc.disc_centre = {4.5, 5.0};
  fc.disc_radius = 0.5;
  field.compute(open, {2.0, 5.0}, open.bounds(), fc);
  // Round a disc of 0.75 m (body + disc) from 2.5 m before its centre to 2.5 m past it: at least the two
  // tangent-ish legs.
  EXPECT_GE(field.length(7.0, 5.0), 2.0 * std::hypot(2.5, 0.75) - 0.2);
  std::vector<Eigen::Vector2d> path;
  field.path(7.0, 5.0, path);
  ASSERT_GE(path.size(), 3u);
  for (const Eigen::Vector2d& p : path)
    EXPECT_GE((p - Eigen::Vector2d(4.5, 5.0)).norm(), 0.75 - 1e-9) << p.transpose();
  EXPECT_FALSE(field.reachable(4.5, 5.0));
  fc.disc_radius = 0.0;  // none
  field.compute(open, {2.0, 5.0}, open.bounds(), fc);
  EXPECT_NEAR(field.length(7.0, 5.0), 5.0, 0.2);
}

// A field round a person standing at `person` (body 0.25 m, margin 0.4 m, the robot's body 0.25 m) whose
// margin costs `person_cost` per metre: the path from `from` to `to`.
std::vector<Eigen::Vector2d> pathRoundPerson(const OccupancyGrid& grid, const Eigen::Vector2d& person,
                                             double person_cost, const Eigen::Vector2d& from,
                                             const Eigen::Vector2d& to) {
  LocalField::Config fc;
  fc.body_radius = 0.25;
  fc.margin = 0.4;
  fc.disc_centre = person;
  fc.disc_radius = 0.25;
  fc.disc_margin_cost = person_cost;
  LocalField field;
  field.compute(grid, from, grid.bounds(), fc);
  std::vector<Eigen::Vector2d> path;
  field.path(to.x(), to.y(), path);
  EXPECT_GE(path.size(), 3u);
  return path;
}

// Inside the margin round the person a path pays disc_margin_cost per metre, as in a costmap's inflation
// round a person: to a goal inside that margin, behind the person, a dear margin keeps the path out of it
// until the last stretch, where a cheap one lets it hug the body all the way round.
TEST(LocalField, ADearMarginRoundTheDiscIsEnteredOnlyAtTheEnd) {
  const OccupancyGrid open = GridBuilder(10, 10, 0, 0).build();
  const Eigen::Vector2d person(5.0, 5.0);
  const auto inside_margin = [&](double cost) {
    const auto path = pathRoundPerson(open, person, cost, {2.0, 5.0}, {5.6, 5.0});
    double metres = 0.0;
    for (std::size_t i = 1; i < path.size(); ++i) {
      const Eigen::Vector2d mid = 0.5 * (path[i - 1] + path[i]);
      if ((mid - person).norm() < 0.25 + 0.25 + 0.4) metres += (path[i] - path[i - 1]).norm();
    }
    return metres;
  };
  const double cheap = inside_margin(1.0);  // as outside it
  const double dear = inside_margin(40.0);
  EXPECT_GT(cheap, 1.0);
  EXPECT_LT(dear, 0.5 * cheap);
}

TEST(LocalField, BesideAWallTheDearerMarginOfThePersonStillApplies) {
  // A wall at x = 5 with two doors: the near one (y 4-5.8), where the person stands in its upper part, and a
  // wide far one (y 7.5-9.5). Through the near door the robot passes nearer the door's edge than the person.
  const OccupancyGrid walls = GridBuilder(10, 10, 0, 0)
                                  .box(4.95, 0.0, 5.05, 4.0)
                                  .box(4.95, 5.8, 5.05, 7.5)
                                  .box(4.95, 9.5, 5.05, 10.0)
                                  .build();
  const auto highest = [&](double person_cost) {
    double y = 0.0;
    for (const auto& p : pathRoundPerson(walls, {5.0, 5.3}, person_cost, {4.0, 5.0}, {6.0, 5.0}))
      y = std::max(y, p.y());
    return y;
  };
  EXPECT_LT(highest(4.0), 6.0) << "at the wall's price the near door is the short way";
  // A costmap charges a cell the largest inflation of any obstacle: the person's, though the edge is nearer.
  EXPECT_GT(highest(40.0), 7.5) << "at the person's price the far door";
}

TEST(LocalField, AnEnclosedPlaceIsUnreachable) {
  const OccupancyGrid boxed = GridBuilder(10, 10, 0, 0)
                                  .box(6.0, 4.0, 8.0, 4.2)
                                  .box(6.0, 5.8, 8.0, 6.0)
                                  .box(6.0, 4.0, 6.2, 6.0)
                                  .box(7.8, 4.0, 8.0, 6.0)
                                  .build();
  LocalField field;
  LocalField::Config fc;
  fc.body_radius = 0.25;
  field.compute(boxed, {2.0, 5.0}, boxed.bounds(), fc);
  EXPECT_FALSE(field.reachable(7.0, 5.0));
  EXPECT_TRUE(std::isinf(field.length(7.0, 5.0)));
  std::vector<Eigen::Vector2d> path{{1, 1}};
  field.path(7.0, 5.0, path);
  EXPECT_TRUE(path.empty());
  EXPECT_TRUE(field.reachable(4.0, 5.0));
}

TEST(MapPrediction, FreeSpaceAndAStandingPersonKeepTheBasePrediction) {
  LocalField scratch;
  std::vector<Hypothesis> h;
  const std::vector<TimedPose> base = straightPrediction(0, 0, 0.3, 0.5, 12);
  predictAlongFreeSpace(FreeSpace{}, 0.3, base, scratch, h);
  ASSERT_EQ(h.size(), 1u);
  EXPECT_DOUBLE_EQ(h[0].weight, 1.0);
  EXPECT_DOUBLE_EQ(h[0].poses.back().x, base.back().x);
  const OccupancyGrid open = GridBuilder(10, 10, -5, -5).build();
  predictAlongFreeSpace(open, 0.3, straightPrediction(0, 0, 0.0, 0.0, 12), scratch, h);
  ASSERT_EQ(h.size(), 1u);
  EXPECT_DOUBLE_EQ(h[0].poses.back().x, 0.0);
}

TEST(MapPrediction, AWalkIntoACornerTurnsWithTheCorridor) {
  // An L corridor 1.6 m wide: east along y in [0, 1.6] to x = 5.6, then north along x in [4, 5.6].
  const OccupancyGrid l = GridBuilder(8, 10, -1, -2)
                              .box(-1, -2, 7, 0)     // south wall
                              .box(5.6, -2, 7, 8)    // east wall
                              .box(-1, 1.6, 4.0, 8)  // the block inside the bend
                              .build();
  LocalField scratch;
  std::vector<Hypothesis> h;
  const std::vector<TimedPose> base =
      straightPrediction(2.0, 0.8, 0.0, 0.6, 12);  // would hit the wall at 5.6
  predictAlongFreeSpace(l, 0.3, base, scratch, h);
  ASSERT_EQ(h.size(), 1u);
  // 3.6 m of walking take the person from x = 2 into the bend (its middle is at x = 4.8): into it, not
  // through the wall (the base prediction ends at x = 5.6, in the wall).
  const TimedPose& end = h[0].poses.back();
  EXPECT_GT(end.x, 4.0);
  EXPECT_LT(end.x, 5.6 - 0.3 + 1e-9) << "the person is predicted into the bend, not through the wall";
  for (const TimedPose& p : h[0].poses) {
    EXPECT_GE(l.exactClearance(p.x, p.y, 1.0), 0.2) << p.x << ", " << p.y;
  }
  EXPECT_EQ(h[0].poses.size(), base.size());
  for (std::size_t k = 0; k < base.size(); ++k) EXPECT_DOUBLE_EQ(h[0].poses[k].t, base[k].t);
  EXPECT_DOUBLE_EQ(h[0].poses[0].x, base[0].x);
}

TEST(MapPrediction, AWalkIntoATJunctionForksLeftAndRightEvenly) {
  // A corridor north along x in [-0.8, 0.8] ending in a crossing corridor y in [1.5, 3.1], open both ways.
  const OccupancyGrid t =
      GridBuilder(14, 10, -7, -3).box(-7, -3, -0.8, 1.5).box(0.8, -3, 7, 1.5).box(-7, 3.1, 7, 7).build();
  LocalField scratch;
  std::vector<Hypothesis> h;
  predictAlongFreeSpace(t, 0.3, straightPrediction(0.0, 0.0, kPi / 2, 0.6, 12), scratch, h);
  ASSERT_EQ(h.size(), 2u);
  double sum = 0.0;
  for (const Hypothesis& x : h) sum += x.weight;
  EXPECT_NEAR(sum, 1.0, 1e-12);
  EXPECT_NEAR(h[0].weight, 0.5, 0.15);
  const double a = h[0].poses.back().x, b = h[1].poses.back().x;
  EXPECT_GT(std::max(a, b), 1.0);
  EXPECT_LT(std::min(a, b), -1.0);
}

TEST(Lead, InFreeSpaceTheGoalIsInFrontOfTheWalker) {
  Planner planner(steeringNet());
  const SearchConfig config = leadConfig();
  const PlanRequest req = walkRequest({1.5, 0.0, 0.0}, 0.0, 0.0, 0.0, 0.5);
  const PlanResult r = planner.plan(req, FreeSpace{}, config, budget(300));
  ASSERT_EQ(r.status, PlanStatus::Ok) << r.reason;
  const TimedPose& now = r.human_prediction[0];
  const double ahead = r.goal.x - now.x, side = r.goal.y - now.y;
  EXPECT_GT(ahead, 1.0);
  EXPECT_LT(ahead, 4.0);
  EXPECT_LT(std::abs(side), 0.7);
  EXPECT_EQ(r.path.size(), static_cast<std::size_t>(config.max_depth) + 1);
  EXPECT_EQ(r.tree[static_cast<std::size_t>(r.goal_node)].depth, config.max_depth);
}

// heading_hold reaches Lead's prediction: a walker whose heading is more uncertain than it is predicted
// standing (here any uncertainty at all), and the other methods never hold.
TEST(Lead, AHeadingHoldPredictsAnUncertainWalkerStanding) {
  Planner planner(steeringNet());
  const PlanRequest req = walkRequest({1.5, 0.0, 0.0}, 0.0, 0.0, 0.0, 0.5);
  SearchConfig config = leadConfig();
  const PlanResult walking = planner.plan(req, FreeSpace{}, config, budget(300));
  ASSERT_EQ(walking.status, PlanStatus::Ok) << walking.reason;
  EXPECT_GT(walking.human_prediction.back().x - walking.human_prediction.front().x, 1.0);
  config.heading_hold = 1e-9;
  const PlanResult held = planner.plan(req, FreeSpace{}, config, budget(300));
  ASSERT_EQ(held.status, PlanStatus::Ok) << held.reason;
  EXPECT_DOUBLE_EQ(held.human_prediction.back().x, held.human_prediction.front().x);
  SearchConfig paper = SearchConfig::paper();
  paper.predictor = PredictorKind::Cv;
  paper.heading_hold = 1e-9;
  const PlanResult mcts_drl = planner.plan(req, FreeSpace{}, paper, budget(300));
  EXPECT_GT(mcts_drl.human_prediction.back().x - mcts_drl.human_prediction.front().x, 1.0);
  SearchConfig bad = leadConfig();
  bad.heading_hold = -0.1;
  EXPECT_THROW(bad.validate(), std::invalid_argument);
  bad.heading_hold = 3.2;
  EXPECT_THROW(bad.validate(), std::invalid_argument);
}

// Eq. 1 is clipped at -1: from alpha of about 90 deg on, every pose is worth the same, so the search could
// not tell a robot level with the person from one further behind. Its own floor (-2 by default) keeps that.
TEST(Lead, BesideThePersonTheSearchStillSeesWhichWayIsNearerTheFront) {
  Planner planner(steeringNet());
  const PlanRequest req = walkRequest({-0.3, 1.3, 0.0}, 0.0, 0.0, 0.0, 0.5);
  SearchConfig eq1 = leadConfig();
  eq1.reward_floor = -1.0;
  const PlanResult clipped = planner.plan(req, FreeSpace{}, eq1, budget(300));
  ASSERT_EQ(clipped.status, PlanStatus::Ok) << clipped.reason;
  double lowest = 0.0;
  for (std::size_t i = 1; i < clipped.tree.size(); ++i) lowest = std::min(lowest, clipped.tree[i].own_value);
  EXPECT_GE(lowest, -1.0 - 1e-9) << "eq. 1's own floor";

  const SearchConfig config = leadConfig();
  EXPECT_DOUBLE_EQ(config.reward_floor, -2.0);
  const PlanResult r = planner.plan(req, FreeSpace{}, config, budget(300));
  ASSERT_EQ(r.status, PlanStatus::Ok) << r.reason;
  // The first step's poses: the further behind (the larger alpha), the lower, below -1.
  double worst_alpha = 0.0, worst_value = 0.0, best_alpha = 180.0, best_value = 0.0;
  for (std::size_t i = 1; i < r.tree.size(); ++i) {
    const Node& n = r.tree[i];
    if (n.depth != 1 || n.status != NodeStatus::Ok) continue;
    const double a = aheadAngleDeg(n.robot, n.human);
    if (a > worst_alpha) worst_alpha = a, worst_value = n.own_value;
    if (a < best_alpha) best_alpha = a, best_value = n.own_value;
  }
  EXPECT_GT(worst_alpha, best_alpha + 10.0);
  EXPECT_LT(worst_value, -1.4);
  EXPECT_GT(best_value, worst_value + 0.2) << "alpha " << best_alpha << " vs " << worst_alpha;
}

// Eq. 1 is flat inside [1, 2] m and falls at the band's edges: for the predicted point alone a robot about to
// reach the far edge is worth as much as one in the middle. Averaged over where the person may be
// (person_spread), the edge is worth less.
TEST(Lead, TheSpreadValuesTheBandsEdgeBelowItsMiddle) {
  Planner planner(steeringNet());
  auto waitValue = [&](double robot_x, const SearchConfig& c) {
    // Candidate 0 is waiting where the robot is: the root's first child, the robot 0.25 m nearer the person.
    const PlanResult r =
        planner.plan(walkRequest({robot_x, 0.0, 0.0}, 0.0, 0.0, 0.0, 0.5), FreeSpace{}, c, budget(300));
    EXPECT_EQ(r.status, PlanStatus::Ok) << r.reason;
    const Node& wait = r.tree[static_cast<std::size_t>(r.tree[0].first_child)];
    EXPECT_EQ(wait.action, 0);
    EXPECT_NEAR(wait.robot.x, robot_x, 1e-9);
    return wait.own_value;
  };
  SearchConfig point = leadConfig();
  point.person_spread = point.person_spread_rate = 0.0;
  EXPECT_NEAR(waitValue(2.2, point), 1.0, 1e-6);  // 1.95 m at depth 1: inside the band, straight ahead
  EXPECT_NEAR(waitValue(1.7, point), 1.0, 1e-6);  // 1.45 m
  const SearchConfig spread = leadConfig();
  EXPECT_LT(waitValue(2.2, spread), waitValue(1.7, spread) - 0.01);
  EXPECT_LT(waitValue(1.7, spread), 1.0);
}

// A robot faster than the person overshoots a goal driven to once and then waits for the person to come
// close; keeping pace with the formation (keep_pace) holds it in the band over the whole horizon.
TEST(Lead, AFasterRobotKeepsPaceWithTheFormationInsteadOfRunningAheadAndWaiting) {
  Planner planner(steeringNet());
  const PlanRequest req = walkRequest({1.98, 0.0, 0.0}, 0.0, 0.0, 0.0, 0.5);
  auto offsets = [&](const SearchConfig& c, double& worst) {
    const PlanResult r = planner.plan(req, FreeSpace{}, c, budget(300));
    EXPECT_EQ(r.status, PlanStatus::Ok) << r.reason;
    double sum = 0.0;
    worst = 0.0;
    for (std::size_t k = 1; k < r.path.size(); ++k) {
      const TimedPose& p = r.human_prediction[std::min(k, r.human_prediction.size() - 1)];
      const double off = std::abs(std::hypot(r.path[k].x - p.x, r.path[k].y - p.y) - 1.5);
      sum += off;
      worst = std::max(worst, off);
    }
    return sum / static_cast<double>(r.path.size() - 1);
  };
  SearchConfig once = leadConfig();
  once.keep_pace = false;
  double worst_once = 0.0, worst_pace = 0.0;
  const double mean_once = offsets(once, worst_once), mean_pace = offsets(leadConfig(), worst_pace);
  EXPECT_LT(worst_pace, 0.5) << "inside [1, 2] m at every depth";
  EXPECT_LT(mean_pace, mean_once - 0.1);
}

// A robot behind a walker at 1.5 m is in the band but 3 m from the formation, and gains on it at only the
// speed the walker leaves it: with formation_tail the search values what lies beyond its horizon by the time
// to reach the point 1.5 m ahead, and ends its horizon nearer that point than the distance-only tail does.
TEST(Lead, TheFormationTailTakesARobotBehindTheWalkerNearerTheFront) {
  Planner planner(steeringNet());
  auto miss = [&](bool formation_tail) {
    SearchConfig c = leadConfig();
    c.formation_tail = formation_tail;
    const PlanRequest req = walkRequest({-1.5, 0.0, 0.0}, 0.0, 0.0, 0.0, 0.5);
    const PlanResult r = planner.plan(req, FreeSpace{}, c, budget(300));
    EXPECT_EQ(r.status, PlanStatus::Ok) << r.reason;
    const TimedPose& p = r.human_prediction.back();
    const Pose2D& end = r.path.back();
    return std::hypot(end.x - (p.x + 1.5 * std::cos(p.theta)), end.y - (p.y + 1.5 * std::sin(p.theta)));
  };
  EXPECT_LT(miss(true), miss(false) - 0.3);
}

// The formation tail counts only where the space round the person is open: someone standing 1.5 m beside
// where the walker will be, or a wall as near, leaves the plan as the distance-only tail has it; someone 6 m
// off does not.
TEST(Lead, TheFormationTailCountsOnlyWhereNothingIsNearThePerson) {
  Planner planner(steeringNet());
  const OccupancyGrid open = GridBuilder(20, 20, -10, -10).build();
  const OccupancyGrid wall = GridBuilder(20, 20, -10, -10).box(-10.0, 1.5, 10.0, 1.7).build();
  auto miss = [&](bool formation_tail, std::vector<PersonDisc> people, const OccupancyGrid& world) {
    SearchConfig c = leadConfig();
    c.formation_tail = formation_tail;
    PlanRequest req = walkRequest({-1.5, 0.0, 0.0}, 0.0, 0.0, 0.0, 0.5);
    req.people = std::move(people);
    const PlanResult r = planner.plan(req, world, c, budget(300));
    EXPECT_EQ(r.status, PlanStatus::Ok) << r.reason;
    const TimedPose& p = r.human_prediction.back();
    const Pose2D& end = r.path.back();
    return std::hypot(end.x - (p.x + 1.5 * std::cos(p.theta)), end.y - (p.y + 1.5 * std::sin(p.theta)));
  };
  const std::vector<PersonDisc> near = {{1.5, 1.5, 0.25, 0.0, 0.0}}, far = {{1.5, 6.0, 0.25, 0.0, 0.0}};
  EXPECT_LT(miss(true, far, open), miss(false, far, open) - 0.3) << "in the open the tail counts";
  EXPECT_DOUBLE_EQ(miss(true, near, open), miss(false, near, open));
  EXPECT_DOUBLE_EQ(miss(true, {}, wall), miss(false, {}, wall));
}

// A robot 0.9 m behind a slow walker reaches the front fastest straight through them, and a navigation stack
// that plans over the map alone would drive it so. With person_radius the plan goes round the person's body.
TEST(Lead, APersonRadiusTakesAnOvertakingRobotRoundThePerson) {
  Planner planner(steeringNet());
  auto closest = [&](double person_radius) {
    SearchConfig c = leadConfig();
    c.person_radius = person_radius;
    const PlanRequest req = walkRequest({-0.9, 0.0, 0.0}, 0.0, 0.0, 0.0, 0.3);
    const PlanResult r = planner.plan(req, FreeSpace{}, c, budget(300));
    EXPECT_EQ(r.status, PlanStatus::Ok) << r.reason;
    EXPECT_EQ(r.path.size(), r.human_prediction.size());
    double nearest = 1e9;
    for (std::size_t k = 1; k < std::min(r.path.size(), r.human_prediction.size()); ++k) {
      // Both move straight within a step: the closest approach of the two.
      const Eigen::Vector2d d0(r.path[k - 1].x - r.human_prediction[k - 1].x,
                               r.path[k - 1].y - r.human_prediction[k - 1].y);
      const Eigen::Vector2d d1(r.path[k].x - r.human_prediction[k].x, r.path[k].y - r.human_prediction[k].y);
      const Eigen::Vector2d v = d1 - d0;
      const double f = v.squaredNorm() > 1e-12 ? std::clamp(-d0.dot(v) / v.squaredNorm(), 0.0, 1.0) : 0.0;
      nearest = std::min(nearest, (d0 + f * v).norm());
    }
    return nearest;
  };
  EXPECT_LT(closest(0.0), 0.25 + 0.25) << "the test's robot does not pass through the person without it";
  EXPECT_GE(closest(0.25), 0.25 + 0.25);
}

// In a corridor too narrow to pass the person, a robot behind them cannot reach the front: a navigation stack
// whose costmap sees the person finds no path there. With person_radius the plan knows it and follows
// behind; without it, the straight lines along the corridor reach the front on paper (the robot never
// catches up within the horizon, so no step touches the person either).
TEST(Lead, APersonRadiusFindsNoWayPastThePersonInANarrowCorridor) {
  // A corridor along y = 5, 1.1 m wide: the robot's centre has 0.3 m either side of the middle.
  const OccupancyGrid corridor =
      GridBuilder(20, 10, 0, 0).box(0.0, 0.0, 20.0, 4.45).box(0.0, 5.55, 20.0, 10.0).build();
  Planner planner(steeringNet());
  auto goal = [&](double person_radius) {
    SearchConfig c = leadConfig();
    c.safety_margin = 0.0;
    c.person_radius = person_radius;
    const PlanRequest req = walkRequest({6.8, 5.0, 0.0}, 8.0, 5.0, 0.0, 0.5);
    const PlanResult r = planner.plan(req, corridor, c, budget(300));
    EXPECT_EQ(r.status, PlanStatus::Ok) << r.reason;
    return r.goal;
  };
  EXPECT_GT(goal(0.0).x, 8.0) << "without it the test's goal is not in front of the person";
  EXPECT_LT(goal(0.25).x, 8.0 - 0.5);
}

// Behind the person where walls keep the robot from the front, it follows rather than detours. The AWS
// bookstore as a closed-loop run found it (bookstore_aisle_turns, seed 1, t = 10 s; the tracker's reports as
// the bridge sent them): the robot, ahead of the person along the corridor above the shelves, has driven past
// the aisle the person turned into; the aisle is too narrow to pass them. Without follow_behind the best goal
// was a detour west along the corridor to come at the front from another aisle, and it lost the person.
TEST(Lead, BehindThePersonWhereWallsKeepItFromTheFrontTheRobotFollows) {
  const OccupancyGrid map = io::loadMapServerMap(FA_SOURCE_DIR "/examples/maps/aws_bookstore.yaml");
  Planner planner(steeringNet());
  PlanRequest req;
  req.robot = {2.2865, 1.7389, -2.7766};
  const double reports[][3] = {
      {7.10, -0.403, 2.114}, {7.20, -0.371, 2.217}, {7.30, -0.380, 2.017}, {7.40, -0.281, 2.136},
      {7.50, -0.226, 2.098}, {7.60, -0.321, 2.050}, {7.70, -0.089, 2.155}, {7.80, -0.067, 2.071},
      {7.90, -0.006, 2.098}, {8.00, -0.052, 2.074}, {8.10, -0.064, 2.038}, {8.30, 0.005, 2.028},
      {8.40, 0.023, 2.068},  {8.50, 0.059, 2.061},  {8.60, -0.034, 1.898}, {8.70, 0.124, 1.948},
      {8.80, 0.151, 1.833},  {9.00, 0.071, 1.886},  {9.10, 0.112, 1.724},  {9.20, 0.060, 1.742},
      {9.30, 0.174, 1.731},  {9.40, -0.020, 1.627}, {9.50, -0.002, 1.550}, {9.70, -0.054, 1.596},
      {9.80, -0.012, 1.438}, {9.90, -0.085, 1.387}, {10.00, -0.033, 1.278}};
  for (const auto& [t, x, y] : reports) req.history.push_back({t, x, y, std::nullopt});
  auto plan = [&](bool follow_behind) {
    SearchConfig c = leadConfig();
    c.follow_behind = follow_behind;
    const PlanResult r = planner.plan(req, map, c, budget(300));
    EXPECT_EQ(r.status, PlanStatus::Ok) << r.reason;
    return r;
  };
  EXPECT_LT(plan(false).goal.x, -1.0) << "without follow_behind the test's goal is no detour";
  const PlanResult r = plan(true);
  // The goal is at the aisle's mouth (x in [-0.6, 0.45] below the corridor), behind the person on their way,
  // in sight of them now and at the end of the horizon.
  const TimedPose& now = r.human_prediction.front();
  const TimedPose& end = r.human_prediction.back();
  EXPECT_GT(r.goal.x, -0.6);
  EXPECT_LT(r.goal.x, 1.0);
  EXPECT_GT(r.goal.y, now.y);
  EXPECT_TRUE(map.lineOfSight(r.goal, {now.x, now.y, now.theta}, SightConfig{}));
  EXPECT_TRUE(map.lineOfSight(r.goal, {end.x, end.y, end.theta}, SightConfig{}));
}

// Tree layout: siblings contiguous, each node its parent's child, the goal's chain the answer's path.
void checkLeadTree(const PlanResult& r) {
  const SearchTree& t = r.tree;
  ASSERT_GE(t.size(), 2u);
  for (std::size_t i = 1; i < t.size(); ++i) {
    const Node& n = t[i];
    ASSERT_GE(n.parent, 0);
    const Node& p = t[static_cast<std::size_t>(n.parent)];
    ASSERT_GE(static_cast<std::int32_t>(i), p.first_child);
    ASSERT_LT(static_cast<std::int32_t>(i), p.first_child + p.child_count);
    ASSERT_EQ(n.depth, p.depth + 1);
    if (n.status == NodeStatus::Collision) {
      EXPECT_EQ(n.child_count, 0);
    }
  }
  std::vector<std::int32_t> chain;
  t.pathTo(r.goal_node, chain);
  ASSERT_EQ(chain.size(), r.path.size());
  for (std::size_t k = 1; k < chain.size(); ++k) {
    EXPECT_DOUBLE_EQ(t[static_cast<std::size_t>(chain[k])].robot.x, r.path[k].x);
  }
}

TEST(Lead, NeverAnAnswerWithoutAGoalForARobotOutOfContactOnARealMap) {
  const OccupancyGrid map = io::loadMapServerMap(FA_SOURCE_DIR "/examples/maps/aws_small_house.yaml");
  Planner planner(steeringNet());
  SearchConfig config = leadConfig();
  std::mt19937_64 rng(11);
  const WorldBounds b = map.bounds();
  std::uniform_real_distribution<double> ux(b.min_x, b.max_x), uy(b.min_y, b.max_y), ua(-kPi, kPi),
      ud(0.5, 3.0);
  int planned = 0, tight = 0;
  PlanResult r;
  while (planned < 300) {
    const Pose2D robot{ux(rng), uy(rng), ua(rng)};
    const double c = map.exactClearance(robot.x, robot.y, 1.0);
    if (map.cell(map.worldToCell(robot.x, robot.y).x(), map.worldToCell(robot.x, robot.y).y()) !=
            CellState::Free ||
        c < config.robot_radius)
      continue;
    // The person somewhere free nearby, walking a random way.
    const double d = ud(rng), a = ua(rng);
    const double px = robot.x + d * std::cos(a), py = robot.y + d * std::sin(a);
    if (map.exactClearance(px, py, 1.0) < 0.3) continue;
    ++planned;
    tight += c < config.robot_radius + config.safety_margin;
    // Every third plan with a one-step horizon: the goals handed over reach beyond it (pacing hands over the
    // formation a second ahead).
    config.max_depth = planned % 3 == 0 ? 1 : 6;
    planner.plan(walkRequest(robot, px, py, ua(rng), 0.5), map, config, budget(300), r);
    ASSERT_EQ(r.status, PlanStatus::Ok) << robot.x << ", " << robot.y << ": " << r.reason;
    checkLeadTree(r);
    // The goal is the robot's own place (wait) or one it can stand on with its margin.
    const bool waits = std::hypot(r.goal.x - robot.x, r.goal.y - robot.y) < 1e-9;
    if (!waits) {
      EXPECT_GE(map.exactClearance(r.goal.x, r.goal.y, 1.0),
                config.robot_radius + config.safety_margin - 1e-9);
    }
  }
  EXPECT_GT(tight, 10);  // robots inside their margin were among them
}

TEST(Lead, ARobotFacingAWallOrInsideItsMarginGetsAGoalOut) {
  const OccupancyGrid map = GridBuilder(8, 6, -4, -3).box(1.0, -3, 4, 3).build();  // a wall face at x = 1
  Planner planner(steeringNet());
  const SearchConfig config = leadConfig();
  // 0.3 m from the wall (inside 0.25 + 0.15), facing it; the person behind, walking towards the wall.
  const Pose2D robot{1.0 - 0.3, 0.0, 0.0};
  const PlanResult r = planner.plan(walkRequest(robot, -1.5, 0.0, 0.0, 0.4), map, config, budget(300));
  ASSERT_EQ(r.status, PlanStatus::Ok) << r.reason;
  EXPECT_GT(map.exactClearance(r.goal.x, r.goal.y, 2.0), 0.3) << "the goal leads out of the margin";
  // In contact it is refused as before.
  const PlanResult touching =
      planner.plan(walkRequest({1.0 - 0.2, 0.0, 0.0}, -1.5, 0.0, 0.0, 0.4), map, config, budget(300));
  EXPECT_EQ(touching.status, PlanStatus::NoGoal);
}

TEST(Lead, APersonBehindAWallIsSoughtWhereTheLineOfSightComesBack) {
  // A wall from y = -5 to y = -1.2 at x in [0, 0.3]; the robot west of it, the person east walking north.
  const OccupancyGrid map = GridBuilder(10, 10, -5, -5).box(0.0, -5, 0.3, -1.2).build();
  Planner planner(steeringNet());
  const SearchConfig config = leadConfig();
  const Pose2D robot{-1.5, -2.0, kPi / 2};
  PlanRequest req = walkRequest(robot, 1.5, -2.0, kPi / 2, 0.4);
  ASSERT_FALSE(map.lineOfSight(robot, {1.5, -2.0, 0}, SightConfig{}));
  const PlanResult r = planner.plan(req, map, config, budget(300));
  ASSERT_EQ(r.status, PlanStatus::Ok) << r.reason;
  // Within the horizon the robot regains sight of the person's predicted pose.
  bool seen = false;
  for (std::size_t k = 1; k < r.path.size(); ++k) {
    const TimedPose& h = r.human_prediction[k];
    seen |= map.lineOfSight(r.path[k], {h.x, h.y, h.theta}, SightConfig{});
  }
  EXPECT_TRUE(seen);
  EXPECT_GT(r.goal.y, robot.y) << "it goes north, round the wall's end, not back";
}

// A step out of sight is worth occlusion_penalty less than the floor, so less than any step in sight: at the
// floor itself (0, the default) a robot behind the person in sight (alpha above 135 deg, also at the floor)
// is worth as much as one that has lost them.
TEST(Lead, AStepOutOfSightIsWorthLessThanAnyStepInSight) {
  const OccupancyGrid map = GridBuilder(10, 10, -5, -5).box(0.0, -5, 0.3, -1.2).build();
  Planner planner(steeringNet());
  const PlanRequest req = walkRequest({-1.5, -2.0, kPi / 2}, 1.5, -2.0, kPi / 2, 0.4);
  auto occluded_values = [&](double penalty) {
    SearchConfig config = leadConfig();
    config.occlusion_penalty = penalty;
    const PlanResult r = planner.plan(req, map, config, budget(300));
    EXPECT_EQ(r.status, PlanStatus::Ok) << r.reason;
    std::vector<double> out;
    for (std::size_t i = 1; i < r.tree.size(); ++i)
      if (r.tree[i].status == NodeStatus::Occluded) out.push_back(r.tree[i].own_value);
    return out;
  };
  const SearchConfig defaults = leadConfig();
  // One way for the person (free space north along the wall), so a step out of its sight is out of sight
  // for every hypothesis and its own value is exactly the occluded one.
  for (double penalty : {0.0, 1.0, 2.5}) {
    const std::vector<double> values = occluded_values(penalty);
    ASSERT_GT(values.size(), 5u) << "the test needs steps behind the wall";
    for (double v : values) EXPECT_DOUBLE_EQ(v, defaults.reward_floor - penalty);
  }
  SearchConfig bad = leadConfig();
  bad.occlusion_penalty = -0.5;
  EXPECT_THROW(bad.validate(), std::invalid_argument);
  bad.occlusion_penalty = 4.5;
  EXPECT_THROW(bad.validate(), std::invalid_argument);
  bad = leadConfig();
  bad.person_margin_cost = 0.5;  // cheaper than open floor
  EXPECT_THROW(bad.validate(), std::invalid_argument);
  bad.person_margin_cost = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(bad.validate(), std::invalid_argument);
}

// The net was trained in free space: where an obstacle of the map is within lead_distance + 1 m of the person
// at the horizon its value counts leaf_near_obstacles of itself (0.35 by default), in full elsewhere.
TEST(Lead, NearObstaclesTheLeafValueCountsItsShare) {
  // A wall along y in [0, 0.3]; the person stands 1 m south of it.
  const OccupancyGrid map = GridBuilder(10, 10, -5, -5).box(-5.0, 0.0, 5.0, 0.3).build();
  Planner planner(steeringNet());
  PlanRequest req;
  req.robot = {1.5, -1.5, kPi};
  req.prediction = straightPrediction(0.0, -1.0, 0.0, 0.0, 12);
  const auto value = [&](LeafValue leaf, double share, const World& world) {
    SearchConfig c = leadConfig();
    c.leaf = leaf;
    c.leaf_near_obstacles = share;
    const PlanResult r = planner.plan(req, world, c, budget(300));
    EXPECT_EQ(r.status, PlanStatus::Ok) << r.reason;
    return r.value;
  };
  EXPECT_DOUBLE_EQ(leadConfig().leaf_near_obstacles, 0.35) << "the default";
  const double zero = value(LeafValue::Zero, 1.0, map);
  EXPECT_DOUBLE_EQ(value(LeafValue::Net, 0.0, map), zero) << "none of the net's value near the wall";
  const double full = value(LeafValue::Net, 1.0, map), share = value(LeafValue::Net, 0.35, map);
  EXPECT_NE(full, zero);
  EXPECT_NE(share, full);
  EXPECT_NE(share, zero);
  // In free space the share does not apply.
  EXPECT_DOUBLE_EQ(value(LeafValue::Net, 0.0, FreeSpace{}), value(LeafValue::Net, 1.0, FreeSpace{}));
  SearchConfig bad = leadConfig();
  bad.leaf_near_obstacles = 1.2;
  EXPECT_THROW(bad.validate(), std::invalid_argument);
  bad.leaf_near_obstacles = -0.1;
  EXPECT_THROW(bad.validate(), std::invalid_argument);
}

TEST(Lead, EqualInputsGiveEqualAnswersAndAReusedPlannerKeepsItsStorage) {
  const OccupancyGrid map = io::loadMapServerMap(FA_SOURCE_DIR "/examples/maps/aws_small_house.yaml");
  for (LeafValue leaf : {LeafValue::Net, LeafValue::Zero, LeafValue::Rollout}) {
    SearchConfig config = leadConfig();
    config.leaf = leaf;
    config.seed = 3;
    const PlanRequest req = walkRequest({0.0, 0.0, 0.0}, -1.5, 0.0, 0.0, 0.5);
    Planner a(steeringNet()), b(steeringNet());
    const PlanResult ra = a.plan(req, map, config, budget(300));
    PlanResult rb;
    b.plan(req, map, config, budget(300), rb);
    const auto* data = rb.tree.nodes().data();
    b.plan(req, map, config, budget(300), rb);
    EXPECT_EQ(rb.tree.nodes().data(), data) << toString(leaf);
    ASSERT_EQ(ra.status, PlanStatus::Ok);
    EXPECT_EQ(ra.tree.size(), rb.tree.size());
    EXPECT_DOUBLE_EQ(ra.goal.x, rb.goal.x);
    EXPECT_DOUBLE_EQ(ra.goal.y, rb.goal.y);
    EXPECT_DOUBLE_EQ(ra.value, rb.value);
  }
}

TEST(Lead, TheNetLeafNeedsANetTheOthersDoNot) {
  Planner none(nullptr);
  SearchConfig config = leadConfig();
  const PlanRequest req = walkRequest({1.5, 0.0, 0.0});
  EXPECT_EQ(none.plan(req, FreeSpace{}, config, budget(10)).status, PlanStatus::InvalidRequest);
  config.leaf = LeafValue::Zero;
  EXPECT_EQ(none.plan(req, FreeSpace{}, config, budget(10)).status, PlanStatus::Ok);
  config.leaf = LeafValue::Rollout;
  EXPECT_EQ(none.plan(req, FreeSpace{}, config, budget(10)).status, PlanStatus::Ok);
}

}  // namespace
}  // namespace followahead
