// The event-driven transport against the real fa-server: read deadlines (408), idle keep-alive connections
// that hold no thread, the connection cap (503 + Retry-After, an idle connection closed first), header
// limits, Expect: 100-continue, HEAD, pipelining, SIGTERM with idle connections. Raw sockets where a client
// library would hide what is tested.
#include "server_fixture.hpp"

namespace {

using namespace server_test;

const std::string kLivez = "GET /livez HTTP/1.1\r\nHost: x\r\n\r\n";

std::string planRequest(const json& body) {
  const std::string text = body.dump();
  return "POST /v1/plan HTTP/1.1\r\nHost: x\r\nContent-Type: application/json\r\nContent-Length: " +
         std::to_string(text.size()) + "\r\n\r\n" + text;
}

class TransportTest : public ServerTest {};

// Connections that trickle a request a byte at a time are answered 408 once they fall behind the read
// deadline (here 2 s + 1 s per 16 KiB), and closed; plans on another connection never wait for them.
TEST_F(TransportTest, ATrickleIsAnswered408AndPlansDoNotWaitForIt) {
  auto& s = start({"--read-deadline-s", "2", "--http-threads", "1", "--threads", "1"});
  std::vector<std::unique_ptr<RawConnection>> tricklers;
  for (int i = 0; i < 30; ++i) tricklers.push_back(std::make_unique<RawConnection>(s.port()));
  const std::string slow =
      "POST /v1/plan HTTP/1.1\r\nHost: x\r\nContent-Type: application/json\r\nContent-Length: 100\r\n";
  std::atomic<bool> done{false};
  std::thread trickle([&] {
    for (std::size_t k = 0; k < slow.size() && !done; ++k) {
      for (auto& t : tricklers) t->send(slow.substr(k, 1));
      std::this_thread::sleep_for(100ms);
    }
  });
  auto c = s.client();
  json req = request("plan_free_space.json");
  req["options"]["tree"] = "none";
  const auto t0 = std::chrono::steady_clock::now();
  int plans = 0;
  double worst = 0;
  while (std::chrono::steady_clock::now() - t0 < 3s) {
    const auto p0 = std::chrono::steady_clock::now();
    auto r = post(c, req);
    worst = std::max(worst, std::chrono::duration<double>(std::chrono::steady_clock::now() - p0).count());
    ASSERT_TRUE(r);
    EXPECT_EQ(r->status, 200);
    ++plans;
  }
  done = true;
  trickle.join();
  EXPECT_GT(plans, 10);
  EXPECT_LT(worst, 1.0) << "a plan waited behind trickling connections";
  for (auto& t : tricklers) {
    const std::string answer = t->readAnswer(3s);
    ASSERT_EQ(statusOf(answer), 408) << "received: " << t->received();
    EXPECT_NE(answer.find("application/problem+json"), std::string::npos);
    EXPECT_NE(answer.find("Connection: close"), std::string::npos);
    const json problem = json::parse(bodyOf(answer));
    expectValid("problem.schema.json", problem);
    EXPECT_EQ(problem["status"], 408);
    EXPECT_TRUE(t->closedWithin(3s));
  }
  // Their request lines never completed: no method or route is known.
  EXPECT_THAT(c.Get("/metrics")->body,
              ::testing::HasSubstr(R"({method="other",route="other",status="408"} 30)"));
}

// Keep-alive connections that sent a request and keep the connection (as a bridge does) wait without a
// thread: with one I/O thread and one planner, 500 of them do not delay a plan, and each can still be used.
TEST_F(TransportTest, IdleKeepAliveConnectionsCostNoThread) {
  auto& s = start({"--http-threads", "1", "--threads", "1"});
  std::vector<std::unique_ptr<RawConnection>> idle;
  for (int i = 0; i < 500; ++i) {
    idle.push_back(std::make_unique<RawConnection>(s.port()));
    ASSERT_TRUE(idle.back()->connected());
    ASSERT_TRUE(idle.back()->send(kLivez));
  }
  for (auto& c : idle) ASSERT_EQ(statusOf(c->readAnswer()), 200);
  auto c = s.client();
  EXPECT_EQ(post(c, request("plan_free_space.json"))->status, 200);
  // The 500 idle ones and this client's; the readiness probe's connection may not have been reaped yet.
  const double open = metric(c, "followahead_http_connections");
  EXPECT_GE(open, 501);
  EXPECT_LE(open, 502);
  for (auto& conn : idle) {
    ASSERT_TRUE(conn->send(kLivez));
    EXPECT_EQ(statusOf(conn->readAnswer()), 200);
  }
}

// At the connection cap an idle keep-alive connection is closed to make room; when none is idle, a new
// connection is answered 503 with Retry-After (problem+json) and closed: never left hanging.
TEST_F(TransportTest, TheConnectionCapClosesAnIdleOneElse503) {
  auto& s = start({"--max-connections", "10"});
  {
    std::vector<std::unique_ptr<RawConnection>> busy;  // each holds half a request: not idle
    for (int i = 0; i < 10; ++i) {
      busy.push_back(std::make_unique<RawConnection>(s.port()));
      ASSERT_TRUE(busy.back()->send("GET /livez HTTP/1.1\r\n"));
    }
    std::this_thread::sleep_for(200ms);
    RawConnection over(s.port());
    const std::string answer = over.readAnswer(5s);
    ASSERT_EQ(statusOf(answer), 503) << answer;
    EXPECT_NE(answer.find("Retry-After: 1"), std::string::npos) << answer;
    const json problem = json::parse(bodyOf(answer));
    expectValid("problem.schema.json", problem);
    EXPECT_EQ(problem["type"], "https://followahead.dev/problems/too-many-connections");
    EXPECT_TRUE(over.closedWithin(5s));
  }
  std::this_thread::sleep_for(200ms);  // the busy ones are closed by now
  std::vector<std::unique_ptr<RawConnection>> idle;
  for (int i = 0; i < 10; ++i) {
    idle.push_back(std::make_unique<RawConnection>(s.port()));
    ASSERT_TRUE(idle.back()->send(kLivez));
    ASSERT_EQ(statusOf(idle.back()->readAnswer()), 200) << i;
  }
  RawConnection newcomer(s.port());
  ASSERT_TRUE(newcomer.send(kLivez));
  EXPECT_EQ(statusOf(newcomer.readAnswer()), 200) << "an idle connection should have made room";
  EXPECT_TRUE(idle.front()->closedWithin(2s)) << "the oldest idle connection was not the one closed";
}

TEST_F(TransportTest, HeadersAboveTheLimitAre431) {
  auto& s = start();
  RawConnection c(s.port());
  ASSERT_TRUE(c.send("GET /livez HTTP/1.1\r\nHost: x\r\nX-Padding: " + std::string(9000, 'a') + "\r\n\r\n"));
  const std::string answer = c.readAnswer();
  ASSERT_EQ(statusOf(answer), 431) << answer;
  expectValid("problem.schema.json", json::parse(bodyOf(answer)));
}

TEST_F(TransportTest, AMalformedRequestIs400ProblemJson) {
  auto& s = start();
  RawConnection c(s.port());
  ASSERT_TRUE(c.send("GET /livez HTTP/1.1\r\nHost: x\r\nbroken header line\r\n\r\n"));
  const std::string answer = c.readAnswer();
  ASSERT_EQ(statusOf(answer), 400) << answer;
  expectValid("problem.schema.json", json::parse(bodyOf(answer)));
  RawConnection d(s.port());
  ASSERT_TRUE(d.send("GET nowhere HTTP/1.1\r\nHost: x\r\n\r\n"));  // not an origin-form target
  EXPECT_EQ(statusOf(d.readAnswer()), 400);
}

// A client that asks first (curl does for bodies over 1 KiB) gets 100 Continue, then its answer; one the
// server would refuse gets the refusal without sending its body.
TEST_F(TransportTest, ExpectContinueIsHonoured) {
  auto& s = start();
  const std::string grid = request("map_grid.json").dump();
  auto head = [&](const std::string& auth) {
    return "PUT /v1/maps/asked HTTP/1.1\r\nHost: x\r\nContent-Type: application/json\r\nExpect: "
           "100-continue\r\n" +
           auth + "Content-Length: " + std::to_string(grid.size()) + "\r\n\r\n";
  };
  RawConnection c(s.port());
  ASSERT_TRUE(c.send(head("Authorization: Bearer " + s.token() + "\r\n")));
  EXPECT_EQ(statusOf(c.readAnswer(5s)), 100);
  ASSERT_TRUE(c.send(grid));
  EXPECT_EQ(statusOf(c.readAnswer(5s)), 201);

  RawConnection refused(s.port());
  ASSERT_TRUE(refused.send(head("")));
  const std::string answer = refused.readAnswer(5s);
  EXPECT_EQ(statusOf(answer), 401) << answer;
  EXPECT_TRUE(refused.closedWithin(5s)) << "the unread body cannot be followed by another request";
}

TEST_F(TransportTest, HeadAnswersTheHeadersOfGet) {
  auto& s = start();
  RawConnection c(s.port());
  ASSERT_TRUE(c.send("HEAD /v1/info HTTP/1.1\r\nHost: x\r\n\r\n"));
  const std::string head = c.readUntil("\r\n\r\n");
  EXPECT_EQ(statusOf(head), 200) << head;
  EXPECT_THAT(head, ::testing::ContainsRegex("Content-Length: [1-9][0-9]*"));
  ASSERT_TRUE(c.send(kLivez));  // nothing but headers came: the next answer starts right after them
  const std::string both = c.readUntil(R"({"status":"alive"})");
  EXPECT_NE(both.find("\r\n\r\nHTTP/1.1 200 OK\r\n"), std::string::npos) << both;
}

TEST_F(TransportTest, PipelinedRequestsAreAnsweredInOrder) {
  auto& s = start();
  RawConnection c(s.port());
  json req = request("plan_free_space.json");
  req["options"]["tree"] = "none";
  ASSERT_TRUE(c.send(kLivez + planRequest(req) + "GET /readyz HTTP/1.1\r\nHost: x\r\n\r\n"));
  EXPECT_EQ(bodyOf(c.readAnswer()), R"({"status":"alive"})");
  const std::string plan = c.readAnswer();
  EXPECT_EQ(statusOf(plan), 200);
  EXPECT_EQ(json::parse(bodyOf(plan))["status"], "ok");
  EXPECT_EQ(bodyOf(c.readAnswer()), R"({"status":"ready"})");
}

// SIGTERM does not wait for idle keep-alive connections (60 s by default): they are closed, a request in
// flight is answered, and the server exits 0.
TEST_F(TransportTest, SigtermClosesIdleConnectionsAndAnswersTheOneInFlight) {
  auto& s = start({"--max-expansions", "100000"});
  std::vector<std::unique_ptr<RawConnection>> idle;
  for (int i = 0; i < 50; ++i) {
    idle.push_back(std::make_unique<RawConnection>(s.port()));
    ASSERT_TRUE(idle.back()->send(kLivez));
    ASSERT_EQ(statusOf(idle.back()->readAnswer()), 200);
  }
  json slow = request("plan_free_space.json");
  slow["options"] = {
      {"method", "mcts_drl"}, {"expansions", 100000}, {"depth", 20}, {"deadline_ms", 800}, {"tree", "none"}};
  RawConnection inflight(s.port());
  ASSERT_TRUE(inflight.send(planRequest(slow)));
  std::this_thread::sleep_for(200ms);
  std::chrono::milliseconds took{};
  EXPECT_EQ(s.stop(SIGTERM, 5000ms, &took), 0) << s.log();
  const std::string answer = inflight.readAnswer(1s);
  EXPECT_EQ(statusOf(answer), 200);
  EXPECT_NE(answer.find("Connection: close"), std::string::npos);
  for (auto& c : idle) EXPECT_TRUE(c->closedWithin(100ms));
  EXPECT_LT(took.count(), 3000);
}

}  // namespace
