// The stamp-driven loop of the NDJSON/UDP adapters: when ticks run, what is written, what is reported.
#include <gtest/gtest.h>

#include <algorithm>
#include <sstream>

#include <nlohmann/json.hpp>

#include "followahead/bridge/stream_adapters.hpp"

namespace {

using namespace followahead;
using nlohmann::json;

struct Rig {
  bridge::BridgeCore core{bridge::BridgeConfig{}};
  std::vector<double> plan_times;  // the robot-pose stamp each plan was asked at (history's newest t)
  std::vector<json> out;
  std::ostringstream log;
  bridge::LineProcessor proc{
      core,
      [this](const client::PlanRequest& r) -> client::Result<client::PlanAnswer> {
        plan_times.push_back(r.history.back().t);
        client::PlanAnswer a;
        a.ok = true;
        a.goal = client::Pose{r.history.back().x + 1.5 + 0.3 * plan_times.size(), 0, 0};
        return a;
      },
      bridge::ClockMode::Stamps, [this](const std::string& l) { out.push_back(json::parse(l)); }, log};
  void step(double t, double px) {
    proc.processLine(json{{"type", "person"}, {"t", t}, {"x", px}, {"y", 0}}.dump());
    proc.processLine(json{{"type", "odom"}, {"t", t}, {"x", 0}, {"y", 0}, {"theta", 0}}.dump());
  }
  int count(const std::string& type) const {
    return static_cast<int>(
        std::count_if(out.begin(), out.end(), [&](const json& j) { return j["type"] == type; }));
  }
};

TEST(LineProcessor, ATickRunsOnceEveryLineOfItsTimeIsIn) {
  Rig r;
  r.step(0.0, -1.2);
  EXPECT_TRUE(r.plan_times.empty()) << "no tick before a later stamp or a sync";
  r.step(0.1, -1.15);  // the tick at 0.0 runs first (a single person sample: waiting)
  EXPECT_TRUE(r.plan_times.empty());
  for (int k = 2; k <= 5; ++k) r.step(0.1 * k, -1.2 + 0.05 * k);
  EXPECT_TRUE(r.plan_times.empty()) << "next tick due at 0.5";
  r.proc.processLine(R"({"type":"sync","id":1})");
  ASSERT_EQ(r.plan_times.size(), 1u) << "the sync ran the tick due at 0.5 with both 0.5 lines in";
  EXPECT_DOUBLE_EQ(r.plan_times[0], 0.5);
  EXPECT_EQ(r.out.back()["type"], "sync");
  EXPECT_EQ(r.count("goal"), 1);
  for (int k = 6; k <= 15; ++k) r.step(0.1 * k, -1.2 + 0.05 * k);
  ASSERT_EQ(r.plan_times.size(), 2u)
      << "the tick at 1.0 ran on the first 1.1 line; the one at 1.5 waits for 1.6";
  EXPECT_DOUBLE_EQ(r.plan_times[1], 1.0);
}

TEST(LineProcessor, ReportsMalformedAndRefusedLinesAndGoesOn) {
  Rig r;
  r.step(0.0, -1.2);
  r.proc.processLine("garbage");
  r.proc.processLine("");
  r.proc.processLine(R"({"type":"odom","t":-5,"x":0,"y":0,"theta":0})");
  ASSERT_EQ(r.count("error"), 2);
  EXPECT_EQ(r.out[0]["line"], 3);
  EXPECT_EQ(r.out[0]["message"], "not valid JSON");
  EXPECT_EQ(r.out[1]["line"], 5);
  EXPECT_NE(r.log.str().find("line 3 skipped"), std::string::npos) << r.log.str();
  EXPECT_EQ(r.proc.errors(), 2u);
  for (int k = 1; k <= 6; ++k) r.step(0.1 * k, -1.2 + 0.05 * k);
  EXPECT_EQ(r.count("goal"), 1);
}

}  // namespace
