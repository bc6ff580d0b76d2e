#include "followahead/server/map_cache.hpp"

#include <fstream>
#include <mutex>
#include <shared_mutex>
#include <sstream>
#include <system_error>

#include "folder_commit.hpp"
#include "followahead/api/codec.hpp"
#include "followahead/io/map_io.hpp"
#include "followahead/io/octomap_io.hpp"
#include "followahead/octomap_world.hpp"

namespace fs = std::filesystem;

namespace followahead::server {

const char* toString(MapKind kind) { return kind == MapKind::Grid ? "grid" : "octomap"; }
const char* toString(MapFormat format) {
  switch (format) {
    case MapFormat::Yaml:
      return "yaml";
    case MapFormat::Bt:
      return "bt";
    case MapFormat::Ot:
      return "ot";
  }
  return "yaml";
}

bool validMapId(const std::string& id) { return api::validMapId(id); }

namespace {

std::uintmax_t sizeOr0(const fs::path& p) {
  std::error_code ec;
  auto s = fs::file_size(p, ec);
  return ec ? 0 : s;
}

// Width and height from a PNG (IHDR) or PGM/PPM header, without decoding the pixels.
std::optional<std::pair<int, int>> imageSize(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  char head[24] = {};
  in.read(head, sizeof head);
  if (in.gcount() >= 24 && static_cast<unsigned char>(head[0]) == 0x89 && head[1] == 'P' && head[2] == 'N') {
    auto be32 = [&](int o) {
      return (static_cast<unsigned char>(head[o]) << 24) | (static_cast<unsigned char>(head[o + 1]) << 16) |
             (static_cast<unsigned char>(head[o + 2]) << 8) | static_cast<unsigned char>(head[o + 3]);
    };
    return std::make_pair(be32(16), be32(20));
  }
  if (head[0] == 'P' && (head[1] == '5' || head[1] == '2' || head[1] == '6' || head[1] == '3')) {
    in.clear();
    in.seekg(2);
    int values[2];
    for (int& v : values) {
      while (true) {
        in >> std::ws;
        if (in.peek() == '#') {
          std::string comment;
          std::getline(in, comment);
          continue;
        }
        break;
      }
      if (!(in >> v)) return std::nullopt;
    }
    return std::make_pair(values[0], values[1]);
  }
  return std::nullopt;
}

// The "res" line of an OctoMap .bt/.ot header.
double octreeResolution(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::string line;
  for (int i = 0; i < 20 && std::getline(in, line); ++i) {
    if (line.rfind("res ", 0) == 0) return std::atof(line.c_str() + 4);
    if (line == "data") break;
  }
  return 0.0;
}

}  // namespace

MapCache::MapCache(fs::path folder, std::size_t budget_bytes, long long max_image_pixels)
    : folder_(std::move(folder)), budget_(budget_bytes), max_image_pixels_(max_image_pixels) {
  std::error_code ec;
  if (fs::is_directory(folder_, ec)) recovered_ = recoverFolder(folder_);
}

std::optional<std::pair<MapFormat, fs::path>> MapCache::locate(const std::string& id) const {
  if (!validMapId(id)) return std::nullopt;
  const std::pair<MapFormat, const char*> candidates[] = {
      {MapFormat::Yaml, ".yaml"}, {MapFormat::Bt, ".bt"}, {MapFormat::Ot, ".ot"}};
  for (const auto& [format, ext] : candidates) {
    fs::path p = folder_ / (id + ext);
    std::error_code ec;
    if (fs::is_regular_file(p, ec)) return std::make_pair(format, p);
  }
  return std::nullopt;
}

FileSignature MapCache::signatureOf(const std::vector<fs::path>& files) const {
  FileSignature sig;
  for (const auto& f : files) {
    std::error_code ec;
    auto t = fs::last_write_time(f, ec);
    std::int64_t ns =
        ec ? -1 : std::chrono::duration_cast<std::chrono::nanoseconds>(t.time_since_epoch()).count();
    auto size = fs::file_size(f, ec);
    sig.files.push_back({f, {ns, ec ? static_cast<std::uintmax_t>(-1) : size}});
  }
  return sig;
}

std::vector<fs::path> MapCache::filesOf(const LoadedMap& map) const {
  std::vector<fs::path> files;
  for (const auto& [path, stamp] : map.signature.files) files.push_back(path);
  return files;
}

std::uint64_t MapCache::readVersion(const std::string& id) const {
  std::ifstream in(folder_ / (id + ".version"));
  std::uint64_t v = 0;
  if (in >> v && v >= 1) return v;
  return 1;
}

std::uint64_t MapCache::nextVersion(const std::string& id) const {
  std::error_code ec;
  const bool known = locate(id).has_value() || fs::exists(folder_ / (id + ".version"), ec);
  return known ? readVersion(id) + 1 : 1;
}

std::shared_ptr<const LoadedMap> MapCache::load(const std::string& id) const {
  std::shared_lock reading(files_mutex_);  // a commit changes the files only between loads
  const auto where = locate(id);
  if (!where) throw MapNotFound("no map '" + id + "' in " + folder_.string());
  auto map = std::make_shared<LoadedMap>();
  map->id = id;
  map->format = where->first;
  std::vector<fs::path> files{where->second};
  try {
    if (where->first == MapFormat::Yaml) {
      const io::MapYaml yaml = io::readMapYaml(where->second);
      files.push_back(yaml.image);
      // Stat before reading, so a file replaced during the load is seen as changed on the next request.
      map->signature = signatureOf(files);
      auto grid = std::make_shared<OccupancyGrid>(io::loadMapServerMap(where->second));
      map->kind = MapKind::Grid;
      map->grid = grid->info();
      map->resolution = grid->info().resolution;
      map->memory_bytes = grid->memoryBytes();
      map->world = std::move(grid);
    } else {
      map->signature = signatureOf(files);
      auto world = std::make_shared<OctoMapWorld>(io::readOcTree(where->second));
      map->kind = MapKind::OctoMap;
      map->grid = world->slice().info();
      map->resolution = octreeResolution(where->second);
      map->memory_bytes = world->memoryBytes();
      map->world = std::move(world);
    }
  } catch (const MapNotFound&) {
    throw;
  } catch (const std::exception& e) {
    throw MapUnreadable("map '" + id + "' cannot be loaded: " + e.what());
  }
  for (const auto& f : files) map->file_bytes += sizeOr0(f);
  map->version = readVersion(id);
  return map;
}

void MapCache::insertLocked(const std::shared_ptr<const LoadedMap>& map) {
  Slot& slot = slots_[map->id];
  if (slot.map) {
    counters_.bytes -= slot.map->memory_bytes;
    lru_.erase(slot.lru);
  }
  slot.map = map;
  lru_.push_front(map->id);
  slot.lru = lru_.begin();
  counters_.bytes += map->memory_bytes;
  evictLocked();
}

void MapCache::evictLocked() {
  // The most recent map always stays, even when it alone exceeds the budget: it is in use right now.
  while (counters_.bytes > budget_ && lru_.size() > 1) {
    const std::string victim = lru_.back();
    lru_.pop_back();
    auto it = slots_.find(victim);
    counters_.bytes -= it->second.map->memory_bytes;
    it->second.map.reset();
    if (!it->second.loading) slots_.erase(it);
    ++counters_.evictions;
  }
}

MapCache::Lookup MapCache::get(const std::string& id) {
  if (!validMapId(id)) throw MapNotFound("'" + id + "' is not a map id");
  std::unique_lock lock(mutex_);
  while (true) {
    auto it = slots_.find(id);
    if (it != slots_.end() && it->second.loading) {
      loaded_cv_.wait(lock);
      continue;
    }
    std::shared_ptr<const LoadedMap> cached = it != slots_.end() ? it->second.map : nullptr;
    if (cached) {
      lock.unlock();
      bool fresh = false;
      {
        std::shared_lock reading(files_mutex_);
        fresh = signatureOf(filesOf(*cached)) == cached->signature;
      }
      lock.lock();
      it = slots_.find(id);
      if (it == slots_.end() || it->second.loading || it->second.map != cached)
        continue;  // changed meanwhile
      if (fresh) {
        lru_.splice(lru_.begin(), lru_, it->second.lru);
        ++counters_.hits;
        return {cached, true};
      }
      ++counters_.reloads;
    }
    ++counters_.misses;
    slots_[id].loading = true;
    lock.unlock();
    std::shared_ptr<const LoadedMap> loaded;
    try {
      loaded = load(id);
    } catch (...) {
      lock.lock();
      ++counters_.load_failures;
      auto failed = slots_.find(id);
      failed->second.loading = false;
      if (failed->second.map) {  // the files went bad or away: forget the old map too
        counters_.bytes -= failed->second.map->memory_bytes;
        lru_.erase(failed->second.lru);
      }
      slots_.erase(failed);
      loaded_cv_.notify_all();
      throw;
    }
    lock.lock();
    ++counters_.loads;
    slots_[id].loading = false;
    insertLocked(loaded);
    loaded_cv_.notify_all();
    return {loaded, false};
  }
}

std::vector<MapListing> MapCache::list() {
  std::shared_lock reading(files_mutex_);
  std::map<std::string, MapListing> found;
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(folder_, ec)) {
    if (!entry.is_regular_file()) continue;
    const std::string ext = entry.path().extension().string();
    const std::string id = entry.path().stem().string();
    if ((ext != ".yaml" && ext != ".bt" && ext != ".ot") || !validMapId(id) || found.count(id)) continue;
    const auto where = locate(id);  // applies the yaml > bt > ot precedence
    if (!where) continue;
    MapListing m;
    m.id = id;
    m.format = where->first;
    m.kind = where->first == MapFormat::Yaml ? MapKind::Grid : MapKind::OctoMap;
    m.version = readVersion(id);
    std::shared_ptr<const LoadedMap> cached;
    {
      std::lock_guard lock(mutex_);
      if (auto it = slots_.find(id); it != slots_.end()) cached = it->second.map;
    }
    if (cached && signatureOf(filesOf(*cached)) == cached->signature) {
      m.resolution = cached->resolution;
      m.width = cached->grid.width;
      m.height = cached->grid.height;
      m.origin = cached->grid.origin;
      m.file_bytes = cached->file_bytes;
      m.memory_bytes = cached->memory_bytes;
      m.version = cached->version;
      m.loaded = true;
    } else if (m.format == MapFormat::Yaml) {
      try {
        const io::MapYaml yaml = io::readMapYaml(where->second);
        m.resolution = yaml.resolution;
        m.origin = yaml.origin;
        if (auto size = imageSize(yaml.image)) {
          m.width = size->first;
          m.height = size->second;
        }
        m.file_bytes = sizeOr0(where->second) + sizeOr0(yaml.image);
      } catch (const std::exception&) {
        continue;  // a broken YAML is not a map; loading it by id reports why
      }
    } else {
      m.resolution = octreeResolution(where->second);
      m.file_bytes = sizeOr0(where->second);
    }
    found.emplace(id, std::move(m));
  }
  std::vector<MapListing> out;
  for (auto& [id, m] : found) out.push_back(std::move(m));
  return out;
}

