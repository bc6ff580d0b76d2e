#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "followahead/occupancy_grid.hpp"

namespace followahead::sim {

/// An axis-aligned box painted onto a synthetic map: centre and size in metres (map frame).
struct MapBox {
  double cx = 0.0, cy = 0.0, w = 0.0, h = 0.0;
  bool occupied = true;  ///< false carves free space out of an occupied base
};

/// A small synthetic map: a rectangle of `width` x `height` metres with its lower-left corner at `origin`,
/// either free with a wall of `wall` metres around it or fully occupied (base_occupied), then the
/// boxes painted in order.
struct SyntheticMap {
  std::string name;
  std::string description;
  double resolution = 0.05;
  double origin_x = 0.0, origin_y = 0.0;
  double width = 10.0, height = 10.0;
  bool base_occupied = false;
  double wall = 0.2;  ///< m of wall around the border (0: none)
  std::vector<MapBox> boxes;
};

/// The maps the scenario suite uses (examples/scenarios/maps/), defined in code so they can be regenerated.
std::vector<SyntheticMap> suiteMaps();

OccupancyGrid rasterize(const SyntheticMap& map);

/// Writes every suite map as `<dir>/<name>.yaml` + `.pgm` (map_server format). Returns the YAML paths.
std::vector<std::filesystem::path> writeSuiteMaps(const std::filesystem::path& dir);

}  // namespace followahead::sim
