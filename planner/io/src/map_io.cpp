#include "followahead/io/map_io.hpp"

#include <climits>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <iomanip>
#include <sstream>
#include <system_error>
#include <utility>
#include <vector>

#include <yaml-cpp/yaml.h>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

namespace followahead::io {
namespace {

[[noreturn]] void fail(const std::filesystem::path& file, const std::string& what) {
  throw MapLoadError(file.string() + ": " + what);
}

[[noreturn]] void failField(const std::filesystem::path& file, const std::string& field,
                            const std::string& what) {
  throw MapLoadError(file.string() + ": field '" + field + "': " + what);
}

bool isPnmSpace(char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\v' || c == '\f'; }

// Reads one decimal field of a netpbm header starting at `pos`, skipping whitespace and '#' comments.
// Returns -1 when there is no number there.
long long pnmHeaderNumber(const std::string& bytes, std::size_t& pos) {
  while (pos < bytes.size()) {
    if (isPnmSpace(bytes[pos])) {
      ++pos;
    } else if (bytes[pos] == '#') {
      while (pos < bytes.size() && bytes[pos] != '\n' && bytes[pos] != '\r') ++pos;
    } else {
      break;
    }
  }
  long long value = 0;
  std::size_t digits = 0;
  while (pos < bytes.size() && bytes[pos] >= '0' && bytes[pos] <= '9' && digits < 12) {
    value = value * 10 + (bytes[pos] - '0');
    ++pos;
    ++digits;
  }
  return digits == 0 ? -1 : value;
}

std::uint32_t bigEndian32(const std::string& bytes, std::size_t at) {
  std::uint32_t v = 0;
  for (std::size_t i = 0; i < 4; ++i) v = (v << 8) | static_cast<std::uint8_t>(bytes[at + i]);
  return v;
}

// Width and height from a PNG IHDR or a netpbm header, without decoding. Throws when the header is not one.
std::pair<long long, long long> imageHeaderSize(const std::string& bytes) {
  if (bytes.compare(0, 8, "\x89PNG\r\n\x1a\n", 8) == 0) {
    // The IHDR chunk must come first: length (13), "IHDR", width, height (big-endian).
    if (bytes.size() < 24 || bytes.compare(12, 4, "IHDR") != 0) {
      throw MapLoadError("map image: cannot decode: the PNG has no IHDR header");
    }
    return {bigEndian32(bytes, 16), bigEndian32(bytes, 20)};
  }
  // OpenCV's netpbm reader wants whitespace right after the magic; anything else would fall through to the
  // other codecs it links.
  if (bytes.size() >= 3 && bytes[0] == 'P' &&
      (bytes[1] == '2' || bytes[1] == '3' || bytes[1] == '5' || bytes[1] == '6') && isPnmSpace(bytes[2])) {
    std::size_t pos = 2;
    const long long w = pnmHeaderNumber(bytes, pos);
    const long long h = pnmHeaderNumber(bytes, pos);
    if (w < 0 || h < 0)
      throw MapLoadError("map image: cannot decode: the PGM/PPM header has no width and height");
    return {w, h};
  }
  throw MapLoadError("map image: cannot decode: not a PNG or PGM/PPM image");
}

double readNumber(const std::filesystem::path& file, const YAML::Node& node, const std::string& field) {
  if (!node.IsScalar()) {
    failField(file, field, "must be a number");
  }
  try {
    return node.as<double>();
  } catch (const YAML::Exception&) {
    failField(file, field, "must be a number, got '" + node.Scalar() + "'");
  }
}

// Classifies a map_server image (already decoded) into cells. Image row 0 is the top of the map (largest y),
// grid row 0 the bottom, so rows are flipped.
OccupancyGrid gridFromImage(const cv::Mat& decoded, const MapYaml& params, GridOptions options,
                            const std::string& source) {
  if (decoded.empty()) {
    throw MapLoadError(source + ": cannot decode the image (not a PGM/PNG/other OpenCV-readable image?)");
  }
  if (!(std::isfinite(params.resolution) && params.resolution > 0.0)) {
    throw MapLoadError(source + ": resolution must be a positive number");
  }
  if (!(params.free_thresh >= 0.0 && params.free_thresh <= params.occupied_thresh &&
        params.occupied_thresh <= 1.0)) {
    throw MapLoadError(source + ": need 0 <= free_thresh <= occupied_thresh <= 1");
  }
  cv::Mat img = decoded;
  if (img.depth() == CV_16U) {
    img.convertTo(img, CV_8U, 1.0 / 257.0);
  } else if (img.depth() != CV_8U) {
    throw MapLoadError(source + ": unsupported pixel depth (need 8 or 16 bits per channel)");
  }
  const int channels = img.channels();
  if (channels < 1 || channels > 4) {
    throw MapLoadError(source + ": unsupported channel count " + std::to_string(channels));
  }
  // Colour channels are averaged; an alpha channel (2 = grey + alpha, 4 = BGRA) is not part of the colour.
  const bool has_alpha = channels == 2 || channels == 4;
  const int colour_channels = has_alpha ? channels - 1 : channels;

  GridInfo info;
  info.resolution = params.resolution;
  info.width = img.cols;
  info.height = img.rows;
  info.origin = params.origin;
  std::vector<CellState> cells(static_cast<std::size_t>(img.cols) * static_cast<std::size_t>(img.rows));
  for (int r = 0; r < img.rows; ++r) {
    const std::uint8_t* px = img.ptr<std::uint8_t>(r);
    CellState* out =
        cells.data() + static_cast<std::size_t>(img.rows - 1 - r) * static_cast<std::size_t>(img.cols);
    for (int c = 0; c < img.cols; ++c, px += channels) {
      int sum = 0;
      for (int k = 0; k < colour_channels; ++k) {
        sum += px[k];
      }
      double v = static_cast<double>(sum) / colour_channels;
      if (params.negate) {
        v = 255.0 - v;
      }
      CellState s = CellState::Unknown;
      if (params.mode == MapMode::Raw) {
        // The value is the occupancy in percent; anything above 100 (255 = map_server's -1) is unknown.
        if (v <= 100.0) {
          const double p = v / 100.0;
          s = p > params.occupied_thresh ? CellState::Occupied
              : p < params.free_thresh   ? CellState::Free
                                         : CellState::Unknown;
        }
      } else {
        const double p = (255.0 - v) / 255.0;
        s = p > params.occupied_thresh ? CellState::Occupied
            : p < params.free_thresh   ? CellState::Free
                                       : CellState::Unknown;
        // Scale mode keeps a transparent pixel unknown, as map_server does.
        if (params.mode == MapMode::Scale && has_alpha && px[channels - 1] == 0) {
          s = CellState::Unknown;
        }
      }
      out[c] = s;
    }
  }
  try {
    return OccupancyGrid(info, std::move(cells), options);
  } catch (const std::invalid_argument& e) {
    throw MapLoadError(source + ": " + e.what());
  }
}

void writeFileAtomically(const std::filesystem::path& path, const std::string& bytes) {
  std::filesystem::path tmp = path;
  tmp += ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) {
      fail(tmp, "cannot open for writing");
    }
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    out.flush();
    if (!out) {
      fail(tmp, "write failed");
    }
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    std::filesystem::remove(tmp, ec);
    fail(path, "cannot rename the temporary file into place");
  }
}

}  // namespace

