#include "followahead/octomap_world.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <memory>
#include <random>
#include <string>

#include <octomap/ColorOcTree.h>
#include <octomap/OcTree.h>

#include "followahead/io/octomap_io.hpp"

namespace followahead {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

const fs::path kGeb079 = fs::path(FA_SOURCE_DIR) / "examples" / "maps" / "geb079.bt";
constexpr double kRes = 0.1;

// A 6 x 6 m room of 0.1 m voxels, floor at z = 0 (occupied voxels just below it), known-free air up to 2 m:
// - a low table x 2.0..2.5, y 3.0..5.0, z 0.3..0.7 (blocks the robot, not its view);
// - a tall wall x 3.5..3.6, y 0..2.0, z 0..2.0 (blocks both);
// - a person-sized column x 1.0..1.1, y 1.0..1.1, z 0..1.8 (the person, as the sensor saw them);
// - a cable x 1.5..1.6, y 4.5..4.6 at z 0..0.1 (below floor clearance) and a lamp x 1.5..1.6, y 2.5..2.6 at
//   z 1.5..1.6 (above the robot);
// - a hole x 5..6, y 5..6 with no voxels, except one free voxel at z 1.5..1.6 over x 5.7..5.8, y 5.7..5.8.
std::shared_ptr<octomap::OcTree> buildRoom() {
  auto tree = std::make_shared<octomap::OcTree>(kRes);
  const auto in = [](double v, double lo, double hi) { return v > lo && v < hi; };
  for (int i = 0; i < 60; ++i) {
    for (int j = 0; j < 60; ++j) {
      const double x = (i + 0.5) * kRes, y = (j + 0.5) * kRes;  // voxel centres, never on boundaries
      if (x > 5.0 && y > 5.0) {
        continue;
      }
      for (int k = -1; k < 20; ++k) {
        const double z = (k + 0.5) * kRes;
        const bool occupied = k < 0 || (in(x, 2.0, 2.5) && in(y, 3.0, 5.0) && in(z, 0.3, 0.7)) ||
                              (in(x, 3.5, 3.6) && in(y, 0.0, 2.0)) ||
                              (in(x, 1.0, 1.1) && in(y, 1.0, 1.1) && z < 1.8) ||
                              (in(x, 1.5, 1.6) && in(y, 4.5, 4.6) && z < 0.1) ||
                              (in(x, 1.5, 1.6) && in(y, 2.5, 2.6) && in(z, 1.5, 1.6));
        tree->updateNode(
            octomap::point3d(static_cast<float>(x), static_cast<float>(y), static_cast<float>(z)), occupied,
            /*lazy_eval=*/true);
      }
    }
  }
  tree->updateNode(octomap::point3d(5.75f, 5.75f, 1.55f), false, true);
  tree->updateInnerOccupancy();
  return tree;
}

Pose2D at(double x, double y) { return Pose2D{x, y, 0.0}; }

TEST(OctoMapWorld, SliceGeometryAndCellStates) {
  const OctoMapWorld w(buildRoom());  // floor_z 0, floor_clearance 0.1, robot_height 1.2
  const OccupancyGrid& s = w.slice();
  EXPECT_DOUBLE_EQ(s.info().resolution, kRes);
  EXPECT_EQ(s.info().width, 60);
  EXPECT_EQ(s.info().height, 60);
  EXPECT_NEAR(s.info().origin.x, 0.0, 1e-9);
  EXPECT_NEAR(s.info().origin.y, 0.0, 1e-9);
  EXPECT_EQ(s.cell(22, 40), CellState::Occupied);  // table
  EXPECT_EQ(s.cell(35, 10), CellState::Occupied);  // wall
  EXPECT_EQ(s.cell(10, 10), CellState::Occupied);  // the person's column
  EXPECT_EQ(s.cell(15, 45), CellState::Free);      // cable below floor clearance
  EXPECT_EQ(s.cell(15, 25), CellState::Free);      // lamp above the robot
  EXPECT_EQ(s.cell(5, 5), CellState::Free);
  EXPECT_EQ(s.cell(52, 52), CellState::Unknown);  // no voxels at all
  EXPECT_EQ(s.cell(57, 57), CellState::Unknown);  // only known above the robot: says nothing at robot height
  EXPECT_EQ(s.count(CellState::Occupied), 5u * 20u + 20u + 1u);
  EXPECT_EQ(s.count(CellState::Unknown), 100u);
  EXPECT_EQ(s.count(CellState::Free), 3600u - 121u - 100u);
  EXPECT_DOUBLE_EQ(w.checkStep(), 0.05);
  const WorldBounds b = w.bounds();
  EXPECT_NEAR(b.min_x, 0.0, 1e-6);
  EXPECT_NEAR(b.max_x, 6.0, 1e-6);
  EXPECT_NEAR(b.max_y, 6.0, 1e-6);
  EXPECT_GT(w.memoryBytes(), w.tree().memoryUsage());
}

TEST(OctoMapWorld, LowTableBlocksMotionButNotSight) {
  const OctoMapWorld w(buildRoom());
  const SightConfig sight;  // sensor 1.0 m, torso 1.2 m, person radius 0.3 m
  EXPECT_DOUBLE_EQ(w.clearance(2.25, 4.05), 0.0);
  EXPECT_FALSE(w.segmentClear({1.85, 4.0}, {2.15, 4.0}, 0.2));  // a 0.3 m step onto the table
  EXPECT_FALSE(w.segmentClear({1.6, 4.0}, {1.9, 4.0}, 0.3));    // close enough to touch it
  EXPECT_TRUE(w.segmentClear({1.2, 4.0}, {1.5, 4.0}, 0.3));  // the cable below floor clearance is no obstacle
  EXPECT_TRUE(w.lineOfSight(at(1.0, 4.0), at(3.0, 4.0), sight));
  EXPECT_TRUE(w.lineOfSight(at(3.0, 4.0), at(1.0, 4.0), sight));
  // A sensor lower than the table top does not see over it.
  SightConfig low = sight;
  low.sensor_height = 0.45;  // voxel centres: a ray along a voxel boundary could fall either side
  low.person_height = 0.45;
  EXPECT_FALSE(w.lineOfSight(at(1.0, 4.0), at(3.0, 4.0), low));
}

TEST(OctoMapWorld, TallWallBlocksMotionAndSightInBothDirections) {
  const OctoMapWorld w(buildRoom());
  const SightConfig sight;
  EXPECT_FALSE(w.segmentClear({3.4, 1.0}, {3.7, 1.0}, 0.0));
  EXPECT_FALSE(w.lineOfSight(at(2.5, 1.0), at(4.5, 1.0), sight));
  // From the far side: a ray cast towards the target point instead of along B - A would miss the wall.
  EXPECT_FALSE(w.lineOfSight(at(4.5, 1.0), at(2.5, 1.0), sight));
  // Past the wall's end (y > 2) the view is open.
  EXPECT_TRUE(w.lineOfSight(at(2.5, 2.6), at(4.5, 2.6), sight));
  EXPECT_TRUE(w.lineOfSight(at(4.5, 2.6), at(2.5, 2.6), sight));
}

TEST(OctoMapWorld, ThePersonsOwnVoxelsDoNotOccludeAndOffMapIsInvisible) {
  const OctoMapWorld w(buildRoom());
  SightConfig sight;
  sight.person_radius = 0.3;
  // The ray to a person at (1.15, 1.05) enters the column at (1.0..1.1, 1.0..1.1) 0.1 m before reaching them.
  EXPECT_TRUE(w.lineOfSight(at(0.3, 0.3), at(1.15, 1.05), sight));
  sight.person_radius = 0.05;
  EXPECT_FALSE(w.lineOfSight(at(0.3, 0.3), at(1.15, 1.05), sight));
  sight.person_radius = 0.3;
  EXPECT_FALSE(w.lineOfSight(at(0.3, 0.3), at(7.0, 7.0), sight));
  EXPECT_TRUE(w.lineOfSight(at(0.5, 0.5), at(0.5, 0.5), sight));  // the same point
}

TEST(OctoMapWorld, UnknownIsFreeForMotionByDefaultAndAnObstacleOnRequest) {
  OctoMapWorldOptions o;
  const OctoMapWorld lenient(buildRoom(), o);
  EXPECT_NEAR(lenient.clearance(5.25, 5.25), (8.0 - std::sqrt(2.0)) * kRes,
              1e-6);  // 8 cells to the map's edge
  o.unknown_is_obstacle = true;
  const OctoMapWorld strict(buildRoom(), o);
  EXPECT_DOUBLE_EQ(strict.clearance(5.25, 5.25), 0.0);
  EXPECT_FALSE(strict.segmentClear({4.5, 5.25}, {5.2, 5.25}, 0.0));
  EXPECT_TRUE(lenient.segmentClear({4.5, 5.25}, {5.2, 5.25}, 0.0));
  // Sight ignores unknown space either way.
  EXPECT_TRUE(strict.lineOfSight(at(4.5, 4.5), at(5.5, 5.5), SightConfig{}));
}

TEST(OctoMapWorld, RejectsBadInput) {
  EXPECT_THROW(OctoMapWorld(nullptr), std::invalid_argument);
  OctoMapWorldOptions o;
  o.robot_height = 0.05;  // below the floor clearance
  EXPECT_THROW(OctoMapWorld(buildRoom(), o), std::invalid_argument);
  EXPECT_THROW(OctoMapWorld(std::make_shared<octomap::OcTree>(0.1)), std::invalid_argument);  // empty tree
}

TEST(OctoMapIo, Geb079LoadsWithTheDocumentedContents) {
  const std::shared_ptr<octomap::OcTree> tree = io::readOcTree(kGeb079);
  ASSERT_TRUE(tree);
  EXPECT_DOUBLE_EQ(tree->getResolution(), 0.08);
  std::size_t occupied = 0, free = 0;
  double occ_min_x = 1e9, occ_max_x = -1e9, occ_min_y = 1e9, occ_max_y = -1e9;
  for (auto it = tree->begin_leafs(), end = tree->end_leafs(); it != end; ++it) {
    if (tree->isNodeOccupied(*it)) {
      ++occupied;
      occ_min_x = std::min(occ_min_x, it.getX());
      occ_max_x = std::max(occ_max_x, it.getX());
      occ_min_y = std::min(occ_min_y, it.getY());
      occ_max_y = std::max(occ_max_y, it.getY());
    } else {
      ++free;
    }
  }
  EXPECT_EQ(occupied, 143729u);
  EXPECT_EQ(free, 284415u);
  EXPECT_NEAR(occ_min_x, -8.0, 0.1);
  EXPECT_NEAR(occ_max_x, 31.0, 0.1);
  EXPECT_NEAR(occ_min_y, -7.5, 0.1);
  EXPECT_NEAR(occ_max_y, 7.4, 0.1);

  // The scanned floor spreads over z -0.24..0.0 (laser noise), so slice from z = 0.1 up: floor_z -0.2, floor
  // clearance 0.3 m. The band's top is z = 1.0 m.
  OctoMapWorldOptions o;
  o.floor_z = -0.2;
  o.floor_clearance = 0.3;
  const OctoMapWorld w(tree, o);
  const WorldBounds b = w.bounds();
  EXPECT_LE(b.min_x, occ_min_x);
  EXPECT_GE(b.max_x, occ_max_x);
  EXPECT_LE(b.min_y, occ_min_y);
  EXPECT_GE(b.max_y, occ_max_y);
  const OccupancyGrid& s = w.slice();
  EXPECT_NEAR(s.info().width * 0.08, b.max_x - b.min_x, 1e-6);
  EXPECT_GT(s.count(CellState::Occupied), 1000u);
  EXPECT_GT(s.count(CellState::Free), s.count(CellState::Occupied));
  // There is room for a robot of radius 0.3 m somewhere, and walls stop the view across the building.
  std::size_t roomy = 0;
  for (int cy = 0; cy < s.info().height; ++cy) {
    for (int cx = 0; cx < s.info().width; ++cx) {
      const Eigen::Vector2d c = s.cellCenter(cx, cy);
      roomy += w.clearance(c.x(), c.y()) >= 0.3 ? 1 : 0;
    }
  }
  EXPECT_GT(roomy, 1000u);
}

class OctoMapFiles : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("fa_octomap_io_" + std::to_string(std::random_device{}()));
    fs::create_directories(dir_);
  }
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }
  static std::string readAll(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), {});
  }
  static std::string messageOf(const std::function<void()>& f) {
    try {
      f();
    } catch (const io::MapLoadError& e) {
      return e.what();
    }
    return "<no MapLoadError>";
  }
  fs::path dir_;
};

