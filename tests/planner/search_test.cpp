#include "followahead/mcts.hpp"

#include <atomic>
#include <cstring>
#include <memory>
#include <random>
#include <stdexcept>

#include <gtest/gtest.h>

#include "followahead/io/map_io.hpp"
#include "followahead/occupancy_grid.hpp"
#include "followahead/reward.hpp"
#include "planner_fixtures.hpp"

namespace followahead {
namespace {

bool sameTree(const SearchTree& a, const SearchTree& b) {
  if (a.size() != b.size()) {
    return false;
  }
  for (std::size_t i = 0; i < a.size(); ++i) {
    const Node &x = a[i], &y = b[i];
    if (x.robot.x != y.robot.x || x.robot.y != y.robot.y || x.robot.theta != y.robot.theta ||
        x.human.x != y.human.x || x.human.y != y.human.y || x.value != y.value ||
        x.own_value != y.own_value || x.parent != y.parent || x.first_child != y.first_child ||
        x.visits != y.visits || x.child_count != y.child_count || x.action != y.action ||
        x.depth != y.depth || x.status != y.status || x.expanded != y.expanded) {
      return false;
    }
  }
  return true;
}

// Invariants every tree must keep: children contiguous and stepped from their parent; collision children
// unvalued and unexpanded; occluded children -1 and unexpanded; visits and values are the backpropagated
// sums.
void checkTree(const PlanResult& r, const SearchConfig& config, const World& world) {
  const SearchTree& t = r.tree;
  ASSERT_FALSE(t.empty());
  const double radius = config.robot_radius + config.safety_margin;
  std::vector<double> child_value(t.size(), 0.0);
  std::vector<std::uint32_t> child_visits(t.size(), 0);
  for (std::size_t i = t.size(); i-- > 1;) {
    const Node& n = t[i];
    ASSERT_GE(n.parent, 0);
    const Node& p = t[static_cast<std::size_t>(n.parent)];
    ASSERT_TRUE(p.expanded);
    ASSERT_GE(static_cast<std::int32_t>(i), p.first_child);
    ASSERT_LT(static_cast<std::int32_t>(i), p.first_child + p.child_count);
    EXPECT_EQ(n.depth, p.depth + 1);
    EXPECT_EQ(static_cast<std::int32_t>(i) - p.first_child, n.action);
    const Pose2D step =
        applyStep(p.robot, config.action_turns[static_cast<std::size_t>(n.action)], config.step_length);
    EXPECT_EQ(step.x, n.robot.x);
    EXPECT_EQ(step.y, n.robot.y);
    const bool clear =
        world.moveClear({p.robot.x, p.robot.y}, {n.robot.x, n.robot.y}, radius, config.robot_radius);
    switch (n.status) {
      case NodeStatus::Collision:
        EXPECT_FALSE(clear);
        EXPECT_EQ(n.visits, 0u);
        EXPECT_FALSE(n.expanded);
        EXPECT_EQ(n.child_count, 0);
        continue;
      case NodeStatus::Occluded:
        EXPECT_TRUE(clear);
        EXPECT_FALSE(world.lineOfSight(n.robot, n.human, config.sight));
        EXPECT_EQ(n.own_value, -1.0);
        // Only the greedy policy walks on from an occluded node (when every move loses sight).
        if (config.method != SearchMethod::Drl) {
          EXPECT_EQ(n.visits, 1u);
          EXPECT_EQ(n.value, -1.0);
          EXPECT_FALSE(n.expanded);
        }
        break;
      case NodeStatus::Ok:
        EXPECT_TRUE(clear);
        EXPECT_TRUE(world.lineOfSight(n.robot, n.human, config.sight));
        EXPECT_LE(n.depth, config.max_depth);
        if (n.depth == config.max_depth) {
          EXPECT_FALSE(n.expanded);
        }
        break;
    }
    EXPECT_EQ(n.visits, 1u + child_visits[i]);
    EXPECT_NEAR(n.value, n.own_value + child_value[i], 1e-9);
    child_visits[static_cast<std::size_t>(n.parent)] += n.visits;
    child_value[static_cast<std::size_t>(n.parent)] += n.value;
  }
  EXPECT_EQ(t[0].visits, 1u + child_visits[0]);
  EXPECT_NEAR(t[0].value, child_value[0], 1e-9);
  EXPECT_EQ(r.stats.nodes, static_cast<int>(t.size()));
  int collisions = 0, occlusions = 0, expanded = 0;
  for (const Node& n : t.nodes()) {
    collisions += n.status == NodeStatus::Collision;
    occlusions += n.status == NodeStatus::Occluded;
    expanded += n.expanded;
  }
  EXPECT_EQ(r.stats.collisions, collisions);
  EXPECT_EQ(r.stats.occlusions, occlusions);
  EXPECT_EQ(r.stats.expansions, expanded);
  if (r.status == PlanStatus::Ok) {
    const Node& g = t[static_cast<std::size_t>(r.goal_node)];
    EXPECT_NE(g.status, NodeStatus::Collision);
    EXPECT_TRUE(world.poseClear(g.robot.x, g.robot.y, config.robot_radius));
    EXPECT_EQ(r.goal.x, g.robot.x);
    EXPECT_EQ(r.goal.y, g.robot.y);
    EXPECT_DOUBLE_EQ(r.value, g.value / g.visits);
    ASSERT_EQ(r.path.size(), static_cast<std::size_t>(g.depth) + 1);
    EXPECT_EQ(r.path.front().x, t[0].robot.x);
    EXPECT_EQ(r.path.back().x, g.robot.x);
    for (std::size_t k = 1; k < r.path.size(); ++k) {
      EXPECT_TRUE(world.moveClear({r.path[k - 1].x, r.path[k - 1].y}, {r.path[k].x, r.path[k].y}, radius,
                                  config.robot_radius));
    }
  }
}

TEST(Planner, EqualInputsGiveEqualTrees) {
  const FreeSpace world;
  const PlanRequest req = walkRequest({1.2, 0.3, 0.2});
  for (SearchMethod method : {SearchMethod::MctsDrl, SearchMethod::Mcts, SearchMethod::Drl}) {
    SearchConfig config;
    config.method = method;
    config.seed = 7;
    Planner a(steeringNet()), b(steeringNet());
    const PlanResult ra = a.plan(req, world, config, budget(150));
    PlanResult rb;
    b.plan(req, world, config, budget(150), rb);
    b.plan(req, world, config, budget(150), rb);  // a reused planner and result answer the same
    ASSERT_EQ(ra.status, PlanStatus::Ok) << toString(method);
    EXPECT_TRUE(sameTree(ra.tree, rb.tree)) << toString(method);
    EXPECT_EQ(ra.goal_node, rb.goal_node);
    EXPECT_EQ(ra.value, rb.value);
    checkTree(ra, config, world);
  }
  // The rollouts follow the seed.
  SearchConfig config;
  config.method = SearchMethod::Mcts;
  Planner p(nullptr);
  config.seed = 1;
  const PlanResult r1 = p.plan(req, world, config, budget(50));
  config.seed = 2;
  const PlanResult r2 = p.plan(req, world, config, budget(50));
  EXPECT_FALSE(sameTree(r1.tree, r2.tree));
}

TEST(Planner, FullTreeHoldsEveryNodeOnce) {
  const FreeSpace world;
  SearchConfig config;
  Planner planner(steeringNet());
  const PlanResult r = planner.plan(walkRequest({1.5, 0.0, 0.0}), world, config, budget(1000));
  ASSERT_EQ(r.status, PlanStatus::Ok);
  EXPECT_EQ(r.stats.nodes, 1093);  // 1 + 3 + ... + 3^6
  EXPECT_EQ(r.stats.expansions, 364);
  EXPECT_EQ(r.tree.capacity(), 1093u);  // reserved from the budget, capped at the complete tree
  EXPECT_EQ(r.tree[r.goal_node].depth, 6);
  checkTree(r, config, world);
  // Each child's own value is Q(o_parent, a) of its parent's observation.
  QNet::Workspace ws;
  for (std::size_t i = 0; i < r.tree.size(); i += 97) {
    const Node& n = r.tree[i];
    if (!n.expanded) {
      continue;
    }
    float q[3];
    planner.qnet()->evaluateOne(n.robot, n.human, q, ws);
    for (int a = 0; a < 3; ++a) {
      EXPECT_EQ(r.tree[n.first_child + a].own_value, static_cast<double>(q[a]));
    }
  }
  // The goal is the deepest node with the highest mean value.
  for (const Node& n : r.tree.nodes()) {
    if (n.depth == 6) {
      EXPECT_LE(n.value / n.visits, r.value);
    }
  }
}

double distanceAhead(const Pose2D& robot, const TimedPose& person) {
  return std::hypot(robot.x - person.x, robot.y - person.y);
}

TEST(Planner, FreeSpaceGoalIsOneToTwoMetresAheadOfThePerson) {
  const FreeSpace world;
  SearchConfig config;
  config.method = SearchMethod::Mcts;
  Planner planner(nullptr);
  struct Case {
    Pose2D robot;
    double heading;
    int expansions;
  };
  // Start poses from which 1-2 m ahead is reachable at the robot's speed (equal to the person's here).
  const Case cases[] = {{{1.5, 0.0, 0.0}, 0.0, 364},  {{1.5, 0.0, 0.0}, 0.0, 100},
                        {{2.5, 0.0, 0.0}, 0.0, 364},  {{1.8, 0.6, -0.3}, 0.0, 200},
                        {{1.5, 0.0, 0.7}, 0.0, 364},  {{0.0, 1.5, kPi / 2}, kPi / 2, 364},
                        {{-1.5, 0.2, kPi}, kPi, 200}, {{1.2, 0.8, 0.3}, 0.3, 100}};
  for (const Case& c : cases) {
    for (std::uint64_t seed : {1u, 2u, 3u}) {
      config.seed = seed;
      const PlanResult r =
          planner.plan(walkRequest(c.robot, 0.0, 0.0, c.heading), world, config, budget(c.expansions));
      ASSERT_EQ(r.status, PlanStatus::Ok);
      const TimedPose& person = r.human_prediction.back();
      EXPECT_NEAR(person.x, 1.8 * std::cos(c.heading), 1e-9);
      const double d = distanceAhead(r.goal, person);
      const double alpha = aheadAngleDeg(r.goal, {person.x, person.y, person.theta});
      EXPECT_GE(d, 1.0) << c.robot.x << "," << c.robot.y << " seed " << seed;
      EXPECT_LE(d, 2.0) << c.robot.x << "," << c.robot.y << " seed " << seed;
      EXPECT_LT(alpha, 30.0) << c.robot.x << "," << c.robot.y << " seed " << seed;
      EXPECT_EQ(r.tree[r.goal_node].depth, 6);
      checkTree(r, config, world);
    }
  }
}

TEST(Planner, DrlFollowsTheGreedyPolicy) {
  const FreeSpace world;
  SearchConfig config;
  config.method = SearchMethod::Drl;
  Planner planner(steeringNet());
  // The point 1.5 m ahead of the person is to the robot's left: the first move turns left.
  const PlanResult r = planner.plan(walkRequest({0.0, -1.0, 0.0}), world, config, {});
  ASSERT_EQ(r.status, PlanStatus::Ok);
  EXPECT_EQ(r.stats.expansions, 6);
  EXPECT_EQ(r.stats.nodes, 19);
  ASSERT_EQ(r.path.size(), 7u);
  EXPECT_GT(r.path[1].theta, 0.0);
  EXPECT_EQ(r.tree[r.goal_node].depth, 6);
  checkTree(r, config, world);
  // Each step took the child with the highest Q.
  QNet::Workspace ws;
  std::vector<std::int32_t> path;
  r.tree.pathTo(r.goal_node, path);
  for (std::size_t k = 0; k + 1 < path.size(); ++k) {
    const Node& n = r.tree[static_cast<std::size_t>(path[k])];
    float q[3];
    planner.qnet()->evaluateOne(n.robot, n.human, q, ws);
    const int best = static_cast<int>(std::max_element(q, q + 3) - q);
    EXPECT_EQ(r.tree[static_cast<std::size_t>(path[k + 1])].action, best);
  }
}

TEST(Planner, GoalAvoidsAnObstacleAheadOfThePerson) {
  SearchConfig config;
  config.method = SearchMethod::Mcts;
  config.seed = 4;
  Planner planner(nullptr);
  const PlanRequest req = walkRequest({1.5, 0.0, 0.0});
  const OccupancyGrid open = GridBuilder(10, 6, -3, -3).build();
  const PlanResult free_plan = planner.plan(req, open, config, budget(364));
  ASSERT_EQ(free_plan.status, PlanStatus::Ok);
  // A block right where the free-space goal is.
  const Pose2D g = free_plan.goal;
  const OccupancyGrid blocked =
      GridBuilder(10, 6, -3, -3).box(g.x - 0.3, g.y - 0.5, g.x + 0.3, g.y + 0.5).build();
  const PlanResult r = planner.plan(req, blocked, config, budget(364));
  ASSERT_EQ(r.status, PlanStatus::Ok);
  EXPECT_GT(r.stats.collisions, 0);
  EXPECT_TRUE(blocked.poseClear(r.goal.x, r.goal.y, config.robot_radius));
  EXPECT_GT(std::hypot(r.goal.x - g.x, r.goal.y - g.y), 0.5);
  checkTree(r, config, blocked);
  // Collision children stay in the tree with their status.
  bool kept = false;
  for (const Node& n : r.tree.nodes()) {
    kept = kept || n.status == NodeStatus::Collision;
  }
  EXPECT_TRUE(kept);
}

TEST(Planner, NoGoalWhenBoxedInOrInCollision) {
  SearchConfig config;
  Planner planner(steeringNet());
  // A 0.85 m pocket: the robot (radius 0.3) fits at its centre, but every 0.3 m move hits the walls.
  const OccupancyGrid pocket = GridBuilder(4, 4, -2, -2)
                                   .box(-2, -2, 2, -0.425)
                                   .box(-2, 0.425, 2, 2)
                                   .box(-2, -2, -0.425, 2)
                                   .box(0.425, -2, 2, 2)
                                   .build();
  ASSERT_TRUE(pocket.poseClear(0.0, 0.0, 0.3));
  for (SearchMethod method : {SearchMethod::MctsDrl, SearchMethod::Mcts, SearchMethod::Drl}) {
    config.method = method;
    const PlanResult r = planner.plan(walkRequest({0.0, 0.0, 0.3}, 0.0, 0.0, 0.0, 0.0), pocket, config, {});
    EXPECT_EQ(r.status, PlanStatus::NoGoal) << toString(method);
    EXPECT_EQ(r.reason, "every move from the robot pose collides");
    EXPECT_EQ(r.stats.nodes, 4);
    EXPECT_EQ(r.stats.collisions, 3);
    EXPECT_EQ(r.stats.expansions, 1);
    EXPECT_TRUE(r.path.empty());
    checkTree(r, config, pocket);
  }
  const PlanResult wall = planner.plan(walkRequest({1.0, 1.0, 0.0}), pocket, SearchConfig{}, {});
  EXPECT_EQ(wall.status, PlanStatus::NoGoal);
  EXPECT_EQ(wall.reason, "robot pose is in collision");
  EXPECT_EQ(wall.stats.nodes, 1);
}

TEST(Planner, ARobotAtTheEdgeOfItsMarginIsPlannedOutOfIt) {
  // fa-sim's drl stood for 29 s here (Table I S walk): 0.401 m from a box, facing past its corner, with a
  // 0.4 m margin radius. The grid's clearance dips below 0.4 m even on the move straight away from the box.
  const OccupancyGrid map = GridBuilder(6, 6, -3, -3).box(0.45, 0.3, 0.95, 1.5).build();
  const Pose2D robot{0.0939, 0.0871, -0.605};
  SearchConfig config;
  config.robot_radius = 0.3;
  config.safety_margin = 0.1;
  const double radius = config.robot_radius + config.safety_margin;
  ASSERT_TRUE(map.poseClear(robot.x, robot.y, radius));
  for (double turn : config.action_turns) {
    const Pose2D next = applyStep(robot, turn, config.step_length);
    EXPECT_FALSE(map.segmentClear({robot.x, robot.y}, {next.x, next.y}, radius)) << turn;  // the old rule
  }
  Planner planner(steeringNet());
  for (SearchMethod method : {SearchMethod::MctsDrl, SearchMethod::Mcts, SearchMethod::Drl}) {
    config.method = method;
    const PlanResult r = planner.plan(walkRequest(robot, -1.5, 0.0, 0.0, 0.3), map, config, budget(100));
    ASSERT_EQ(r.status, PlanStatus::Ok) << toString(method) << ": " << r.reason;
    ASSERT_GE(r.path.size(), 2u);
    // The first move leads away from the box (checkTree: every move keeps out of contact).
    EXPECT_GT(map.clearance(r.path[1].x, r.path[1].y), map.clearance(robot.x, robot.y)) << toString(method);
    checkTree(r, config, map);
  }
  // Inside the margin but out of contact (below the box, facing along it) the robot is still planned for, and
  // moved out; in contact it is not.
  config.method = SearchMethod::MctsDrl;
  Pose2D inside{0.7, 0.3, -0.3};
  while (map.clearance(inside.x, inside.y) < config.robot_radius + 0.03) {
    inside.y -= 0.005;
  }
  ASSERT_FALSE(map.poseClear(inside.x, inside.y, radius));
  const PlanResult out = planner.plan(walkRequest(inside, -1.5, 0.0, 0.0, 0.3), map, config, budget(100));
  ASSERT_EQ(out.status, PlanStatus::Ok) << out.reason;
  EXPECT_GT(map.clearance(out.path[1].x, out.path[1].y), map.clearance(inside.x, inside.y));
  checkTree(out, config, map);
  // "In contact" is decided on the exact distance: the grid's lower bound is up to 1.5 sqrt(2) cells short.
  Pose2D contact = inside;
  while (map.exactClearance(contact.x, contact.y, 1.0) >= config.robot_radius) {
    contact.y += 0.005;
  }
  const PlanResult touching = planner.plan(walkRequest(contact, -1.5, 0.0, 0.0, 0.3), map, config, {});
  EXPECT_EQ(touching.status, PlanStatus::NoGoal);
  EXPECT_EQ(touching.reason, "robot pose is in collision");
}

TEST(Planner, OccludedChildrenGetMinusOneAndAreNotExpanded) {
  SearchConfig config;
  Planner planner(steeringNet());
  // The person stands inside a closed ring of wall (0.6 m out, beyond its own 0.3 m radius); the robot is
  // outside, so every child loses sight.
  const OccupancyGrid ring =
      GridBuilder(8, 8, -4, -4).box(-0.7, -0.7, 0.7, 0.7).box(-0.6, -0.6, 0.6, 0.6, CellState::Free).build();
  PlanRequest req;
  req.robot = {2.0, 0.0, 0.0};
  req.prediction = {{0.0, 0.0, 0.0, 0.0}};
  const PlanResult r = planner.plan(req, ring, config, {});
  ASSERT_EQ(r.status, PlanStatus::Ok);
  EXPECT_EQ(r.reason, "person occluded on every branch");
  EXPECT_EQ(r.stats.expansions, 1);
  EXPECT_EQ(r.stats.occlusions, 3);
  EXPECT_EQ(r.tree[r.goal_node].status, NodeStatus::Occluded);
  EXPECT_EQ(r.value, -1.0);
  EXPECT_EQ(r.tree[0].value, -3.0);
  EXPECT_EQ(r.tree[0].visits, 4u);
  checkTree(r, config, ring);

  // A wall that hides the person only from the left-turning moves: those are occluded, the rest searched.
  const OccupancyGrid half = GridBuilder(10, 8, -3, -4).box(1.0, 0.45, 1.1, 3.0).build();
  req.robot = {1.5, 0.0, 0.0};
  req.prediction = {{0.0, 0.0, 0.0, 0.0}, {0.5, 0.3, 0.0, 0.0}};
  config.robot_radius = 0.2;
  const PlanResult h = planner.plan(req, half, config, budget(200));
  ASSERT_EQ(h.status, PlanStatus::Ok);
  EXPECT_EQ(h.reason, "");
  EXPECT_GT(h.stats.occlusions, 0);
  EXPECT_EQ(h.tree[h.goal_node].status, NodeStatus::Ok);
  checkTree(h, config, half);
}

TEST(Planner, BudgetDeadlineAndCancelAreHonoured) {
  const FreeSpace world;
  SearchConfig config;
  Planner planner(steeringNet());
  const PlanRequest req = walkRequest({1.5, 0.0, 0.0});
  PlanResult r = planner.plan(req, world, config, budget(10));
  EXPECT_EQ(r.stats.expansions, 10);
  EXPECT_EQ(r.stats.nodes, 31);
  EXPECT_FALSE(r.stats.stopped_by_deadline);
  checkTree(r, config, world);

  r = planner.plan(req, world, config, budget(300, std::chrono::steady_clock::now()));
  EXPECT_EQ(r.status, PlanStatus::Ok);  // anytime: the root's children are an answer
  EXPECT_EQ(r.stats.expansions, 1);
  EXPECT_TRUE(r.stats.stopped_by_deadline);

  std::atomic<bool> cancel{true};
  r = planner.plan(req, world, config, budget(300, std::nullopt, &cancel));
  EXPECT_EQ(r.stats.expansions, 1);
  EXPECT_TRUE(r.stats.cancelled);
  EXPECT_EQ(r.status, PlanStatus::Ok);

  config.max_depth = 14;
  r = planner.plan(req, world, config,
                   budget(100000, std::chrono::steady_clock::now() + std::chrono::milliseconds(3)));
  EXPECT_TRUE(r.stats.stopped_by_deadline);
  EXPECT_LT(r.stats.expansions, 100000);
  EXPECT_EQ(r.status, PlanStatus::Ok);
}

TEST(Planner, NodePoolIsReservedOnceAndNeverOutgrown) {
  const FreeSpace world;
  SearchConfig config;
  Planner planner(steeringNet());
  PlanResult r;
  planner.plan(walkRequest({1.5, 0.0, 0.0}), world, config, budget(50), r);
  EXPECT_EQ(r.tree.capacity(), 151u);  // 1 + 3 * 50
  EXPECT_EQ(r.tree.size(), 151u);
  const Node* data = r.tree.nodes().data();
  const std::size_t path_capacity = r.path.capacity();
  for (int i = 0; i < 5; ++i) {
    planner.plan(walkRequest({1.5, 0.1 * i, 0.0}), world, config, budget(50), r);
    EXPECT_EQ(r.tree.nodes().data(), data);
    EXPECT_EQ(r.tree.capacity(), 151u);
    EXPECT_EQ(r.path.capacity(), path_capacity);
  }
  config.method = SearchMethod::Drl;
  PlanResult d;
  planner.plan(walkRequest({1.5, 0.0, 0.0}), world, config, {}, d);
  EXPECT_EQ(d.tree.capacity(), 19u);  // 1 + 3 * max_depth
}

TEST(Planner, InvalidRequestsAreAnswered) {
  const FreeSpace world;
  SearchConfig config;
  Planner no_net(nullptr);
  PlanResult r = no_net.plan(walkRequest({1.5, 0, 0}), world, config, {});
  EXPECT_EQ(r.status, PlanStatus::InvalidRequest);
  EXPECT_NE(r.reason.find("needs a Q-network"), std::string::npos);
  EXPECT_TRUE(r.tree.empty());

  Planner planner(steeringNet());
  PlanRequest req = walkRequest({1.5, 0, 0});
  req.history.resize(1);
  r = planner.plan(req, world, config, {});
  EXPECT_EQ(r.status, PlanStatus::InvalidRequest);
  EXPECT_NE(r.reason.find("history"), std::string::npos);
  EXPECT_TRUE(r.tree.empty());

  req = walkRequest({std::nan(""), 0, 0});
  EXPECT_EQ(planner.plan(req, world, config, {}).status, PlanStatus::InvalidRequest);
  // A sample at 1e308 s made the line fit overflow to NaN positions (found by fuzzing).
  req = walkRequest({1.5, 0, 0});
  req.history.back().t = 1e308;
  r = planner.plan(req, world, config, {});
  EXPECT_EQ(r.status, PlanStatus::InvalidRequest);
  EXPECT_NE(r.reason.find("1e12"), std::string::npos) << r.reason;

  req = walkRequest({1.5, 0, 0});
  SearchConfig five = config;
  five.action_turns = {-0.8, -0.4, 0.0, 0.4, 0.8};
  r = planner.plan(req, world, five, {});
  EXPECT_EQ(r.status, PlanStatus::InvalidRequest);
  EXPECT_NE(r.reason.find("3 actions"), std::string::npos);
  five.method = SearchMethod::Mcts;  // rollouts need no net: five actions are fine
  EXPECT_EQ(planner.plan(req, world, five, {}).status, PlanStatus::Ok);

  EXPECT_EQ(planner.plan(req, world, config, budget(0)).status, PlanStatus::InvalidRequest);
  req.prediction = {{0, 0, 0, 0}, {0.5, std::numeric_limits<double>::infinity(), 0, 0}};
  EXPECT_EQ(planner.plan(req, world, config, {}).status, PlanStatus::InvalidRequest);

  SearchConfig bad;
  bad.max_depth = 0;
  EXPECT_THROW(planner.plan(walkRequest({1.5, 0, 0}), world, bad, {}), std::invalid_argument);
  bad = {};
  bad.step_length = -0.3;
  EXPECT_THROW(planner.plan(walkRequest({1.5, 0, 0}), world, bad, {}), std::invalid_argument);
}

TEST(Planner, GivenPredictionIsUsedAsIs) {
  const FreeSpace world;
  SearchConfig config;
  Planner planner(steeringNet());
  PlanRequest req;
  req.robot = {1.0, 0.0, 0.0};
  req.prediction = {{0.0, 0.0, 0.0, 0.0}, {0.5, 0.2, 0.1, 0.1}, {1.0, 0.4, 0.3, 4.0}};
  const PlanResult r = planner.plan(req, world, config, budget(364));
  ASSERT_EQ(r.human_prediction.size(), 7u);
  EXPECT_NEAR(r.human_prediction[2].theta, wrapAngle(4.0), 1e-12);
  for (std::size_t k = 3; k < 7; ++k) {
    EXPECT_EQ(r.human_prediction[k].x, 0.4);  // the last pose repeats
  }
  for (const Node& n : r.tree.nodes()) {
    const TimedPose& p = r.human_prediction[n.depth];
    EXPECT_EQ(n.human.x, p.x);
    EXPECT_EQ(n.human.y, p.y);
  }
}

TEST(Planner, PredictsThePersonForwardToNow) {
  const FreeSpace world;
  SearchConfig config;
  config.predictor = PredictorKind::Linear;
  Planner planner(steeringNet());
  PlanRequest req = walkRequest({1.0, 0.0, 0.0}, 0.0, 0.0, 0.0, 0.5);  // newest sample at t = 2 s, x = 0
  const double newest = req.history.back().t;
  PlanResult at_newest = planner.plan(req, world, config, budget(20));
  req.now = newest + 1.0;  // the tracker lost the person a second ago
  PlanResult later = planner.plan(req, world, config, budget(20));
  ASSERT_EQ(later.status, PlanStatus::Ok);
  EXPECT_NEAR(later.human_prediction[0].t, newest + 1.0, 1e-9);
  EXPECT_NEAR(later.human_prediction[0].x, at_newest.human_prediction[2].x, 1e-9);
  req.now = newest - 0.05;  // a robot pose a little older than the person: the newest sample's time
  EXPECT_NEAR(planner.plan(req, world, config, budget(20)).human_prediction[0].t, newest, 1e-12);
  req.now = newest + kMaxHistoryAge + 1.0;
  const PlanResult stale = planner.plan(req, world, config, budget(20));
  EXPECT_EQ(stale.status, PlanStatus::InvalidRequest);
  EXPECT_NE(stale.reason.find("older than now"), std::string::npos);
  req.now = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(planner.plan(req, world, config, budget(20)).status, PlanStatus::InvalidRequest);
}

TEST(Planner, NeverAGoalInCollisionOnARealMap) {
  const OccupancyGrid map = io::loadMapServerMap(FA_SOURCE_DIR "/examples/maps/aws_small_house.yaml");
  std::vector<Eigen::Vector2d> free_cells;
  for (int cy = 0; cy < map.info().height; ++cy) {
    for (int cx = 0; cx < map.info().width; ++cx) {
      const Eigen::Vector2d c = map.cellCenter(cx, cy);
      if (map.cell(cx, cy) == CellState::Free && map.poseClear(c.x(), c.y(), 0.05)) {
        free_cells.push_back(c);
      }
    }
  }
  ASSERT_GT(free_cells.size(), 10000u);
  std::mt19937_64 rng(2024);
  std::uniform_int_distribution<std::size_t> pick(0, free_cells.size() - 1);
  std::uniform_real_distribution<double> angle(-kPi, kPi), speed(0.0, 1.2);
  Planner planner(steeringNet());
  PlanResult r;
  int ok = 0, no_goal = 0, occluded = 0;
  for (int i = 0; i < 3000; ++i) {
    SearchConfig config;
    config.method = static_cast<SearchMethod>(i % 3);
    config.seed = static_cast<std::uint64_t>(i);
    config.predictor = i % 2 ? PredictorKind::Ctrv : PredictorKind::Linear;
    config.safety_margin = (i % 4) * 0.05;
    const Eigen::Vector2d robot = free_cells[pick(rng)];
    const Eigen::Vector2d person = free_cells[pick(rng)];
    const PlanRequest req =
        walkRequest({robot.x(), robot.y(), angle(rng)}, person.x(), person.y(), angle(rng), speed(rng));
    planner.plan(req, map, config, budget(40), r);
    ASSERT_NE(r.status, PlanStatus::InvalidRequest) << r.reason;
    if (r.status == PlanStatus::Ok) {
      ++ok;
      occluded += r.tree[r.goal_node].status == NodeStatus::Occluded;
    } else {
      ++no_goal;
    }
    checkTree(r, config, map);
    if (testing::Test::HasFailure()) {
      FAIL() << "case " << i;
    }
  }
  // The cases must exercise both outcomes and occlusion, or the test proves little.
  EXPECT_GT(ok, 1000);
  EXPECT_GT(no_goal, 10);
  EXPECT_GT(occluded, 10);
}

}  // namespace
}  // namespace followahead
