// Fuzzes the map_server YAML reader (io::readMapYaml; the loader only takes a path, so each input is written
// to a private temporary folder) and, when the YAML names the small image placed next to it, the whole
// io::loadMapServerMap. Other image paths are parsed but not opened, so the fuzzer cannot wander into
// /dev or /proc files.
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "followahead/io/map_io.hpp"
#include "fuzz_common.hpp"

using namespace followahead;
namespace fs = std::filesystem;

namespace {
fs::path g_dir;

void writeFile(const fs::path& p, const std::string& bytes) {
  std::ofstream out(p, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}
}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  std::string tmpl = (fs::temp_directory_path() / "fa_fuzz_yaml_XXXXXX").string();
  if (mkdtemp(tmpl.data()) == nullptr) std::abort();
  g_dir = tmpl;
  // 4 x 3 map: a wall column, free cells, one unknown (205) cell.
  std::string pgm = "P5\n4 3\n255\n";
  const unsigned char px[12] = {0, 254, 254, 205, 0, 254, 254, 254, 0, 254, 254, 254};
  pgm.append(reinterpret_cast<const char*>(px), sizeof px);
  writeFile(g_dir / "m.pgm", pgm);
  std::atexit([] {
    std::error_code ec;
    fs::remove_all(g_dir, ec);
  });
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const fs::path yaml = g_dir / "m.yaml";
  writeFile(yaml, fuzz::bytes(data, size));
  try {
    const io::MapYaml params = io::readMapYaml(yaml);
    if (!(params.resolution > 0.0) || params.free_thresh > params.occupied_thresh) std::abort();
    if (params.image.lexically_normal() != (g_dir / "m.pgm").lexically_normal()) return 0;
    const OccupancyGrid grid = io::loadMapServerMap(yaml);
    if (grid.info().width != 4 || grid.info().height != 3) std::abort();
  } catch (const io::MapLoadError&) {
  }
  return 0;
}
