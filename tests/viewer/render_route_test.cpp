// The viewer's routes on the real fa-server binary over loopback HTTP: GET /v1/maps/{id}/image,
// POST /v1/plan/render, and the page's own files.
#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

// Eigen (through the planner headers) before httplib.h: httplib pulls in <resolv.h>, whose `_res` macro
// breaks Eigen's parameter names.
#include "../common/fa_server.hpp"
#include "followahead/io/plan_render.hpp"
#include "followahead/io/weights_io.hpp"
#include "test_weights.hpp"

#include <gtest/gtest.h>
#include <httplib.h>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

// The real fa-server on a loopback port (tests/common/fa_server.hpp), stopped with SIGTERM.
class ServerProcess {
 public:
  ServerProcess() {
    const fs::path dir = fs::path(FA_BINARY_DIR) / "tests" / "viewer";
    fs::create_directories(dir);
    const fs::path weights = dir / "render-route-qnet.json";
    followahead::io::writeWeightsFile(followahead::testing::randomTestWeights(), weights);
    fa_test::FaServerOptions o;
    o.weights = weights;
    o.maps = fs::path(FA_SOURCE_DIR) / "examples/maps";
    o.args = {"--threads", "2", "--no-access-log", "--log-level", "warn"};
    server_ = std::make_unique<fa_test::FaServer>(dir, o);
    if (!server_->ready()) ADD_FAILURE() << "fa-server did not become ready: " << server_->log();
  }
  ~ServerProcess() { server_->stop(); }
  int port() const { return server_->port(); }
  bool running() const { return server_->ready(); }

 private:
  std::unique_ptr<fa_test::FaServer> server_;
};

cv::Vec3b bgrOf(followahead::io::Rgb c) { return {c.b, c.g, c.r}; }

std::string readFile(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

class RenderRoute : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { server_ = new ServerProcess(); }
  static void TearDownTestSuite() {
    delete server_;
    server_ = nullptr;
  }
  void SetUp() override {
    ASSERT_TRUE(server_->running());
    client_ = std::make_unique<httplib::Client>("127.0.0.1", server_->port());
    client_->set_tcp_nodelay(true);
    client_->set_read_timeout(30, 0);
  }

  // A person walking +x towards the robot's position, the robot 1.5 m ahead: in the middle of the house.
  static json planBody(const std::string& map_id) {
    json history = json::array();
    for (int i = 0; i < 5; ++i) history.push_back({{"t", 0.5 * i}, {"x", -3.0 + 0.3 * i}, {"y", 1.0}});
    json body = {{"robot", {{"x", -0.3}, {"y", 1.0}, {"theta", 0.0}}},
                 {"human", {{"history", history}}},
                 {"options", {{"expansions", 200}}}};
    if (!map_id.empty()) body["map"] = {{"id", map_id}};
    return body;
  }

  static ServerProcess* server_;
  std::unique_ptr<httplib::Client> client_;
};
ServerProcess* RenderRoute::server_ = nullptr;

TEST_F(RenderRoute, MapImageIsTheGridOnePixelPerCell) {
  auto info = client_->Get("/v1/maps/aws_small_house");
  ASSERT_TRUE(info);
  ASSERT_EQ(info->status, 200) << info->body;
  const json listing = json::parse(info->body);

  auto r = client_->Get("/v1/maps/aws_small_house/image");
  ASSERT_TRUE(r);
  ASSERT_EQ(r->status, 200) << r->body;
  EXPECT_EQ(r->get_header_value("Content-Type"), "image/png");
  const std::vector<std::uint8_t> bytes(r->body.begin(), r->body.end());
  const cv::Mat img = cv::imdecode(bytes, cv::IMREAD_UNCHANGED);
  ASSERT_FALSE(img.empty());
  EXPECT_EQ(img.type(), CV_8UC1);
  EXPECT_EQ(img.cols, listing["width"].get<int>());
  EXPECT_EQ(img.rows, listing["height"].get<int>());
  EXPECT_DOUBLE_EQ(std::stod(r->get_header_value("X-Map-Resolution")), listing["resolution"].get<double>());
  EXPECT_DOUBLE_EQ(std::stod(r->get_header_value("X-Map-Origin-X")), listing["origin"]["x"].get<double>());
  EXPECT_DOUBLE_EQ(std::stod(r->get_header_value("X-Map-Origin-Y")), listing["origin"]["y"].get<double>());
  // map_server's trinary colours only.
  for (int v = 0; v < 256; ++v) {
    cv::Mat eq = img == v;
    if (cv::countNonZero(eq) > 0) {
      EXPECT_TRUE(v == 0 || v == 205 || v == 254) << "grey level " << v;
    }
  }
}