MapListing MapCache::describe(const std::string& id) { return listingOf(*get(id).map); }

MapListing listingOf(const LoadedMap& map) {
  MapListing m;
  m.id = map.id;
  m.kind = map.kind;
  m.format = map.format;
  m.resolution = map.resolution;
  m.width = map.grid.width;
  m.height = map.grid.height;
  m.origin = map.grid.origin;
  m.file_bytes = map.file_bytes;
  m.memory_bytes = map.memory_bytes;
  m.version = map.version;
  m.loaded = true;
  return m;
}

std::vector<std::string> MapCache::otherFormatFiles(const std::string& id, MapFormat keep,
                                                    const std::string& keep_image) const {
  std::vector<std::string> names;
  std::error_code ec;
  if (keep != MapFormat::Yaml) {
    const fs::path yaml = folder_ / (id + ".yaml");
    if (fs::exists(yaml, ec)) {
      try {
        const fs::path image = io::readMapYaml(yaml).image;
        // Only the map's own image: another map may share a differently named one.
        if (image.parent_path() == folder_ && image.stem() == id) names.push_back(image.filename().string());
      } catch (const std::exception&) {
      }
      names.push_back(id + ".yaml");
    }
  } else {
    for (const char* ext : {".pgm", ".png"}) {
      const std::string name = id + ext;
      if (name != keep_image && fs::exists(folder_ / name, ec)) names.push_back(name);
    }
  }
  if (keep != MapFormat::Bt && fs::exists(folder_ / (id + ".bt"), ec)) names.push_back(id + ".bt");
  if (keep != MapFormat::Ot && fs::exists(folder_ / (id + ".ot"), ec)) names.push_back(id + ".ot");
  return names;
}

