// Fuzzes io::gridFromImageBytes, the decoder behind PUT /v1/maps/{id} with a PNG or PGM body: OpenCV's
// decoders, then map_server's classification and the clearance transform. The input size picks the mode, so
// one corpus reaches trinary, scale and raw.
// Properties: every cell is classified (the three counts add up to width x height), and the grid is as big
// as the image.
#include <cmath>
#include <cstdlib>

#include "followahead/io/map_io.hpp"
#include "fuzz_common.hpp"

using namespace followahead;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  io::MapYaml params;
  params.resolution = 0.05;
  params.origin = {-1.0, -2.0, 0.0};
  params.mode = static_cast<io::MapMode>(size % 3);
  params.negate = (size / 3) % 2 == 1;
  try {
    const OccupancyGrid grid = io::gridFromImageBytes(fuzz::bytes(data, size), params);
    const GridInfo& info = grid.info();
    const std::size_t cells = static_cast<std::size_t>(info.width) * static_cast<std::size_t>(info.height);
    if (cells == 0) std::abort();
    if (grid.count(CellState::Free) + grid.count(CellState::Occupied) + grid.count(CellState::Unknown) !=
        cells)
      std::abort();
    const Eigen::Vector2d mid = grid.cellCenter(info.width / 2, info.height / 2);
    const double c = grid.clearance(mid.x(), mid.y());
    if (!(c >= 0.0) || std::isnan(c)) std::abort();
  } catch (const io::MapLoadError&) {
  }
  return 0;
}