TEST_F(RenderRoute, OctoMapImageIsItsCollisionSlice) {
  auto r = client_->Get("/v1/maps/geb079/image");
  ASSERT_TRUE(r);
  ASSERT_EQ(r->status, 200) << r->body;
  const cv::Mat img =
      cv::imdecode(std::vector<std::uint8_t>(r->body.begin(), r->body.end()), cv::IMREAD_UNCHANGED);
  ASSERT_FALSE(img.empty());
  EXPECT_GT(cv::countNonZero(img == 0), 0) << "the slice has obstacles";
}

TEST_F(RenderRoute, PlanPictureHasTheMapsAspectRatioAndTheGoalStarAtTheGoal) {
  const json listing = json::parse(client_->Get("/v1/maps/aws_small_house")->body);
  const std::string body = planBody("aws_small_house").dump();

  auto plan = client_->Post("/v1/plan", body, "application/json");
  ASSERT_TRUE(plan);
  ASSERT_EQ(plan->status, 200) << plan->body;
  const json answer = json::parse(plan->body);
  ASSERT_EQ(answer["status"], "ok") << plan->body;

  auto r = client_->Post("/v1/plan/render", body, "application/json");
  ASSERT_TRUE(r);
  ASSERT_EQ(r->status, 200) << r->body;
  EXPECT_EQ(r->get_header_value("Content-Type"), "image/png");
  EXPECT_EQ(r->get_header_value("X-Plan-Status"), "ok");
  const cv::Mat img =
      cv::imdecode(std::vector<std::uint8_t>(r->body.begin(), r->body.end()), cv::IMREAD_COLOR);
  ASSERT_FALSE(img.empty());
  cv::imwrite(std::string(FA_BINARY_DIR) + "/tests/viewer/render_route_house.png", img);

  const int w = listing["width"], h = listing["height"];
  EXPECT_NEAR(double(img.cols) / img.rows, double(w) / h, 1.0 / std::min(img.cols, img.rows));

  // The goal of the JSON answer (same body, deterministic method), through the map's geometry.
  const double res = listing["resolution"], ox = listing["origin"]["x"], oy = listing["origin"]["y"];
  const double gx = answer["goal"]["x"], gy = answer["goal"]["y"];
  const double px = (gx - ox) / res * (double(img.cols) / w);
  const double py = img.rows - (gy - oy) / res * (double(img.rows) / h);
  ASSERT_TRUE(px >= 0 && py >= 0 && px < img.cols && py < img.rows);
  EXPECT_EQ(img.at<cv::Vec3b>(int(py), int(px)), bgrOf(followahead::io::kGoalColor))
      << "at " << px << "," << py;
}

TEST_F(RenderRoute, FreeSpacePlansRenderToo) {
  auto r = client_->Post("/v1/plan/render?max_size=900&min_size=500&legend=0", planBody("").dump(),
                         "application/json");
  ASSERT_TRUE(r);
  ASSERT_EQ(r->status, 200) << r->body;
  const cv::Mat img =
      cv::imdecode(std::vector<std::uint8_t>(r->body.begin(), r->body.end()), cv::IMREAD_COLOR);
  ASSERT_FALSE(img.empty());
  EXPECT_EQ(std::max(img.cols, img.rows), 500);
  cv::Mat star;
  cv::inRange(img, bgrOf(followahead::io::kGoalColor), bgrOf(followahead::io::kGoalColor), star);
  EXPECT_GT(cv::countNonZero(star), 30);
}

