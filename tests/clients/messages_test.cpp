#include <gtest/gtest.h>

#include "followahead/bridge/messages.hpp"

namespace {

using namespace followahead::bridge;

TEST(Messages, ParsesOdomPersonAndSync) {
  auto o = parseInput(R"({"type":"odom","t":1.5,"x":1,"y":2,"theta":0.3,"frame":"map"})");
  ASSERT_TRUE(std::holds_alternative<OdomInput>(o));
  EXPECT_DOUBLE_EQ(std::get<OdomInput>(o).pose.theta, 0.3);
  EXPECT_EQ(std::get<OdomInput>(o).frame, "map");
  auto p = parseInput(R"({"type":"person","t":1.5,"x":1,"y":2,"id":42})");
  ASSERT_TRUE(std::holds_alternative<PersonInput>(p));
  EXPECT_EQ(std::get<PersonInput>(p).id, "42");
  EXPECT_FALSE(std::get<PersonInput>(p).theta);
  auto s = parseInput(R"({"type":"sync","id":"x"})");
  ASSERT_TRUE(std::holds_alternative<SyncInput>(s));
  EXPECT_EQ(syncJson(std::get<SyncInput>(s)), R"({"id":"x","type":"sync"})");
}

TEST(Messages, MalformedLinesSayWhatIsWrong) {
  const std::pair<const char*, const char*> cases[] = {
      {"not json", "not valid JSON"},
      {"[1,2]", "not a JSON object"},
      {R"({"t":1})", "missing \"type\""},
      {R"({"type":"teleport"})", "unknown type 'teleport'"},
      {R"({"type":"odom","t":1,"x":0,"y":0})", "odom: missing \"theta\""},
      {R"({"type":"odom","t":"now","x":0,"y":0,"theta":0})", "odom: \"t\" is not a number"},
      {R"({"type":"odom","t":1,"x":1e999,"y":0,"theta":0})", "not valid JSON"},
      {R"({"type":"person","t":1,"x":0,"y":0,"id":[1]})", "person: \"id\" is not a string or an integer"},
      {R"({"type":"person","t":1,"x":0,"y":0,"frame":3})", "person: \"frame\" is not a string"},
      {"{\"type\":\"person\",\"t\":1,\"x\":0,\"y\":\xff}", "not valid JSON"},
  };
  for (const auto& [line, why] : cases) {
    auto in = parseInput(line);
    ASSERT_TRUE(std::holds_alternative<ParseError>(in)) << line;
    EXPECT_EQ(std::get<ParseError>(in).message, why) << line;
  }
}

TEST(Messages, ParsesPeopleTargetsAndMaps) {
  auto p = parseInput(
      R"({"type":"people","t":2,"frame":"map","poses":[{"x":1,"y":2,"theta":0.5},{"x":3,"y":4}]})");
  ASSERT_TRUE(std::holds_alternative<PeopleInput>(p)) << std::get<ParseError>(p).message;
  const auto& people = std::get<PeopleInput>(p);
  ASSERT_EQ(people.people.size(), 2u);
  EXPECT_DOUBLE_EQ(*people.people[0].theta, 0.5);
  EXPECT_FALSE(people.people[1].theta);
  EXPECT_EQ(people.frame, "map");
  auto empty = parseInput(R"({"type":"people","t":2,"poses":[]})");
  ASSERT_TRUE(std::holds_alternative<PeopleInput>(empty));
  EXPECT_TRUE(std::get<PeopleInput>(empty).people.empty());

  auto by_id = parseInput(R"({"type":"target","id":7})");
  ASSERT_TRUE(std::holds_alternative<TargetInput>(by_id));
  EXPECT_EQ(std::get<TargetInput>(by_id).id, "7");
  auto by_point = parseInput(R"({"type":"target","x":1.5,"y":-2})");
  ASSERT_TRUE(std::holds_alternative<TargetInput>(by_point));
  EXPECT_DOUBLE_EQ(*std::get<TargetInput>(by_point).y, -2.0);
  auto release = parseInput(R"({"type":"target"})");
  ASSERT_TRUE(std::holds_alternative<TargetInput>(release));
  EXPECT_TRUE(std::get<TargetInput>(release).id.empty());
  EXPECT_FALSE(std::get<TargetInput>(release).x);

  auto m = parseInput(
      R"({"type":"map","t":3,"frame":"map","resolution":0.5,"width":2,"height":1,"origin":{"x":-1,"y":2,"theta":0},"data":[-1,100]})");
  ASSERT_TRUE(std::holds_alternative<MapInput>(m)) << std::get<ParseError>(m).message;
  const auto& map = std::get<MapInput>(m);
  EXPECT_EQ(map.grid.width, 2);
  EXPECT_DOUBLE_EQ(map.grid.origin.y, 2.0);
  EXPECT_EQ(map.grid.data, (std::vector<std::int8_t>{-1, 100}));
}

TEST(Messages, MalformedPeopleTargetsAndMapsSayWhatIsWrong) {
  const std::pair<const char*, const char*> cases[] = {
      {R"({"type":"people","t":1})", "people: missing \"poses\" (an array)"},
      {R"({"type":"people","t":1,"poses":[{"x":1}]})", "people: poses/0: missing \"y\""},
      {R"({"type":"people","t":1,"poses":[3]})", "people: poses/0: not an object"},
      {R"({"type":"target","x":1})", "target: a point needs both \"x\" and \"y\""},
      {R"({"type":"target","id":[1]})", "target: \"id\" is not a string or an integer"},
      {R"({"type":"map","resolution":1,"width":1.5,"height":1,"origin":{"x":0,"y":0,"theta":0},"data":[0]})",
       "map: \"width\" and \"height\" must be integers in 1..100000"},
      {R"({"type":"map","resolution":1,"width":1,"height":1,"origin":{"x":0,"y":0,"theta":0},"data":[101]})",
       "map: data: every cell is an integer in -1..100"},
      {R"({"type":"map","resolution":1,"width":1,"height":1,"data":[0]})",
       "map: origin: missing (an object with x, y, theta)"},
  };
  for (const auto& [line, message] : cases) {
    auto in = parseInput(line);
    ASSERT_TRUE(std::holds_alternative<ParseError>(in)) << line;
    EXPECT_EQ(std::get<ParseError>(in).message, message) << line;
  }
}

TEST(Messages, OutputsAreSingleLineJson) {
  Goal g{3, 12.5, {1, 2, 0.5}, "map"};
  auto j = nlohmann::json::parse(goalJson(g));
  EXPECT_EQ(j["type"], "goal");
  EXPECT_EQ(j["seq"], 3);
  EXPECT_EQ(j["frame"], "map");
  auto s = nlohmann::json::parse(stateJson(1.0, State{Mode::Holding, "person lost", "", 0, false}));
  EXPECT_EQ(s["text"], "holding: person lost");
  EXPECT_EQ(s["state"], "holding");
  EXPECT_TRUE(s["target"].is_null());
  EXPECT_EQ(s["others"], 0);
  auto f = nlohmann::json::parse(stateJson(1.0, State{Mode::Following, "", "p2", 2, true}));
  EXPECT_EQ(f["text"], "following (track p2, 2 others in view)");
  EXPECT_EQ(f["target"], "p2");
  EXPECT_EQ(f["others"], 2);
  EXPECT_EQ(nlohmann::json::parse(holdJson(1.0, "no goal"))["reason"], "no goal");
  EXPECT_EQ(goalJson(g).find('\n'), std::string::npos);
}

}  // namespace
