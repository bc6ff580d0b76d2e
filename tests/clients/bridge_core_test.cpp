// The bridge's state machine and safety rules, driven by an injected clock (the `now` arguments). The service
// is replaced by answers built here from the request (canned data, not a model of the planner): the
// end-to-end tests run the real fa-server.
#include <gtest/gtest.h>

// GCC 12 at -O3 warns that a copied std::optional<std::string> (BridgeConfig::track_id) "may be used
// uninitialized" (a false positive of its inliner, GCC bug 105562).
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif

#include <cmath>
#include <numbers>

#include "followahead/bridge/bridge_core.hpp"

namespace {

using namespace followahead;
using bridge::BridgeConfig;
using bridge::BridgeCore;
using bridge::InputStatus;
using bridge::Mode;

// An answer whose goal is `ahead` metres in front of the newest person sample, along +x, and whose prediction
// walks on at 0.5 m/s along +x from the newest sample (absolute times, 0.5 s apart).
client::PlanAnswer answerFor(const client::PlanRequest& r, double ahead = 1.5) {
  client::PlanAnswer a;
  a.ok = true;
  const double px = r.prediction.empty() ? r.history.back().x : r.prediction.front().x;
  const double py = r.prediction.empty() ? r.history.back().y : r.prediction.front().y;
  const double pt = r.prediction.empty() ? r.history.back().t : r.prediction.front().t;
  a.goal = client::Pose{px + ahead, py, 0.0};
  for (int k = 0; k <= 6; ++k) a.human_prediction.push_back({pt + 0.5 * k, px + 0.25 * k, py, 0.0});
  a.path = {r.robot, *a.goal};
  return a;
}

client::Error error(client::ErrorKind kind) {
  client::Error e;
  e.kind = kind;
  return e;
}

struct Harness {
  BridgeCore core;
  int calls = 0;
  std::optional<client::PlanRequest> last_request;
  explicit Harness(BridgeConfig c = {}) : core(std::move(c)) {}

