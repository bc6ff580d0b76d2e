#include "followahead/io/map_io.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <random>
#include <string>
#include <vector>

#include <opencv2/imgcodecs.hpp>

namespace followahead::io {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

const fs::path kMaps = fs::path(FA_SOURCE_DIR) / "examples" / "maps";

// A fresh folder per test, under the system temp dir.
class TempDir {
 public:
  TempDir() {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    path_ = fs::temp_directory_path() /
            ("fa_map_io_" + std::string(info->name()) + "_" + std::to_string(std::random_device{}()));
    fs::remove_all(path_);
    fs::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  const fs::path& path() const { return path_; }

 private:
  fs::path path_;
};

void writeFile(const fs::path& p, const std::string& bytes) {
  std::ofstream out(p, std::ios::binary);
  out << bytes;
}

std::string readFile(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

// A binary PGM written by hand (not by the library under test): `rows` top to bottom.
std::string pgm(int w, int h, const std::vector<std::uint8_t>& pixels) {
  std::string s = "P5\n" + std::to_string(w) + " " + std::to_string(h) + "\n255\n";
  s.append(pixels.begin(), pixels.end());
  return s;
}

std::string messageOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const MapLoadError& e) {
    return e.what();
  }
  return "<no MapLoadError>";
}

struct MapCase {
  const char* id;
  int width, height;
  double origin_x, origin_y;
  std::size_t free, occupied, unknown;
};

// The counts of /work/shared/data/README.md's table (trinary, thresholds 0.65 / 0.196).
class RealMap : public ::testing::TestWithParam<MapCase> {};

TEST_P(RealMap, LoadsWithTheDocumentedSizeOriginAndCellCounts) {
  const MapCase& m = GetParam();
  const OccupancyGrid g = loadMapServerMap(kMaps / (std::string(m.id) + ".yaml"));
  EXPECT_EQ(g.info().width, m.width);
  EXPECT_EQ(g.info().height, m.height);
  EXPECT_DOUBLE_EQ(g.info().resolution, 0.05);
  EXPECT_DOUBLE_EQ(g.info().origin.x, m.origin_x);
  EXPECT_DOUBLE_EQ(g.info().origin.y, m.origin_y);
  EXPECT_DOUBLE_EQ(g.info().origin.theta, 0.0);
  EXPECT_EQ(g.count(CellState::Free), m.free);
  EXPECT_EQ(g.count(CellState::Occupied), m.occupied);
  EXPECT_EQ(g.count(CellState::Unknown), m.unknown);
  const WorldBounds b = g.bounds();
  EXPECT_NEAR(b.max_x - b.min_x, m.width * 0.05, 1e-9);
  EXPECT_NEAR(b.max_y - b.min_y, m.height * 0.05, 1e-9);
}

INSTANTIATE_TEST_SUITE_P(
    ExampleMaps, RealMap,
    ::testing::Values(MapCase{"willow_garage", 1165, 945, 0.0, 0.0, 549308, 13459, 538158},
                      MapCase{"aws_small_house", 500, 500, -12.5, -12.5, 63021, 3442, 183537},
                      MapCase{"aws_bookstore", 384, 384, -10.0, -10.0, 61884, 4954, 80618},
                      MapCase{"aws_small_warehouse", 286, 423, -7.0, -10.5, 93698, 3673, 23607},
                      MapCase{"turtlebot3_world", 384, 384, -10.0, -10.0, 7939, 795, 138722}),
    [](const auto& info) { return std::string(info.param.id); });

TEST(MapIo, WillowGarageCorridorIsFreeAndItsWallsBlock) {
  const OccupancyGrid g = loadMapServerMap(kMaps / "willow_garage.yaml");
  // The README's 2 m corridor along y ~ 17.5 from x ~ 11.8 to 51.6: a robot of radius 0.25 fits at x = 30.
  EXPECT_TRUE(g.poseClear(30.0, 17.5, 0.25));
  EXPECT_TRUE(g.lineOfSight({20.0, 17.5, 0.0}, {22.0, 17.5, 0.0}, SightConfig{}));
  EXPECT_FALSE(g.poseClear(30.0, 17.5, 2.0));  // wider than the corridor
}

TEST(MapIo, ImageRowZeroIsTheTopOfTheMap) {
  TempDir dir;
  // 3 x 2 image; top-left black (occupied), bottom-right 205 (unknown), the rest 254 (free).
  writeFile(dir.path() / "m.pgm", pgm(3, 2, {0, 254, 254, 254, 254, 205}));
  writeFile(dir.path() / "m.yaml",
            "image: m.pgm\nresolution: 0.5\norigin: [1.0, 2.0, 0.0]\nnegate: 0\n"
            "occupied_thresh: 0.65\nfree_thresh: 0.196\n");
  const OccupancyGrid g = loadMapServerMap(dir.path() / "m.yaml");
  ASSERT_EQ(g.info().width, 3);
  ASSERT_EQ(g.info().height, 2);
  EXPECT_EQ(g.cell(0, 1), CellState::Occupied);  // top row = largest y
  EXPECT_EQ(g.cell(2, 0), CellState::Unknown);
  EXPECT_EQ(g.cell(0, 0), CellState::Free);
  EXPECT_EQ(g.worldToCell(1.25, 2.75), Eigen::Vector2i(0, 1));
}

TEST(MapIo, NegateScaleAndRawModes) {
  TempDir dir;
  // One row: 0, 60, 100, 130, 200, 255.
  writeFile(dir.path() / "m.pgm", pgm(6, 1, {0, 60, 100, 130, 200, 255}));
  const auto load = [&](const std::string& extra) {
    writeFile(dir.path() / "m.yaml", "image: m.pgm\nresolution: 1\norigin: [0, 0, 0]\n" + extra);
    const OccupancyGrid g = loadMapServerMap(dir.path() / "m.yaml", GridOptions{false, false});
    std::string s;
    for (int i = 0; i < 6; ++i) {
      const CellState c = g.cell(i, 0);
      s += c == CellState::Free ? '.' : c == CellState::Occupied ? '#' : '?';
    }
    return s;
  };
  // p = (255 - v) / 255 = 1, .76, .61, .49, .22, 0
  EXPECT_EQ(load("negate: 0\n"), "##???.");
  EXPECT_EQ(load("mode: trinary\n"), "##???.");
  EXPECT_EQ(load("mode: scale\n"), "##???.");  // three states kept: in between is unknown
  // negate: p = v / 255 = 0, .24, .39, .51, .78, 1
  EXPECT_EQ(load("negate: 1\n"), ".???##");
  EXPECT_EQ(load("negate: true\n"), ".???##");
  // raw: v is the occupancy in percent: 0 free, 60 unknown, 100 occupied, above 100 unknown.
  EXPECT_EQ(load("mode: raw\n"), ".?#???");
  EXPECT_EQ(load("mode: raw\noccupied_thresh: 0.5\nfree_thresh: 0.1\n"), ".##???");
}

TEST(MapIo, ColourAndAlphaImagesAverageTheColourChannels) {
  TempDir dir;
  // BGRA PNG, 3 pixels: black (opaque), white (transparent), cyan-ish B=255 G=255 R=0 -> mean 170, p = 0.33.
  cv::Mat bgra(1, 3, CV_8UC4);
  bgra.at<cv::Vec4b>(0, 0) = {0, 0, 0, 255};
  bgra.at<cv::Vec4b>(0, 1) = {255, 255, 255, 0};
  bgra.at<cv::Vec4b>(0, 2) = {255, 255, 0, 255};
  ASSERT_TRUE(cv::imwrite((dir.path() / "c.png").string(), bgra));
  writeFile(dir.path() / "c.yaml", "image: c.png\nresolution: 0.1\norigin: [0, 0, 0]\n");
  const OccupancyGrid g = loadMapServerMap(dir.path() / "c.yaml");
  EXPECT_EQ(g.cell(0, 0), CellState::Occupied);
  EXPECT_EQ(g.cell(1, 0), CellState::Free);  // alpha is not averaged in (trinary)
  EXPECT_EQ(g.cell(2, 0), CellState::Unknown);
  writeFile(dir.path() / "c.yaml", "image: c.png\nresolution: 0.1\norigin: [0, 0, 0]\nmode: scale\n");
  EXPECT_EQ(loadMapServerMap(dir.path() / "c.yaml").cell(1, 0), CellState::Unknown);  // transparent in scale
}

TEST(MapIo, ImageBytesGiveTheSameGridAsTheFile) {
  const MapYaml y = readMapYaml(kMaps / "aws_small_warehouse.yaml");
  EXPECT_EQ(y.image, kMaps / "aws_small_warehouse.png");
  const OccupancyGrid from_file = loadMapServerMap(kMaps / "aws_small_warehouse.yaml");
  const OccupancyGrid from_bytes = gridFromImageBytes(readFile(y.image), y);
  ASSERT_EQ(from_bytes.info().width, from_file.info().width);
  ASSERT_EQ(from_bytes.info().height, from_file.info().height);
  for (int cy = 0; cy < from_file.info().height; ++cy) {
    for (int cx = 0; cx < from_file.info().width; ++cx) {
      ASSERT_EQ(from_bytes.cell(cx, cy), from_file.cell(cx, cy)) << cx << ", " << cy;
    }
  }
  EXPECT_THAT(messageOf([&] { gridFromImageBytes("definitely not an image", y); }), HasSubstr("decode"));
  EXPECT_THROW(gridFromImageBytes("", y), MapLoadError);
}

TEST(MapIo, ImageBytesAreSizedFromTheHeaderBeforeDecoding) {
  MapYaml y;
  // A 33-byte PNG signature + IHDR declaring 60000 x 60000: OpenCV would allocate 3.6 GB before reading.
  std::string png("\x89PNG\r\n\x1a\n\0\0\0\x0dIHDR\0\0\xea\x60\0\0\xea\x60\x08\0\0\0\0\0\0\0\0", 33);
  EXPECT_THAT(messageOf([&] { gridFromImageBytes(png, y); }), HasSubstr("60000 x 60000 pixels"));
  EXPECT_THAT(messageOf([&] { gridFromImageBytes("P5\n# comment\n70000 70000\n255\n", y); }),
              HasSubstr("70000 x 70000 pixels"));
  // A smaller limit is honoured: a real 4 x 2 PGM passes at 8 pixels and fails at 7.
  const std::string pgm("P5 4 2 255\n\xfe\xfe\0\0\xfe\xfe\0\0", 19);
  EXPECT_EQ(gridFromImageBytes(pgm, y, {}, 8).info().width, 4);
  EXPECT_THAT(messageOf([&] { gridFromImageBytes(pgm, y, {}, 7); }), HasSubstr("at most 7 pixels"));
  // Headers OpenCV's netpbm reader would decline fall through to other codecs: refused here instead.
  EXPECT_THAT(messageOf([&] {
                gridFromImageBytes(std::string("P5\x8a"
                                               "16 16\n255\n",
                                               13),
                                   y);
              }),
              HasSubstr("not a PNG or PGM"));
  EXPECT_THAT(messageOf([&] { gridFromImageBytes("P5 \n255\n", y); }), HasSubstr("no width and height"));
  EXPECT_THAT(messageOf([&] { gridFromImageBytes(std::string("\x89PNG\r\n\x1a\n\0\0\0\x0dIHDX", 16), y); }),
              HasSubstr("IHDR"));
}

TEST(MapIo, SaveThenLoadRoundTripsCellsAndRotatedOrigin) {
  TempDir dir;
  GridInfo info;
  info.resolution = 0.025;
  info.width = 7;
  info.height = 5;
  info.origin = {-1.25, 3.5, 0.3};
  std::vector<CellState> cells(35);
  for (std::size_t i = 0; i < cells.size(); ++i) {
    cells[i] = static_cast<CellState>(i * 7 % 3);
  }
  const OccupancyGrid g(info, cells);
  saveMapServerMap(g, dir.path() / "saved.yaml");
  EXPECT_TRUE(fs::exists(dir.path() / "saved.pgm"));
  for (const auto& entry : fs::directory_iterator(dir.path())) {
    EXPECT_NE(entry.path().extension(), ".tmp") << entry.path();
  }
  const OccupancyGrid back = loadMapServerMap(dir.path() / "saved.yaml");
  EXPECT_EQ(back.info().width, 7);
  EXPECT_EQ(back.info().height, 5);
  EXPECT_DOUBLE_EQ(back.info().resolution, 0.025);
  EXPECT_DOUBLE_EQ(back.info().origin.x, -1.25);
  EXPECT_DOUBLE_EQ(back.info().origin.y, 3.5);
  EXPECT_DOUBLE_EQ(back.info().origin.theta, 0.3);
  for (int cy = 0; cy < 5; ++cy) {
    for (int cx = 0; cx < 7; ++cx) {
      EXPECT_EQ(back.cell(cx, cy), g.cell(cx, cy)) << cx << ", " << cy;
    }
  }
  // Saving again over the old files works (rename replaces).
  saveMapServerMap(back, dir.path() / "saved.yaml");
  EXPECT_THROW(saveMapServerMap(g, dir.path() / "no_such_dir" / "x.yaml"), MapLoadError);
}

TEST(MapIo, YamlErrorsNameTheFileAndTheField) {
  TempDir dir;
  writeFile(dir.path() / "m.pgm", pgm(1, 1, {254}));
  const fs::path y = dir.path() / "bad.yaml";
  const auto error = [&](const std::string& text) {
    writeFile(y, text);
    return messageOf([&] { loadMapServerMap(y); });
  };
  const std::string ok_origin = "origin: [0, 0, 0]\n";
  EXPECT_THAT(error("image: m.pgm\n" + ok_origin), HasSubstr("field 'resolution': missing"));
  EXPECT_THAT(error("image: m.pgm\nresolution: -0.05\n" + ok_origin), HasSubstr("field 'resolution'"));
  EXPECT_THAT(error("image: m.pgm\nresolution: fine\n" + ok_origin), HasSubstr("field 'resolution'"));
  EXPECT_THAT(error("image: m.pgm\nresolution: 0.05\norigin: [0, 0]\n"), HasSubstr("field 'origin'"));
  EXPECT_THAT(error("image: m.pgm\nresolution: 0.05\norigin: [0, x, 0]\n"), HasSubstr("field 'origin'"));
  EXPECT_THAT(error("resolution: 0.05\n" + ok_origin), HasSubstr("field 'image': missing"));
  EXPECT_THAT(error("image: nope.pgm\nresolution: 0.05\n" + ok_origin),
              HasSubstr("field 'image': no such file"));
  EXPECT_THAT(error("image: m.pgm\nresolution: 0.05\n" + ok_origin + "mode: fancy\n"),
              HasSubstr("field 'mode'"));
  EXPECT_THAT(error("image: m.pgm\nresolution: 0.05\n" + ok_origin + "negate: 2\n"),
              HasSubstr("field 'negate'"));
  EXPECT_THAT(error("image: m.pgm\nresolution: 0.05\n" + ok_origin + "occupied_thresh: 1.5\n"),
              HasSubstr("field 'occupied_thresh'"));
  EXPECT_THAT(
      error("image: m.pgm\nresolution: 0.05\n" + ok_origin + "occupied_thresh: 0.1\nfree_thresh: 0.3\n"),
      HasSubstr("field 'free_thresh'"));
  EXPECT_THAT(error("image: m.pgm\nresolution: [0.05\n"), HasSubstr("line "));
  EXPECT_THAT(error("- just\n- a list\n"), HasSubstr("mapping"));
  // Every message starts with the YAML file's path.
  EXPECT_THAT(error("image: m.pgm\n" + ok_origin), ::testing::StartsWith(y.string()));
  EXPECT_THAT(messageOf([&] { readMapYaml(dir.path() / "missing.yaml"); }),
              ::testing::AllOf(HasSubstr("missing.yaml"), HasSubstr("cannot open")));
  // A corrupt image names the image file.
  writeFile(dir.path() / "broken.pgm", "P5\n9 9\n255\nxx");
  EXPECT_THAT(error("image: broken.pgm\nresolution: 0.05\n" + ok_origin), HasSubstr("broken.pgm"));
  // An absolute image path is kept as is.
  writeFile(y, "image: " + (dir.path() / "m.pgm").string() + "\nresolution: 0.05\n" + ok_origin);
  EXPECT_EQ(readMapYaml(y).image, dir.path() / "m.pgm");
}

}  // namespace
}  // namespace followahead::io