MapYaml readMapYaml(const std::filesystem::path& yaml_path) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(yaml_path.string());
  } catch (const YAML::BadFile&) {
    fail(yaml_path, "cannot open the file");
  } catch (const YAML::ParserException& e) {
    fail(yaml_path, "line " + std::to_string(e.mark.line + 1) + ", column " +
                        std::to_string(e.mark.column + 1) + ": " + e.msg);
  } catch (const YAML::Exception& e) {
    fail(yaml_path, e.what());
  }
  if (!root.IsMap()) {
    fail(yaml_path, "not a YAML mapping of map_server keys");
  }
  const YAML::Node& doc = root;  // const: a missing key reads as an invalid node, never inserts one
  MapYaml m;

  const YAML::Node image = doc["image"];
  if (!image || !image.IsScalar() || image.Scalar().empty()) {
    failField(yaml_path, "image", image ? "must be a file name" : "missing");
  }
  m.image = image.Scalar();
  if (m.image.is_relative()) {
    m.image = yaml_path.parent_path() / m.image;
  }

  const YAML::Node resolution = doc["resolution"];
  if (!resolution) {
    failField(yaml_path, "resolution", "missing");
  }
  m.resolution = readNumber(yaml_path, resolution, "resolution");
  if (!(std::isfinite(m.resolution) && m.resolution > 0.0)) {
    failField(yaml_path, "resolution", "must be a positive number, got '" + resolution.Scalar() + "'");
  }

  const YAML::Node origin = doc["origin"];
  if (!origin) {
    failField(yaml_path, "origin", "missing");
  }
  if (!origin.IsSequence() || origin.size() != 3) {
    failField(yaml_path, "origin", "must be a list [x, y, yaw]");
  }
  m.origin.x = readNumber(yaml_path, origin[0], "origin");
  m.origin.y = readNumber(yaml_path, origin[1], "origin");
  m.origin.theta = readNumber(yaml_path, origin[2], "origin");
  if (!(std::isfinite(m.origin.x) && std::isfinite(m.origin.y) && std::isfinite(m.origin.theta))) {
    failField(yaml_path, "origin", "must be finite");
  }

  if (const YAML::Node negate = doc["negate"]) {
    if (!negate.IsScalar()) {
      failField(yaml_path, "negate", "must be 0, 1, true or false");
    }
    int n = -1;
    try {
      n = negate.as<int>();
    } catch (const YAML::Exception&) {
      try {
        n = negate.as<bool>() ? 1 : 0;
      } catch (const YAML::Exception&) {
        n = -1;
      }
    }
    if (n != 0 && n != 1) {
      failField(yaml_path, "negate", "must be 0, 1, true or false, got '" + negate.Scalar() + "'");
    }
    m.negate = n == 1;
  }
  if (const YAML::Node occ = doc["occupied_thresh"]) {
    m.occupied_thresh = readNumber(yaml_path, occ, "occupied_thresh");
    if (!(m.occupied_thresh >= 0.0 && m.occupied_thresh <= 1.0)) {
      failField(yaml_path, "occupied_thresh", "must be in [0, 1], got '" + occ.Scalar() + "'");
    }
  }
  if (const YAML::Node fre = doc["free_thresh"]) {
    m.free_thresh = readNumber(yaml_path, fre, "free_thresh");
    if (!(m.free_thresh >= 0.0 && m.free_thresh <= 1.0)) {
      failField(yaml_path, "free_thresh", "must be in [0, 1], got '" + fre.Scalar() + "'");
    }
  }
  if (m.free_thresh > m.occupied_thresh) {
    failField(yaml_path, "free_thresh", "must not exceed occupied_thresh");
  }
  if (const YAML::Node mode = doc["mode"]) {
    const std::string s = mode.IsScalar() ? mode.Scalar() : std::string();
    if (s == "trinary") {
      m.mode = MapMode::Trinary;
    } else if (s == "scale") {
      m.mode = MapMode::Scale;
    } else if (s == "raw") {
      m.mode = MapMode::Raw;
    } else {
      failField(yaml_path, "mode", "must be trinary, scale or raw, got '" + s + "'");
    }
  }
  return m;
}

