#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include "followahead/client/result.hpp"
#include "followahead/client/types.hpp"

namespace followahead::bridge {

/// A map the robot publishes (ROS: nav_msgs/OccupancyGrid on /map), already in the client's grid shape.
struct MapInput {
  client::OccupancyGridMap grid;
  std::string frame;       ///< the grid's frame; empty = the map frame
  double stamp = 0.0;      ///< header stamp, s (for the log only: map_server stamps the load time)
  double load_time = 0.0;  ///< info.map_load_time, s: the robot's own version of the map (for the log)
};

/// Keeps the service's copy of the robot's map up to date: a map that differs from the last one offered is
/// uploaded (PUT /v1/maps/{id}); an unchanged one is not. A failed upload is retried with exponential
/// backoff when the service is down, slow or overloaded; a refused one (4xx: too large, invalid) is not
/// retried until a different map arrives. Times are the bridge clock (s). No I/O: the caller makes the call.
/// Not thread-safe.
class MapSync {
 public:
  enum class Status {
    NoMap,     ///< nothing offered yet
    Pending,   ///< the newest map is not on the service yet (never tried, or retrying)
    Uploaded,  ///< the service has the newest map, at version()
    Refused,   ///< the newest map is refused (locally or by the service); waits for a different map
  };

  struct Config {
    std::string id;  ///< the service's map id
    std::string map_frame = "map";
    double retry_initial = 0.5;  ///< s from a failed upload to the first retry; doubled each failure
    double retry_max = 10.0;     ///< s, the longest wait between retries
    void validate() const;       ///< throws std::invalid_argument
  };

  explicit MapSync(Config config);

  /// A map from the robot. Accepted means it differs from the last one and will be uploaded; `unchanged`
  /// is set when it is the same map again (no upload); a malformed map (cells out of range, sizes that do
  /// not match, a foreign frame, non-finite numbers) is refused here and never uploaded.
  struct Offer {
    bool accepted = false;
    bool unchanged = false;
    std::string reason;  ///< refused: a fixed phrase for the state ("map malformed", "map in frame 'x', ...")
    std::string why;     ///< refused: with the numbers
  };
  Offer offer(MapInput map, double now);

  /// The grid to upload now, if an upload is due (pending and past its backoff); nullptr otherwise.
  const client::OccupancyGridMap* due(double now) const;
  /// The outcome of the upload that due() handed out.
  void finish(const client::Result<client::MapInfo>& result, double now);
  /// The service lost the map or holds another version than ours (another client replaced it): upload
  /// again at the next due().
  void invalidate(const std::string& why, double now);

  /// The clock jumped back: a pending retry is due at once.
  void resetTime() { next_try_ = -1e300; }

  Status status() const { return status_; }
  const std::string& id() const { return config_.id; }
  /// The service's version of our upload (while Uploaded).
  std::optional<std::int64_t> version() const { return version_; }
  /// Why planning must wait for the map: a fixed phrase ("no map", "map too large for the service", "service
  /// unreachable", ...); empty when Uploaded.
  const std::string& reason() const { return reason_; }
  /// The numbers behind reason(), and what the last upload did, for the log.
  const std::string& detail() const { return detail_; }
  /// Uploads sent so far (successful or not).
  int uploads() const { return uploads_; }

 private:
  Config config_;
  Status status_ = Status::NoMap;
  std::optional<client::OccupancyGridMap> grid_;
  std::uint64_t hash_ = 0;
  std::optional<std::int64_t> version_;
  std::string reason_ = "no map";
  std::string detail_;
  double next_try_ = 0.0;
  double backoff_ = 0.0;
  int uploads_ = 0;
  double load_time_ = 0.0;
};

/// FNV-1a over the grid's geometry and cells: two maps with the same hash are taken as the same map.
std::uint64_t mapHash(const client::OccupancyGridMap& grid);

}  // namespace followahead::bridge
