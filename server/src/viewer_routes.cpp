#include "followahead/server/viewer_routes.hpp"

#include <charconv>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string>

#include <httplib.h>

#include "followahead/io/plan_render.hpp"
#include "followahead/server/problem.hpp"

namespace followahead::server {
namespace {

void sendProblem(const httplib::Request& req, httplib::Response& res, const Problem& p) {
  res.status = httpStatus(p.kind);
  res.set_content(problemJson(p, req.path, res.get_header_value("X-Request-ID")), "application/problem+json");
}

void methodNotAllowed(const httplib::Request& req, httplib::Response& res, const char* allow) {
  res.set_header("Allow", allow);
  sendProblem(req, res, {ProblemKind::MethodNotAllowed, req.method + " is not allowed here; use " + allow, {}});
}

std::string formatNumber(double v) {
  char buf[32];
  auto [end, ec] = std::to_chars(buf, buf + sizeof buf, v);
  return ec == std::errc() ? std::string(buf, end) : "0";
}

// An integer query parameter in [lo, hi]; records a problem otherwise.
bool intParam(const httplib::Request& req, const char* name, int lo, int hi, int& out, Problem& problem) {
  if (!req.has_param(name)) return true;
  const std::string text = req.get_param_value(name);
  int v = 0;
  auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
  if (ec != std::errc() || end != text.data() + text.size() || v < lo || v > hi) {
    problem.errors.push_back({"", "query parameter '" + std::string(name) + "' must be an integer in [" +
                                      std::to_string(lo) + ", " + std::to_string(hi) + "]"});
    return false;
  }
  out = v;
  return true;
}

bool boolParam(const httplib::Request& req, const char* name, bool& out, Problem& problem) {
  if (!req.has_param(name)) return true;
  const std::string v = req.get_param_value(name);
  if (v == "1" || v == "true") return out = true, true;
  if (v == "0" || v == "false") return out = false, true;
  problem.errors.push_back({"", "query parameter '" + std::string(name) + "' must be 0, 1, true or false"});
  return false;
}

class AssetSource {
 public:
  explicit AssetSource(std::filesystem::path dir) : dir_(std::move(dir)) {}

  // Only the files the build embedded are served, from disk in dir mode: a request path is never a file path.
  bool serve(const std::string& name, httplib::Response& res) const {
    for (const ViewerAsset& a : embeddedViewerAssets()) {
      if (a.path != name) continue;
      std::string body(a.body);
      if (!dir_.empty()) {
        std::ifstream in(dir_ / std::string(a.path), std::ios::binary);
        if (!in) return false;
        body.assign(std::istreambuf_iterator<char>(in), {});
      }
      res.set_header("Cache-Control", "no-cache");
      res.set_content(std::move(body), std::string(a.content_type));
      return true;
    }
    return false;
  }

 private:
  std::filesystem::path dir_;
};

}  // namespace

void registerViewerRoutes(httplib::Server& http, MapCache& maps, PlanPipeline plan, ViewerRoutesConfig config) {
  if (config.dir.empty()) {
    if (const char* env = std::getenv("FA_VIEWER_DIR"); env != nullptr && *env != '\0') config.dir = env;
  }
  auto assets = std::make_shared<const AssetSource>(config.dir);

  http.Get("/", [](const httplib::Request&, httplib::Response& res) { res.set_redirect("/viewer/"); });
  http.Get("/viewer", [](const httplib::Request&, httplib::Response& res) { res.set_redirect("/viewer/"); });
  http.Get(R"(/viewer/(.*))", [assets](const httplib::Request& req, httplib::Response& res) {
    const std::string name = req.matches[1].str().empty() ? "index.html" : req.matches[1].str();
    if (!assets->serve(name, res)) {
      sendProblem(req, res, {ProblemKind::NotFound, "the viewer has no file '" + name + "'", {}});
    }
  });

  http.Get(R"(/v1/maps/([^/]+)/image)", [&maps](const httplib::Request& req, httplib::Response& res) {
    const std::string id = req.matches[1];
    if (!validMapId(id)) {
      return sendProblem(req, res, {ProblemKind::BadParameter,
                                    "'" + id + "' is not a map id (^[A-Za-z0-9][A-Za-z0-9._-]{0,63}$)",
                                    {{"", "bad map id"}}});
    }
    MapCache::Lookup lookup;
    try {
      lookup = maps.get(id);
    } catch (const MapNotFound& e) {
      return sendProblem(req, res, {ProblemKind::NotFound, e.what(), {}});
    } catch (const MapUnreadable& e) {
      return sendProblem(req, res, {ProblemKind::Unprocessable, e.what(), {}});
    }
    const OccupancyGrid* grid = io::drawableGrid(*lookup.map->world);
    if (grid == nullptr) {
      return sendProblem(req, res, {ProblemKind::Unprocessable, "map '" + id + "' has no 2D grid to draw", {}});
    }
    const GridInfo& info = grid->info();
    const auto png = io::renderGridPng(*grid);
    res.set_header("X-Map-Resolution", formatNumber(info.resolution));
    res.set_header("X-Map-Origin-X", formatNumber(info.origin.x));
    res.set_header("X-Map-Origin-Y", formatNumber(info.origin.y));
    res.set_header("X-Map-Origin-Theta", formatNumber(info.origin.theta));
    res.set_header("X-Map-Version", std::to_string(lookup.map->version));
    res.set_header("Cache-Control", "no-cache");
    res.set_content(std::string(png.begin(), png.end()), "image/png");
  });
  const std::string image_path = R"(/v1/maps/([^/]+)/image)";
  auto only_get = [](const httplib::Request& req, httplib::Response& res) { methodNotAllowed(req, res, "GET"); };
  http.Post(image_path, only_get).Put(image_path, only_get).Delete(image_path, only_get).Patch(image_path, only_get);

  http.Post("/v1/plan/render", [plan](const httplib::Request& req, httplib::Response& res) {
    io::RenderOptions options;
    Problem bad{ProblemKind::BadParameter, "", {}};
    intParam(req, "max_size", 64, 4096, options.max_size, bad);
    intParam(req, "min_size", 16, 4096, options.min_size, bad);
    options.min_size = std::min(options.min_size, options.max_size);
    boolParam(req, "legend", options.legend, bad);
    boolParam(req, "scale_bar", options.scale_bar, bad);
    if (!bad.errors.empty()) {
      bad.detail = bad.errors.front().message;
      return sendProblem(req, res, bad);
    }
    plan(req, res, [&options](const PlanQuery& query, const World& world, const PlanResult& result,
                              const PlanMapInfo& map, double plan_ms, httplib::Response& out) {
      const auto png = io::renderPlanPng(world, query.request, result, options);
      out.status = 200;
      out.set_header("X-Plan-Status", toString(result.status));
      out.set_header("X-Plan-Ms", formatNumber(plan_ms));
      if (!map.id.empty()) out.set_header("X-Map-Version", std::to_string(map.version));
      out.set_content(std::string(png.begin(), png.end()), "image/png");
    });
  });
  auto only_post = [](const httplib::Request& req, httplib::Response& res) { methodNotAllowed(req, res, "POST"); };
  http.Get("/v1/plan/render", only_post)
      .Put("/v1/plan/render", only_post)
      .Delete("/v1/plan/render", only_post)
      .Patch("/v1/plan/render", only_post);
}

}  // namespace followahead::server