void MapCache::commit(FolderCommit& change) {
  try {
    change.commit([this](const std::function<void()>& apply) {
      std::unique_lock renaming(files_mutex_);
      apply();
    });
  } catch (const std::system_error& e) {
    throw MapUnreadable(std::string("cannot store the map: ") + e.what());
  }
}

std::shared_ptr<const LoadedMap> MapCache::storeUploaded(const std::string& id) {
  auto map = load(id);
  std::lock_guard lock(mutex_);
  ++counters_.loads;
  insertLocked(map);
  return map;
}

namespace {

std::string yamlText(const std::string& image, double resolution, const Pose2D& origin, bool negate,
                     double occupied_thresh, double free_thresh) {
  std::ostringstream y;
  y.precision(17);
  y << "image: " << image << "\nresolution: " << resolution << "\norigin: [" << origin.x << ", " << origin.y
    << ", " << origin.theta << "]\nnegate: " << (negate ? 1 : 0) << "\noccupied_thresh: " << occupied_thresh
    << "\nfree_thresh: " << free_thresh << "\n";
  return y.str();
}

}  // namespace

std::shared_ptr<const LoadedMap> MapCache::upload(const std::string& id,
                                                  const std::function<void(FolderCommit&)>& fill) {
  std::lock_guard write(write_mutex_);
  try {
    FolderCommit change(folder_, id);
    fill(change);
    commit(change);
  } catch (const MapUnreadable&) {
    throw;
  } catch (const std::exception& e) {
    throw MapUnreadable(std::string("cannot store the map: ") + e.what());
  }
  return storeUploaded(id);
}

