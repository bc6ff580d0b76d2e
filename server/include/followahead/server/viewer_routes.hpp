#pragma once

#include <filesystem>
#include <functional>
#include <span>
#include <string_view>

#include "followahead/plan.hpp"
#include "followahead/server/map_cache.hpp"
#include "followahead/server/plan_api.hpp"

namespace httplib {
class Server;
struct Request;
struct Response;
}  // namespace httplib

namespace followahead::server {

/// One file of the debug viewer page, compiled into the binary (server/viewer/, see embed_assets.cmake).
struct ViewerAsset {
  std::string_view path;          ///< relative to server/viewer/, e.g. "viewer.js"
  std::string_view content_type;
  std::string_view body;
};
/// Static storage; generated at build time.
std::span<const ViewerAsset> embeddedViewerAssets();

/// Called by the plan pipeline with a plan it would answer 200 to (Ok or NoGoal), while the map and the
/// planner's result are still held; writes the answer into `res`.
using PlanAnswer = std::function<void(const PlanQuery& query, const World& world, const PlanResult& result,
                                      const PlanMapInfo& map, double plan_ms, httplib::Response& res)>;
/// The service's own POST /v1/plan handling (content type, parsing, schema, map cache, admission, planning,
/// problem answers), ending in `answer` instead of the JSON writer.
using PlanPipeline =
    std::function<void(const httplib::Request& req, httplib::Response& res, const PlanAnswer& answer)>;

struct ViewerRoutesConfig {
  /// Serve the page's files from this folder instead of the embedded copy (edit-and-reload while working
  /// on the page). Empty: the FA_VIEWER_DIR environment variable, else the embedded copy.
  std::filesystem::path dir;
};

/// Registers the debug viewer on `http`:
///   GET  /                    -> 302 to /viewer/
///   GET  /viewer/, /viewer/*  -> the page (index.html, viewer.js, viewer.css)
///   GET  /v1/maps/{id}/image  -> image/png, the map's grid (an OctoMap's collision slice), one pixel per cell,
///                                top row = highest y; X-Map-Resolution, X-Map-Origin-X/-Y/-Theta headers
///   POST /v1/plan/render      -> image/png, the plan of the same body as /v1/plan, drawn by io::renderPlanPng
/// `maps` and `plan` must outlive `http`. Thread-safe as the handlers of httplib are.
void registerViewerRoutes(httplib::Server& http, MapCache& maps, PlanPipeline plan, ViewerRoutesConfig config = {});

}  // namespace followahead::server
