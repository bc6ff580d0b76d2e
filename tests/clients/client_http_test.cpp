// The client's HTTP behaviour that fa-server cannot be made to show on demand (503 + Retry-After, a slow
// answer, a non-JSON 200, a dropped connection): a real cpp-httplib server in this process, on an ephemeral
// loopback port, answering as scripted. The happy path and real problem+json answers are tested against the
// real fa-server in e2e/.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <mutex>
#include <thread>

#include <httplib.h>

#include "followahead/client/client.hpp"
#include "followahead/client/json.hpp"

namespace {

using namespace followahead::client;
using Clock = std::chrono::steady_clock;

const char* kOkAnswer = R"({"status":"ok","goal":{"x":1,"y":2,"theta":0.5},"value":0.7,
  "path":[{"x":0,"y":0,"theta":0},{"x":1,"y":2,"theta":0.5}],
  "human_prediction":[{"t":1,"x":0,"y":0,"theta":0},{"t":1.5,"x":0.3,"y":0,"theta":0}],
  "tree":{"nodes":[{"id":0,"parent":null,"depth":0,"action":null,"robot":{"x":0,"y":0,"theta":0},
                    "human":{"x":0,"y":0,"theta":0},"visits":3,"value":0.1,"status":"ok"},
                   {"id":1,"parent":0,"depth":1,"action":2,"robot":{"x":1,"y":2,"theta":0.5},
                    "human":{"x":0.3,"y":0,"theta":0},"visits":1,"value":-1,"status":"occluded"}]},
  "stats":{"expansions":5,"nodes":2,"collisions":0,"occlusions":1,"plan_ms":0.4,"map_cache":"none"},
  "map":null})";

class ScriptedServer {
 public:
  explicit ScriptedServer(int port = 0) {
    server_.set_tcp_nodelay(true);
    server_.set_keep_alive_timeout(1);
    if (port) {
      if (!server_.bind_to_port("127.0.0.1", port)) throw std::runtime_error("cannot bind the test port");
      port_ = port;
    } else {
      port_ = server_.bind_to_any_port("127.0.0.1");
    }
    thread_ = std::thread([this] { server_.listen_after_bind(); });
    while (!server_.is_running()) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  ~ScriptedServer() {
    server_.stop();
    thread_.join();
  }
  httplib::Server& http() { return server_; }
  std::string url() const { return "http://127.0.0.1:" + std::to_string(port_); }

 private:
  httplib::Server server_;
  int port_ = 0;
  std::thread thread_;
};

PlanRequest request() {
  PlanRequest r;
  r.history = {{1.0, 0.0, 0.0, {}}, {1.5, 0.2, 0.0, 0.0}};
  return r;
}

ClientConfig config(const std::string& url) {
  ClientConfig c;
  c.base_url = url;
  c.seed = 7;
  return c;
}

TEST(ClientHttp, ParsesAFullAnswerAndSendsTheRequestAsTheApiSays) {
  ScriptedServer s;
  std::string body, content_type, request_id;
  s.http().Post("/v1/plan", [&](const httplib::Request& req, httplib::Response& res) {
    body = req.body;
    content_type = req.get_header_value("Content-Type");
    request_id = req.get_header_value("X-Request-ID");
    res.set_header("X-Request-ID", "abc");
    res.set_content(kOkAnswer, "application/json");
  });
  Client c(config(s.url()));
  PlanRequest r = request();
  r.map_id = "house";
  r.options.expansions = 50;
  r.options.tree = "full";
  CallOptions call;
  call.request_id = "mine-1";
  auto a = c.plan(r, call);
  ASSERT_TRUE(a) << a.error().message();
  EXPECT_TRUE(a->ok);
  ASSERT_TRUE(a->goal);
  EXPECT_DOUBLE_EQ(a->goal->y, 2.0);
  EXPECT_EQ(a->path.size(), 2u);
  EXPECT_EQ(a->human_prediction.size(), 2u);
  ASSERT_EQ(a->tree.size(), 2u);
  EXPECT_EQ(a->tree[0].parent, -1);
  EXPECT_EQ(a->tree[1].status, NodeStatus::Occluded);
  EXPECT_EQ(a->stats.occlusions, 1);
  EXPECT_EQ(a->request_id, "abc");
  EXPECT_FALSE(a->map);
  EXPECT_EQ(content_type, "application/json");
  EXPECT_EQ(request_id, "mine-1");
  auto j = nlohmann::json::parse(body);
  EXPECT_EQ(j["map"]["id"], "house");
  EXPECT_EQ(j["options"]["expansions"], 50);
  EXPECT_EQ(j["human"]["history"].size(), 2u);
  EXPECT_FALSE(j["human"]["history"][0].contains("theta")) << "an unknown heading is left out";
  EXPECT_FALSE(j["human"].contains("prediction"));
}

TEST(ClientHttp, RetriesA503HonouringRetryAfter) {
  ScriptedServer s;
  std::atomic<int> hits{0};
  s.http().Post("/v1/plan", [&](const httplib::Request&, httplib::Response& res) {
    if (++hits <= 2) {
      res.status = 503;
      res.set_header("Retry-After", "0.2");
      res.set_content(
          R"({"type":"about:blank","title":"Service Unavailable","status":503,"detail":"queue full"})",
          "application/problem+json");
      return;
    }
    res.set_content(kOkAnswer, "application/json");
  });
  Client c(config(s.url()));
  const auto t0 = Clock::now();
  auto a = c.plan(request());
  const double took = std::chrono::duration<double>(Clock::now() - t0).count();
  ASSERT_TRUE(a) << a.error().message();
  EXPECT_EQ(hits.load(), 3);
  EXPECT_GE(took, 0.4) << "waited Retry-After twice";
  EXPECT_LT(took, 1.5);
}

TEST(ClientHttp, A503BeyondTheDeadlineIsReportedAtOnce) {
  ScriptedServer s;
  std::atomic<int> hits{0};
  s.http().Post("/v1/plan", [&](const httplib::Request&, httplib::Response& res) {
    ++hits;
    res.status = 503;
    res.set_header("Retry-After", "3");
    res.set_content(R"({"title":"Service Unavailable","status":503,"detail":"queue full"})",
                    "application/problem+json");
  });
  Client c(config(s.url()));
  CallOptions call;
  call.deadline = 0.5;
  const auto t0 = Clock::now();
  auto a = c.plan(request(), call);
  ASSERT_FALSE(a);
  EXPECT_LT(std::chrono::duration<double>(Clock::now() - t0).count(), 0.4);
  EXPECT_EQ(a.error().kind, ErrorKind::Overloaded);
  EXPECT_EQ(a.error().status, 503);
  ASSERT_TRUE(a.error().retry_after);
  EXPECT_DOUBLE_EQ(*a.error().retry_after, 3.0);
  EXPECT_EQ(a.error().detail, "queue full");
  EXPECT_EQ(hits.load(), 1);
}

TEST(ClientHttp, ProblemJsonBecomesATypedErrorWithPointersAndIsNotRetried) {
  ScriptedServer s;
  std::atomic<int> hits{0};
  s.http().Post("/v1/plan", [&](const httplib::Request&, httplib::Response& res) {
    ++hits;
    res.status = 422;
    res.set_content(
        R"({"type":"https://followahead.dev/problems/unprocessable","title":"Unprocessable Content",
      "status":422,"detail":"history not strictly increasing in t","request_id":"r-9",
      "errors":[{"pointer":"/human/history/1/t","message":"not after the previous sample"}]})",
        "application/problem+json");
  });
  Client c(config(s.url()));
  auto a = c.plan(request());
  ASSERT_FALSE(a);
  const Error& e = a.error();
  EXPECT_EQ(e.kind, ErrorKind::Problem);
  EXPECT_EQ(e.status, 422);
  EXPECT_EQ(e.title, "Unprocessable Content");
  ASSERT_EQ(e.errors.size(), 1u);
  EXPECT_EQ(e.errors[0].pointer, "/human/history/1/t");
  EXPECT_EQ(e.request_id, "r-9");
  EXPECT_EQ(hits.load(), 1);
  EXPECT_NE(e.message().find("/human/history/1/t"), std::string::npos) << e.message();
}

