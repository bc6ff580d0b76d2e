// The metrics: sums that do not wrap, the build, request durations by route; unit tests of Metrics and what
// the real server exports.
#include <sstream>

#include "followahead/server/metrics.hpp"
#include "server_fixture.hpp"

namespace {

using namespace server_test;

// The value of the sample `line_prefix` ("name{labels}") in a Prometheus text exposition, or NaN.
double sample(const std::string& text, const std::string& line_prefix) {
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line))
    if (line.rfind(line_prefix + " ", 0) == 0) return std::stod(line.substr(line_prefix.size() + 1));
  return std::nan("");
}

// The nodes histogram kept its sum as integer nano-units: 1.8e19 of them, about 1.8e10 nodes, and it wrapped.
TEST(Metrics, SumsDoNotWrap) {
  followahead::server::Metrics m({"0.1.0", "abc", "GNU", "Release"});
  for (int i = 0; i < 10; ++i) m.observePlan(0.25, 2'000'000'000, "ok");
  const std::string text = m.render({});
  EXPECT_DOUBLE_EQ(sample(text, "followahead_plan_nodes_sum"), 2e10);
  EXPECT_DOUBLE_EQ(sample(text, "followahead_plan_nodes_count"), 10);
  EXPECT_DOUBLE_EQ(sample(text, "followahead_plan_duration_seconds_sum"), 2.5);
  EXPECT_DOUBLE_EQ(sample(text, R"(followahead_plans_total{status="ok"})"), 10);
}

TEST(Metrics, BuildInfoAndRequestDurationsByRoute) {
  followahead::server::Metrics m({"0.1.0", "abc123", "GNU 12.2.0", "Release"});
  m.countRequest("GET", "/livez", 200, 0.002);
  m.countRequest("GET", "/livez", 200, 0.2);
  m.countRequest("POST", "/v1/plan", 503, 0.0001);
  const std::string text = m.render({});
  EXPECT_DOUBLE_EQ(
      sample(
          text,
          R"(followahead_build_info{build_type="Release",compiler="GNU 12.2.0",revision="abc123",version="0.1.0"})"),
      1);
  EXPECT_DOUBLE_EQ(
      sample(text, R"(followahead_http_requests_total{method="GET",route="/livez",status="200"})"), 2);
  EXPECT_DOUBLE_EQ(
      sample(text,
             R"(followahead_http_request_duration_seconds_bucket{method="GET",route="/livez",le="0.0025"})"),
      1);
  EXPECT_DOUBLE_EQ(
      sample(text,
             R"(followahead_http_request_duration_seconds_bucket{method="GET",route="/livez",le="0.25"})"),
      2);
  EXPECT_DOUBLE_EQ(
      sample(text, R"(followahead_http_request_duration_seconds_count{method="POST",route="/v1/plan"})"), 1);
  EXPECT_NE(text.find("# TYPE followahead_http_request_duration_seconds histogram"), std::string::npos);
}

class MetricsRoute : public ServerTest {};

TEST_F(MetricsRoute, TheServerExportsItsBuildAndDurations) {
  auto& s = start();
  auto c = s.client();
  ASSERT_EQ(post(c, request("plan_free_space.json"))->status, 200);
  std::string text;
  for (int i = 0; i < 100; ++i) {  // an answer is counted once it is written: scrape until it shows
    text = c.Get("/metrics")->body;
    if (sample(text, R"(followahead_http_request_duration_seconds_count{method="POST",route="/v1/plan"})") ==
        1)
      break;
    std::this_thread::sleep_for(20ms);
  }
  EXPECT_DOUBLE_EQ(
      sample(text, R"(followahead_http_request_duration_seconds_count{method="POST",route="/v1/plan"})"), 1);
  const json info = json::parse(c.Get("/v1/info")->body);
  EXPECT_NE(text.find("followahead_build_info{build_type=\""), std::string::npos);
  EXPECT_NE(text.find("version=\"" + info["version"].get<std::string>() + "\"} 1"), std::string::npos)
      << text;
  EXPECT_GE(sample(text, "followahead_http_connections"), 1);
}

}  // namespace
