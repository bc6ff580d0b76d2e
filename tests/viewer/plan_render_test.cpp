// plan_render on real maps and real plans (the MCTS baseline, which needs no weights).
#include "followahead/io/plan_render.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <opencv2/imgcodecs.hpp>

#include "followahead/io/map_io.hpp"
#include "followahead/mcts.hpp"

namespace fa = followahead;
namespace io = followahead::io;

namespace {

const std::string kMaps = std::string(FA_SOURCE_DIR) + "/examples/maps/";

// Pictures are kept as test artefacts, for a person to look at.
void keep(const cv::Mat& img, const std::string& name) {
  cv::imwrite(std::string(FA_BINARY_DIR) + "/tests/viewer/" + name, img);
}

cv::Vec3b bgrOf(io::Rgb c) { return {c.b, c.g, c.r}; }

// The free cell farthest from any obstacle: a robot placed there has room for a whole tree.
fa::Pose2D roomiest(const fa::OccupancyGrid& grid) {
  fa::Pose2D best;
  double best_clear = -1;
  for (int cy = 0; cy < grid.info().height; cy += 2) {
    for (int cx = 0; cx < grid.info().width; cx += 2) {
      const Eigen::Vector2d c = grid.cellCenter(cx, cy);
      const double clear = grid.clearance(c.x(), c.y());
      if (std::isfinite(clear) && clear > best_clear) best_clear = clear, best = {c.x(), c.y(), 0.0};
    }
  }
  return best;
}

fa::PlanRequest walkBehind(const fa::Pose2D& robot) {
  fa::PlanRequest req;
  req.robot = robot;
  for (int i = 0; i < 5; ++i) req.history.push_back({0.5 * i, robot.x - 2.0 + 0.3 * i, robot.y, 0.0});
  return req;
}

fa::PlanResult planMcts(const fa::PlanRequest& req, const fa::World& world) {
  fa::Planner planner(nullptr);
  fa::SearchConfig config;
  config.method = fa::SearchMethod::Mcts;
  fa::StopCondition stop;
  stop.max_expansions = 300;
  return planner.plan(req, world, config, stop);
}

}  // namespace

TEST(PlanRender, GridPictureKeepsAspectRatioAndPutsTheGoalStarOnTheGoal) {
  const fa::OccupancyGrid grid = io::loadMapServerMap(kMaps + "aws_small_warehouse.yaml");
  const fa::PlanRequest req = walkBehind(roomiest(grid));
  const fa::PlanResult res = planMcts(req, grid);
  ASSERT_EQ(res.status, fa::PlanStatus::Ok) << res.reason;

  io::PixelTransform tf;
  const cv::Mat img = io::renderPlanImage(&grid, req, res, {}, &tf);
  ASSERT_EQ(img.type(), CV_8UC3);
  keep(img, "plan_render_warehouse.png");
  EXPECT_EQ(std::max(img.cols, img.rows), io::RenderOptions{}.min_size);  // 423 cells, enlarged
  const double map_aspect = double(grid.info().width) / grid.info().height;
  EXPECT_NEAR(double(img.cols) / img.rows, map_aspect, 1.0 / img.rows);

  const cv::Point2d g = tf.toPixel(res.goal.x, res.goal.y);
  EXPECT_EQ(img.at<cv::Vec3b>(int(g.y), int(g.x)), bgrOf(io::kGoalColor));
  // The robot is drawn where it stands, and the predicted person path is on the picture.
  const cv::Point2d r = tf.toPixel(req.robot.x, req.robot.y);
  EXPECT_EQ(img.at<cv::Vec3b>(int(r.y), int(r.x) - 2), bgrOf(io::kRobotColor));
  cv::Mat prediction;
  cv::inRange(img, bgrOf(io::kPredictionColor), bgrOf(io::kPredictionColor), prediction);
  EXPECT_GT(cv::countNonZero(prediction), 20);
}