TEST(ClientHttp, ASlowServerIsATimeoutWithinTheDeadline) {
  ScriptedServer s;
  s.http().Post("/v1/plan", [&](const httplib::Request&, httplib::Response& res) {
    std::this_thread::sleep_for(std::chrono::milliseconds(800));
    res.set_content(kOkAnswer, "application/json");
  });
  Client c(config(s.url()));
  CallOptions call;
  call.deadline = 0.25;
  const auto t0 = Clock::now();
  auto a = c.plan(request(), call);
  const double took = std::chrono::duration<double>(Clock::now() - t0).count();
  ASSERT_FALSE(a);
  EXPECT_EQ(a.error().kind, ErrorKind::Timeout);
  EXPECT_GE(took, 0.2);
  EXPECT_LT(took, 0.6);
}

TEST(ClientHttp, ANonJsonAnswerIsAProtocolError) {
  ScriptedServer s;
  s.http().Post("/v1/plan", [](const httplib::Request&, httplib::Response& res) {
    res.set_content("<html>proxy error</html>", "text/html");
  });
  s.http().Get("/v1/maps", [](const httplib::Request&, httplib::Response& res) {
    res.set_content(R"({"maps":[{"id":"a","kind":"grid"},{"kind":"grid"}]})", "application/json");
  });
  Client c(config(s.url()));
  auto a = c.plan(request());
  ASSERT_FALSE(a);
  EXPECT_EQ(a.error().kind, ErrorKind::Protocol);
  auto m = c.listMaps();
  ASSERT_FALSE(m);
  EXPECT_EQ(m.error().kind, ErrorKind::Protocol);
  EXPECT_NE(m.error().detail.find("/id"), std::string::npos);
}

