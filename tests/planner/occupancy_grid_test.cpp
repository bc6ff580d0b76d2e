#include "followahead/occupancy_grid.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "followahead/world.hpp"

namespace followahead {
namespace {

const double kSqrt2 = std::sqrt(2.0);

// A grid drawn as text the way a map image looks: the first string is the TOP row (largest y).
// '#' occupied, '.' free, '?' unknown.
OccupancyGrid drawGrid(const std::vector<std::string>& rows, double resolution = 1.0, Pose2D origin = {},
                       GridOptions options = {}) {
  GridInfo info;
  info.resolution = resolution;
  info.height = static_cast<int>(rows.size());
  info.width = static_cast<int>(rows.front().size());
  info.origin = origin;
  std::vector<CellState> cells(static_cast<std::size_t>(info.width * info.height));
  for (int r = 0; r < info.height; ++r) {
    const int cy = info.height - 1 - r;
    for (int cx = 0; cx < info.width; ++cx) {
      const char c = rows[static_cast<std::size_t>(r)][static_cast<std::size_t>(cx)];
      cells[static_cast<std::size_t>(cy * info.width + cx)] = c == '#'   ? CellState::Occupied
                                                              : c == '?' ? CellState::Unknown
                                                                         : CellState::Free;
    }
  }
  return OccupancyGrid(info, std::move(cells), options);
}

// A w x h free grid with the cells `pred(cx, cy)` occupied.
template <class Pred>
OccupancyGrid gridWhere(int w, int h, double res, Pred pred, GridOptions options = {}) {
  GridInfo info;
  info.resolution = res;
  info.width = w;
  info.height = h;
  std::vector<CellState> cells(static_cast<std::size_t>(w * h), CellState::Free);
  for (int cy = 0; cy < h; ++cy) {
    for (int cx = 0; cx < w; ++cx) {
      if (pred(cx, cy)) {
        cells[static_cast<std::size_t>(cy * w + cx)] = CellState::Occupied;
      }
    }
  }
  return OccupancyGrid(info, std::move(cells), options);
}

// True distance (metres) from (x, y) to the nearest blocking cell square or to the map's edge, by brute
// force.
double bruteForceDistance(const OccupancyGrid& g, double x, double y) {
  const GridInfo& in = g.info();
  const double r = in.resolution;
  double best = std::min({x - 0.0, y - 0.0, in.width * r - x, in.height * r - y});  // origin (0,0), yaw 0
  for (int cy = 0; cy < in.height; ++cy) {
    for (int cx = 0; cx < in.width; ++cx) {
      const CellState s = g.cell(cx, cy);
      if (s == CellState::Occupied || (s == CellState::Unknown && g.options().unknown_is_obstacle)) {
        const double dx = std::max({cx * r - x, 0.0, x - (cx + 1) * r});
        const double dy = std::max({cy * r - y, 0.0, y - (cy + 1) * r});
        best = std::min(best, std::hypot(dx, dy));
      }
    }
  }
  return best;
}

TEST(OccupancyGrid, ClearanceExactValuesAroundOneObstacle) {
  // 11 x 11 cells of 0.1 m, one occupied cell at (5, 5).
  const auto g = gridWhere(11, 11, 0.1, [](int cx, int cy) { return cx == 5 && cy == 5; });
  const auto at = [&](int cx, int cy) {
    const Eigen::Vector2d c = g.cellCenter(cx, cy);
    return g.clearance(c.x(), c.y());
  };
  EXPECT_DOUBLE_EQ(at(5, 5), 0.0);  // on the obstacle
  EXPECT_DOUBLE_EQ(at(5, 6), 0.0);  // 4-neighbour: centre distance 1 cell < sqrt(2)
  EXPECT_DOUBLE_EQ(at(6, 6), 0.0);  // 8-neighbour: centre distance sqrt(2)
  EXPECT_NEAR(at(5, 7), (2.0 - kSqrt2) * 0.1, 1e-6);
  EXPECT_NEAR(at(7, 7), (std::sqrt(8.0) - kSqrt2) * 0.1, 1e-6);
  EXPECT_NEAR(at(7, 6), (std::sqrt(5.0) - kSqrt2) * 0.1, 1e-6);
  EXPECT_NEAR(at(8, 6), (3.0 - kSqrt2) * 0.1,
              1e-6);  // obstacle sqrt(10) cells off, the frame beyond x = 1.1 only 3
  // Every point of a cell reads the same value (one lookup per query).
  EXPECT_FLOAT_EQ(static_cast<float>(g.clearance(0.701, 0.701)),
                  static_cast<float>(g.clearance(0.799, 0.799)));
}

TEST(OccupancyGrid, MapEdgeIsAnObstacleAndOutsideIsCollision) {
  const auto g = gridWhere(9, 9, 0.1, [](int, int) { return false; });
  const auto at = [&](int cx, int cy) {
    const Eigen::Vector2d c = g.cellCenter(cx, cy);
    return g.clearance(c.x(), c.y());
  };
  EXPECT_DOUBLE_EQ(at(0, 4), 0.0);                    // edge cell
  EXPECT_NEAR(at(1, 4), (2.0 - kSqrt2) * 0.1, 1e-6);  // two cells from the frame outside
  EXPECT_NEAR(at(4, 4), (5.0 - kSqrt2) * 0.1, 1e-6);  // centre: 5 cells to the frame
  EXPECT_DOUBLE_EQ(g.clearance(-0.01, 0.45), 0.0);
  EXPECT_DOUBLE_EQ(g.clearance(0.45, 0.91), 0.0);
  EXPECT_DOUBLE_EQ(g.clearance(std::nan(""), 0.4), 0.0);
  EXPECT_DOUBLE_EQ(g.clearance(1e300, -1e300), 0.0);
  EXPECT_FALSE(g.poseClear(-0.01, 0.45, 0.0));
  // Driving off the map is a collision even in free space.
  EXPECT_TRUE(g.segmentClear({0.45, 0.45}, {0.55, 0.45}, 0.1));
  EXPECT_FALSE(g.segmentClear({0.45, 0.45}, {1.2, 0.45}, 0.0));
}

TEST(OccupancyGrid, ClearanceNeverExceedsTheTrueDistanceSoCloseRobotsCollide) {
  // Random obstacles; 20,000 random query points. A robot of radius r whose centre is closer than r to an
  // obstacle square (or the edge) must be reported as a collision.
  std::mt19937 rng(42);
  std::bernoulli_distribution occupied(0.04);
  std::vector<bool> occ(30 * 20);
  for (std::size_t i = 0; i < occ.size(); ++i) {
    occ[i] = occupied(rng);
  }
  const auto g =
      gridWhere(30, 20, 0.05, [&](int cx, int cy) { return occ[static_cast<std::size_t>(cy * 30 + cx)]; });
  std::uniform_real_distribution<double> ux(0.0, 1.5), uy(0.0, 1.0), ur(0.0, 0.3);
  int close = 0;
  for (int i = 0; i < 20000; ++i) {
    const double x = ux(rng), y = uy(rng), radius = ur(rng);
    const double truth = bruteForceDistance(g, x, y);
    ASSERT_LE(g.clearance(x, y), truth + 1e-6) << x << ", " << y;
    // ... and it falls short by at most clearanceError(): 1.5 sqrt(2) cells.
    ASSERT_GE(g.clearance(x, y), truth - g.clearanceError() - 1e-6) << x << ", " << y;
    if (truth < radius) {
      ++close;
      ASSERT_FALSE(g.poseClear(x, y, radius)) << x << ", " << y << " r " << radius;
    }
  }
  EXPECT_GT(close, 1000);  // the property was exercised
}

TEST(OccupancyGrid, ExactClearanceIsTheTrueDistanceUpToTheLimit) {
  std::mt19937 rng(7);
  std::bernoulli_distribution occupied(0.03);
  std::vector<bool> occ(40 * 30);
  for (std::size_t i = 0; i < occ.size(); ++i) {
    occ[i] = occupied(rng);
  }
  const auto g =
      gridWhere(40, 30, 0.05, [&](int cx, int cy) { return occ[static_cast<std::size_t>(cy * 40 + cx)]; });
  std::uniform_real_distribution<double> ux(-0.1, 2.1), uy(-0.1, 1.6), ul(0.0, 0.5);
  int exact = 0, above = 0;
  for (int i = 0; i < 20000; ++i) {
    const double x = ux(rng), y = uy(rng), limit = ul(rng);
    const double truth = std::max(0.0, bruteForceDistance(g, x, y));  // outside the map: 0
    const double got = g.exactClearance(x, y, limit);
    if (truth < limit) {
      ASSERT_NEAR(got, truth, 1e-9) << x << ", " << y << " limit " << limit;
      ++exact;
    } else {
      ASSERT_GE(got, limit - 1e-9) << x << ", " << y << " truth " << truth;
      ++above;
    }
  }
  EXPECT_GT(exact, 2000);
  EXPECT_GT(above, 2000);
}

TEST(OccupancyGrid, RobotJustTooCloseToAWallCollides) {
  // Wall along cx = 10 (x in [0.5, 0.55]) of a 0.05 m grid; a robot of radius 0.3 at 0.25 m from its face.
  const auto g = gridWhere(40, 40, 0.05, [](int cx, int) { return cx == 10; });
  EXPECT_FALSE(g.poseClear(0.55 + 0.25, 1.0, 0.3));
  EXPECT_FALSE(g.poseClear(0.55 + 0.299, 1.0, 0.3));
  EXPECT_TRUE(g.poseClear(0.55 + 0.45, 1.0, 0.3));  // 0.45 m is clear even after the margin
}

TEST(OccupancyGrid, ThinWallBlocksA30cmStepAndSight) {
  // 0.05 m cells, a one-cell wall at cx = 20 (x in [1.00, 1.05]) except a door at cy 30..39 (y 1.5..2.0).
  const auto g = gridWhere(40, 60, 0.05, [](int cx, int cy) { return cx == 20 && (cy < 30 || cy >= 40); });
  // A 0.3 m step straight through the wall, and an oblique one.
  EXPECT_FALSE(g.segmentClear({0.9, 0.5}, {1.2, 0.5}, 0.0));
  EXPECT_FALSE(g.segmentClear({0.9, 0.5}, {0.9 + 0.3 * std::cos(0.6), 0.5 + 0.3 * std::sin(0.6)}, 0.0));
  EXPECT_FALSE(g.segmentClear({0.9, 0.5}, {1.2, 0.5}, 0.2));
  // The same step through the door, with a robot radius that fits (door 0.5 m wide, robot 0.1 m).
  EXPECT_TRUE(g.segmentClear({0.88, 1.75}, {1.18, 1.75}, 0.1));
  EXPECT_FALSE(g.segmentClear({0.88, 1.75}, {1.18, 1.75}, 0.3));
  // Sight through the wall is blocked, through the door it is not.
  SightConfig sight;
  sight.person_radius = 0.1;
  EXPECT_FALSE(g.lineOfSight({0.5, 0.5, 0.0}, {1.6, 0.6, 0.0}, sight));
  EXPECT_TRUE(g.lineOfSight({0.5, 1.7, 0.0}, {1.6, 1.8, 0.0}, sight));
  EXPECT_TRUE(g.lineOfSight({0.5, 0.5, 0.0}, {0.9, 2.5, 0.0}, sight));  // same side of the wall
}

TEST(OccupancyGrid, DiagonalWallOneCellThickBlocksMotionAndSight) {
  // Anti-diagonal wall: cells with cx + cy == 41, 0.05 m cells. Neighbouring wall cells touch only at
  // corners, and the main diagonal passes exactly through those corners.
  const auto g = gridWhere(60, 60, 0.05, [](int cx, int cy) { return cx + cy == 41; });
  const Eigen::Vector2d a = g.cellCenter(18, 18);
  const Eigen::Vector2d b =
      a + Eigen::Vector2d(0.3, 0.3) / kSqrt2;  // a 0.3 m step through the corner (21, 21)
  EXPECT_FALSE(g.segmentClear(a, b, 0.0));
  SightConfig sight;
  sight.person_radius = 0.05;
  // Along the main diagonal the ray passes exactly through wall-cell corners; a plain 8-connected line would
  // step from (20, 20) to (21, 21) between the wall cells (21, 20) and (20, 21).
  const Eigen::Vector2d far = g.cellCenter(25, 25);
  EXPECT_FALSE(g.lineOfSight({a.x(), a.y(), 0.0}, {far.x(), far.y(), 0.0}, sight));
  // A slightly skewed ray passes through a wall cell.
  EXPECT_FALSE(g.lineOfSight({a.x() + 0.013, a.y(), 0.0}, {far.x(), far.y() + 0.021, 0.0}, sight));
  // Both ends on the same side: visible.
  const Eigen::Vector2d near = g.cellCenter(10, 25);
  EXPECT_TRUE(g.lineOfSight({a.x(), a.y(), 0.0}, {near.x(), near.y(), 0.0}, sight));
  // Parallel to the wall on one side (the line u + v = 38 in cells).
  const Eigen::Vector2d p0 = g.cellCenter(7, 30), p1 = g.cellCenter(30, 7);
  EXPECT_TRUE(g.lineOfSight({p0.x(), p0.y(), 0.0}, {p1.x(), p1.y(), 0.0}, sight));
}

TEST(OccupancyGrid, UnknownCellsBlockMotionButNotSightByDefault) {
  const std::vector<std::string> rows = {
      ".........", ".........", "....?....", "....?....", "....?....", ".........", ".........",
  };
  const Pose2D robot{1.5, 3.5, 0.0}, person{7.5, 3.5, 0.0};
  SightConfig sight;
  sight.person_radius = 0.5;
  {
    const auto g = drawGrid(rows);  // defaults: unknown_is_obstacle = true, unknown_occludes = false
    EXPECT_DOUBLE_EQ(g.clearance(4.5, 3.5), 0.0);
    EXPECT_FALSE(g.segmentClear({3.5, 3.5}, {5.5, 3.5}, 0.0));
    EXPECT_TRUE(g.lineOfSight(robot, person, sight));
    EXPECT_EQ(g.count(CellState::Unknown), 3u);
    EXPECT_EQ(g.count(CellState::Free), 60u);
  }
  {
    GridOptions o;
    o.unknown_is_obstacle = false;
    o.unknown_occludes = true;
    const auto g = drawGrid(rows, 1.0, {}, o);
    EXPECT_NEAR(g.clearance(4.5, 3.5), (4.0 - kSqrt2) * 1.0, 1e-6);  // only the frame, 4 cells away, counts
    EXPECT_TRUE(g.segmentClear({3.5, 3.5}, {5.5, 3.5}, 0.0));
    EXPECT_FALSE(g.lineOfSight(robot, person, sight));
  }
}

TEST(OccupancyGrid, PersonsOwnCellsDoNotOccludeButAPersonOffTheMapIsInvisible) {
  // The person stands on an occupied cell (the map saw them); a wall farther back.
  const std::vector<std::string> rows = {
      "..........",
      "......#...",
      "..........",
  };
  const Pose2D robot{0.5, 1.5, 0.0}, person{6.6, 1.5, 0.0};  // 0.1 m off the occupied cell's centre
  const auto g = drawGrid(rows);
  SightConfig sight;
  sight.person_radius = 0.3;
  EXPECT_TRUE(g.lineOfSight(robot, person, sight));
  sight.person_radius = 0.0;
  EXPECT_FALSE(g.lineOfSight(robot, person, sight));
  sight.person_radius = 0.3;
  // Standing behind the occupied cell, 1 m beyond: the cell is 1 m away, more than 0.3 m, so it occludes.
  EXPECT_FALSE(g.lineOfSight(robot, {7.5, 1.5, 0.0}, sight));
  EXPECT_FALSE(g.lineOfSight(robot, {10.5, 1.5, 0.0}, sight));  // off the map
  EXPECT_FALSE(g.lineOfSight(robot, {5.0, -0.1, 0.0}, sight));
  EXPECT_TRUE(g.lineOfSight(robot, {0.6, 1.6, 0.0}, sight));  // same cell
}

TEST(OccupancyGrid, RotatedOriginRoundTripsAndRotatesObstacles) {
  const Pose2D origin{2.0, -1.0, 0.5235987755982988};  // 30 degrees
  const std::vector<std::string> rows = {
      ".....",
      "..#..",
      ".....",
      ".....",
  };
  const auto g = drawGrid(rows, 0.5, origin, GridOptions{false, false});
  for (int cy = 0; cy < 4; ++cy) {
    for (int cx = 0; cx < 5; ++cx) {
      const Eigen::Vector2d c = g.cellCenter(cx, cy);
      EXPECT_EQ(g.worldToCell(c.x(), c.y()), Eigen::Vector2i(cx, cy));
    }
  }
  // Cell (0, 0)'s centre is half a cell along the rotated axes from the origin.
  const Eigen::Vector2d c00 = g.cellCenter(0, 0);
  const double c = std::cos(origin.theta), s = std::sin(origin.theta);
  EXPECT_NEAR(c00.x(), 2.0 + 0.25 * c - 0.25 * s, 1e-12);
  EXPECT_NEAR(c00.y(), -1.0 + 0.25 * s + 0.25 * c, 1e-12);
  // The obstacle is cell (2, 2); its centre is an obstacle, a point just outside the rotated map is too.
  const Eigen::Vector2d obstacle = g.cellCenter(2, 2);
  EXPECT_EQ(g.cell(2, 2), CellState::Occupied);
  EXPECT_DOUBLE_EQ(g.clearance(obstacle.x(), obstacle.y()), 0.0);
  EXPECT_DOUBLE_EQ(g.clearance(2.0 - 0.01 * c, -1.0 - 0.01 * s),
                   0.0);  // behind the origin along the grid's x
  // In the unrotated frame (2,2)'s centre would be at (3.25, 0.25): here that point reads another cell.
  EXPECT_NE(g.worldToCell(3.25, 0.25), Eigen::Vector2i(2, 2));
  // Sight along the grid row through the obstacle is blocked; along the row below it is not.
  const Eigen::Vector2d l = g.cellCenter(0, 2), r = g.cellCenter(4, 2);
  const Eigen::Vector2d l1 = g.cellCenter(0, 1), r1 = g.cellCenter(4, 1);
  SightConfig sight;
  sight.person_radius = 0.1;
  EXPECT_FALSE(g.lineOfSight({l.x(), l.y(), 0.0}, {r.x(), r.y(), 0.0}, sight));
  EXPECT_TRUE(g.lineOfSight({l1.x(), l1.y(), 0.0}, {r1.x(), r1.y(), 0.0}, sight));
  // Bounds are the axis-aligned box of the rotated rectangle (2.5 m x 2 m).
  const WorldBounds b = g.bounds();
  EXPECT_NEAR(b.min_x, 2.0 - 2.0 * s, 1e-12);
  EXPECT_NEAR(b.max_x, 2.0 + 2.5 * c, 1e-12);
  EXPECT_NEAR(b.min_y, -1.0, 1e-12);
  EXPECT_NEAR(b.max_y, -1.0 + 2.5 * s + 2.0 * c, 1e-12);
}

TEST(OccupancyGrid, FromOccupancyValuesUsesTheThresholds) {
  GridInfo info;
  info.resolution = 0.1;
  info.width = 8;
  info.height = 1;
  info.origin = {1.0, 2.0, 0.0};
  const std::vector<std::int8_t> data = {-1, 0, 19, 20, 65, 66, 100, -5};
  const auto g = OccupancyGrid::fromOccupancyValues(info, data);
  const CellState expected[] = {CellState::Unknown,  CellState::Free,    CellState::Free,
                                CellState::Unknown,  CellState::Unknown, CellState::Occupied,
                                CellState::Occupied, CellState::Unknown};
  for (int i = 0; i < 8; ++i) {
    EXPECT_EQ(g.cell(i, 0), expected[i]) << i;
  }
  EXPECT_EQ(g.count(CellState::Free), 2u);
  EXPECT_EQ(g.count(CellState::Occupied), 2u);
  EXPECT_EQ(g.count(CellState::Unknown), 4u);
  EXPECT_EQ(g.cell(-1, 0), CellState::Unknown);
  EXPECT_EQ(g.cell(8, 0), CellState::Unknown);
  const WorldBounds b = g.bounds();
  EXPECT_DOUBLE_EQ(b.min_x, 1.0);
  EXPECT_DOUBLE_EQ(b.max_x, 1.8);
  EXPECT_DOUBLE_EQ(b.min_y, 2.0);
  EXPECT_DOUBLE_EQ(b.max_y, 2.1);
  EXPECT_DOUBLE_EQ(g.checkStep(), 0.05);
  EXPECT_GE(g.memoryBytes(), 8u * (sizeof(CellState) + sizeof(float)));
  EXPECT_THROW(OccupancyGrid::fromOccupancyValues(info, {0, 0, 0, 0, 0, 0, 0, 101}), std::invalid_argument);
  EXPECT_THROW(OccupancyGrid::fromOccupancyValues(info, data, 0.1, 0.5), std::invalid_argument);
}

TEST(OccupancyGrid, RejectsBadGeometry) {
  GridInfo info;
  info.width = 3;
  info.height = 2;
  EXPECT_THROW(OccupancyGrid(info, std::vector<CellState>(5)), std::invalid_argument);
  info.resolution = 0.0;
  EXPECT_THROW(OccupancyGrid(info, std::vector<CellState>(6)), std::invalid_argument);
  info.resolution = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(OccupancyGrid(info, std::vector<CellState>(6)), std::invalid_argument);
  info.resolution = 0.05;
  info.width = 0;
  EXPECT_THROW(OccupancyGrid(info, std::vector<CellState>()), std::invalid_argument);
  info.width = 3;
  info.origin.x = std::numeric_limits<double>::infinity();
  EXPECT_THROW(OccupancyGrid(info, std::vector<CellState>(6)), std::invalid_argument);
  info.origin.x = 0.0;
  std::vector<CellState> bad(6, CellState::Free);
  bad[3] = static_cast<CellState>(7);
  EXPECT_THROW(OccupancyGrid(info, bad), std::invalid_argument);
}

TEST(OccupancyGrid, ClearanceDipsAtMostItsErrorAlongAMoveThatKeepsItsDistance) {
  EXPECT_NEAR(gridWhere(4, 4, 0.05, [](int, int) { return false; }).clearanceError(), 1.5 * kSqrt2 * 0.05,
              1e-12);
  std::mt19937 rng(7);
  std::bernoulli_distribution occupied(0.03);
  std::vector<bool> occ(30 * 20);
  for (std::size_t i = 0; i < occ.size(); ++i) {
    occ[i] = occupied(rng);
  }
  const auto g =
      gridWhere(30, 20, 0.05, [&](int cx, int cy) { return occ[static_cast<std::size_t>(cy * 30 + cx)]; });
  std::uniform_real_distribution<double> ux(0.0, 1.5), uy(0.0, 1.0), step(-0.1, 0.1);
  int dipped = 0, pairs = 0;
  for (int i = 0; i < 20000; ++i) {
    const double ax = ux(rng), ay = uy(rng), bx = ax + step(rng), by = ay + step(rng);
    if (bruteForceDistance(g, bx, by) < bruteForceDistance(g, ax, ay)) {
      continue;
    }
    ++pairs;
    dipped += g.clearance(bx, by) < g.clearance(ax, ay);
    ASSERT_GE(g.clearance(bx, by), g.clearance(ax, ay) - g.clearanceError() - 1e-6) << ax << ", " << ay;
  }
  EXPECT_GT(pairs, 5000);
  EXPECT_GT(dipped,
            100);  // the per-cell bound really is not monotone, which is why moveClear needs the error
}

TEST(World, MoveClearLetsARobotOutOfItsMarginButNeverDeeperOrIntoContact) {
  // Wall along cx = 10 (its face at x = 0.55); robot radius 0.3, margin radius 0.4.
  const auto g = gridWhere(60, 60, 0.05, [](int cx, int) { return cx == 10; });
  const double r = 0.3, margin = 0.4;
  auto at = [](double x) { return Eigen::Vector2d(x, 1.5); };
  // Where the clearance first reaches the margin radius: the edge of the margin.
  double edge = 0.55;
  while (g.clearance(edge, 1.5) < margin) {
    edge += 0.001;
  }
  // At the edge, the move straight away and the one along the wall are clear, the one towards it not.
  EXPECT_TRUE(g.moveClear(at(edge), at(edge + 0.3), margin, r));
  EXPECT_TRUE(g.moveClear(at(edge), {edge, 1.8}, margin, r));
  EXPECT_FALSE(g.moveClear(at(edge), at(edge - 0.1), margin, r));
  // Inside the margin (and out of contact): out is clear, deeper or along it is not.
  double inside = 0.55;
  while (g.clearance(inside, 1.5) < r + 0.05) {
    inside += 0.001;
  }
  ASSERT_LT(g.clearance(inside, 1.5), margin);
  EXPECT_FALSE(g.segmentClear(at(inside), at(inside + 0.3), margin));
  EXPECT_TRUE(g.moveClear(at(inside), at(inside + 0.3), margin, r));
  EXPECT_TRUE(g.moveClear(at(inside), {inside + 0.21, 1.71}, margin, r));  // out at 45 degrees
  EXPECT_FALSE(g.moveClear(at(inside), {inside, 1.8}, margin, r));
  EXPECT_FALSE(g.moveClear(at(inside), at(inside - 0.05), margin, r));
  // In contact: nothing is clear, not even out.
  const double touching = edge - 0.15;
  ASSERT_LT(g.clearance(touching, 1.5), r);
  EXPECT_FALSE(g.moveClear(at(touching), at(touching + 0.3), margin, r));
  // Well clear of the margin the rule is segmentClear's.
  EXPECT_FALSE(g.moveClear({0.55 + 0.6, 1.5}, {0.55 + 0.35, 1.6}, margin, r));
  // A move that ends farther out but passes a box's corner closer than the robot's radius is refused.
  const auto box =
      gridWhere(60, 60, 0.05, [](int cx, int cy) { return cx >= 20 && cx <= 22 && cy >= 20 && cy <= 22; });
  ASSERT_LT(box.clearance(0.6, 1.3), margin + box.clearanceError());
  ASSERT_GT(box.clearance(1.6, 1.4), box.clearance(0.6, 1.3));
  EXPECT_FALSE(box.moveClear({0.6, 1.3}, {1.6, 1.4}, margin, r));
  // Without a margin there is nothing to get out of.
  EXPECT_FALSE(g.moveClear(at(touching), at(touching + 0.3), r, r));
}

TEST(FreeSpace, HasNoObstaclesAndNoEdges) {
  const FreeSpace w;
  EXPECT_TRUE(std::isinf(w.clearance(1e6, -1e6)));
  EXPECT_TRUE(w.poseClear(0.0, 0.0, 10.0));
  EXPECT_TRUE(w.segmentClear({0.0, 0.0}, {100.0, -3.0}, 0.5));
  EXPECT_TRUE(w.moveClear({0.0, 0.0}, {100.0, -3.0}, 0.5, 0.3));
  EXPECT_EQ(w.clearanceError(), 0.0);
  EXPECT_FALSE(w.segmentClear({0.0, 0.0}, {std::nan(""), 0.0}, 0.5));
  EXPECT_TRUE(w.lineOfSight({0, 0, 0}, {5, 5, 0}, SightConfig{}));
  const WorldBounds b = w.bounds();
  EXPECT_TRUE(std::isinf(b.min_x) && b.min_x < 0 && std::isinf(b.max_y) && b.max_y > 0);
}

}  // namespace
}  // namespace followahead
