// The debug viewer's page: GET /, /viewer, /viewer/{file}. Its files are compiled in (server/viewer/).
#include <cstdlib>
#include <fstream>
#include <iterator>

#include "routes.hpp"

namespace followahead::server::routes {
namespace {

Response redirect(const char* to) {
  Response r = Response::empty(httpStatus(Success::Found));
  r.header("Location", to);
  return r;
}

// Only the files the build embedded are served (from disk in dir mode): a request path is never a file path.
Response file(const Request& request, const std::filesystem::path& dir) {
  const std::string name = request.params.at(0).empty() ? "index.html" : request.params.at(0);
  for (const ViewerAsset& a : embeddedViewerAssets()) {
    if (a.path != name) continue;
    std::string body(a.body);
    if (!dir.empty()) {
      std::ifstream in(dir / std::string(a.path), std::ios::binary);
      if (!in) break;
      body.assign(std::istreambuf_iterator<char>(in), {});
    }
    Response r{httpStatus(Success::Ok), std::string(a.content_type), std::move(body), {}, false};
    r.header("Cache-Control", "no-cache");
    return r;
  }
  throw ProblemError(ProblemKind::NotFound, "the viewer has no file '" + name + "'");
}

}  // namespace

void addViewerRoutes(Router& router, ServiceState&, ViewerRoutesConfig config) {
  if (config.dir.empty()) {
    if (const char* env = std::getenv("FA_VIEWER_DIR"); env != nullptr && *env != '\0') config.dir = env;
  }
  router.add("GET", "/", Work::Inline, [](const Request&, RouteContext&) { return redirect("/viewer/"); });
  router.add("GET", "/viewer", Work::Inline,
             [](const Request&, RouteContext&) { return redirect("/viewer/"); });
  // In dir mode the file is read from disk: a map thread, not the I/O thread.
  router.add("GET", "/viewer/{file...}", config.dir.empty() ? Work::Inline : Work::Maps,
             [dir = config.dir](const Request& q, RouteContext&) { return file(q, dir); });
}

}  // namespace followahead::server::routes
