// Other people in a plan (PlanRequest::people, PeopleWorld): planned round, and blocking the line of sight.
#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "followahead/mcts.hpp"
#include "planner_fixtures.hpp"

namespace followahead {
namespace {

TEST(PeopleWorld, ADiscIsAnObstacleWhereverTheBaseIsFree) {
  const FreeSpace free;
  const std::vector<PersonDisc> people{{2.0, 0.0, 0.3}, {-3.0, 1.0, 0.25}};
  const PeopleWorld world(free, people);
  EXPECT_FALSE(world.obstacleFree());
  const std::vector<PersonDisc> nobody;
  EXPECT_TRUE(PeopleWorld(free, nobody).obstacleFree());
  EXPECT_NEAR(world.clearance(0.0, 0.0), 1.7, 1e-12);
  EXPECT_NEAR(world.exactClearance(0.0, 0.0, 5.0), 1.7, 1e-12);
  EXPECT_NEAR(world.clearance(-3.0, 2.0), 0.75, 1e-12);
  EXPECT_EQ(world.clearance(2.1, 0.0), 0.0) << "inside a disc";
  EXPECT_LE(world.checkStep(), 0.05) << "free space has no step of its own; a disc must hold a sample";
  // A straight move through the disc is refused, one beside it is not.
  EXPECT_FALSE(world.segmentClear({0.0, 0.0}, {4.0, 0.0}, 0.25));
  EXPECT_TRUE(world.segmentClear({0.0, 0.7}, {4.0, 0.7}, 0.25));

  // On a map the nearer of the wall and the disc counts.
  const OccupancyGrid map = GridBuilder(10, 10, -5, -5).box(-5, -5, 5, -4).build();
  const PeopleWorld on_map(map, people);
  EXPECT_NEAR(on_map.exactClearance(2.0, -3.0, 5.0), 1.0, 0.06) << "the wall at y = -4";
  EXPECT_NEAR(on_map.exactClearance(2.0, 1.0, 5.0), 0.7, 1e-9) << "the disc";
  EXPECT_EQ(on_map.bounds().max_x, map.bounds().max_x);
}

TEST(PeopleWorld, ABodyBetweenBlocksTheSightButOneAtThePersonsShoulderDoesNot) {
  const FreeSpace free;
  const SightConfig sight;  // person_radius 0.3
  const Pose2D robot{0.0, 0.0, 0.0}, person{4.0, 0.0, 0.0};
  const auto sees = [&](const World& base, std::vector<PersonDisc> people) {
    return PeopleWorld(base, people).lineOfSight(robot, person, sight);
  };
  EXPECT_FALSE(sees(free, {{2.0, 0.1, 0.25}}));
  EXPECT_TRUE(sees(free, {{2.0, 0.4, 0.25}})) << "beside the ray";
  EXPECT_TRUE(sees(free, {{3.9, 0.3, 0.25}}))
      << "at the person's shoulder the ray has reached their own body";
  EXPECT_TRUE(sees(free, {{-1.0, 0.0, 0.25}})) << "behind the robot";
  // And a wall still blocks, people or not.
  const OccupancyGrid wall = GridBuilder(10, 10, -5, -5).box(1.9, -5, 2.1, 5).build();
  EXPECT_FALSE(sees(wall, {}));
}

// Plans `req` alone, then with someone standing on the goal it got alone.
struct StanderOnTheGoal {
  PlanResult alone, among;
  PersonDisc stander;
};
StanderOnTheGoal planWithStanderOnTheGoal(PlanRequest req, const SearchConfig& config) {
  Planner planner(steeringNet());
  StanderOnTheGoal out;
  out.alone = planner.plan(req, FreeSpace{}, config, budget(300));
  out.stander = {out.alone.goal.x, out.alone.goal.y, 0.3};
  req.people = {out.stander};
  out.among = planner.plan(req, FreeSpace{}, config, budget(300));
  return out;
}

// The robot 1 m behind a walker heading east: the formation in front of the walker is where Lead goes, unless
// someone stands there.
TEST(PlanPeople, LeadKeepsItsGoalOffSomeoneStandingInTheFormation) {
  const SearchConfig config = leadConfig();
  const auto [alone, r, stander] =
      planWithStanderOnTheGoal(walkRequest({-1.0, 0.0, 0.0}, 0.0, 0.0, 0.0, 0.5), config);
  ASSERT_EQ(alone.status, PlanStatus::Ok) << alone.reason;
  ASSERT_EQ(r.status, PlanStatus::Ok) << r.reason;
  EXPECT_GE(std::hypot(r.goal.x - stander.x, r.goal.y - stander.y), stander.radius + config.robot_radius)
      << "goal " << r.goal.x << ", " << r.goal.y;
  // Every pose the robot is expected to drive through keeps its footprint off them.
  for (const Pose2D& p : r.path)
    EXPECT_GE(std::hypot(p.x - stander.x, p.y - stander.y), stander.radius + config.robot_radius - 1e-6)
        << p.x << ", " << p.y;
  EXPECT_GT(r.goal.x, 0.5) << "still in front of the walker";
}

// The robot 1.4 m behind a walker: the goal in front of them is farther than the robot gets within the
// horizon, but its navigation stack drives on to it, so someone standing there still pushes it away.
TEST(PlanPeople, LeadKeepsAGoalBeyondItsHorizonOffSomeoneStanding) {
  const SearchConfig config = leadConfig();
  const auto [alone, r, stander] =
      planWithStanderOnTheGoal(walkRequest({-1.4, 0.0, 0.0}, 0.0, 0.0, 0.0, 0.6), config);
  ASSERT_EQ(alone.status, PlanStatus::Ok) << alone.reason;
  const double reach = stander.radius + config.robot_radius + config.safety_margin;
  ASSERT_GT(std::hypot(alone.path.back().x - stander.x, alone.path.back().y - stander.y), reach)
      << "the case is a goal the horizon does not reach";
  ASSERT_EQ(r.status, PlanStatus::Ok) << r.reason;
  EXPECT_GE(std::hypot(r.goal.x - stander.x, r.goal.y - stander.y), stander.radius + config.robot_radius)
      << "goal " << r.goal.x << ", " << r.goal.y;
}

// Someone standing between the robot and the person hides them: the steps behind that body are occluded, and
// the best answer moves to where the person is seen again.
TEST(PlanPeople, ABodyBetweenHidesThePersonAndTheAnswerLooksPastIt) {
  Planner planner(steeringNet());
  const SearchConfig config = leadConfig();
  // The person stands 3 m east of the robot; someone stands halfway.
  PlanRequest req = walkRequest({0.0, 0.0, 0.0}, 3.0, 0.0, 0.0, 0.0);
  const PlanResult alone = planner.plan(req, FreeSpace{}, config, budget(300));
  ASSERT_EQ(alone.status, PlanStatus::Ok) << alone.reason;
  EXPECT_EQ(alone.stats.occlusions, 0);
  req.people = {{1.5, 0.0, 0.3}};
  const PlanResult r = planner.plan(req, FreeSpace{}, config, budget(300));
  ASSERT_EQ(r.status, PlanStatus::Ok) << r.reason;
  EXPECT_GT(r.stats.occlusions, 0);
  const FreeSpace free;
  const PeopleWorld world(free, req.people);
  const TimedPose& h = r.human_prediction.back();
  EXPECT_TRUE(world.lineOfSight(r.path.back(), {h.x, h.y, h.theta}, config.sight))
      << "at the horizon the robot sees the person past the body";
  // The paper's search sees the same body.
  SearchConfig paper = SearchConfig{};
  paper.method = SearchMethod::Mcts;
  EXPECT_GT(planner.plan(req, FreeSpace{}, paper, budget(100)).stats.occlusions, 0);
}

// Someone walking gets out of the way by themselves: Lead predicts them along their velocity. A walker
// crossing the formation point now, at 1.5 m/s, has left it long before the robot gets there, so the goal
// stays where it is without them; the same person standing there pushes it away. And one walking into the
// line of sight hides the person on the steps when they are in it, not now.
TEST(PlanPeople, LeadPredictsSomeoneWalkingAlongTheirVelocity) {
  Planner planner(steeringNet());
  const SearchConfig config = leadConfig();
  PlanRequest req = walkRequest({-1.0, 0.0, 0.0}, 0.0, 0.0, 0.0, 0.5);
  const PlanResult alone = planner.plan(req, FreeSpace{}, config, budget(300));
  ASSERT_EQ(alone.status, PlanStatus::Ok) << alone.reason;
  PersonDisc crosser{alone.goal.x, alone.goal.y, 0.3, 0.0, 1.5};
  req.people = {crosser};
  const PlanResult walking = planner.plan(req, FreeSpace{}, config, budget(300));
  ASSERT_EQ(walking.status, PlanStatus::Ok) << walking.reason;
  EXPECT_LT(std::hypot(walking.goal.x - alone.goal.x, walking.goal.y - alone.goal.y), 0.35);
  crosser.vy = 0.0;
  req.people = {crosser};
  const PlanResult standing = planner.plan(req, FreeSpace{}, config, budget(300));
  EXPECT_GE(std::hypot(standing.goal.x - crosser.x, standing.goal.y - crosser.y), 0.55);

  // The person stands 3 m east of the robot; someone 1.5 m south of the line walks north at 1 m/s: in the
  // line from about 1.2 s to 1.8 s.
  PlanRequest still = walkRequest({0.0, 0.0, 0.0}, 3.0, 0.0, 0.0, 0.0);
  still.people = {{1.5, -1.5, 0.3, 0.0, 1.0}};
  const PlanResult r = planner.plan(still, FreeSpace{}, config, budget(300));
  ASSERT_EQ(r.status, PlanStatus::Ok) << r.reason;
  EXPECT_GT(r.stats.occlusions, 0);
  still.people = {{1.5, -1.5, 0.3, 0.0, 0.0}};  // standing there, they hide nothing
  EXPECT_EQ(planner.plan(still, FreeSpace{}, config, budget(300)).stats.occlusions, 0);
}

TEST(PlanPeople, SomeoneTouchingTheRobotStillLeavesItAWayOut) {
  Planner planner(steeringNet());
  const SearchConfig config = leadConfig();
  PlanRequest req = walkRequest({0.0, 0.0, 0.0}, 3.0, 0.0, 0.0, 0.5);
  req.people = {{0.3, 0.0, 0.3}};  // overlapping the robot's footprint
  const PlanResult r = planner.plan(req, FreeSpace{}, config, budget(300));
  EXPECT_EQ(r.status, PlanStatus::Ok) << r.reason;
  // The paper's search has no waiting move: every move from inside the body would collide.
  SearchConfig paper = SearchConfig{};
  paper.method = SearchMethod::Mcts;
  paper.robot_radius = 0.25;
  const PlanResult m = planner.plan(req, FreeSpace{}, paper, budget(100));
  EXPECT_EQ(m.status, PlanStatus::Ok) << m.reason;
}

TEST(PlanPeople, ABadPersonIsAnInvalidRequestAndFarOrDuplicatePeopleAreIgnored) {
  Planner planner(steeringNet());
  const SearchConfig config = leadConfig();
  PlanRequest req = walkRequest({-1.0, 0.0, 0.0}, 0.0, 0.0, 0.0, 0.5);
  const PlanResult alone = planner.plan(req, FreeSpace{}, config, budget(300));
  for (const PersonDisc bad :
       {PersonDisc{std::numeric_limits<double>::quiet_NaN(), 0.0, 0.3}, PersonDisc{1.0, 0.0, 0.0},
        PersonDisc{1.0, 0.0, -0.2}, PersonDisc{1.0, std::numeric_limits<double>::infinity(), 0.3},
        PersonDisc{1.0, 0.0, 0.3, std::numeric_limits<double>::quiet_NaN(), 0.0}}) {
    req.people = {{5.0, 5.0, 0.3}, bad};
    const PlanResult r = planner.plan(req, FreeSpace{}, config, budget(300));
    EXPECT_EQ(r.status, PlanStatus::InvalidRequest);
    EXPECT_NE(r.reason.find("people[1]"), std::string::npos) << r.reason;
  }
  // The followed person reported again at their own place, and someone beyond kPeopleRange: the same answer
  // as without them.
  const TimedPose& now = alone.human_prediction.front();
  req.people = {{now.x + 0.1, now.y, 0.3}, {alone.goal.x + kPeopleRange + 2.0, alone.goal.y, 0.3}};
  const PlanResult r = planner.plan(req, FreeSpace{}, config, budget(300));
  ASSERT_EQ(r.status, PlanStatus::Ok) << r.reason;
  EXPECT_DOUBLE_EQ(r.goal.x, alone.goal.x);
  EXPECT_DOUBLE_EQ(r.goal.y, alone.goal.y);
  EXPECT_EQ(r.stats.occlusions, alone.stats.occlusions);
}

}  // namespace
}  // namespace followahead