  void odom(double t, double x = 0, double y = 0, double th = 0) {
    ASSERT_EQ(core.addOdom({t, {x, y, th}, ""}, t).status, InputStatus::Accepted);
  }
  void person(double t, double x, double y = 0, std::string id = "") {
    auto r = core.addPerson({t, x, y, 0.0, std::move(id), ""}, t);
    ASSERT_NE(r.status, InputStatus::Refused) << r.why;
  }
  bridge::TickOutput tick(double now, double ahead = 1.5) {
    return core.tick(now, [&](const client::PlanRequest& r) -> client::Result<client::PlanAnswer> {
      ++calls;
      last_request = r;
      return answerFor(r, ahead);
    });
  }
  bridge::TickOutput tickWith(double now, client::Result<client::PlanAnswer> answer) {
    return core.tick(now, [&](const client::PlanRequest& r) {
      ++calls;
      last_request = r;
      return answer;
    });
  }
  // Robot at the origin, the person walking +x at 0.5 m/s behind it, sampled at 10 Hz over [t0, t1].
  void walk(double t0, double t1, double x0 = -1.0) {
    const int n = static_cast<int>(std::lround((t1 - t0) / 0.1));
    for (int i = 0; i <= n; ++i) {
      const double t = i == n ? t1 : t0 + 0.1 * i;
      odom(t);
      person(t, x0 + 0.5 * t);
    }
  }
};

// The hold rules without the seeking that follows them (BridgeConfig::seek_time).
BridgeConfig holdAtOnce() {
  BridgeConfig c;
  c.seek_time = 0.0;
  return c;
}

TEST(BridgeCore, WaitsUntilThePersonIsCloseEnough) {
  Harness h;
  h.odom(0.0);
  h.person(0.0, -3.0);
  h.odom(0.1);
  h.person(0.1, -2.9);
  auto out = h.tick(0.1);
  EXPECT_EQ(h.calls, 0);
  EXPECT_FALSE(out.goal);
  ASSERT_TRUE(out.state);
  EXPECT_EQ(out.state->text(), "waiting: person too far (1 in view)");

  h.odom(0.2);
  h.person(0.2, -2.1);  // 2.1 m < 2.2 m
  out = h.tick(0.2);
  EXPECT_EQ(h.calls, 1);
  ASSERT_TRUE(out.goal);
  EXPECT_EQ(out.goal->seq, 1u);
  EXPECT_DOUBLE_EQ(out.goal->stamp, 0.2);
  EXPECT_EQ(out.goal->frame, "map");
  EXPECT_EQ(h.core.state().text(), "following");
  ASSERT_TRUE(h.last_request);
  EXPECT_EQ(h.last_request->history.size(), 3u);
  EXPECT_TRUE(h.last_request->prediction.empty());
}

TEST(BridgeCore, WaitsWithoutOdometryOrPerson) {
  Harness h;
  EXPECT_EQ(h.tick(0.0).state->text(), "waiting: no odometry");
  h.odom(0.1);
  EXPECT_EQ(h.tick(0.1).state->text(), "waiting: no person in view");
  EXPECT_EQ(h.calls, 0);
}

TEST(BridgeCore, StaleOdometryHoldsOnceThenResumesWithAFreshGoal) {
  Harness h;
  h.walk(0.0, 1.0);
  ASSERT_TRUE(h.tick(1.0).goal);
  // Person keeps coming, odometry stops at 1.0.
  for (double t = 1.1; t <= 1.6 + 1e-9; t += 0.1) h.person(t, -1.0 + 0.5 * t);
  auto out = h.tick(1.6);
  EXPECT_EQ(h.calls, 1) << "no plan on stale odometry";
  ASSERT_TRUE(out.hold);
  EXPECT_EQ(*out.hold, "odometry stale");
  EXPECT_EQ(h.core.state().text(), "holding: odometry stale");
  EXPECT_FALSE(out.goal);
  h.person(2.1, 0.05);
  out = h.tick(2.1);
  EXPECT_FALSE(out.hold) << "the same hold is not repeated every tick";
  EXPECT_FALSE(out.state);

  h.odom(2.2);
  h.person(2.2, 0.1);
  out = h.tick(2.2);
  ASSERT_TRUE(out.goal) << "after a hold the next fresh goal is sent even if close to the last one";
  EXPECT_EQ(out.goal->seq, 2u);
  EXPECT_DOUBLE_EQ(out.goal->stamp, 2.2);
  EXPECT_EQ(h.core.state().mode, Mode::Following);
}

TEST(BridgeCore, RefusesStaleOutOfOrderForeignAndNonFiniteInputs) {
  Harness h;
  EXPECT_EQ(h.core.addOdom({9.4, {0, 0, 0}, ""}, 10.0).status, InputStatus::Refused);  // 0.6 s > 0.5 s
  EXPECT_EQ(h.core.addOdom({9.6, {0, 0, 0}, ""}, 10.0).status, InputStatus::Accepted);
  EXPECT_EQ(h.core.addOdom({9.5, {0, 0, 0}, ""}, 10.0).status, InputStatus::Refused);  // older than previous
  EXPECT_EQ(h.core.addOdom({9.7, {0, 0, 0}, "odom"}, 10.0).status, InputStatus::Refused);
  EXPECT_EQ(h.core.addOdom({9.7, {NAN, 0, 0}, ""}, 10.0).status, InputStatus::Refused);
  EXPECT_EQ(h.core.addPerson({8.9, 1, 0, {}, "", ""}, 10.0).status, InputStatus::Refused);  // 1.1 s > 1 s
  EXPECT_EQ(h.core.addPerson({9.2, 1, 0, {}, "", ""}, 10.0).status, InputStatus::Accepted);
  EXPECT_EQ(h.core.addPerson({9.2, 1, 0, {}, "", ""}, 10.0).status, InputStatus::Refused);  // same stamp
  EXPECT_EQ(h.core.addPerson({9.3, 1, 0, {}, "", "camera"}, 10.0).status, InputStatus::Refused);
  EXPECT_EQ(h.core.addPerson({9.3, 1, 0, INFINITY, "", ""}, 10.0).status, InputStatus::Refused);
  auto r = h.core.addOdom({9.0, {0, 0, 0}, ""}, 10.0);
  EXPECT_NE(r.why.find("old"), std::string::npos) << r.why;
}

TEST(BridgeCore, PersonFrameIsMappedWithTheStaticTransform) {
  BridgeConfig c;
  c.person_frame = "tracker";
  c.person_tf = {1.0, 2.0, std::numbers::pi / 2};
  Harness h(c);
  h.odom(0.0, 1.0, 2.5);
  ASSERT_EQ(h.core.addPerson({0.0, 0.5, 0.0, 0.0, "", "tracker"}, 0.0).status, InputStatus::Accepted);
  ASSERT_EQ(h.core.addPerson({0.1, 1.0, 0.0, 0.0, "", "tracker"}, 0.1).status, InputStatus::Accepted);
  h.odom(0.1, 1.0, 2.5);
  h.tick(0.1);
  ASSERT_TRUE(h.last_request);
  const auto& s = h.last_request->history.back();
  EXPECT_NEAR(s.x, 1.0, 1e-12);
  EXPECT_NEAR(s.y, 3.0, 1e-12);
  ASSERT_TRUE(s.theta);
  EXPECT_NEAR(*s.theta, std::numbers::pi / 2, 1e-12);
  EXPECT_EQ(h.core.addPerson({0.2, 1.0, 0.0, 0.0, "", "other"}, 0.2).status, InputStatus::Refused);
}

TEST(BridgeCore, KeepsThreeSecondsOfHistory) {
  Harness h;
  h.walk(0.0, 5.0, -3.0);
  h.tick(5.0);
  ASSERT_TRUE(h.last_request);
  const auto& hist = h.last_request->history;
  EXPECT_GE(hist.front().t, 5.0 - 3.0 - 1e-9);
  EXPECT_LE(hist.front().t, 5.0 - 3.0 + 0.1 + 1e-9);
  EXPECT_DOUBLE_EQ(hist.back().t, 5.0);
}

TEST(BridgeCore, PosesLessThanAMillisecondApartKeepOnlyTheNewest) {
  // A tracker that sends two poses in one burst (seen with UDP in docker/test-container.sh): fa-server
  // answers 422 for history samples closer than 1 ms, so the bridge must never ask with them.
  Harness h;
  h.walk(0.0, 1.0);
  h.person(1.0004, -0.4);
  h.person(1.0008, -0.39);
  h.person(1.1, -0.45);
  h.odom(1.1);
  h.tick(1.1);
  ASSERT_TRUE(h.last_request);
  const auto& hist = h.last_request->history;
  for (std::size_t i = 1; i < hist.size(); ++i) EXPECT_GE(hist[i].t - hist[i - 1].t, 1e-3) << i;
  ASSERT_GE(hist.size(), 3u);
  EXPECT_DOUBLE_EQ(hist[hist.size() - 2].t, 1.0008);
  EXPECT_DOUBLE_EQ(hist[hist.size() - 2].x, -0.39);
  EXPECT_DOUBLE_EQ(hist.back().t, 1.1);
}

TEST(BridgeCore, ShortOcclusionPlansOnTheShiftedPredictionThenHolds) {
  Harness h(holdAtOnce());
  h.walk(0.0, 1.0);
  ASSERT_TRUE(h.tick(1.0).goal);  // prediction: x = -0.5 + 0.25 k at t = 1.0 + 0.5 k
  // Person unseen from here on; odometry keeps coming.
  for (double t = 1.1; t <= 2.0 + 1e-9; t += 0.1) h.odom(t);
  h.tick(1.45);  // 0.45 s: not yet occluded, plans on the history
  EXPECT_TRUE(h.last_request->prediction.empty());
  // ... and tells the service when the robot pose is, so it predicts the person forward to it.
  EXPECT_EQ(h.last_request->now, std::optional<double>(1.45));
  EXPECT_LT(h.last_request->history.back().t, 1.45);
  auto out = h.tick(2.0);  // 1.0 s unseen: the prediction shifted to now
  EXPECT_EQ(h.calls, 3);
  EXPECT_EQ(h.core.state().mode, Mode::Following);
  const auto& p = h.last_request->prediction;
  EXPECT_FALSE(h.last_request->now);  // the prediction is already at now
  ASSERT_EQ(p.size(), 7u);
  for (int k = 0; k < 7; ++k) {
    EXPECT_NEAR(p[k].t, 2.0 + 0.5 * k, 1e-9);
    EXPECT_NEAR(p[k].x, -0.5 + 0.5 * (1.0 + 0.5 * k), 1e-9) << "k=" << k;  // interpolated, then extrapolated
  }
  for (double t = 2.1; t <= 2.6 + 1e-9; t += 0.1) h.odom(t);
  h.tick(2.45);  // 1.45 s: still within the tolerance
  EXPECT_EQ(h.calls, 4);
  h.odom(2.7);
  out = h.tick(2.7);  // 1.7 s > 1.5 s
  EXPECT_EQ(h.calls, 4);
  ASSERT_TRUE(out.hold);
  EXPECT_EQ(*out.hold, "person lost");
}

TEST(BridgeCore, ALostPersonIsSoughtWhereTheServicePredictsThemThenHeld) {
  Harness h;  // occlusion_tolerance 1.5 s, seek_time 8 s
  h.walk(0.0, 1.0);
  ASSERT_TRUE(h.tick(1.0).goal);
  // Person unseen from here on; odometry keeps coming.
  for (double t = 1.1; t <= 2.7 + 1e-9; t += 0.1) h.odom(t);
  const int calls = h.calls;
  auto out = h.tick(2.7);  // 1.7 s unseen: past the tolerance, seeking
  EXPECT_EQ(h.calls, calls + 1);
  EXPECT_FALSE(out.hold);
  EXPECT_EQ(h.core.state().mode, Mode::Following);
  ASSERT_TRUE(h.last_request);
  EXPECT_TRUE(h.last_request->prediction.empty()) << "planned from the history, not the old prediction";
  ASSERT_TRUE(h.last_request->now);
  EXPECT_DOUBLE_EQ(*h.last_request->now, 2.7);
  EXPECT_DOUBLE_EQ(h.last_request->history.back().t, 1.0);
  for (double t = 2.8; t <= 10.6 + 1e-9; t += 0.1) h.odom(t);
  h.tick(10.4);  // 9.4 s unseen: still within 1.5 + 8 s
  EXPECT_EQ(h.calls, calls + 2);
  out = h.tick(10.6);  // 9.6 s
  EXPECT_EQ(h.calls, calls + 2);
  ASSERT_TRUE(out.hold);
  EXPECT_EQ(*out.hold, "person lost");
}

// Re-acquisition (BridgeConfig::reacquire_near): the service would have the robot wait where it lost the
// person; the bridge sends it to where they were last seen instead, keeps it going there whatever the service
// answers, and hands back to the service once there or once the person is seen again.
TEST(BridgeCore, AnUnseenPersonIsLookedForWhereTheyWereLastSeenInsteadOfWaiting) {
  BridgeConfig c;
  c.reacquire_near = 0.3;
  Harness h(c);
  h.walk(0.0, 1.0);  // last seen at x = -0.5 at t = 1
  ASSERT_TRUE(h.tick(1.0).goal);
  // The service's goal `dx` from the robot at (rx, ry).
  auto answerAt = [&](double now, double rx, double ry, double dx) {
    h.odom(now, rx, ry);
    return h.core.tick(now, [&](const client::PlanRequest& r) -> client::Result<client::PlanAnswer> {
      ++h.calls;
      auto a = answerFor(r);
      a.goal = client::Pose{rx + dx, ry, 0.0};
      return a;
    });
  };
  for (double t = 1.1; t < 1.5 - 1e-9; t += 0.1) h.odom(t);
  // Unseen 0.5 s is not yet occluded: the service's goal beside the robot goes out as it is.
  auto out = answerAt(1.5, 0.0, 0.0, 0.2);
  ASSERT_TRUE(out.goal);
  EXPECT_DOUBLE_EQ(out.goal->pose.x, 0.2);
  // Unseen 1 s, the service would wait: where they were last seen, facing it.
  out = answerAt(2.0, 0.0, 0.0, 0.1);
  ASSERT_TRUE(out.goal);
  EXPECT_NEAR(out.goal->pose.x, -0.5, 1e-9);
  EXPECT_NEAR(out.goal->pose.y, 0.0, 1e-9);
  EXPECT_NEAR(std::abs(out.goal->pose.theta), std::numbers::pi, 1e-9);
  EXPECT_NE(out.detail.find("where they were last seen"), std::string::npos) << out.detail;
  // On the way (still riding the last prediction), a service goal elsewhere does not take the robot off it.
  out = answerAt(2.5, -0.2, 0.3, 2.0);
  ASSERT_TRUE(out.goal);
  EXPECT_NEAR(out.goal->pose.x, -0.5, 1e-9);
  EXPECT_NEAR(out.goal->pose.theta, std::atan2(-0.3, -0.3), 1e-9);
  // There and still unseen: the service's goals again, even one beside the robot.
  out = answerAt(3.0, -0.45, 0.05, 0.1);
  ASSERT_TRUE(out.goal);
  EXPECT_NEAR(out.goal->pose.x, -0.35, 1e-9);
  EXPECT_EQ(out.detail.find("last seen"), std::string::npos) << out.detail;
  // Seen again and lost again: looked for where they were seen last this time.
  for (int i = 31; i <= 34; ++i) {
    h.odom(0.1 * i, -0.45, 0.05);
    h.person(0.1 * i, 1.0);
  }
  ASSERT_TRUE(answerAt(3.45, -0.45, 0.05, 2.0).goal);
  for (double t = 3.6; t < 4.5 - 1e-9; t += 0.1) h.odom(t, -0.45, 0.05);
  out = answerAt(4.5, -0.45, 0.05, 0.0);
  ASSERT_TRUE(out.goal);
  EXPECT_NEAR(out.goal->pose.x, 1.0, 1e-9);
}

TEST(BridgeCore, WithoutReacquisitionTheServicesWaitingGoalGoesOut) {
  Harness h;  // reacquire_near 0: off
  h.walk(0.0, 1.0);
  ASSERT_TRUE(h.tick(1.0).goal);
  for (double t = 1.1; t <= 2.0 + 1e-9; t += 0.1) h.odom(t);
  auto out = h.core.tick(2.0, [&](const client::PlanRequest& r) -> client::Result<client::PlanAnswer> {
    auto a = answerFor(r);
    a.goal = client::Pose{0.16, 0.0, 0.0};
    return a;
  });
  ASSERT_TRUE(out.goal);
  EXPECT_DOUBLE_EQ(out.goal->pose.x, 0.16);
}

TEST(BridgeCore, RefusedPersonPosesAreHeldNotSought) {
  Harness h;
  h.walk(0.0, 1.0);
  ASSERT_TRUE(h.tick(1.0).goal);
  const int calls = h.calls;
  for (int i = 11; i <= 27; ++i) {
    const double t = 0.1 * i;
    h.odom(t);
    EXPECT_EQ(h.core.addPerson({t, std::nan(""), 0.0, 0.0, "", ""}, t).status, InputStatus::Refused);
  }
  auto out = h.tick(2.7);
  EXPECT_EQ(h.calls, calls);
  ASSERT_TRUE(out.hold);
  EXPECT_EQ(h.core.state().mode, Mode::Holding);
}

TEST(BridgeCore, WithoutAPredictionAPersonUnseenForOneSecondHolds) {
  Harness h(holdAtOnce());
  h.walk(0.0, 1.0);
  // The answer carries no prediction: nothing to ride on.
  auto no_prediction = [&](double now) {
    return h.core.tick(now, [&](const client::PlanRequest& r) -> client::Result<client::PlanAnswer> {
      ++h.calls;
      auto a = answerFor(r);
      a.human_prediction.clear();
      return a;
    });
  };
  ASSERT_TRUE(no_prediction(1.0).goal);
  for (double t = 1.1; t <= 2.1 + 1e-9; t += 0.1) h.odom(t);
  EXPECT_FALSE(no_prediction(1.9).hold);  // 0.9 s
  auto out = no_prediction(2.1);          // 1.1 s
  ASSERT_TRUE(out.hold);
  EXPECT_EQ(*out.hold, "person lost");
}

TEST(BridgeCore, ServiceFailuresHoldAndRecoverByThemselves) {
  Harness h;
  h.walk(0.0, 1.0);
  ASSERT_TRUE(h.tick(1.0).goal);
  h.walk(1.1, 1.5);
  auto out = h.tickWith(1.5, error(client::ErrorKind::Connection));
  ASSERT_TRUE(out.hold);
  EXPECT_EQ(*out.hold, "service unreachable");
  EXPECT_FALSE(out.goal);
  h.walk(1.6, 2.0);
  out = h.tickWith(2.0, error(client::ErrorKind::Timeout));
  ASSERT_TRUE(out.hold);
  EXPECT_EQ(*out.hold, "service too slow");
  h.walk(2.1, 2.5);
  out = h.tickWith(2.5, error(client::ErrorKind::Overloaded));
  EXPECT_EQ(h.core.state().text(), "holding: service overloaded");
  h.walk(2.6, 3.0);
  out = h.tick(3.0);
  ASSERT_TRUE(out.goal);
  EXPECT_EQ(out.goal->seq, 2u);
  EXPECT_DOUBLE_EQ(out.goal->stamp, 3.0);
  EXPECT_EQ(h.core.state().text(), "following");
}

TEST(BridgeCore, ALateAnswerIsDroppedAsTooSlow) {
  Harness h;
  h.walk(0.0, 1.0);
  auto b = h.core.beginTick(1.0);
  ASSERT_TRUE(b.request);
  auto out = h.core.finishTick(answerFor(*b.request), 1.0 + 0.41);  // deadline 0.4 s
  EXPECT_FALSE(out.goal);
  ASSERT_TRUE(out.hold);
  EXPECT_EQ(*out.hold, "service too slow");
}

TEST(BridgeCore, NoGoalHolds) {
  Harness h;
  h.walk(0.0, 1.0);
  client::PlanAnswer a;
  a.ok = false;
  a.reason = "every move collides";
  auto out = h.tickWith(1.0, a);
  ASSERT_TRUE(out.hold);
  EXPECT_EQ(*out.hold, "no goal");
  EXPECT_EQ(out.detail, "every move collides");
}

TEST(BridgeCore, ResendsOnlyGoalsThatMovedOrTurnedEnough) {
  BridgeConfig c;
  c.goal_min_move = 0.15;
  c.goal_min_turn = 0.2;
  Harness h(c);
  h.walk(0.0, 1.0);
  auto fixed = [&](double now, client::Pose g) {
    return h.core.tick(now, [&](const client::PlanRequest& r) -> client::Result<client::PlanAnswer> {
      auto a = answerFor(r);
      a.goal = g;
      return a;
    });
  };
  ASSERT_TRUE(fixed(1.0, {1.0, 0.0, 0.0}).goal);
  h.walk(1.1, 1.5);
  EXPECT_FALSE(fixed(1.5, {1.1, 0.0, 0.1}).goal);  // 0.1 m, 0.1 rad
  h.walk(1.6, 2.0);
  EXPECT_FALSE(fixed(2.0, {1.14, 0.0, 0.19}).goal);  // still measured from the last SENT goal
  h.walk(2.1, 2.5);
  auto out = fixed(2.5, {1.2, 0.0, 0.0});  // 0.2 m
  ASSERT_TRUE(out.goal);
  EXPECT_EQ(out.goal->seq, 2u);
  h.walk(2.6, 3.0);
  out = fixed(3.0, {1.2, 0.0, -0.3});  // turned 0.3 rad
  ASSERT_TRUE(out.goal);
  EXPECT_EQ(out.goal->seq, 3u);
  h.walk(3.1, 3.5);
  out = fixed(3.5, {1.2, 0.0, -0.3 + 2 * std::numbers::pi});  // the same heading, wrapped
  EXPECT_FALSE(out.goal);
}

TEST(BridgeCore, NeverHandsOutAnAnswerTwiceOrWithoutATick) {
  Harness h;
  h.walk(0.0, 1.0);
  client::PlanRequest stray;
  stray.history = {{0.9, 0, 0, {}}, {1.0, 0.1, 0, {}}};
  EXPECT_FALSE(h.core.finishTick(answerFor(stray), 1.0).goal) << "no tick pending";
  auto b = h.core.beginTick(1.0);
  ASSERT_TRUE(b.request);
  const auto a = answerFor(*b.request);
  EXPECT_TRUE(h.core.finishTick(a, 1.0).goal);
  EXPECT_FALSE(h.core.finishTick(a, 1.0).goal) << "the same answer again";
}

TEST(BridgeCore, LocksOnTheNearestPersonAndKeepsThem) {
  Harness h;
  for (int i = 0; i <= 5; ++i) {
    const double t = 0.1 * i;
    h.odom(t);
    h.person(t, -1.5, 0.0, "far");
    h.person(t, -1.0, 0.5, "near");
  }
  h.tick(0.5);
  ASSERT_EQ(h.core.lockedTrack(), std::optional<std::string>("near"));
  EXPECT_DOUBLE_EQ(h.last_request->history.back().y, 0.5);
  // "far" walks right up to the robot; the bridge keeps following "near".
  for (int i = 6; i <= 10; ++i) {
    const double t = 0.1 * i;
    h.odom(t);
    EXPECT_EQ(h.core.addPerson({t, -0.3, 0.0, 0.0, "far", ""}, t).status, InputStatus::Ignored);
    h.person(t, -1.0 + 0.05 * (i - 5), 0.5, "near");
  }
  h.tick(1.0);
  EXPECT_EQ(h.core.lockedTrack(), std::optional<std::string>("near"));
  EXPECT_DOUBLE_EQ(h.last_request->history.back().y, 0.5);
}

TEST(BridgeCore, FollowsOnlyTheConfiguredTrack) {
  BridgeConfig c;
  c.track_id.emplace("7");
  Harness h(c);
  for (int i = 0; i <= 5; ++i) {
    const double t = 0.1 * i;
    h.odom(t);
    EXPECT_EQ(h.core.addPerson({t, -0.5, 0.0, 0.0, "3", ""}, t).status, InputStatus::Ignored);
  }
  EXPECT_EQ(h.tick(0.5).state->text(), "waiting: no person in view (track 7, 1 other in view)");
  for (int i = 6; i <= 8; ++i) {
    const double t = 0.1 * i;
    h.odom(t);
    h.person(t, -1.2, 0.0, "7");
  }
  EXPECT_TRUE(h.tick(0.8).goal);
  EXPECT_EQ(h.core.lockedTrack(), std::optional<std::string>("7"));
}

TEST(BridgeCore, ReleasesTheLockAfterThePersonIsLostLong) {
  Harness h(holdAtOnce());
  h.walk(0.0, 1.0);
  ASSERT_TRUE(h.tick(1.0).goal);
  double t = 1.1;
  for (; t <= 9.0; t += 0.1) {
    h.odom(t);
    h.tick(t);
  }
  EXPECT_EQ(h.core.state().text(), "waiting: no person in view");
  EXPECT_FALSE(h.core.lockedTrack());
  // Someone else appears close: a new lock.
  for (int i = 0; i < 3; ++i, t += 0.1) {
    h.odom(t);
    h.person(t, -1.0, 1.0, "b");
  }
  h.tick(t - 0.1);
  EXPECT_EQ(h.core.lockedTrack(), std::optional<std::string>("b"));
}

// Two people without ids (a PoseArray): A walks +x along y = 0 from behind the robot, B walks -y across A's
// path and meets A at (0.25, 0) at t = 2.5. The array's order changes every message.
struct TwoWalkers {
  static client::Pose a(double t) { return {-1.0 + 0.5 * t, 0.0, 0.0}; }
  static client::Pose b(double t) { return {0.25, 1.25 - 0.5 * t, -std::numbers::pi / 2}; }
  static bridge::PeopleInput at(double t) {
    bridge::PeopleInput in;
    in.stamp = t;
    const auto pa = a(t), pb = b(t);
    bridge::PersonDetection da{pa.x, pa.y, pa.theta}, db{pb.x, pb.y, pb.theta};
    const bool swap = static_cast<int>(std::lround(t * 10)) % 2 == 1;
    in.people =
        swap ? std::vector<bridge::PersonDetection>{db, da} : std::vector<bridge::PersonDetection>{da, db};
    return in;
  }
};

TEST(BridgeCore, APoseArrayFollowsTheLockedPersonThroughACrossing) {
  Harness h;
  std::string a_id;
  for (int i = 0; i <= 50; ++i) {
    const double t = 0.1 * i;
    h.odom(t);
    const auto in = TwoWalkers::at(t);
    const auto r = h.core.addPeople(in, t);
    ASSERT_NE(r.result.status, InputStatus::Refused) << r.result.why;
    ASSERT_EQ(r.track_ids.size(), 2u);
    const std::size_t ia = in.people[0].y == 0.0 && in.people[0].x == TwoWalkers::a(t).x ? 0 : 1;
    if (i == 0) a_id = r.track_ids[ia];
    if (h.core.lockedTrack()) {
      ASSERT_TRUE(r.followed) << "t=" << t;
      EXPECT_EQ(*r.followed, ia) << "t=" << t << ": the followed track took B's detection";
      EXPECT_LT(r.followed_offset, 0.2) << "t=" << t;
    }
    if (i % 5 == 0) h.tick(t);
  }
  ASSERT_EQ(h.core.lockedTrack(), std::optional<std::string>(a_id)) << "A was nearer at the start";
  for (const auto& s : h.last_request->history)
    EXPECT_DOUBLE_EQ(s.y, 0.0) << "a sample of B in A's history, t=" << s.t;
  EXPECT_EQ(h.core.state().target, a_id);
  EXPECT_EQ(h.core.state().others, 1);
  EXPECT_EQ(h.core.state().text(), "following (track " + a_id + ", 1 other in view)");
  ASSERT_EQ(h.core.others().size(), 1u);
  EXPECT_NEAR(h.core.others()[0].last.y, TwoWalkers::b(5.0).y, 1e-12) << "B is kept per tick for the request";
}

// With people_max_age (0.5 s by default), the others in view go with each plan as its `people`, where they
// were last seen, with their velocity over the last 0.5 s; someone not seen for longer than it does not, and
// 0 sends none.
TEST(BridgeCore, OtherPeopleInViewGoWithEachPlan) {
  auto run = [](double max_age) {
    BridgeConfig c;
    c.people_max_age = max_age;
    Harness h(c);
    for (int i = 0; i <= 20; ++i) {
      const double t = 0.1 * i;
      h.odom(t);
      h.core.addPeople(TwoWalkers::at(t), t);
      if (i <= 5) h.person(t, 3.0, -2.0, "c");  // a third person, last seen at t = 0.5
    }
    h.tick(2.0);
    EXPECT_TRUE(h.last_request.has_value());
    return h.last_request ? h.last_request->people : std::vector<api::Person>{};
  };
  const std::vector<api::Person> people = run(0.5);
  ASSERT_EQ(people.size(), 1u) << "B only: A is followed, C unseen for 1.5 s";
  EXPECT_DOUBLE_EQ(people[0].x, TwoWalkers::b(2.0).x);
  EXPECT_DOUBLE_EQ(people[0].y, TwoWalkers::b(2.0).y);
  EXPECT_FALSE(people[0].radius) << "the service's default body";
  // B walks -y at 0.5 m/s: the displacement over the last 0.5 s says so.
  ASSERT_TRUE(people[0].vx && people[0].vy);
  EXPECT_NEAR(*people[0].vx, 0.0, 1e-9);
  EXPECT_NEAR(*people[0].vy, -0.5, 1e-9);
  const std::vector<api::Person> within = run(2.0);
  ASSERT_EQ(within.size(), 2u) << "C too, within 2 s";
  for (const api::Person& p : within)
    if (p.x == 3.0) {
      ASSERT_TRUE(p.vx && p.vy);
      EXPECT_EQ(*p.vx, 0.0) << "C stood for 0.5 s";
    }
  EXPECT_TRUE(run(0.0).empty());
  EXPECT_EQ(BridgeConfig{}.people_max_age, 0.5) << "on by default (it met its rule in the crowd family)";
}

TEST(BridgeCore, APoseArrayWithoutTheFollowedPersonIsOcclusion) {
  Harness h(holdAtOnce());
  for (int i = 0; i <= 10; ++i) {
    const double t = 0.1 * i;
    h.odom(t);
    h.core.addPeople(TwoWalkers::at(t), t);
  }
  ASSERT_TRUE(h.tick(1.0).goal);
  const std::string followed = *h.core.lockedTrack();
  // Only someone far away from then on: a new track, not the followed one.
  bridge::PeopleResult r;
  for (int i = 11; i <= 30; ++i) {
    const double t = 0.1 * i;
    h.odom(t);
    r = h.core.addPeople({t, {{5.0, 5.0, {}}}, ""}, t);
    EXPECT_EQ(r.result.status, InputStatus::Ignored);
    EXPECT_FALSE(r.followed);
  }
  EXPECT_NE(r.track_ids[0], followed);
  auto out = h.tick(3.0);
  EXPECT_EQ(h.core.state().text(), "holding: person lost (track " + followed + ", 1 other in view)");
  EXPECT_EQ(h.core.lockedTrack(), std::optional<std::string>(followed));
}

TEST(BridgeCore, ATargetCanBePickedByIdOrPointAndReleased) {
  Harness h(holdAtOnce());
  for (int i = 0; i <= 10; ++i) {
    const double t = 0.1 * i;
    h.odom(t);
    h.person(t, -1.0 + 0.05 * i, 0.0, "near");
    h.person(t, -1.5, 1.0, "other");
  }
  ASSERT_TRUE(h.tick(1.0).goal);
  ASSERT_EQ(h.core.lockedTrack(), std::optional<std::string>("near"));
  EXPECT_EQ(h.core.selectTarget("other", 1.0).status, InputStatus::Accepted);
  for (int i = 11; i <= 15; ++i) {
    const double t = 0.1 * i;
    h.odom(t);
    h.person(t, -0.5, 0.0, "near");
    h.person(t, -1.5, 1.0 + 0.01 * i, "other");
  }
  auto out = h.tick(1.5);
  ASSERT_TRUE(out.hold) << "a base following the old target is stopped";
  EXPECT_EQ(*out.hold, "target changed");
  ASSERT_TRUE(out.goal) << "the new target is within the start distance: followed at once";
  EXPECT_EQ(h.core.state().text(), "following (track other, 1 other in view)");
  EXPECT_GT(h.last_request->history.back().y, 1.0);

  // A point picks the nearest person within the gate; a point far from everyone is refused.
  EXPECT_EQ(h.core.selectTargetNear(4.0, 4.0, 1.5).status, InputStatus::Refused);
  EXPECT_EQ(h.core.lockedTrack(), std::optional<std::string>("other"));
  EXPECT_EQ(h.core.selectTargetNear(-0.3, 0.2, 1.5).status, InputStatus::Accepted);
  EXPECT_EQ(h.core.lockedTrack(), std::optional<std::string>("near"));
  // A picked target stays picked when lost (it is never released by lock_release) ...
  double t = 1.6;
  for (; t < 8.0; t += 0.1) {
    h.odom(t);
    h.person(t, -1.5, 1.0, "other");
    h.tick(t);
  }
  EXPECT_EQ(h.core.lockedTrack(), std::optional<std::string>("near"));
  EXPECT_EQ(h.core.state().text(), "holding: person lost (track near, 1 other in view)");
  // ... until released: then the nearest person in view is locked on.
  h.core.releaseTarget();
  for (int i = 0; i < 3; ++i, t += 0.1) {
    h.odom(t);
    h.person(t, -1.5, 1.0, "other");
  }
  h.tick(t - 0.1);
  EXPECT_EQ(h.core.lockedTrack(), std::optional<std::string>("other"));
}

TEST(BridgeCore, RefusedInputsSayWhyInTheState) {
  BridgeConfig c;
  c.robot_pose_name = "transform map -> base_link";
  Harness h(c);
  h.core.refuseRobotPose("no transform map -> base_link",
                         "\"base_link\" passed to lookupTransform does not exist", 0.0);
  EXPECT_EQ(h.tick(0.0).state->text(), "waiting: no transform map -> base_link");
  h.walk(0.1, 1.0);
  ASSERT_TRUE(h.tick(1.0).goal);
  // The transform stops at 1.0: each tick's lookup gives the same, ageing stamp.
  h.person(1.3, -0.35);
  auto r = h.core.addOdom({1.0, {0, 0, 0}, "map"}, 1.6);
  EXPECT_EQ(r.reason, "transform map -> base_link stale");
  auto out = h.tick(1.6);
  ASSERT_TRUE(out.hold);
  EXPECT_EQ(h.core.state().text(), "holding: transform map -> base_link stale");
  EXPECT_NE(out.detail.find("0.60 s old"), std::string::npos) << out.detail;
  h.walk(1.7, 2.2);
  ASSERT_TRUE(h.tick(2.2).goal);

  // Person poses that cannot be transformed: the state names the transform, not just "person lost".
  // (1.8 s: past the 1.5 s of riding on the last prediction.)
  for (double t = 2.3; t <= 4.0 + 1e-9; t += 0.1) {
    h.odom(t);
    h.core.refusePerson("no transform camera -> map", "frame camera does not exist", t);
  }
  h.tick(4.0);
  EXPECT_EQ(h.core.state().text(), "holding: no transform camera -> map");
  // A foreign frame and a non-finite pose from the core's own checks.
  r = h.core.addPerson({4.0, 0, 0, {}, "", "camera"}, 4.0);
  EXPECT_EQ(r.reason, "person pose in frame 'camera', not 'map'");
  h.odom(4.1);
  h.core.addPeople({4.1, {{0.0, NAN, {}}}, ""}, 4.1);
  h.tick(4.1);
  EXPECT_EQ(h.core.state().text(), "holding: person pose not finite");
  // Good poses again: the refusal no longer explains anything.
  h.walk(4.2, 5.0, -3.0);
  ASSERT_TRUE(h.tick(5.0).goal);
  EXPECT_EQ(h.core.state().text(), "following");
}

TEST(BridgeCore, AClockJumpBackForgetsTheTimedInputs) {
  Harness h;
  h.walk(0.0, 10.0, -5.5);
  ASSERT_TRUE(h.tick(10.0).goal);
  h.core.resetTime();
  h.walk(0.0, 1.0);  // the same bag again, from its start
  auto out = h.tick(1.0);
  ASSERT_TRUE(out.hold) << "a following base is stopped";
  EXPECT_EQ(*out.hold, "clock jumped back");
  EXPECT_TRUE(out.goal) << "the person is close: the start rule lets it follow at once";
  EXPECT_LE(h.last_request->history.back().t, 1.0);
  EXPECT_GE(h.last_request->history.front().t, 0.0);
}

// The robot's map: uploaded once per change, planned on only once the service has it.
struct MapHarness : Harness {
  std::vector<std::pair<std::string, client::OccupancyGridMap>> puts;
  std::vector<client::Result<client::MapInfo>> put_answers;  // popped front; empty = success
  std::int64_t version = 0;
  static BridgeConfig config() {
    BridgeConfig c;
    c.map_id = "robot";
    c.upload_map = true;
    return c;
  }
  MapHarness() : Harness(config()) {}
  static bridge::MapInput map(std::int8_t cell = 0) {
    bridge::MapInput m;
    m.grid.resolution = 0.5;
    m.grid.width = 4;
    m.grid.height = 2;
    m.grid.data.assign(8, cell);
    m.frame = "map";
    return m;
  }
  bridge::TickOutput tickMap(double now, std::optional<std::int64_t> answer_version = {}) {
    return core.tick(
        now,
        [&](const client::PlanRequest& r) -> client::Result<client::PlanAnswer> {
          ++calls;
          last_request = r;
          auto a = answerFor(r);
          a.map = client::MapRef{"robot", answer_version.value_or(version)};
          return a;
        },
        {},
        [&](const std::string& id, const client::OccupancyGridMap& g) -> client::Result<client::MapInfo> {
          puts.emplace_back(id, g);
          if (!put_answers.empty()) {
            auto a = put_answers.front();
            put_answers.erase(put_answers.begin());
            if (!a) return a;
          }
          client::MapInfo info;
          info.id = id;
          info.version = ++version;
          return info;
        });
  }
};

client::Error problem(int status) {
  client::Error e = error(client::ErrorKind::Problem);
  e.status = status;
  return e;
}

TEST(BridgeCore, UploadsTheRobotsMapOncePerChangeAndPlansOnIt) {
  MapHarness h;
  h.walk(0.0, 1.0);
  EXPECT_EQ(h.tickMap(1.0).state->text(), "waiting: no map (1 in view)");
  EXPECT_EQ(h.calls, 0);
  ASSERT_EQ(h.core.addMap(MapHarness::map(), 1.0).status, InputStatus::Accepted);
  h.walk(1.1, 1.5);
  auto out = h.tickMap(1.5);
  ASSERT_EQ(h.puts.size(), 1u);
  EXPECT_EQ(h.puts[0].first, "robot");
  ASSERT_TRUE(out.map_event);
  EXPECT_NE(out.map_event->find("version 1"), std::string::npos) << *out.map_event;
  ASSERT_TRUE(out.goal);
  EXPECT_EQ(h.last_request->map_id, std::optional<std::string>("robot"));

  // The same map again (a latched topic re-sent): no upload.
  EXPECT_EQ(h.core.addMap(MapHarness::map(), 1.5).status, InputStatus::Ignored);
  h.walk(1.6, 2.0);
  h.tickMap(2.0);
  EXPECT_EQ(h.puts.size(), 1u);
  // A changed map: uploaded before the next plan, which must come back on the new version.
  EXPECT_EQ(h.core.addMap(MapHarness::map(100), 2.0).status, InputStatus::Accepted);
  h.walk(2.1, 2.5);
  h.tickMap(2.5);
  ASSERT_EQ(h.puts.size(), 2u);
  EXPECT_EQ(h.puts[1].second.data[0], 100);
  EXPECT_EQ(h.core.mapSync()->version(), std::optional<std::int64_t>(2));
  EXPECT_EQ(h.core.state().text(), "following");
}

TEST(BridgeCore, RetriesAMapUploadWithBackoffWhileTheServiceIsDown) {
  MapHarness h;
  h.core.addMap(MapHarness::map(), 0.0);
  for (int i = 0; i < 5; ++i) h.put_answers.push_back(error(client::ErrorKind::Connection));
  std::vector<double> tried_at;
  for (double t = 0.0; t <= 12.0 + 1e-9; t += 0.5) {
    h.odom(t);
    const auto before = h.puts.size();
    h.tickMap(t);
    if (h.puts.size() > before) tried_at.push_back(t);
  }
  // Waits 0.5, 1, 2, 4, 8 s after the failures at 0, 0.5, 1.5, 3.5, 7.5: the 6th try (a success) is at 15.5.
  EXPECT_EQ(tried_at, (std::vector<double>{0.0, 0.5, 1.5, 3.5, 7.5})) << "exponential backoff";
  EXPECT_EQ(h.core.state().text(), "waiting: service unreachable");
  EXPECT_EQ(h.calls, 0) << "never a plan without the robot's map";
  for (double t = 12.5; t <= 16.0 + 1e-9; t += 0.5) {
    h.odom(t);
    h.tickMap(t);
  }
  EXPECT_EQ(h.puts.size(), 6u);
  EXPECT_EQ(h.core.mapSync()->status(), bridge::MapSync::Status::Uploaded);
}

TEST(BridgeCore, AMapTheServiceRefusesIsNeverPlannedOnNorSentAgain) {
  MapHarness h;
  h.walk(0.0, 1.0);
  h.core.addMap(MapHarness::map(), 1.0);
  h.put_answers.push_back(problem(413));
  auto out = h.tickMap(1.0);
  EXPECT_EQ(h.core.state().text(), "waiting: map too large for the service (1 in view)");
  EXPECT_FALSE(out.goal);
  EXPECT_EQ(h.core.addMap(MapHarness::map(), 1.0).status, InputStatus::Ignored) << "the same map: not resent";
  for (double t = 1.5; t <= 5.0; t += 0.5) {
    h.walk(t - 0.4, t);
    EXPECT_FALSE(h.tickMap(t).goal);
  }
  EXPECT_EQ(h.puts.size(), 1u);
  EXPECT_EQ(h.calls, 0);
  // A malformed map is refused here, never sent.
  auto bad = MapHarness::map();
  bad.grid.data.pop_back();
  EXPECT_EQ(h.core.addMap(bad, 5.0).reason, "map malformed");
  auto foreign = MapHarness::map(50);
  foreign.frame = "odom";
  EXPECT_EQ(h.core.addMap(foreign, 5.0).reason, "map in frame 'odom', not 'map'");
  h.walk(5.1, 5.5);
  h.tickMap(5.5);
  EXPECT_EQ(h.core.state().text(), "waiting: map in frame 'odom', not 'map' (1 in view)");
  EXPECT_EQ(h.puts.size(), 1u);
  // A different, good map goes up.
  h.core.addMap(MapHarness::map(100), 5.5);
  h.walk(5.6, 6.0);
  EXPECT_TRUE(h.tickMap(6.0).goal);
  EXPECT_EQ(h.puts.size(), 2u);
}

TEST(BridgeCore, AMapLostOrReplacedOnTheServiceIsUploadedAgain) {
  MapHarness h;
  h.core.addMap(MapHarness::map(), 0.0);
  h.walk(0.0, 1.0);
  ASSERT_TRUE(h.tickMap(1.0).goal);
  // Someone else put another map under our id: the answer (version 5) is not planned on the robot's map.
  h.walk(1.1, 1.5);
  auto out = h.tickMap(1.5, 5);
  EXPECT_FALSE(out.goal);
  EXPECT_EQ(h.core.state().text(), "holding: map replaced on the service");
  h.walk(1.6, 2.0);
  EXPECT_TRUE(h.tickMap(2.0).goal);
  EXPECT_EQ(h.puts.size(), 2u);
  // A new server without the map answers 404: uploaded again at the next tick.
  h.walk(2.1, 2.5);
  out = h.core.tick(
      2.5, [](const client::PlanRequest&) -> client::Result<client::PlanAnswer> { return problem(404); });
  EXPECT_EQ(h.core.state().text(), "holding: map not on the service");
  h.walk(2.6, 3.0);
  EXPECT_TRUE(h.tickMap(3.0).goal);
  EXPECT_EQ(h.puts.size(), 3u);
}

TEST(BridgeCore, ConfigValidation) {
  BridgeConfig c;
  c.period = 0;
  EXPECT_THROW(BridgeCore{c}, std::invalid_argument);
  c = {};
  c.map_frame = "";
  EXPECT_THROW(BridgeCore{c}, std::invalid_argument);
  c = {};
  c.goal_min_move = -1;
  EXPECT_THROW(BridgeCore{c}, std::invalid_argument);
  c = {};
  c.upload_map = true;  // needs a map id
  EXPECT_THROW(BridgeCore{c}, std::invalid_argument);
  c.map_id = "not a valid id";
  EXPECT_THROW(BridgeCore{c}, std::invalid_argument);
  c = {};
  c.people_max_age = -0.1;
  EXPECT_THROW(BridgeCore{c}, std::invalid_argument);
  EXPECT_NO_THROW(BridgeCore{BridgeConfig{}});
}

}  // namespace
