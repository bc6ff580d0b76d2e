// Who may change maps: every write route without, with a wrong and with the right token; a server without a
// token refuses writes unless --allow-anonymous-writes; plans and reads need no credential. And TLS.
#include <cstdlib>
#include <functional>
#include <set>

#include "server_fixture.hpp"

namespace {

using namespace server_test;

// One write: PUT in each body format, and DELETE of an example map; `success` is its status with the token.
struct Write {
  const char* name;
  std::function<httplib::Result(httplib::Client&, const httplib::Headers&)> send;
  int success;
};

std::vector<Write> writeRoutes() {
  const std::string grid = readFile(fs::path(FA_SOURCE_DIR) / "examples/requests/map_grid.json");
  const std::string pgm = readFile(fs::path(FA_SOURCE_DIR) / "examples/maps/aws_bookstore.pgm");
  const std::string png = readFile(fs::path(FA_SOURCE_DIR) / "examples/maps/aws_small_warehouse.png");
  const std::string bt = readFile(fs::path(FA_SOURCE_DIR) / "examples/maps/geb079.bt");
  return {
      {"PUT grid JSON",
       [grid](httplib::Client& c, const httplib::Headers& h) {
         return c.Put("/v1/maps/w1", h, grid, "application/json");
       },
       201},
      {"PUT PGM",
       [pgm](httplib::Client& c, const httplib::Headers& h) {
         return c.Put("/v1/maps/w2?resolution=0.05", h, pgm, "image/x-portable-graymap");
       },
       201},
      {"PUT PNG",
       [png](httplib::Client& c, const httplib::Headers& h) {
         return c.Put("/v1/maps/w3?resolution=0.05", h, png, "image/png");
       },
       201},
      {"PUT OctoMap",
       [bt](httplib::Client& c, const httplib::Headers& h) {
         return c.Put("/v1/maps/w4?format=bt", h, bt, "application/octet-stream");
       },
       201},
      {"DELETE",
       [](httplib::Client& c, const httplib::Headers& h) { return c.Delete("/v1/maps/aws_bookstore", h); },
       204},
  };
}

httplib::Client plainClient(const ServerProcess& s) {
  httplib::Client c("127.0.0.1", s.port());
  c.set_read_timeout(30, 0);
  return c;
}

std::set<std::string> filesIn(const fs::path& dir) {
  std::set<std::string> names;
  for (const auto& e : fs::directory_iterator(dir)) names.insert(e.path().filename().string());
  return names;
}

class AuthTest : public ServerTest {};

TEST_F(AuthTest, EveryWriteRouteWantsTheToken) {
  auto& s = start();
  auto c = plainClient(s);
  const auto before = filesIn(dir_ / "maps");
  for (const Write& w : writeRoutes()) {
    SCOPED_TRACE(w.name);
    auto none = w.send(c, {});
    const json p = expectProblem(none, 401);
    EXPECT_EQ(p["type"], "https://followahead.dev/problems/unauthorized");
    EXPECT_EQ(none->get_header_value("WWW-Authenticate"), R"(Bearer realm="fa-server")");
    auto basic = w.send(c, {{"Authorization", "Basic dXNlcjpwYXNz"}});
    expectProblem(basic, 401);
    auto wrong = w.send(c, {{"Authorization", "Bearer " + s.token() + "x"}});
    expectProblem(wrong, 401);
    EXPECT_EQ(wrong->get_header_value("WWW-Authenticate"),
              R"(Bearer realm="fa-server", error="invalid_token")");
    auto prefix = w.send(c, {{"Authorization", "Bearer " + s.token().substr(0, s.token().size() - 1)}});
    expectProblem(prefix, 401);
    EXPECT_EQ(filesIn(dir_ / "maps"), before) << "a refused write changed the folder";
  }
  for (const Write& w : writeRoutes()) {
    SCOPED_TRACE(w.name);
    auto right = w.send(c, {{"Authorization", "Bearer " + s.token()}});
    ASSERT_TRUE(right);
    EXPECT_EQ(right->status, w.success) << right->body.substr(0, 300);
  }
  auto lower = c.Put("/v1/maps/w1", {{"Authorization", "bearer " + s.token()}},
                     request("map_grid.json").dump(), "application/json");
  EXPECT_EQ(lower->status, 200) << "the scheme is case-insensitive";
  EXPECT_THAT(s.log(), ::testing::Not(::testing::HasSubstr(s.token()))) << "the token was logged";
  EXPECT_THAT(c.Get("/metrics")->body,
              ::testing::HasSubstr(R"({method="PUT",route="/v1/maps/{id}",status="401"} 16)"));
}

TEST_F(AuthTest, PlansAndReadsNeedNoToken) {
  auto& s = start();
  auto c = plainClient(s);
  EXPECT_EQ(post(c, request("plan_house.json"))->status, 200);
  EXPECT_EQ(c.Get("/v1/maps")->status, 200);
  EXPECT_EQ(c.Get("/v1/maps/aws_small_house")->status, 200);
  EXPECT_EQ(c.Get("/v1/maps/aws_small_house/image")->status, 200);
  EXPECT_EQ(c.Post("/v1/plan/render", request("plan_house.json").dump(), "application/json")->status, 200);
  EXPECT_EQ(c.Get("/v1/info")->status, 200);
  EXPECT_EQ(c.Get("/metrics")->status, 200);
  EXPECT_EQ(json::parse(c.Get("/v1/info")->body)["map_writes"], true);
}

TEST_F(AuthTest, WithoutATokenMapsAreReadOnly) {
  auto o = options();
  o.write_token = false;
  server_ = std::make_unique<ServerProcess>(dir_, o);
  ASSERT_TRUE(server_->ready()) << server_->log();
  auto c = plainClient(*server_);
  for (const Write& w : writeRoutes()) {
    SCOPED_TRACE(w.name);
    const json p = expectProblem(w.send(c, {{"Authorization", "Bearer anything"}}), 403);
    EXPECT_EQ(p["type"], "https://followahead.dev/problems/forbidden");
    EXPECT_THAT(p["detail"].get<std::string>(), ::testing::HasSubstr("--write-token-file"));
  }
  EXPECT_EQ(post(c, request("plan_house.json"))->status, 200);
  EXPECT_EQ(json::parse(c.Get("/v1/info")->body)["map_writes"], false);
  EXPECT_THAT(server_->log(), ::testing::HasSubstr("map writes: off"));
}

TEST_F(AuthTest, AnonymousWritesOnlyWhenAllowed) {
  auto o = options({"--allow-anonymous-writes"});
  o.write_token = false;
  server_ = std::make_unique<ServerProcess>(dir_, o);
  ASSERT_TRUE(server_->ready()) << server_->log();
  auto c = plainClient(*server_);
  for (const Write& w : writeRoutes()) {
    SCOPED_TRACE(w.name);
    auto r = w.send(c, {});
    ASSERT_TRUE(r);
    EXPECT_EQ(r->status, w.success) << r->body.substr(0, 300);
  }
}

TEST_F(AuthTest, BadCredentialSettingsStopTheStart) {
  auto o = options({"--allow-anonymous-writes"});  // and a token file: contradictory
  server_ = std::make_unique<ServerProcess>(dir_, o);
  EXPECT_EQ(server_->exitCode(), 2);
  EXPECT_THAT(server_->log(), ::testing::HasSubstr("allow-anonymous-writes"));

  std::ofstream(dir_ / "empty-token") << "\n";
  o = options({"--write-token-file", (dir_ / "empty-token").string()});
  o.write_token = false;
  server_ = std::make_unique<ServerProcess>(dir_, o);
  EXPECT_EQ(server_->exitCode(), 2);
  EXPECT_THAT(server_->log(), ::testing::HasSubstr("is empty"));

  o = options({"--write-token-file", (dir_ / "missing-token").string()});
  o.write_token = false;
  server_ = std::make_unique<ServerProcess>(dir_, o);
  EXPECT_EQ(server_->exitCode(), 2);
  EXPECT_THAT(server_->log(), ::testing::HasSubstr("cannot be opened"));
}

TEST_F(AuthTest, TheTokenFileCanComeFromTheEnvironment) {
  std::ofstream(dir_ / "env-token") << "from-the-environment-0123456789\n";
  auto o = options();
  o.write_token = false;
  o.env = {{"FA_WRITE_TOKEN_FILE", (dir_ / "env-token").string()}};
  server_ = std::make_unique<ServerProcess>(dir_, o);
  ASSERT_TRUE(server_->ready()) << server_->log();
  auto c = plainClient(*server_);
  const std::string grid = request("map_grid.json").dump();
  expectProblem(c.Put("/v1/maps/e", grid, "application/json"), 401);
  EXPECT_EQ(c.Put("/v1/maps/e", {{"Authorization", "Bearer from-the-environment-0123456789"}}, grid,
                  "application/json")
                ->status,
            201);
}

// --tls-cert/--tls-key: the same API over HTTPS (a self-signed certificate made with the openssl command).
TEST_F(AuthTest, TlsServesTheApiOverHttps) {
  const fs::path cert = dir_ / "cert.pem", key = dir_ / "key.pem";
  const std::string make = "openssl req -x509 -newkey rsa:2048 -nodes -days 1 -subj /CN=127.0.0.1 -keyout " +
                           key.string() + " -out " + cert.string() + " > " + (dir_ / "openssl.log").string() +
                           " 2>&1";
  if (std::system(make.c_str()) != 0) GTEST_SKIP() << "openssl cannot make a certificate here";
  auto o = options({"--tls-cert", cert.string(), "--tls-key", key.string()});
  o.wait_ready = false;  // the helper's probe speaks plain HTTP
  server_ = std::make_unique<ServerProcess>(dir_, o);
  httplib::SSLClient tls("127.0.0.1", server_->port());
  tls.enable_server_certificate_verification(false);  // self-signed
  tls.set_bearer_token_auth(server_->token());
  int live = 0;
  for (int i = 0; i < 200 && live == 0; ++i) {
    if (auto r = tls.Get("/livez"))
      live = r->status;
    else
      std::this_thread::sleep_for(20ms);
  }
  ASSERT_EQ(live, 200) << server_->log();
  auto plan = tls.Post("/v1/plan", request("plan_free_space.json").dump(), "application/json");
  ASSERT_TRUE(plan);
  EXPECT_EQ(plan->status, 200);
  expectValid("plan-response.schema.json", json::parse(plan->body));
  auto put = tls.Put("/v1/maps/secure", request("map_grid.json").dump(), "application/json");
  ASSERT_TRUE(put);
  EXPECT_EQ(put->status, 201);
  httplib::Client plain("127.0.0.1", server_->port());
  plain.set_read_timeout(2, 0);
  auto refused = plain.Get("/livez");
  EXPECT_FALSE(refused && refused->status == 200) << "plain HTTP was answered on the TLS port";
  EXPECT_THAT(server_->log(), ::testing::HasSubstr("listening on https://"));
}

}  // namespace
