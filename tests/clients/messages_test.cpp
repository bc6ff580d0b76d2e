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

TEST(Messages, OutputsAreSingleLineJson) {
  Goal g{3, 12.5, {1, 2, 0.5}, "map"};
  auto j = nlohmann::json::parse(goalJson(g));
  EXPECT_EQ(j["type"], "goal");
  EXPECT_EQ(j["seq"], 3);
  EXPECT_EQ(j["frame"], "map");
  auto s = nlohmann::json::parse(stateJson(1.0, State{Mode::Holding, "person lost"}));
  EXPECT_EQ(s["text"], "holding: person lost");
  EXPECT_EQ(s["state"], "holding");
  EXPECT_EQ(nlohmann::json::parse(holdJson(1.0, "no goal"))["reason"], "no goal");
  EXPECT_EQ(goalJson(g).find('\n'), std::string::npos);
}

}  // namespace
