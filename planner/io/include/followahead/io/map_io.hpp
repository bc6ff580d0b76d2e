#pragma once

#include <filesystem>
#include <string>

#include "followahead/occupancy_grid.hpp"

namespace followahead::io {

enum class MapMode { Trinary, Scale, Raw };

/// The fields of a map_server YAML file.
struct MapYaml {
  std::filesystem::path image;  ///< resolved against the YAML's folder
  double resolution = 0.05;
  Pose2D origin;
  bool negate = false;
  double occupied_thresh = 0.65;
  double free_thresh = 0.196;
  MapMode mode = MapMode::Trinary;
};

/// Thrown by every loader here: what is wrong, and where (file, field or line).
class MapLoadError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Parses a map_server YAML file. Throws MapLoadError naming the file and the field.
MapYaml readMapYaml(const std::filesystem::path& yaml_path);

/// Loads a map_server map (YAML + PGM/PNG/any OpenCV-readable image; colour images averaged as map_server
/// does).
OccupancyGrid loadMapServerMap(const std::filesystem::path& yaml_path, GridOptions options = {});

/// Largest map image gridFromImageBytes decodes by default: 2^26 pixels (8192 x 8192, 410 m square at 5 cm).
inline constexpr long long kMaxMapImagePixels = 1LL << 26;

/// Builds a grid from an image already in memory (PNG, or PGM/PPM bytes; anything else is refused before
/// decoding) with map_server semantics. The size in the image's header is checked against `max_pixels`
/// before anything is decoded: a few kilobytes of PNG can declare gigapixels.
OccupancyGrid gridFromImageBytes(const std::string& bytes, const MapYaml& params, GridOptions options = {},
                                 long long max_pixels = kMaxMapImagePixels);

/// Writes `grid` as map_server YAML + PGM (trinary: 0 occupied, 254 free, 205 unknown) next to each other.
void saveMapServerMap(const OccupancyGrid& grid, const std::filesystem::path& yaml_path);

}  // namespace followahead::io
