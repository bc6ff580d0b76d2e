// GET /v1/maps, GET/PUT/DELETE /v1/maps/{id}, GET /v1/maps/{id}/image. They touch the disk: Work::Maps.
#include <charconv>

#include <nlohmann/json.hpp>

#include "followahead/api/codec.hpp"
#include "followahead/io/plan_render.hpp"
#include "followahead/server/plan_api.hpp"
#include "routes.hpp"

namespace followahead::server::routes {
namespace {

api::MapInfo toApi(const MapListing& m) {
  api::MapInfo out;
  out.id = m.id;
  out.kind = toString(m.kind);
  out.format = toString(m.format);
  out.resolution = m.resolution;
  out.width = m.width;
  out.height = m.height;
  if (m.origin) out.origin = api::Pose{m.origin->x, m.origin->y, m.origin->theta};
  out.bytes = static_cast<std::int64_t>(m.file_bytes);
  if (m.memory_bytes) out.memory_bytes = static_cast<std::int64_t>(*m.memory_bytes);
  out.version = static_cast<std::int64_t>(m.version);
  out.loaded = m.loaded;
  return out;
}

std::string formatNumber(double v) {
  char buf[32];
  auto [end, ec] = std::to_chars(buf, buf + sizeof buf, v);
  return ec == std::errc() ? std::string(buf, end) : "0";
}

Response listMaps(ServiceState& s) {
  std::vector<api::MapInfo> maps;
  for (const auto& m : s.maps.list()) maps.push_back(toApi(m));
  return jsonAnswer(Success::Ok, api::mapListJson(maps).dump());
}

Response getMap(const Request& request, ServiceState& s) {
  return jsonAnswer(Success::Ok, api::toJson(toApi(s.maps.describe(mapIdOf(request)))).dump());
}

Response deleteMap(const Request& request, ServiceState& s) {
  s.maps.remove(mapIdOf(request));
  return Response::empty(httpStatus(Success::NoContent));
}

// An OccupancyGrid JSON body: schema, then the codec (which also checks data has width * height values).
std::shared_ptr<const LoadedMap> putGridJson(const std::string& id, const Request& request, ServiceState& s) {
  nlohmann::json doc;
  if (auto p = parseJsonBody(request.body, doc)) throw ProblemError(std::move(*p));
  if (auto errors = s.validator.validate("map-upload.schema.json", doc); !errors.empty()) {
    const std::string detail = "at '" + errors.front().pointer + "': " + errors.front().detail;
    throw ProblemError(ProblemKind::SchemaViolation, detail, std::move(errors));
  }
  auto grid = api::occupancyGridFromJson(doc);
  if (!grid) throw ProblemError(ProblemKind::Unprocessable, grid.errors().front().detail, grid.errors());
  GridInfo info;
  info.resolution = grid->resolution;
  info.width = grid->width;
  info.height = grid->height;
  info.origin = {grid->origin.x, grid->origin.y, grid->origin.theta};
  return s.maps.putGrid(id, OccupancyGrid::fromOccupancyValues(info, grid->data));
}

// A PNG or PGM body with map_server's parameters in the query.
std::shared_ptr<const LoadedMap> putImage(const std::string& id, const Request& request, bool png,
                                          ServiceState& s) {
  Problem bad;
  const auto resolution = numberParam(request, "resolution", std::nullopt, bad);
  const auto ox = numberParam(request, "origin_x", 0.0, bad);
  const auto oy = numberParam(request, "origin_y", 0.0, bad);
  const auto oth = numberParam(request, "origin_theta", 0.0, bad);
  const auto occ = numberParam(request, "occupied_thresh", 0.65, bad);
  const auto fre = numberParam(request, "free_thresh", 0.196, bad);
  const auto neg = numberParam(request, "negate", 0.0, bad);
  if (resolution && !(*resolution > 0))
    bad.errors.push_back({"", "query parameter 'resolution' must be > 0"});
  throwIfBad(bad);
  return s.maps.putImage(id, request.body, png ? "png" : "pgm", *resolution, {*ox, *oy, *oth}, *neg != 0.0,
                         *occ, *fre);
}

Response putMap(const Request& request, ServiceState& s) {
  const std::string id = mapIdOf(request);
  const bool existed = s.maps.exists(id);
  std::shared_ptr<const LoadedMap> stored;
  if (request.param("format") == std::optional<std::string>("bt")) {
    if (!request.mediaTypeIs("application/octet-stream"))
      throw ProblemError(ProblemKind::UnsupportedMediaType, "?format=bt takes application/octet-stream");
    stored = s.maps.putOctoMap(id, request.body);
  } else if (request.mediaTypeIs("application/json")) {
    stored = putGridJson(id, request, s);
  } else if (request.mediaTypeIs("image/png")) {
    stored = putImage(id, request, true, s);
  } else if (request.mediaTypeIs("image/x-portable-graymap") ||
             request.mediaTypeIs("image/x-portable-anymap")) {
    stored = putImage(id, request, false, s);
  } else {
    throw ProblemError(ProblemKind::UnsupportedMediaType,
                       "PUT /v1/maps/{id} takes application/json (OccupancyGrid), image/png or "
                       "image/x-portable-graymap (with ?resolution=&origin_x=&origin_y=), or "
                       "application/octet-stream with ?format=bt");
  }
  Response r =
      jsonAnswer(existed ? Success::Ok : Success::Created, api::toJson(toApi(listingOf(*stored))).dump());
  r.header("Location", "/v1/maps/" + id);
  return r;
}

// The map's grid (an OctoMap's collision slice) as a PNG, one pixel per cell, for the viewer.
Response mapImage(const Request& request, ServiceState& s) {
  const std::string id = mapIdOf(request);
  const auto lookup = s.maps.get(id);
  const OccupancyGrid* grid = io::drawableGrid(*lookup.map->world);
  if (grid == nullptr)
    throw ProblemError(ProblemKind::Unprocessable, "map '" + id + "' has no 2D grid to draw");
  const GridInfo& info = grid->info();
  const auto png = io::renderGridPng(*grid);
  Response r{httpStatus(Success::Ok), "image/png", std::string(png.begin(), png.end()), {}, false};
  r.header("X-Map-Resolution", formatNumber(info.resolution))
      .header("X-Map-Origin-X", formatNumber(info.origin.x))
      .header("X-Map-Origin-Y", formatNumber(info.origin.y))
      .header("X-Map-Origin-Theta", formatNumber(info.origin.theta))
      .header("X-Map-Version", std::to_string(lookup.map->version))
      .header("Cache-Control", "no-cache");
  return r;
}

}  // namespace

void addMapRoutes(Router& router, ServiceState& s) {
  router.add("GET", "/v1/maps", Work::Maps, [&s](const Request&, RouteContext&) { return listMaps(s); });
  router.add("GET", "/v1/maps/{id}", Work::Maps,
             [&s](const Request& q, RouteContext&) { return getMap(q, s); });
  router.add(
      "PUT", "/v1/maps/{id}", Work::Maps, [&s](const Request& q, RouteContext&) { return putMap(q, s); },
      true);
  router.add(
      "DELETE", "/v1/maps/{id}", Work::Maps,
      [&s](const Request& q, RouteContext&) { return deleteMap(q, s); }, true);
  router.add("GET", "/v1/maps/{id}/image", Work::Maps,
             [&s](const Request& q, RouteContext&) { return mapImage(q, s); });
}

}  // namespace followahead::server::routes