TEST(ClientHttp, ConnectionRefusedIsRetriedWithBackoffThenReported) {
  ScriptedServer s;  // bind a port, then stop the server so nothing listens there
  const std::string url = s.url();
  s.http().stop();
  ClientConfig cfg = config(url);
  cfg.max_attempts = 4;
  cfg.backoff_initial = 0.05;  // waits in [0.025,0.05] + [0.05,0.1] + [0.1,0.2]
  Client c(cfg);
  const auto t0 = Clock::now();
  auto a = c.plan(request());
  const double took = std::chrono::duration<double>(Clock::now() - t0).count();
  ASSERT_FALSE(a);
  EXPECT_EQ(a.error().kind, ErrorKind::Connection);
  EXPECT_EQ(a.error().attempts, 4);
  EXPECT_GE(took, 0.175);
  EXPECT_LT(took, 1.0);
}

TEST(ClientHttp, RecoversWhenTheServerComesBackOnTheSamePort) {
  auto serve = [](ScriptedServer& s) {
    s.http().Post("/v1/plan", [](const httplib::Request&, httplib::Response& res) {
      res.set_content(kOkAnswer, "application/json");
    });
  };
  auto first = std::make_unique<ScriptedServer>();
  serve(*first);
  const std::string url = first->url();
  const int port = std::stoi(url.substr(url.rfind(':') + 1));
  Client c(config(url));
  ASSERT_TRUE(c.plan(request()));
  first.reset();  // gone, and with it the kept-alive connection
  auto down = c.plan(request());
  ASSERT_FALSE(down);
  EXPECT_EQ(down.error().kind, ErrorKind::Connection);
  ScriptedServer second(port);
  serve(second);
  auto up = c.plan(request());
  ASSERT_TRUE(up) << up.error().message();
}

TEST(ClientHttp, InvalidRequestsAreRefusedWithoutSending) {
  Client c(config("http://127.0.0.1:1"));
  PlanRequest r = request();
  r.robot.x = std::nan("");
  auto a = c.plan(r);
  ASSERT_FALSE(a);
  EXPECT_EQ(a.error().kind, ErrorKind::InvalidArgument);
  EXPECT_EQ(a.error().attempts, 0);
  EXPECT_EQ(c.getMap("../etc/passwd").error().kind, ErrorKind::InvalidArgument);
  EXPECT_TRUE(isValidMapId("house_2.v1"));
  EXPECT_FALSE(isValidMapId(""));
  EXPECT_FALSE(isValidMapId(std::string(65, 'a')));
  ClientConfig bad;
  bad.max_attempts = 0;
  EXPECT_THROW(Client{bad}, std::invalid_argument);
  bad = {};
  bad.base_url = "127.0.0.1:8080";
  EXPECT_THROW(Client{bad}, std::invalid_argument);
}

TEST(ClientHttp, SendsTheBearerTokenOnEveryRequestWhenSet) {
  ScriptedServer s;
  std::vector<std::string> seen;
  std::mutex m;
  auto record = [&](const httplib::Request& req) {
    std::lock_guard l(m);
    seen.push_back(req.has_header("Authorization") ? req.get_header_value("Authorization") : "<none>");
  };
  s.http().Post("/v1/plan", [&](const httplib::Request& req, httplib::Response& res) {
    record(req);
    res.set_content(kOkAnswer, "application/json");
  });
  s.http().Put(R"(/v1/maps/(\w+))", [&](const httplib::Request& req, httplib::Response& res) {
    record(req);
    res.status = 201;
    res.set_content(
        R"({"id":"m","kind":"grid","resolution":0.5,"width":1,"height":1,"origin":{"x":0,"y":0,"theta":0},
                        "bytes":10,"version":1,"loaded":true})",
        "application/json");
  });
  auto c = config(s.url());
  c.bearer_token = "s3cret-token";
  Client with(c);
  ASSERT_TRUE(with.plan(request()));
  OccupancyGridMap map;
  map.resolution = 0.5;
  map.width = map.height = 1;
  map.data = {0};
  ASSERT_TRUE(with.putMap("m", map));
  Client without(config(s.url()));
  ASSERT_TRUE(without.plan(request()));
  std::lock_guard l(m);
  EXPECT_EQ(seen, (std::vector<std::string>{"Bearer s3cret-token", "Bearer s3cret-token", "<none>"}));

  c.bearer_token = "two\r\nX-Injected: 1";
  EXPECT_THROW(Client{c}, std::invalid_argument);
}

TEST(ClientJson, AnswerParserNamesTheBadField) {
  auto bad = parsePlanAnswer(nlohmann::json::parse(R"({"status":"ok","goal":{"x":"one","y":0}})"));
  ASSERT_FALSE(bad);
  EXPECT_NE(bad.error().detail.find("/goal/x"), std::string::npos) << bad.error().detail;
  auto status = parsePlanAnswer(nlohmann::json::parse(R"({"status":"maybe"})"));
  ASSERT_FALSE(status);
  auto nogoal =
      parsePlanAnswer(nlohmann::json::parse(R"({"status":"no_goal","reason":"boxed in","goal":null})"));
  ASSERT_TRUE(nogoal);
  EXPECT_FALSE(nogoal->ok);
  EXPECT_EQ(nogoal->reason, "boxed in");
}

}  // namespace