OccupancyGrid loadMapServerMap(const std::filesystem::path& yaml_path, GridOptions options) {
  const MapYaml params = readMapYaml(yaml_path);
  std::error_code ec;
  if (!std::filesystem::is_regular_file(params.image, ec)) {
    failField(yaml_path, "image", "no such file '" + params.image.string() + "'");
  }
  const cv::Mat img = cv::imread(params.image.string(), cv::IMREAD_UNCHANGED);
  return gridFromImage(img, params, options, params.image.string());
}

OccupancyGrid gridFromImageBytes(const std::string& bytes, const MapYaml& params, GridOptions options,
                                 long long max_pixels) {
  if (bytes.empty() || bytes.size() > static_cast<std::size_t>(INT_MAX)) {
    throw MapLoadError("map image: " + std::to_string(bytes.size()) + " bytes is not a valid image size");
  }
  // cv::imdecode picks a decoder by content, not by the upload's type: without this check an upload body
  // reaches every codec OpenCV links (OpenEXR, TIFF, JPEG 2000, GDAL, GDCM, ...). Fuzzing found a 60-byte
  // OpenEXR header that makes OpenEXR allocate 1 GB, and "P5" followed by a non-space byte (which OpenCV's
  // netpbm reader declines) reaching GDCM, which allocated 4 GB. Only PNG and well-formed netpbm headers
  // (PGM P2/P5, PPM P3/P6) are map images. OpenCV allocates the whole image from the header before it reads
  // a pixel, so the declared size is checked here too.
  const auto [width, height] = imageHeaderSize(bytes);
  if (width < 1 || height < 1 || width > INT_MAX || height > INT_MAX || width * height > max_pixels) {
    throw MapLoadError("map image: " + std::to_string(width) + " x " + std::to_string(height) +
                       " pixels; at most " + std::to_string(max_pixels) + " pixels are accepted");
  }
  const cv::Mat raw(1, static_cast<int>(bytes.size()), CV_8U, const_cast<char*>(bytes.data()));
  cv::Mat img;
  try {
    img = cv::imdecode(raw, cv::IMREAD_UNCHANGED);
  } catch (const cv::Exception& e) {
    throw MapLoadError(std::string("map image: cannot decode: ") + e.what());
  }
  return gridFromImage(img, params, options, "map image");
}

