#pragma once

// The ROS tests' robot map as plain cells (C++17: the ROS 1 rig includes it).
#include <cmath>
#include <cstdint>
#include <vector>

namespace fa_test {

/// A square room of `cells` x `cells` at `resolution` m, centred on the origin (origin at -cells * res / 2),
/// walls on its border and a 0.8 m pillar at (4, 1): row-major cells, 100 occupied, 0 free.
inline std::vector<std::int8_t> roomCells(int cells, double resolution) {
  std::vector<std::int8_t> data(static_cast<std::size_t>(cells) * cells, 0);
  const double origin = -0.5 * cells * resolution;
  for (int r = 0; r < cells; ++r) {
    for (int c = 0; c < cells; ++c) {
      const double x = origin + (c + 0.5) * resolution;
      const double y = origin + (r + 0.5) * resolution;
      const bool border = r < 2 || c < 2 || r >= cells - 2 || c >= cells - 2;
      const bool pillar = std::abs(x - 4.0) < 0.4 && std::abs(y - 1.0) < 0.4;
      if (border || pillar) data[static_cast<std::size_t>(r) * cells + c] = 100;
    }
  }
  return data;
}

}  // namespace fa_test
