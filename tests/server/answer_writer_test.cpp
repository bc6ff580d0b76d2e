// The hand-rolled answer writer (planResponseJson): its fixed-point numbers, string escapes and buffer
// growth, read back with nlohmann and checked against the schema the service promises.
#include <cmath>
#include <limits>
#include <random>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "followahead/server/plan_api.hpp"
#include "followahead/server/schema_validator.hpp"

namespace {

using namespace followahead;
using namespace followahead::server;
using nlohmann::json;

PlanResult resultWith(std::size_t nodes, std::uint32_t seed) {
  PlanResult r;
  r.status = PlanStatus::Ok;
  r.goal = {1.25, -0.5, 0.785398};
  r.goal_node = 0;
  r.path = {{0, 0, 0}, r.goal};
  r.human_prediction = {{0.0, 1.0, 2.0, 0.0}, {0.5, 1.3, 2.0, 0.0}};
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-50.0, 50.0);
  for (std::size_t i = 0; i < nodes; ++i) {
    Node n;
    n.robot = {u(rng), u(rng), u(rng) / 16};
    n.human = {u(rng), u(rng), u(rng) / 16};
    n.parent = i == 0 ? -1 : static_cast<std::int32_t>(rng() % i);
    n.action = i == 0 ? -1 : static_cast<std::int8_t>(rng() % 3);
    n.depth = static_cast<std::uint8_t>(i == 0 ? 0 : 1 + rng() % 6);
    n.visits = static_cast<std::uint32_t>(rng() % 50);
    n.value = u(rng) * n.visits;
    n.own_value = u(rng);
    r.tree.add(n);
  }
  return r;
}

TEST(AnswerWriter, NumbersRoundTripToTheMicrometre) {
  PlanResult r = resultWith(1, 1);
  const double values[] = {0.0,        -0.0,       1.0,         -1.5,      0.000001,  -0.000001, 0.0000004,
                           -0.0000004, 123.456789, -98765.4321, 1e-7,      0.1 + 0.2, 2.5e12,    -8.9e12,
                           4.2e13,     -7.5e15,    1e300,       0.9999996, -0.9999996};
  for (double v : values) {
    r.value = v;
    const json j = json::parse(planResponseJson(r, TreeOutput::None, {}, 0.0));
    ASSERT_TRUE(j["value"].is_number()) << v;
    const double back = j["value"].get<double>();
    if (std::fabs(v) < 9e12) {
      EXPECT_NEAR(back, v, 5.000001e-7) << v;
    } else {
      EXPECT_DOUBLE_EQ(back, v) << "outside fixed-point range: written exactly";
    }
  }
  r.value = 0.9999996;
  EXPECT_NE(planResponseJson(r, TreeOutput::None, {}, 0.0).find("\"value\":1.0,"), std::string::npos);
  r.value = -2.5;
  EXPECT_NE(planResponseJson(r, TreeOutput::None, {}, 0.0).find("\"value\":-2.5,"), std::string::npos);
  r.value = -0.0000004;  // rounds to zero: no "-0.0"
  EXPECT_NE(planResponseJson(r, TreeOutput::None, {}, 0.0).find("\"value\":0.0,"), std::string::npos);
  r.value = 3.000012;
  EXPECT_NE(planResponseJson(r, TreeOutput::None, {}, 0.0).find("\"value\":3.000012,"), std::string::npos);
  r.value = std::numeric_limits<double>::quiet_NaN();
  EXPECT_TRUE(json::parse(planResponseJson(r, TreeOutput::None, {}, 0.0))["value"].is_null());
  r.value = -std::numeric_limits<double>::infinity();
  EXPECT_TRUE(json::parse(planResponseJson(r, TreeOutput::None, {}, 0.0))["value"].is_null());
}

TEST(AnswerWriter, StringsAreEscaped) {
  PlanResult r = resultWith(1, 2);
  r.status = PlanStatus::NoGoal;
  r.reason = "quote \" backslash \\ newline \n bell \x07 end";
  PlanMapInfo map{"a\"b", 3, "hit"};
  const json j = json::parse(planResponseJson(r, TreeOutput::None, map, 1.5));
  EXPECT_EQ(j["reason"], r.reason);
  EXPECT_EQ(j["map"]["id"], "a\"b");
  EXPECT_EQ(j["map"]["version"], 3);
  EXPECT_TRUE(j["goal"].is_null());
  // Far past the initial reservation (512 bytes without a tree): the buffer grows.
  r.reason = std::string(5000, '\x01') + std::string(3000, '"');
  EXPECT_EQ(json::parse(planResponseJson(r, TreeOutput::None, map, 1.5))["reason"], r.reason);
}

TEST(AnswerWriter, BigTreesGrowTheBufferAndMatchTheStructs) {
  const SchemaValidator validator;
  for (std::size_t nodes : {1u, 7u, 1093u, 20000u}) {
    const PlanResult r = resultWith(nodes, static_cast<std::uint32_t>(nodes));
    const std::string text = planResponseJson(r, TreeOutput::Full, {"house", 2, "miss"}, 0.25);
    const json j = json::parse(text);
    for (const auto& e : validator.validate("plan-response.schema.json", j))
      ADD_FAILURE() << nodes << " nodes: " << e.pointer << ": " << e.detail;
    ASSERT_EQ(j["tree"]["nodes"].size(), nodes);
    for (std::size_t i = 0; i < nodes; i += 97) {
      const Node& n = r.tree[i];
      const json& o = j["tree"]["nodes"][i];
      EXPECT_EQ(o["id"], i);
      EXPECT_NEAR(o["robot"]["x"].get<double>(), n.robot.x, 5.000001e-7);
      EXPECT_NEAR(o["human"]["theta"].get<double>(), n.human.theta, 5.000001e-7);
      EXPECT_NEAR(o["value"].get<double>(), n.visits > 0 ? n.value / n.visits : n.own_value, 5.000001e-7);
      EXPECT_EQ(o["visits"], n.visits);
      if (n.parent < 0) {
        EXPECT_TRUE(o["parent"].is_null());
      } else {
        EXPECT_EQ(o["parent"], n.parent);
      }
    }
  }
}

}  // namespace
