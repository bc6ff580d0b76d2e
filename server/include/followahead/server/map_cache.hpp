#pragma once

#include <condition_variable>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <list>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <shared_mutex>
#include <string>
#include <vector>

#include "followahead/occupancy_grid.hpp"
#include "followahead/world.hpp"

namespace followahead::server {

class FolderCommit;

enum class MapKind { Grid, OctoMap };
enum class MapFormat { Yaml, Bt, Ot };

const char* toString(MapKind kind);
const char* toString(MapFormat format);

/// True when `id` matches ^[A-Za-z0-9][A-Za-z0-9._-]{0,63}$ (so it is never a path).
bool validMapId(const std::string& id);

/// Size and modification time of every file a map was loaded from; a difference means "reload".
struct FileSignature {
  std::vector<std::pair<std::filesystem::path, std::pair<std::int64_t, std::uintmax_t>>>
      files;  ///< mtime ns, size
  bool operator==(const FileSignature&) const = default;
};

/// A loaded map: immutable and shared read-only by every request that uses it (thread-safe).
struct LoadedMap {
  std::string id;
  MapKind kind = MapKind::Grid;
  MapFormat format = MapFormat::Yaml;
  std::shared_ptr<const World> world;
  GridInfo grid;                 ///< the grid, or the octomap's 2D collision slice
  double resolution = 0.0;       ///< cell or voxel size, metres
  std::size_t memory_bytes = 0;  ///< what the cache charges for it
  std::uintmax_t file_bytes = 0;
  std::uint64_t version = 1;
  FileSignature signature;
};

/// What GET /v1/maps says about one map, loaded or not.
struct MapListing {
  std::string id;
  MapKind kind = MapKind::Grid;
  MapFormat format = MapFormat::Yaml;
  double resolution = 0.0;
  std::optional<int> width, height;
  std::optional<Pose2D> origin;
  std::uintmax_t file_bytes = 0;
  std::optional<std::size_t> memory_bytes;
  std::uint64_t version = 1;
  bool loaded = false;
};

/// The listing of a map that is loaded now.
MapListing listingOf(const LoadedMap& map);

struct MapCacheCounters {
  std::uint64_t hits = 0, misses = 0, evictions = 0, loads = 0, load_failures = 0, reloads = 0;
  std::size_t bytes = 0;  ///< memory_bytes of the maps cached now
  std::size_t entries = 0;
};

/// Thrown by MapCache for a map that does not exist (404) or cannot be read (422: the file is broken).
class MapNotFound : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};
class MapUnreadable : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// The map folder and a byte-bounded LRU cache of its loaded maps.
///
/// get(id) answers from the cache when the files are unchanged (same mtime and size), else loads (once, even
/// when many threads ask for the same id at the same time: the others wait for that load). Maps are handed
/// out as shared_ptr<const LoadedMap>, so eviction never pulls a map from under a running plan. Uploads are
/// written atomically (temporary file in the folder, then rename) with a version sidecar `<id>.version`, so a
/// restart keeps both the map and its version. All members are thread-safe.
class MapCache {
 public:
  /// `max_image_pixels` bounds the images putImage accepts (checked from the header, before decoding).
  MapCache(std::filesystem::path folder, std::size_t budget_bytes, long long max_image_pixels = 1LL << 24);

  struct Lookup {
    std::shared_ptr<const LoadedMap> map;
    bool hit = false;
  };
  /// Throws MapNotFound or MapUnreadable.
  Lookup get(const std::string& id);

  std::vector<MapListing> list();
  /// True when the folder holds a map file for `id` (loaded or not).
  bool exists(const std::string& id) const { return locate(id).has_value(); }
  /// Throws MapNotFound.
  MapListing describe(const std::string& id);

  /// Upload bodies. Each validates by loading, writes atomically, bumps the version, replaces other formats
  /// of the same id and returns the new map (cached). Throw MapUnreadable for a body that is not a valid map.
  std::shared_ptr<const LoadedMap> putGrid(const std::string& id, const OccupancyGrid& grid);
  /// `image` is PNG or PGM bytes; `extension` "png" or "pgm"; map_server semantics.
  std::shared_ptr<const LoadedMap> putImage(const std::string& id, const std::string& image,
                                            const std::string& extension, double resolution, Pose2D origin,
                                            bool negate, double occupied_thresh, double free_thresh);
  std::shared_ptr<const LoadedMap> putOctoMap(const std::string& id, const std::string& bt_bytes);
  /// Removes the map's files (the version sidecar stays, so a new upload continues the count). Throws
  /// MapNotFound.
  void remove(const std::string& id);

  MapCacheCounters counters() const;
  const std::filesystem::path& folder() const { return folder_; }
  std::size_t budgetBytes() const { return budget_; }
  long long maxImagePixels() const { return max_image_pixels_; }
  /// What the start-up recovery of the folder did (FolderCommit): finished commits, removed leftovers.
  const std::vector<std::string>& recovered() const { return recovered_; }

 private:
  struct Slot {
    std::shared_ptr<const LoadedMap> map;  ///< null until loaded
    bool loading = false;                  ///< one thread is loading it; the others wait on loaded_cv_
    std::list<std::string>::iterator lru;  ///< position in lru_; valid when map is set
  };

  std::shared_ptr<const LoadedMap> load(const std::string& id) const;
  std::optional<std::pair<MapFormat, std::filesystem::path>> locate(const std::string& id) const;
  FileSignature signatureOf(const std::vector<std::filesystem::path>& files) const;
  std::vector<std::filesystem::path> filesOf(const LoadedMap& map) const;
  std::uint64_t readVersion(const std::string& id) const;
  std::uint64_t nextVersion(const std::string& id) const;
  void insertLocked(const std::shared_ptr<const LoadedMap>& map);
  void evictLocked();
  /// The files of `id` in other formats than `keep` (a new format replaces them).
  std::vector<std::string> otherFormatFiles(const std::string& id, MapFormat keep,
                                            const std::string& keep_image) const;
  void commit(FolderCommit& change);
  /// One upload: `fill` adds the new files and removals to a commit, made under the write lock; then cached.
  std::shared_ptr<const LoadedMap> upload(const std::string& id,
                                          const std::function<void(FolderCommit&)>& fill);
  std::shared_ptr<const LoadedMap> storeUploaded(const std::string& id);

  std::filesystem::path folder_;
  std::size_t budget_;
  long long max_image_pixels_;
  mutable std::mutex mutex_;
  std::condition_variable loaded_cv_;
  std::map<std::string, Slot> slots_;
  std::list<std::string> lru_;  ///< most recently used first
  std::mutex write_mutex_;      ///< serialises uploads and deletes
  /// Readers of the folder's files hold it shared; a commit holds it alone while it renames (microseconds),
  /// so no load sees half of a change.
  mutable std::shared_mutex files_mutex_;
  std::vector<std::string> recovered_;
  MapCacheCounters counters_;
};

}  // namespace followahead::server