std::shared_ptr<const LoadedMap> MapCache::putGrid(const std::string& id, const OccupancyGrid& grid) {
  return upload(id, [&](FolderCommit& change) {
    // saveMapServerMap writes YAML + PGM side by side: into the commit's scratch folder, then the PGM is
    // adopted and the YAML written again, naming the image relative to its own folder.
    const fs::path scratch = change.scratch();
    io::saveMapServerMap(grid, scratch / (id + ".yaml"));
    const io::MapYaml yaml = io::readMapYaml(scratch / (id + ".yaml"));
    const std::string image_name = id + yaml.image.extension().string();
    change.adopt(image_name, yaml.image);
    change.write(id + ".yaml", yamlText(image_name, grid.info().resolution, grid.info().origin, false,
                                        yaml.occupied_thresh, yaml.free_thresh));
    change.write(id + ".version", std::to_string(nextVersion(id)) + "\n");
    for (const auto& name : otherFormatFiles(id, MapFormat::Yaml, image_name)) change.remove(name);
  });
}

std::shared_ptr<const LoadedMap> MapCache::putImage(const std::string& id, const std::string& image,
                                                    const std::string& extension, double resolution,
                                                    Pose2D origin, bool negate, double occupied_thresh,
                                                    double free_thresh) {
  io::MapYaml params;
  params.resolution = resolution;
  params.origin = origin;
  params.negate = negate;
  params.occupied_thresh = occupied_thresh;
  params.free_thresh = free_thresh;
  try {
    // Validates the image (size from its header first) before anything touches the folder.
    (void)io::gridFromImageBytes(image, params, {}, max_image_pixels_);
  } catch (const std::exception& e) {
    throw MapUnreadable(std::string("the image is not a usable map: ") + e.what());
  }
  const std::string image_name = id + "." + extension;
  // The image and the YAML that names it, and the version: one commit, so no crash leaves a new image under
  // an old YAML (their renames were two steps, and the version a third).
  return upload(id, [&](FolderCommit& change) {
    change.write(image_name, image);
    change.write(id + ".yaml",
                 yamlText(image_name, resolution, origin, negate, occupied_thresh, free_thresh));
    change.write(id + ".version", std::to_string(nextVersion(id)) + "\n");
    for (const auto& name : otherFormatFiles(id, MapFormat::Yaml, image_name)) change.remove(name);
  });
}

std::shared_ptr<const LoadedMap> MapCache::putOctoMap(const std::string& id, const std::string& bt_bytes) {
  std::shared_ptr<octomap::OcTree> tree;
  try {
    tree = io::readOcTreeBinary(bt_bytes);
  } catch (const std::exception& e) {
    throw MapUnreadable(std::string("the body is not an OctoMap .bt stream: ") + e.what());
  }
  // Build the world exactly as load() will, before anything touches the folder: a readable tree can still be
  // unusable (fuzzing: a 200-byte tree whose extent is too large for the collision slice replaced the old map
  // with a file that no longer loaded).
  try {
    (void)OctoMapWorld(std::move(tree));
  } catch (const std::exception& e) {
    throw MapUnreadable(std::string("the OctoMap is not a usable map: ") + e.what());
  }
  return upload(id, [&](FolderCommit& change) {
    change.write(id + ".bt", bt_bytes);
    change.write(id + ".version", std::to_string(nextVersion(id)) + "\n");
    for (const auto& name : otherFormatFiles(id, MapFormat::Bt, "")) change.remove(name);
  });
}

void MapCache::remove(const std::string& id) {
  std::lock_guard write(write_mutex_);
  if (!locate(id)) throw MapNotFound("no map '" + id + "'");
  // Every format's files in one commit; the version sidecar stays, so a new upload continues the count.
  FolderCommit change(folder_, id);
  for (const auto& name : otherFormatFiles(id, MapFormat::Bt, "")) change.remove(name);
  change.remove(id + ".bt");
  commit(change);
  std::lock_guard lock(mutex_);
  if (auto it = slots_.find(id); it != slots_.end() && it->second.map) {
    counters_.bytes -= it->second.map->memory_bytes;
    lru_.erase(it->second.lru);
    it->second.map.reset();
    if (!it->second.loading) slots_.erase(it);
  }
}

MapCacheCounters MapCache::counters() const {
  std::lock_guard lock(mutex_);
  MapCacheCounters c = counters_;
  c.entries = lru_.size();
  return c;
}

}  // namespace followahead::server
