// fa-server: flags (each also an FA_* environment variable), logging, signals. Everything else lives in
// followahead_server (server/src/).
#include <pthread.h>
#include <signal.h>

#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <thread>

#include <CLI/CLI.hpp>
#include <spdlog/spdlog.h>

#include "followahead/server/service.hpp"

namespace fs = std::filesystem;

namespace {

// The bundled weights and maps: next to an installed binary (<prefix>/share/followahead), else in the
// source tree the binary was built from.
fs::path bundled(const fs::path& relative) {
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    const fs::path installed = exe.parent_path().parent_path() / "share" / "followahead" / relative;
    if (fs::exists(installed, ec)) return installed;
  }
  return fs::path(FA_SOURCE_DIR) / relative;
}

}  // namespace

int main(int argc, char** argv) {
  followahead::server::ServerConfig config;
  config.weights = bundled("models/qnet-default.json");
  config.maps = fs::exists("examples/maps") ? fs::path("examples/maps") : bundled("examples/maps");
  std::string weights = config.weights.string(), maps = config.maps.string();
  bool no_access_log = false;

  CLI::App app{"fa-server: the follow-ahead planning service (HTTP/JSON, API v1)"};
  app.option_defaults()->always_capture_default();
  app.add_option("--host", config.host, "address to listen on")->envname("FA_HOST");
  app.add_option("--port", config.port, "TCP port (0 = any free port)")->envname("FA_PORT");
  app.add_option("--weights", weights, "Q-net weights JSON")->envname("FA_WEIGHTS");
  app.add_option("--maps", maps, "map folder: <id>.yaml (+ image), <id>.bt, <id>.ot")->envname("FA_MAPS");
  app.add_option("--map-cache-mb", config.map_cache_mb, "byte budget of the map cache, MiB")->envname("FA_MAP_CACHE_MB");
  app.add_option("--threads", config.threads, "planner threads (0 = one per core)")->envname("FA_THREADS");
  app.add_option("--queue", config.queue, "plans that may wait for a planner before 503 (-1 = 4 x threads)")
      ->envname("FA_QUEUE");
  app.add_option("--http-threads", config.http_threads,
                 "connection threads (0 = threads + queue + 16; each keep-alive connection holds one)")
      ->envname("FA_HTTP_THREADS");
  app.add_option("--max-body-kb", config.max_body_kb, "largest request body, KiB (413 above)")->envname("FA_MAX_BODY_KB");
  app.add_option("--max-map-pixels", config.max_map_pixels, "largest PNG/PGM map upload, pixels (422 above)")
      ->envname("FA_MAX_MAP_PIXELS");
  app.add_option("--max-expansions", config.max_expansions, "largest options.expansions (422 above)")
      ->envname("FA_MAX_EXPANSIONS");
  app.add_option("--log-level", config.log_level, "trace|debug|info|warn|error|critical|off")->envname("FA_LOG_LEVEL");
  app.add_flag("--no-access-log", no_access_log, "do not log one line per request")->envname("FA_NO_ACCESS_LOG");
  CLI11_PARSE(app, argc, argv);
  config.weights = weights;
  config.maps = maps;
  config.access_log = !no_access_log;

  try {
    config.validate();
  } catch (const std::invalid_argument& e) {
    std::cerr << "fa-server: " << e.what() << "\n";
    return 2;
  }
  spdlog::set_level(spdlog::level::from_str(config.log_level));
  spdlog::set_pattern("%Y-%m-%dT%H:%M:%S.%e %^%l%$ %v");

  // Block SIGINT/SIGTERM before any thread exists, so only the watcher below receives them.
  sigset_t signals;
  sigemptyset(&signals);
  sigaddset(&signals, SIGINT);
  sigaddset(&signals, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &signals, nullptr);

  try {
    followahead::server::Service service(config);
    spdlog::info("weights {} sha256 {}", config.weights.string(), service.weightsSha256());
    spdlog::info("maps from {}", fs::absolute(config.maps).string());
    service.bind();
    std::thread watcher([&] {
      int sig = 0;
      sigwait(&signals, &sig);
      spdlog::info("signal {}: no new connections; finishing the requests in flight", sig == SIGTERM ? "SIGTERM" : "SIGINT");
      service.stop();
    });
    const bool ok = service.run();
    if (watcher.joinable()) {
      pthread_kill(watcher.native_handle(), SIGTERM);  // wakes the watcher if run() ended by itself
      watcher.join();
    }
    spdlog::info("stopped");
    return ok ? 0 : 1;
  } catch (const followahead::server::StartupError& e) {
    spdlog::critical("cannot start: {}", e.what());
    return 2;
  } catch (const std::exception& e) {
    spdlog::critical("cannot start: {}", e.what());
    return 2;
  }
}