TEST_F(OctoMapFiles, BinaryFromMemoryMatchesTheFile) {
  const auto from_file = io::readOcTree(kGeb079);
  const auto from_bytes = io::readOcTreeBinary(readAll(kGeb079));
  EXPECT_EQ(from_bytes->size(), from_file->size());
  EXPECT_EQ(from_bytes->getNumLeafNodes(), from_file->getNumLeafNodes());
}

TEST_F(OctoMapFiles, FullOtFileRoundTripsAndOtherTreeTypesAreRefused) {
  const auto room = buildRoom();
  ASSERT_TRUE(room->write((dir_ / "room.ot").string()));
  const auto back = io::readOcTree(dir_ / "room.ot");
  EXPECT_EQ(back->size(), room->size());
  EXPECT_EQ(OctoMapWorld(back).slice().count(CellState::Occupied), 121u);

  octomap::ColorOcTree colour(0.1);
  colour.updateNode(octomap::point3d(0.05f, 0.05f, 0.05f), true);
  ASSERT_TRUE(colour.write((dir_ / "colour.ot").string()));
  EXPECT_THAT(messageOf([&] { io::readOcTree(dir_ / "colour.ot"); }), HasSubstr("ColorOcTree"));
}

TEST_F(OctoMapFiles, BadFilesGiveMapLoadErrors) {
  EXPECT_THAT(messageOf([&] { io::readOcTree(dir_ / "missing.bt"); }), HasSubstr("missing.bt"));
  std::ofstream(dir_ / "map.pcd") << "x";
  EXPECT_THAT(messageOf([&] { io::readOcTree(dir_ / "map.pcd"); }), HasSubstr(".pcd"));
  std::ofstream(dir_ / "junk.bt") << "this is not an octree\n";
  EXPECT_THAT(messageOf([&] { io::readOcTree(dir_ / "junk.bt"); }), HasSubstr("junk.bt"));
  std::ofstream(dir_ / "junk.ot") << "this is not an octree\n";
  EXPECT_THAT(messageOf([&] { io::readOcTree(dir_ / "junk.ot"); }), HasSubstr("junk.ot"));
  EXPECT_THROW(io::readOcTreeBinary(""), io::MapLoadError);
  const std::string bytes = readAll(kGeb079);
  EXPECT_THROW(io::readOcTreeBinary(bytes.substr(0, bytes.size() / 2)), io::MapLoadError);
  EXPECT_THROW(io::readOcTreeBinary(bytes.substr(0, 120)), io::MapLoadError);
}

}  // namespace
}  // namespace followahead
