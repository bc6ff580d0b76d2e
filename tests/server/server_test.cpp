// Integration tests: the real build/server/fa-server on a free loopback port, real HTTP (cpp-httplib client),
// every answer checked against schemas/ with the same valijson schemas the server embeds
// (server_fixture.hpp).
#include "server_fixture.hpp"

namespace {

using namespace server_test;

TEST_F(ServerTest, OperationsRoutesAndRequestIds) {
  auto& s = start();
  auto c = s.client();
  for (const char* path : {"/livez", "/healthz", "/readyz"}) {
    auto r = c.Get(path);
    ASSERT_TRUE(r) << path << ": " << httplib::to_string(r.error()) << "\n" << s.log();
    EXPECT_EQ(r->status, 200) << path;
    EXPECT_FALSE(r->get_header_value("X-Request-ID").empty());
  }
  auto echoed = c.Get("/livez", httplib::Headers{{"X-Request-ID", "abc-123"}});
  EXPECT_EQ(echoed->get_header_value("X-Request-ID"), "abc-123");
  auto two = c.Get("/livez");
  EXPECT_NE(two->get_header_value("X-Request-ID"), c.Get("/livez")->get_header_value("X-Request-ID"));

  auto info = c.Get("/v1/info");
  ASSERT_EQ(info->status, 200);
  const json j = json::parse(info->body);
  expectValid("info.schema.json", j);
  EXPECT_EQ(j["weights"]["sha256"], followahead::io::sha256Hex(readFile(weights_)));
  EXPECT_EQ(j["limits"]["max_expansions"], 20000);
  EXPECT_EQ(j["planner"]["method"], "lead");
  EXPECT_EQ(j["planner"]["predictor"], "cv");
  EXPECT_EQ(j["methods"], json::array({"lead", "mcts_drl", "mcts", "drl"}));

  // The viewer's routes get labels of their own (bounded: no map id and no file name becomes a label).
  EXPECT_EQ(c.Get("/viewer/viewer.js")->status, 200);
  EXPECT_EQ(c.Get("/viewer/index.html")->status, 200);
  EXPECT_EQ(c.Get("/v1/maps/aws_bookstore/image")->status, 200);
  EXPECT_EQ(c.Get("/v1/maps/nosuchmap/image")->status, 404);

  // Requests are counted by httplib's logger, which runs after the answer is written: on a fresh connection
  // a scrape can come in before the count of the answer just read (CI saw it). Scrape until it shows, 2 s
  // at most.
  const std::vector<std::string> counts{R"(route="/viewer/{file}",status="200"} 2)",
                                        R"(route="/v1/maps/{id}/image",status="200"} 1)",
                                        R"(route="/v1/maps/{id}/image",status="404"} 1)"};
  auto counted = [&](const std::string& body) {
    for (const auto& line : counts)
      if (body.find(line) == std::string::npos) return false;
    return true;
  };
  auto metrics = c.Get("/metrics");
  for (int i = 0; i < 100 && metrics && !counted(metrics->body); ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    metrics = c.Get("/metrics");
  }
  ASSERT_EQ(metrics->status, 200);
  EXPECT_THAT(metrics->body,
              ::testing::HasSubstr(
                  R"(followahead_http_requests_total{method="GET",route="/viewer/{file}",status="200"} 2)"));
  EXPECT_THAT(metrics->body, ::testing::HasSubstr(R"(route="/v1/maps/{id}/image",status="200"} 1)"));
  EXPECT_THAT(metrics->body, ::testing::HasSubstr(R"(route="/v1/maps/{id}/image",status="404"} 1)"));
  EXPECT_THAT(metrics->body, ::testing::Not(::testing::HasSubstr("aws_bookstore")));
  EXPECT_THAT(metrics->get_header_value("Content-Type"), ::testing::StartsWith("text/plain"));
  EXPECT_THAT(
      metrics->body,
      ::testing::HasSubstr(R"(followahead_http_requests_total{method="GET",route="/livez",status="200"} 4)"));
  EXPECT_THAT(metrics->body, ::testing::HasSubstr("# TYPE followahead_plan_duration_seconds histogram"));
  EXPECT_THAT(s.log(), ::testing::HasSubstr("id=abc-123"));  // the access log line carries the request id
  EXPECT_THAT(s.log(), ::testing::HasSubstr(followahead::io::sha256Hex(readFile(weights_))));
}

TEST_F(ServerTest, PlanInFreeSpaceMatchesTheSchemaForEveryTreeMode) {
  auto& s = start();
  auto c = s.client();
  json req = request("plan_free_space.json");
  auto r = post(c, req);
  ASSERT_TRUE(r);
  ASSERT_EQ(r->status, 200) << r->body.substr(0, 400);
  EXPECT_EQ(r->get_header_value("Content-Type"), "application/json");
  const json full = json::parse(r->body);
  expectValid("plan-response.schema.json", full);
  EXPECT_EQ(full["status"], "ok");
  EXPECT_TRUE(full["map"].is_null());
  EXPECT_EQ(full["stats"]["map_cache"], "none");
  EXPECT_EQ(full["stats"]["expansions"], 300);
  EXPECT_EQ(full["tree"]["nodes"].size(), full["stats"]["nodes"].get<std::size_t>());
  EXPECT_TRUE(full["tree"]["nodes"][0]["parent"].is_null());
  EXPECT_EQ(full["path"].back(), full["goal"]);
  EXPECT_EQ(full["human_prediction"].size(), 7u);  // now + 6 steps

  req["options"]["tree"] = "path";
  const json path = json::parse(post(c, req)->body);
  expectValid("plan-response.schema.json", path);
  ASSERT_EQ(path["tree"]["nodes"].size(), path["path"].size());
  for (std::size_t i = 1; i < path["tree"]["nodes"].size(); ++i)
    EXPECT_EQ(path["tree"]["nodes"][i]["parent"], path["tree"]["nodes"][i - 1]["id"]);
  EXPECT_EQ(path["goal"], full["goal"]);  // mcts_drl is deterministic

  req["options"]["tree"] = "none";
  const json none = json::parse(post(c, req)->body);
  expectValid("plan-response.schema.json", none);
  EXPECT_TRUE(none["tree"].is_null());

  const json pred = json::parse(post(c, request("plan_prediction.json"))->body);
  expectValid("plan-response.schema.json", pred);
  EXPECT_EQ(pred["human_prediction"][1]["x"], 1.3);
}

TEST_F(ServerTest, MapImagesLargerThanTheLimitAreRefusedFromTheirHeader) {
  auto& s = start({"--max-map-pixels", "100000"});
  auto c = s.client();
  // aws_bookstore.pgm is 384 x 384 = 147456 pixels; a 300 x 300 one (90000) passes.
  auto r = c.Put("/v1/maps/shop?resolution=0.05",
                 readFile(fs::path(FA_SOURCE_DIR) / "examples/maps/aws_bookstore.pgm"),
                 "image/x-portable-graymap");
  const json p = expectProblem(r, 422);
  EXPECT_THAT(p["detail"].get<std::string>(), ::testing::HasSubstr("384 x 384 pixels; at most 100000"));
  EXPECT_FALSE(fs::exists(dir_ / "maps/shop.yaml"));
  std::string small = "P5 300 300 255\n";
  small.append(300 * 300, static_cast<char>(254));
  r = c.Put("/v1/maps/shop?resolution=0.05", small, "image/x-portable-graymap");
  ASSERT_EQ(r->status, 201) << r->body;
  EXPECT_EQ(json::parse(c.Get("/v1/info")->body)["limits"]["max_map_pixels"], 100000);
}

TEST_F(ServerTest, AnOctoMapThatCannotBeSlicedLeavesTheOldMap) {
  // Found by fuzz_map_upload: a readable 200-byte .bt whose x-y extent is too large for the collision slice
  // replaced the stored grid, and GET /v1/maps/base then answered 422.
  auto& s = start();
  auto c = s.client();
  auto r = c.Put("/v1/maps/base", request("map_grid.json").dump(), "application/json");
  ASSERT_EQ(r->status, 201) << r->body;
  const std::string input = readFile(
      fs::path(FA_SOURCE_DIR) / "tests/fuzz/regressions/fuzz_map_upload/bt-extent-too-large-replaced-map");
  const json p =
      expectProblem(c.Put("/v1/maps/base?format=bt", input.substr(1), "application/octet-stream"), 422);
  EXPECT_THAT(p["detail"].get<std::string>(), ::testing::HasSubstr("not a usable map"));
  r = c.Get("/v1/maps/base");
  ASSERT_EQ(r->status, 200) << r->body;
  EXPECT_EQ(json::parse(r->body)["version"], 1);
  EXPECT_EQ(json::parse(r->body)["kind"], "grid");
  EXPECT_FALSE(fs::exists(dir_ / "maps/base.bt"));
}

TEST_F(ServerTest, EveryErrorClassIsProblemJson) {
  auto& s = start({"--max-body-kb", "64", "--max-expansions", "1000"});
  auto c = s.client();
  const json good = request("plan_free_space.json");

  expectProblem(c.Post("/v1/plan", "{\"robot\": ", "application/json"), 400, "");
  json bad = good;
  bad["robot"]["x"] = "zero";
  expectProblem(post(c, bad), 400, "/robot/x");
  bad = good;
  bad.erase("robot");
  expectProblem(post(c, bad), 400);
  bad = good;
  bad["options"]["method"] = "astar";
  expectProblem(post(c, bad), 400, "/options/method");
  bad = good;
  bad["map"] = {{"id", "../etc/passwd"}};
  expectProblem(post(c, bad), 400, "/map/id");

  std::string inf = good.dump();
  inf.replace(inf.find("\"x\":0.0"), 7, "\"x\":1e999");
  expectProblem(c.Post("/v1/plan", inf, "application/json"), 422, "");
  bad = good;
  bad["human"]["history"][2]["t"] = 10.5;
  expectProblem(post(c, bad), 422, "/human/history/2/t");
  bad = good;
  bad["human"]["history"] = json::array({good["human"]["history"][0]});
  expectProblem(post(c, bad), 422, "/human/history");
  bad = good;
  bad["options"]["expansions"] = 1001;
  expectProblem(post(c, bad), 422, "/options/expansions");

  bad = good;
  bad["map"] = {{"id", "no_such_map"}};
  expectProblem(post(c, bad), 404, "/map/id");
  expectProblem(c.Get("/v1/maps/no_such_map"), 404);
  expectProblem(c.Get("/v1/maps/-not-an-id"), 400);
  expectProblem(c.Delete("/v1/maps/.."), 400);
  expectProblem(c.Get("/v2/nothing"), 404);

  auto r = c.Get("/v1/plan");
  expectProblem(r, 405);
  EXPECT_EQ(r->get_header_value("Allow"), "POST");
  expectProblem(c.Delete("/v1/maps"), 405);

  expectProblem(c.Post("/v1/plan", std::string(100 * 1024, ' '), "application/json"), 413);
  expectProblem(c.Post("/v1/plan", good.dump(), "text/plain"), 415);
  expectProblem(c.Put("/v1/maps/x", "hello", "text/plain"), 415);

  // No input crashed it, and nothing answered 500.
  EXPECT_EQ(c.Get("/livez")->status, 200);
  EXPECT_THAT(c.Get("/metrics")->body, ::testing::Not(::testing::HasSubstr("status=\"500\"")));
}

TEST_F(ServerTest, MapCacheHitMissReloadAndEviction) {
  auto& s = start({"--map-cache-mb", "1"});
  auto c = s.client();
  json req = request("plan_house.json");
  json a = json::parse(post(c, req)->body);
  expectValid("plan-response.schema.json", a);
  EXPECT_EQ(a["stats"]["map_cache"], "miss");
  EXPECT_EQ(a["map"]["id"], "aws_small_house");
  EXPECT_EQ(a["map"]["version"], 1);
  EXPECT_EQ(json::parse(post(c, req)->body)["stats"]["map_cache"], "hit");
  EXPECT_EQ(metric(c, "followahead_map_loads_total"), 1);

  // A changed file (new size and mtime) is reloaded.
  {
    std::ofstream y(dir_ / "maps/aws_small_house.yaml", std::ios::app);
    y << "# edited\n";
  }
  EXPECT_EQ(json::parse(post(c, req)->body)["stats"]["map_cache"], "miss");
  EXPECT_EQ(metric(c, "followahead_map_loads_total"), 2);
  EXPECT_EQ(metric(c, "followahead_map_reloads_total"), 1);

  // Each real map is larger than the 1 MiB budget: loading another evicts the first.
  req["map"]["id"] = "aws_bookstore";
  ASSERT_EQ(post(c, req)->status, 200);
  EXPECT_GE(metric(c, "followahead_map_cache_evictions_total"), 1);
  EXPECT_EQ(metric(c, "followahead_map_cache_entries"), 1);
  req["map"]["id"] = "aws_small_house";
  EXPECT_EQ(json::parse(post(c, req)->body)["stats"]["map_cache"], "miss");

  const json list = json::parse(c.Get("/v1/maps")->body);
  expectValid("map-list.schema.json", list);
  ASSERT_EQ(list["maps"].size(), 4u);
  for (const auto& m : list["maps"]) {
    expectValid("map-info.schema.json", m);
    if (m["id"] == "willow_garage") {  // read from the PGM header without loading the map
      EXPECT_FALSE(m["loaded"]);
      const json loaded = json::parse(c.Get("/v1/maps/willow_garage")->body);
      EXPECT_TRUE(loaded["loaded"]);
      EXPECT_EQ(m["width"], loaded["width"]);
      EXPECT_EQ(m["height"], loaded["height"]);
    }
    if (m["id"] == "geb079") {
      EXPECT_EQ(m["kind"], "octomap");
    }
  }
}

// The cache keeps the most recently used maps: with room for three of four equal maps, the one evicted is the
// least recently used (neither the oldest upload nor the newest). A budget that holds one map cannot tell.
TEST_F(ServerTest, MapCacheEvictsTheLeastRecentlyUsedOfSeveralMaps) {
  auto& s = start({"--map-cache-mb", "1"});
  auto c = s.client();
  // 300 x 200 cells: 60000 cell states + 60000 float clearances, about 300 KB each; three fit in 1 MiB, four
  // not.
  json grid = {{"resolution", 0.05},
               {"width", 300},
               {"height", 200},
               {"origin", {{"x", 0.0}, {"y", 0.0}, {"theta", 0.0}}}};
  grid["data"] = std::vector<int>(300 * 200, 0);
  const std::string body = grid.dump();
  auto loaded = [&] {
    std::map<std::string, bool> out;
    const json list = json::parse(c.Get("/v1/maps")->body);  // a named document: the loop must not outlive it
    for (const auto& m : list["maps"]) out[m["id"].get<std::string>()] = m["loaded"].get<bool>();
    return out;
  };
  for (const char* id : {"a", "b", "c"})
    ASSERT_EQ(c.Put(std::string("/v1/maps/") + id, body, "application/json")->status, 201);
  const json info = json::parse(c.Get("/v1/maps/c")->body);
  ASSERT_GT(info["memory_bytes"].get<double>() * 3, 0.8 * 1024 * 1024) << info.dump();
  ASSERT_LT(info["memory_bytes"].get<double>() * 3, 1024 * 1024) << info.dump();
  EXPECT_EQ(metric(c, "followahead_map_cache_evictions_total"), 0);
  EXPECT_EQ(metric(c, "followahead_map_cache_entries"), 3);

  ASSERT_EQ(c.Get("/v1/maps/a")->status, 200);  // use a: b is now the least recently used
  ASSERT_EQ(c.Put("/v1/maps/d", body, "application/json")->status, 201);
  auto now = loaded();
  EXPECT_TRUE(now["a"]);
  EXPECT_FALSE(now["b"]) << "b was the least recently used";
  EXPECT_TRUE(now["c"]);
  EXPECT_TRUE(now["d"]);
  EXPECT_EQ(metric(c, "followahead_map_cache_evictions_total"), 1);

  // A plan uses c (a hit), then b comes back (a miss): a is now the least recently used and goes.
  json req = request("plan_free_space.json");
  req["robot"] = {{"x", 7.5}, {"y", 5.0}, {"theta", 0.0}};
  req["human"]["history"] =
      json::array({{{"t", 0.0}, {"x", 5.5}, {"y", 5.0}}, {{"t", 0.5}, {"x", 5.8}, {"y", 5.0}}});
  req["map"] = {{"id", "c"}};
  EXPECT_EQ(json::parse(post(c, req)->body)["stats"]["map_cache"], "hit");
  req["map"] = {{"id", "b"}};
  EXPECT_EQ(json::parse(post(c, req)->body)["stats"]["map_cache"], "miss");
  now = loaded();
  EXPECT_FALSE(now["a"]) << "a was the least recently used";
  EXPECT_TRUE(now["b"]);
  EXPECT_TRUE(now["c"]);
  EXPECT_TRUE(now["d"]);
  EXPECT_EQ(metric(c, "followahead_map_cache_evictions_total"), 2);
  EXPECT_EQ(metric(c, "followahead_map_cache_entries"), 3);
}

TEST_F(ServerTest, ConcurrentFirstLoadsLoadOnce) {
  auto& s = start({"--threads", "2", "--queue", "64"});
  json req = request("plan_house.json");
  req["map"]["id"] = "willow_garage";
  std::vector<std::thread> threads;
  std::atomic<int> ok{0};
  for (int i = 0; i < 8; ++i)
    threads.emplace_back([&] {
      auto c = s.client();
      if (auto r = post(c, req); r && r->status == 200) ++ok;
    });
  for (auto& t : threads) t.join();
  EXPECT_EQ(ok, 8);
  auto c = s.client();
  EXPECT_EQ(metric(c, "followahead_map_loads_total"), 1);
}

TEST_F(ServerTest, ParallelClientsAllAnswered) {
  auto& s = start({"--threads", "2", "--queue", "64"});
  std::vector<std::thread> threads;
  std::atomic<int> ok{0};
  for (int i = 0; i < 6; ++i)
    threads.emplace_back([&, i] {
      auto c = s.client();
      json req = request("plan_free_space.json");
      req["options"]["tree"] = "none";
      req["robot"]["y"] = 0.1 * i;
      for (int k = 0; k < 10; ++k)
        if (auto r = post(c, req); r && r->status == 200 && json::parse(r->body)["status"] == "ok") ++ok;
    });
  for (auto& t : threads) t.join();
  EXPECT_EQ(ok, 60);
}

// A deadline-bound plan: depth 20 has far more than 100000 expandable nodes, so the 600 ms deadline stops it.
json slowPlan(json req, int deadline_ms) {
  // The paper's search runs to its deadline; lead's is done in a millisecond.
  req["options"] = {{"method", "mcts_drl"},
                    {"expansions", 100000},
                    {"depth", 20},
                    {"deadline_ms", deadline_ms},
                    {"tree", "none"}};
  return req;
}

TEST_F(ServerTest, FullQueueAnswers503WithRetryAfter) {
  auto& s = start({"--threads", "1", "--queue", "0", "--max-expansions", "100000"});
  const json slow = slowPlan(request("plan_free_space.json"), 600);
  std::atomic<int> ok{0}, busy{0}, other{0};
  std::vector<std::thread> threads;
  for (int i = 0; i < 4; ++i)
    threads.emplace_back([&] {
      auto c = s.client();
      auto r = post(c, slow);
      if (!r) {
        ++other;
      } else if (r->status == 200) {
        ++ok;
      } else if (r->status == 503) {
        ++busy;
        EXPECT_EQ(r->get_header_value("Retry-After"), "1");
        expectProblem(r, 503);
      } else {
        ++other;
      }
    });
  for (auto& t : threads) t.join();
  // One planner, no queue: of 4 simultaneous 600 ms plans at least one runs and at least one is refused.
  EXPECT_GE(ok, 1);
  EXPECT_GE(busy, 1);
  EXPECT_EQ(other, 0);
  auto c = s.client();
  EXPECT_EQ(metric(c, "followahead_plans_rejected_total"), busy.load());
  EXPECT_EQ(post(c, request("plan_free_space.json"))->status, 200);  // free again afterwards
}

TEST_F(ServerTest, SigtermFinishesThePlanInFlightAndExitsZero) {
  auto& s = start({"--max-expansions", "100000"});
  const json slow = slowPlan(request("plan_free_space.json"), 1500);
  int status = 0;
  std::chrono::steady_clock::time_point answered;
  std::thread inflight([&] {
    auto c = s.client();
    auto r = post(c, slow);
    answered = std::chrono::steady_clock::now();
    status = r ? r->status : -1;
  });
  std::this_thread::sleep_for(300ms);
  const auto signalled = std::chrono::steady_clock::now();
  std::chrono::milliseconds took{};
  EXPECT_EQ(s.signalAndWait(SIGTERM, 5000ms, &took), 0) << s.log();
  inflight.join();
  EXPECT_EQ(status, 200);          // the plan in flight was finished and answered...
  EXPECT_GT(answered, signalled);  // ...after the signal (so it really was in flight)
  EXPECT_LT(took.count(), 5000);
  EXPECT_THAT(s.log(), ::testing::HasSubstr("SIGTERM"));
}

TEST_F(ServerTest, UploadEveryFormatPersistsAcrossRestartAndDelete) {
  {
    auto& s = start();
    auto c = s.client();
    const std::string grid = request("map_grid.json").dump();
    auto r = c.Put("/v1/maps/room", grid, "application/json");
    ASSERT_TRUE(r);
    ASSERT_EQ(r->status, 201) << r->body;
    json info = json::parse(r->body);
    expectValid("map-info.schema.json", info);
    EXPECT_EQ(info["version"], 1);
    EXPECT_EQ(info["width"], 8);
    r = c.Put("/v1/maps/room", grid, "application/json");
    ASSERT_EQ(r->status, 200);
    EXPECT_EQ(json::parse(r->body)["version"], 2);
    EXPECT_TRUE(fs::exists(dir_ / "maps/room.yaml"));

    // PGM and PNG bodies with the geometry in the query.
    r = c.Put("/v1/maps/shop?resolution=0.05&origin_x=-1&origin_y=-2",
              readFile(fs::path(FA_SOURCE_DIR) / "examples/maps/aws_bookstore.pgm"),
              "image/x-portable-graymap");
    ASSERT_EQ(r->status, 201) << r->body;
    EXPECT_EQ(json::parse(r->body)["origin"]["x"], -1.0);
    r = c.Put("/v1/maps/hall?resolution=0.05",
              readFile(fs::path(FA_SOURCE_DIR) / "examples/maps/aws_small_warehouse.png"), "image/png");
    ASSERT_EQ(r->status, 201) << r->body;
    // An OctoMap replaces the grid of the same id.
    r = c.Put("/v1/maps/room?format=bt", readFile(dir_ / "maps/geb079.bt"), "application/octet-stream");
    ASSERT_EQ(r->status, 200) << r->body;
    info = json::parse(r->body);
    EXPECT_EQ(info["kind"], "octomap");
    EXPECT_EQ(info["version"], 3);
    EXPECT_FALSE(fs::exists(dir_ / "maps/room.yaml"));

    expectProblem(c.Put("/v1/maps/shop2", "not an image", "image/png"), 400);  // no resolution
    expectProblem(c.Put("/v1/maps/shop2?resolution=0.05", "not an image", "image/png"), 422);
    expectProblem(c.Put("/v1/maps/shop2?format=bt", "garbage", "application/octet-stream"), 422);
    json wrong = request("map_grid.json");
    wrong["width"] = 9;
    expectProblem(c.Put("/v1/maps/shop2", wrong.dump(), "application/json"), 422, "/data");
    expectProblem(c.Put("/v1/maps/.hidden", grid, "application/json"), 400);
    EXPECT_FALSE(fs::exists(dir_ / "maps/shop2.yaml"));
    EXPECT_EQ(s.signalAndWait(SIGTERM, 5000ms), 0);
  }
  {
    auto& s = start();
    auto c = s.client();
    auto r = c.Get("/v1/maps/room");
    ASSERT_EQ(r->status, 200);
    EXPECT_EQ(json::parse(r->body)["version"], 3);
    json req = request("plan_free_space.json");
    req["map"] = {{"id", "shop"}};
    req["robot"] = {{"x", 8.0}, {"y", 8.0}, {"theta", 0.0}};
    auto plan = post(c, req);
    ASSERT_EQ(plan->status, 200) << plan->body.substr(0, 400);
    expectValid("plan-response.schema.json", json::parse(plan->body));
    EXPECT_EQ(c.Delete("/v1/maps/shop")->status, 204);
    expectProblem(c.Get("/v1/maps/shop"), 404);
    expectProblem(c.Delete("/v1/maps/shop"), 404);
    expectProblem(post(c, req), 404, "/map/id");
  }
}

TEST_F(ServerTest, StartupFailsFastOnBadWeights) {
  std::ofstream(dir_ / "broken.json") << "{\"layers\": 3}";
  auto o = options();
  o.weights = dir_ / "broken.json";
  server_ = std::make_unique<ServerProcess>(dir_, o);
  EXPECT_EQ(server_->exitCode(), 2);
  EXPECT_THAT(server_->log(), ::testing::HasSubstr("broken.json"));
  o.weights = dir_ / "missing.json";
  server_ = std::make_unique<ServerProcess>(dir_, o);
  EXPECT_EQ(server_->exitCode(), 2);
  EXPECT_THAT(server_->log(), ::testing::HasSubstr("cannot be opened"));
}

// A robot whose every move collides gets 200 with status no_goal, a reason and a null goal.
TEST_F(ServerTest, NoGoalIsAnAnswerNotAnError) {
  auto& s = start();
  auto c = s.client();
  ASSERT_EQ(c.Put("/v1/maps/tiny", request("map_grid.json").dump(), "application/json")->status, 201);
  json req = request("plan_free_space.json");
  req["map"] = {{"id", "tiny"}};  // 0.6 x 0.4 m of free cells: a 0.3 m robot collides everywhere
  auto r = post(c, req);
  ASSERT_EQ(r->status, 200) << r->body.substr(0, 400);
  const json j = json::parse(r->body);
  expectValid("plan-response.schema.json", j);
  EXPECT_EQ(j["status"], "no_goal");
  EXPECT_TRUE(j["goal"].is_null());
  EXPECT_FALSE(j["reason"].get<std::string>().empty());
  EXPECT_EQ(j["map"]["id"], "tiny");
}

// options.safety_margin reaches the planner: a robot inside its margin (but out of contact) is planned out of
// it.
TEST_F(ServerTest, ARobotInsideItsSafetyMarginIsPlannedOutOfIt) {
  auto& s = start();
  auto c = s.client();
  // 6 x 4 m at 5 cm, origin (-1, -2); a wall 0.5 m below the robot (y in [-0.6, -0.5]).
  json grid = {{"resolution", 0.05},
               {"width", 120},
               {"height", 80},
               {"origin", {{"x", -1.0}, {"y", -2.0}, {"theta", 0.0}}}};
  std::vector<int> data(120 * 80, 0);
  for (int cy = 28; cy < 30; ++cy)
    for (int cx = 0; cx < 120; ++cx) data[static_cast<std::size_t>(cy * 120 + cx)] = 100;
  grid["data"] = data;
  ASSERT_EQ(c.Put("/v1/maps/wall", grid.dump(), "application/json")->status, 201);
  json req = request("plan_free_space.json");
  req["map"] = {{"id", "wall"}};
  req["options"]["safety_margin"] = 0.3;  // margin radius 0.6 m: the robot is inside it
  auto r = post(c, req);
  ASSERT_EQ(r->status, 200) << r->body.substr(0, 400);
  const json in = json::parse(r->body);
  expectValid("plan-response.schema.json", in);
  ASSERT_EQ(in["status"], "ok") << in["reason"];
  EXPECT_GT(in["path"][1]["y"].get<double>(), 0.0);  // the first move leads away from the wall
  const json free = json::parse(post(c, request("plan_free_space.json"))->body);
  EXPECT_EQ(free["stats"]["collisions"], 0);
  EXPECT_GT(in["stats"]["collisions"].get<int>(), 0);

  req["options"]["robot_radius"] = 0.55;  // now in contact with the wall
  const json touching = json::parse(post(c, req)->body);
  EXPECT_EQ(touching["status"], "no_goal");
  EXPECT_EQ(touching["reason"], "robot pose is in collision");

  req["options"]["safety_margin"] = -0.1;
  r = post(c, req);
  EXPECT_EQ(r->status, 400);  // the schema's minimum
  EXPECT_NE(r->body.find("/options/safety_margin"), std::string::npos) << r->body;
  const json info = json::parse(c.Get("/v1/info")->body);
  EXPECT_EQ(info["planner"]["safety_margin"], 0.0);
}

// A request without a method is planned by lead: on a real map, a goal ahead of the person, with its tree.
TEST_F(ServerTest, TheDefaultMethodIsLeadAndLeadsThePerson) {
  auto& s = start();
  auto c = s.client();
  json req = request("plan_house.json");
  ASSERT_FALSE(req["options"].contains("method"));
  req["options"]["tree"] = "full";
  auto r = post(c, req);
  ASSERT_EQ(r->status, 200) << r->body.substr(0, 400);
  const json j = json::parse(r->body);
  expectValid("plan-response.schema.json", j);
  ASSERT_EQ(j["status"], "ok") << j["reason"];
  // The person walks +x from x = 1.4: the goal is in front of them, not behind.
  EXPECT_GT(j["goal"]["x"].get<double>(), 1.4);
  EXPECT_GT(j["tree"]["nodes"].size(), 1u);
  // Lead's path is the drive its navigation stack is expected to make, one pose per time_step (the goal may
  // lie beyond it): no step longer than max_speed allows.
  auto longest_step = [](const json& answer) {
    double longest = 0.0;
    for (std::size_t i = 1; i < answer["path"].size(); ++i) {
      const json &a = answer["path"][i - 1], &b = answer["path"][i];
      longest = std::max(longest, std::hypot(b["x"].get<double>() - a["x"].get<double>(),
                                             b["y"].get<double>() - a["y"].get<double>()));
    }
    return longest;
  };
  const double time_step = json::parse(c.Get("/v1/info")->body)["planner"]["time_step"].get<double>();
  EXPECT_GT(longest_step(j), 0.2 * time_step);
  req["options"]["max_speed"] = 0.2;
  const json slow = json::parse(post(c, req)->body);
  ASSERT_EQ(slow["status"], "ok");
  EXPECT_LE(longest_step(slow), 0.2 * time_step + 1e-6);

  req["now"] = 1.0 + 60.0;  // the person was last seen a minute ago
  r = post(c, req);
  EXPECT_EQ(r->status, 422);
  EXPECT_NE(r->body.find("/now"), std::string::npos) << r->body;
}

// Someone standing where the formation would be: over real HTTP on the real house map, the goal keeps the
// robot's footprint off them. Bad people are 400 (schema) or 422 (finite, range) with the field's pointer.
TEST_F(ServerTest, OtherPeopleArePlannedRoundAndBadOnesNamed) {
  auto& s = start();
  auto c = s.client();
  json req = request("plan_people.json");
  const json stander = req["people"][0];
  req.erase("people");
  auto r = post(c, req);
  ASSERT_EQ(r->status, 200) << r->body.substr(0, 400);
  const json alone = json::parse(r->body);
  ASSERT_EQ(alone["status"], "ok") << alone["reason"];
  auto from_stander = [&](const json& answer) {
    return std::hypot(answer["goal"]["x"].get<double>() - stander["x"].get<double>(),
                      answer["goal"]["y"].get<double>() - stander["y"].get<double>());
  };
  ASSERT_LT(from_stander(alone), 0.3) << "the example puts them where the goal is without them";
  r = post(c, request("plan_people.json"));
  ASSERT_EQ(r->status, 200) << r->body.substr(0, 400);
  const json among = json::parse(r->body);
  expectValid("plan-response.schema.json", among);
  ASSERT_EQ(among["status"], "ok") << among["reason"];
  const double robot_radius = json::parse(c.Get("/v1/info")->body)["planner"]["robot_radius"].get<double>();
  EXPECT_GE(from_stander(among), stander["radius"].get<double>() + robot_radius);

  json bad = request("plan_people.json");
  bad["people"][1]["radius"] = 0;
  expectProblem(post(c, bad), 400, "/people/1/radius");
  bad = request("plan_people.json");
  bad["people"][0].erase("y");
  expectProblem(post(c, bad), 400, "/people/0");
  bad = request("plan_people.json");
  bad["people"][1].erase("vy");  // a velocity is both components
  expectProblem(post(c, bad), 422, "/people/1");
  bad = request("plan_people.json");
  bad["people"][1]["vx"] = 12.0;
  expectProblem(post(c, bad), 400, "/people/1/vx");
  bad = request("plan_people.json");
  bad["people"][1]["x"] = 5e6;
  expectProblem(post(c, bad), 422, "/people/1");
  bad = request("plan_people.json");
  bad["people"] = json::array();
  for (int i = 0; i < 201; ++i) bad["people"].push_back({{"x", 20.0}, {"y", 0.0}});
  expectProblem(post(c, bad), 400, "/people");
}

// Without --weights the server loads the bundled models/qnet-default.json (from branch train).
TEST_F(ServerTest, DefaultWeightsAreTheBundledFile) {
  const fs::path bundled = fs::path(FA_SOURCE_DIR) / "models/qnet-default.json";
  if (!fs::exists(bundled)) GTEST_SKIP() << bundled << " is not on this branch yet";
  fa_test::FaServerOptions o = options();
  o.defaults = false;  // no --weights: the bundled file
  o.args = {"--host", "127.0.0.1", "--port", "0", "--maps", (dir_ / "maps").string()};
  server_ = std::make_unique<ServerProcess>(dir_, o);
  ASSERT_GT(server_->port(), 0) << server_->log();
  auto c = server_->client();
  const json info = json::parse(c.Get("/v1/info")->body);
  EXPECT_EQ(info["weights"]["sha256"], followahead::io::sha256Hex(readFile(bundled)));
  const fs::path lead = fs::path(FA_SOURCE_DIR) / "models/qnet-lead.json";
  EXPECT_EQ(info["lead_weights"]["sha256"], followahead::io::sha256Hex(readFile(lead)));
  EXPECT_EQ(info["lead_weights"]["path"], lead.string());
  EXPECT_EQ(post(c, request("plan_free_space.json"))->status, 200);
}

}  // namespace