TEST(PlanRender, CollisionEdgesAreRedNearWalls) {
  const fa::OccupancyGrid grid = io::loadMapServerMap(kMaps + "aws_small_house.yaml");
  // Beside a wall: walk a line in from the roomiest point until clearance drops below 0.5 m.
  fa::Pose2D robot = roomiest(grid);
  while (grid.clearance(robot.x + 0.05, robot.y) > 0.45) robot.x += 0.05;
  const fa::PlanRequest req = walkBehind(robot);
  const fa::PlanResult res = planMcts(req, grid);
  ASSERT_GT(res.stats.collisions, 0) << "the scene must produce pruned children";
  const cv::Mat img = io::renderPlanImage(&grid, req, res);
  keep(img, "plan_render_house_wall.png");
  cv::Mat red;
  cv::inRange(img, bgrOf(io::kCollisionColor), bgrOf(io::kCollisionColor), red);
  EXPECT_GT(cv::countNonZero(red), 0);
}

TEST(PlanRender, FreeSpaceGetsAWhiteCanvasAroundTheTree) {
  const fa::FreeSpace world;
  const fa::PlanRequest req = walkBehind({3.0, -2.0, 0.0});
  const fa::PlanResult res = planMcts(req, world);
  ASSERT_EQ(res.status, fa::PlanStatus::Ok);
  const std::vector<std::uint8_t> png = io::renderPlanPng(world, req, res);
  const cv::Mat img = cv::imdecode(png, cv::IMREAD_COLOR);
  ASSERT_FALSE(img.empty());
  keep(img, "plan_render_free_space.png");

  io::PixelTransform tf = io::planPixelTransform(nullptr, req, res, {});
  ASSERT_EQ(img.cols, tf.width);
  ASSERT_EQ(img.rows, tf.height);
  for (const auto& n : res.tree.nodes()) {
    const cv::Point2d p = tf.toPixel(n.robot.x, n.robot.y);
    EXPECT_TRUE(p.x > 0 && p.y > 0 && p.x < img.cols && p.y < img.rows) << n.robot.x << "," << n.robot.y;
  }
  const cv::Point2d g = tf.toPixel(res.goal.x, res.goal.y);
  EXPECT_EQ(img.at<cv::Vec3b>(int(g.y), int(g.x)), bgrOf(io::kGoalColor));
  EXPECT_EQ(img.at<cv::Vec3b>(img.rows - 2, img.cols - 2), cv::Vec3b(255, 255, 255));
}

TEST(PlanRender, GridPngIsOnePixelPerCellWithTheTopRowAtTheHighestY) {
  const fa::OccupancyGrid grid = io::loadMapServerMap(kMaps + "turtlebot3_world.yaml");
  const std::vector<std::uint8_t> png = io::renderGridPng(grid);
  const cv::Mat img = cv::imdecode(png, cv::IMREAD_UNCHANGED);
  ASSERT_EQ(img.type(), CV_8UC1);
  ASSERT_EQ(img.cols, grid.info().width);
  ASSERT_EQ(img.rows, grid.info().height);
  int checked = 0;
  for (int cy = 0; cy < grid.info().height; cy += 7) {
    for (int cx = 0; cx < grid.info().width; cx += 7) {
      const std::uint8_t want = grid.cell(cx, cy) == fa::CellState::Free       ? 254
                                : grid.cell(cx, cy) == fa::CellState::Occupied ? 0
                                                                               : 205;
      ASSERT_EQ(img.at<std::uint8_t>(grid.info().height - 1 - cy, cx), want) << cx << "," << cy;
      ++checked;
    }
  }
  EXPECT_GT(grid.count(fa::CellState::Occupied), 0u);
  EXPECT_GT(checked, 1000);
}

TEST(PlanRender, OptionsAreValidated) {
  io::RenderOptions bad;
  bad.max_size = 10;
  EXPECT_THROW(bad.validate(), std::invalid_argument);
  bad = {};
  bad.free_space_margin = std::nan("");
  EXPECT_THROW(bad.validate(), std::invalid_argument);
  EXPECT_NO_THROW(io::RenderOptions{}.validate());
}

TEST(PlanRender, OctoMapWorldsDrawTheirSlice) {
  // drawableGrid finds the 2D grid behind each kind of world.
  const fa::OccupancyGrid grid = io::loadMapServerMap(kMaps + "turtlebot3_world.yaml");
  EXPECT_EQ(io::drawableGrid(grid), &grid);
  EXPECT_EQ(io::drawableGrid(fa::FreeSpace{}), nullptr);
}