TEST_F(RenderRoute, BadRequestsGetTheSameProblemsAsPlan) {
  json body = planBody("aws_small_house");
  body["options"]["depth"] = "six";
  for (const std::string& b : {body.dump(), std::string("{\"robot\": ")}) {
    auto plan = client_->Post("/v1/plan", b, "application/json");
    auto render = client_->Post("/v1/plan/render", b, "application/json");
    ASSERT_TRUE(plan && render);
    EXPECT_EQ(render->status, 400);
    EXPECT_EQ(render->status, plan->status);
    EXPECT_EQ(render->get_header_value("Content-Type"), "application/problem+json");
    const json a = json::parse(plan->body), c = json::parse(render->body);
    EXPECT_EQ(c["errors"], a["errors"]);
    EXPECT_EQ(c["detail"], a["detail"]);
  }
  auto unknown = client_->Post("/v1/plan/render", planBody("no_such_map").dump(), "application/json");
  ASSERT_TRUE(unknown);
  EXPECT_EQ(unknown->status, 404);
  auto text = client_->Post("/v1/plan/render", planBody("").dump(), "text/plain");
  ASSERT_TRUE(text);
  EXPECT_EQ(text->status, 415);
  for (const char* query : {"max_size=huge", "max_size=100000", "legend=maybe"}) {
    auto bad_param =
        client_->Post(std::string("/v1/plan/render?") + query, planBody("").dump(), "application/json");
    ASSERT_TRUE(bad_param);
    EXPECT_EQ(bad_param->status, 400) << query;
    EXPECT_EQ(bad_param->get_header_value("Content-Type"), "application/problem+json");
  }
  auto get = client_->Get("/v1/plan/render");
  ASSERT_TRUE(get);
  EXPECT_EQ(get->status, 405);
  EXPECT_EQ(get->get_header_value("Allow"), "POST");
  auto no_map = client_->Get("/v1/maps/no_such_map/image");
  ASSERT_TRUE(no_map);
  EXPECT_EQ(no_map->status, 404);
  EXPECT_EQ(no_map->get_header_value("Content-Type"), "application/problem+json");
  auto bad_id = client_->Get("/v1/maps/..hidden/image");
  ASSERT_TRUE(bad_id);
  EXPECT_EQ(bad_id->status, 400);
}

TEST_F(RenderRoute, ThePageIsServedFromTheBinary) {
  auto root = client_->Get("/");
  ASSERT_TRUE(root);
  EXPECT_EQ(root->status, 302);
  EXPECT_EQ(root->get_header_value("Location"), "/viewer/");
  auto index = client_->Get("/viewer/");
  ASSERT_TRUE(index);
  ASSERT_EQ(index->status, 200);
  EXPECT_EQ(index->get_header_value("Content-Type"), "text/html; charset=utf-8");
  const fs::path src = fs::path(FA_SOURCE_DIR) / "server" / "viewer";
  EXPECT_EQ(index->body, readFile(src / "index.html"));
  for (const char* name : {"viewer.js", "viewer.css"}) {
    auto r = client_->Get(std::string("/viewer/") + name);
    ASSERT_TRUE(r);
    ASSERT_EQ(r->status, 200) << name;
    EXPECT_EQ(r->body, readFile(src / name)) << name << ": the embedded copy is stale";
  }
  for (const char* path :
       {"/viewer/README.md", "/viewer/../CMakeLists.txt", "/viewer/%2e%2e/CMakeLists.txt"}) {
    auto r = client_->Get(path);
    ASSERT_TRUE(r) << path;
    EXPECT_EQ(r->status, 404) << path;
  }
}

}  // namespace
