#pragma once

#include <filesystem>
#include <span>
#include <string_view>

namespace followahead::server {

/// One file of the debug viewer page, compiled into the binary (server/viewer/, see embed_assets.cmake).
struct ViewerAsset {
  std::string_view path;  ///< relative to server/viewer/, e.g. "viewer.js"
  std::string_view content_type;
  std::string_view body;
};
/// Static storage; generated at build time.
std::span<const ViewerAsset> embeddedViewerAssets();

/// The viewer's routes (server/src/routes/viewer.cpp):
///   GET /                    -> 302 to /viewer/
///   GET /viewer/, /viewer/*  -> the page (index.html, viewer.js, viewer.css)
/// Its data routes are the maps' and the plans': GET /v1/maps/{id}/image, POST /v1/plan/render.
struct ViewerRoutesConfig {
  /// Serve the page's files from this folder instead of the embedded copy (edit-and-reload while working
  /// on the page). Empty: the FA_VIEWER_DIR environment variable, else the embedded copy.
  std::filesystem::path dir;
};

}  // namespace followahead::server