void saveMapServerMap(const OccupancyGrid& grid, const std::filesystem::path& yaml_path) {
  const GridInfo& info = grid.info();
  cv::Mat img(info.height, info.width, CV_8U);
  for (int cy = 0; cy < info.height; ++cy) {
    auto* row = img.ptr<std::uint8_t>(info.height - 1 - cy);
    for (int cx = 0; cx < info.width; ++cx) {
      const CellState s = grid.cell(cx, cy);
      row[cx] = s == CellState::Occupied ? 0 : s == CellState::Free ? 254 : 205;
    }
  }
  std::vector<std::uint8_t> pgm;
  if (!cv::imencode(".pgm", img, pgm)) {
    fail(yaml_path, "cannot encode the PGM image");
  }
  std::filesystem::path image_path = yaml_path;
  image_path.replace_extension(".pgm");
  if (image_path == yaml_path) {
    fail(yaml_path, "the YAML path must not end in .pgm (the image is written next to it)");
  }

  std::ostringstream yaml;
  yaml << std::setprecision(17);
  yaml << "image: " << image_path.filename().string() << "\n"
       << "resolution: " << info.resolution << "\n"
       << "origin: [" << info.origin.x << ", " << info.origin.y << ", " << info.origin.theta << "]\n"
       << "negate: 0\n"
       << "occupied_thresh: 0.65\n"
       << "free_thresh: 0.196\n"
       << "mode: trinary\n";
  // Image first: a reader that sees the new YAML always finds its image complete.
  writeFileAtomically(image_path, std::string(pgm.begin(), pgm.end()));
  writeFileAtomically(yaml_path, yaml.str());
}

}  // namespace followahead::io
