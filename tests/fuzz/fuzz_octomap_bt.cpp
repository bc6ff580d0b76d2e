// Fuzzes io::readOcTreeBinary, the reader behind PUT /v1/maps/{id}?format=bt, then the OctoMapWorld built
// from the tree (its 2D collision slice and clearance map) and one clearance / line-of-sight query, as the
// map cache does for an upload.
#include <cstdlib>
#include <iostream>
#include <sstream>
#include <stdexcept>

#include <octomap/OcTree.h>

#include "followahead/io/octomap_io.hpp"
#include "followahead/octomap_world.hpp"
#include "fuzz_common.hpp"

using namespace followahead;

namespace {
std::ostringstream g_sink;  // OctoMap writes "Reading binary octree ..." to std::cerr on every read
}

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  std::cerr.rdbuf(g_sink.rdbuf());  // sanitizer and libFuzzer reports use fd 2 directly and stay visible
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  g_sink.str({});
  std::shared_ptr<octomap::OcTree> tree;
  try {
    tree = io::readOcTreeBinary(fuzz::bytes(data, size));
  } catch (const io::MapLoadError&) {
    return 0;
  }
  if (!tree || tree->size() == 0) std::abort();
  try {
    const OctoMapWorld world(tree);
    const WorldBounds b = world.bounds();
    const double cx = 0.5 * (b.min_x + b.max_x), cy = 0.5 * (b.min_y + b.max_y);
    (void)world.clearance(cx, cy);
    (void)world.lineOfSight({b.min_x, b.min_y, 0.0}, {cx, cy, 0.0}, SightConfig{});
  } catch (const std::invalid_argument&) {
  }
  return 0;
}
