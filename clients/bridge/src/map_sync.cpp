#include "followahead/bridge/map_sync.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <stdexcept>

#include "followahead/client/client.hpp"

namespace followahead::bridge {
namespace {

constexpr std::uint64_t kFnvOffset = 1469598103934665603ull;
constexpr std::uint64_t kFnvPrime = 1099511628211ull;

void mix(std::uint64_t& h, const void* data, std::size_t n) {
  const auto* p = static_cast<const unsigned char*>(data);
  for (std::size_t i = 0; i < n; ++i) h = (h ^ p[i]) * kFnvPrime;
}

template <class T>
void mixValue(std::uint64_t& h, T v) {
  mix(h, &v, sizeof v);
}

}  // namespace

std::uint64_t mapHash(const client::OccupancyGridMap& g) {
  std::uint64_t h = kFnvOffset;
  mixValue(h, g.resolution);
  mixValue(h, g.width);
  mixValue(h, g.height);
  mixValue(h, g.origin.x);
  mixValue(h, g.origin.y);
  mixValue(h, g.origin.theta);
  mix(h, g.data.data(), g.data.size());
  return h;
}

void MapSync::Config::validate() const {
  if (!client::isValidMapId(id)) {
    throw std::invalid_argument("map id '" + id + "' does not match ^[A-Za-z0-9][A-Za-z0-9._-]{0,63}$");
  }
  if (!(retry_initial > 0.0) || !(retry_max >= retry_initial) || !std::isfinite(retry_max)) {
    throw std::invalid_argument("map upload retry: need 0 < initial <= max");
  }
}

MapSync::MapSync(Config config) : config_(std::move(config)) { config_.validate(); }

MapSync::Offer MapSync::offer(MapInput map, double now) {
  Offer o;
  const auto& g = map.grid;
  auto refuse = [&](std::string reason, std::string why) {
    o.reason = std::move(reason);
    o.why = std::move(why);
    // The robot's newest map is unusable: never plan on the older one as if nothing happened.
    grid_.reset();
    hash_ = 0;
    version_.reset();
    status_ = Status::Refused;
    reason_ = o.reason;
    detail_ = o.why;
    return o;
  };
  if (!map.frame.empty() && map.frame != config_.map_frame) {
    return refuse("map in frame '" + map.frame + "', not '" + config_.map_frame + "'",
                  "the map's frame_id is '" + map.frame + "'");
  }
  if (!(g.resolution > 0.0) || !std::isfinite(g.resolution) || !std::isfinite(g.origin.x) ||
      !std::isfinite(g.origin.y) || !std::isfinite(g.origin.theta)) {
    return refuse("map malformed", "resolution or origin not finite (or resolution <= 0)");
  }
  if (g.width < 1 || g.height < 1 ||
      g.data.size() != static_cast<std::size_t>(g.width) * static_cast<std::size_t>(g.height)) {
    return refuse("map malformed", std::to_string(g.data.size()) + " cells for " + std::to_string(g.width) +
                                       " x " + std::to_string(g.height));
  }
  if (std::any_of(g.data.begin(), g.data.end(), [](std::int8_t v) { return v < -1 || v > 100; })) {
    return refuse("map malformed", "a cell outside -1..100");
  }
  const std::uint64_t h = mapHash(g);
  if (grid_ && h == hash_) {
    o.unchanged = true;
    return o;
  }
  if (!grid_ && status_ == Status::Refused && h == hash_) {
    o.unchanged = true;  // the same map the service refused: it would refuse it again
    return o;
  }
  grid_ = std::move(map.grid);
  hash_ = h;
  load_time_ = map.load_time;
  version_.reset();
  status_ = Status::Pending;
  reason_ = "map not uploaded yet";
  detail_.clear();
  backoff_ = 0.0;
  next_try_ = now;
  o.accepted = true;
  return o;
}

const client::OccupancyGridMap* MapSync::due(double now) const {
  if (status_ != Status::Pending || !grid_ || now < next_try_) return nullptr;
  return &*grid_;
}

void MapSync::finish(const client::Result<client::MapInfo>& r, double now) {
  if (status_ != Status::Pending || !grid_) return;
  ++uploads_;
  const auto& g = *grid_;
  const std::string what = std::to_string(g.width) + " x " + std::to_string(g.height) + " cells at " +
                           std::to_string(g.resolution) + " m";
  if (r) {
    status_ = Status::Uploaded;
    version_ = r->version;
    reason_.clear();
    detail_ = "map '" + config_.id + "' (" + what + ", map_load_time " + std::to_string(load_time_) +
              ") uploaded: version " + std::to_string(r->version);
    backoff_ = 0.0;
    return;
  }
  const client::Error& e = r.error();
  detail_ = "map upload: " + e.message();
  auto retry = [&](const char* reason) {
    reason_ = reason;
    backoff_ = backoff_ == 0.0 ? config_.retry_initial : std::min(config_.retry_max, 2.0 * backoff_);
    double wait = backoff_;
    if (e.retry_after) wait = std::max(wait, std::min(*e.retry_after, config_.retry_max));
    next_try_ = now + wait;
    detail_ += " (retry in " + std::to_string(wait) + " s)";
  };
  auto refuse = [&](const char* reason) {
    status_ = Status::Refused;
    reason_ = reason;
    grid_.reset();  // keeps hash_: the same map again is not sent again
  };
  switch (e.kind) {
    case client::ErrorKind::Connection:
      return retry("service unreachable");
    case client::ErrorKind::Timeout:
      return retry("service too slow");
    case client::ErrorKind::Overloaded:
      return retry("service overloaded");
    case client::ErrorKind::Protocol:
      return retry("bad answer from service");
    case client::ErrorKind::InvalidArgument:
      return refuse("map refused by the client");
    case client::ErrorKind::Problem:
      if (e.status >= 500) return retry("service error");
      if (e.status == 413) return refuse("map too large for the service");
      if (e.status == 401 || e.status == 403) return refuse("map upload not authorised");
      return refuse("map refused by the service");
  }
}

void MapSync::invalidate(const std::string& why, double now) {
  if (status_ != Status::Uploaded) return;
  status_ = Status::Pending;
  version_.reset();
  reason_ = "map not on the service";
  detail_ = why;
  backoff_ = 0.0;
  next_try_ = now;
}

}  // namespace followahead::bridge
