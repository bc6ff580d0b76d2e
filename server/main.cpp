// fa-server: flags (each also an FA_* environment variable), logging, signals. Everything else lives in
// followahead_server (server/src/).
#include <pthread.h>
#include <signal.h>

#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <thread>

#include <spdlog/spdlog.h>
#include <CLI/CLI.hpp>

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
  config.lead_weights = bundled("models/qnet-lead.json");
  config.maps = fs::exists("examples/maps") ? fs::path("examples/maps") : bundled("examples/maps");
  std::string weights = config.weights.string(), maps = config.maps.string();
  std::string lead_weights = config.lead_weights.string();
  bool no_access_log = false;

  CLI::App app{"fa-server: the follow-ahead planning service (HTTP/JSON, API v1)"};
  app.option_defaults()->always_capture_default();
  app.add_option("--host", config.host, "address to listen on")->envname("FA_HOST");
  app.add_option("--port", config.port, "TCP port (0 = any free port)")->envname("FA_PORT");
  app.add_option("--weights", weights, "the paper's Q-net weights JSON (methods mcts_drl, drl)")
      ->envname("FA_WEIGHTS");
  app.add_option("--lead-weights", lead_weights,
                 "method lead's leaf net (fa-train --actions lead); empty: lead uses --weights")
      ->envname("FA_LEAD_WEIGHTS");
  app.add_option("--maps", maps, "map folder: <id>.yaml (+ image), <id>.bt, <id>.ot")->envname("FA_MAPS");
  app.add_option("--map-cache-mb", config.map_cache_mb, "byte budget of the map cache, MiB")
      ->envname("FA_MAP_CACHE_MB");
  app.add_option("--threads", config.threads, "planner threads (0 = one per core)")->envname("FA_THREADS");
  app.add_option("--queue", config.queue, "plans that may wait for a planner before 503 (-1 = 4 x threads)")
      ->envname("FA_QUEUE");
  app.add_option("--http-threads", config.http_threads,
                 "I/O threads serving every connection (0 = 1 per 4 cores; connections hold no thread)")
      ->envname("FA_HTTP_THREADS");
  app.add_option("--max-body-kb", config.max_body_kb, "largest request body, KiB (413 above)")
      ->envname("FA_MAX_BODY_KB");
  app.add_option("--max-map-pixels", config.max_map_pixels, "largest PNG/PGM map upload, pixels (422 above)")
      ->envname("FA_MAX_MAP_PIXELS");
  app.add_option("--max-expansions", config.max_expansions, "largest options.expansions (422 above)")
      ->envname("FA_MAX_EXPANSIONS");
  app.add_option("--max-connections", config.max_connections,
                 "open connections at most; beyond: an idle one is closed, else 503 + Retry-After")
      ->envname("FA_MAX_CONNECTIONS");
  app.add_option("--read-deadline-s", config.read_deadline_s,
                 "a request must arrive within this + 1 s per --read-min-rate-kib received (else 408)")
      ->envname("FA_READ_DEADLINE_S");
  app.add_option("--read-min-rate-kib", config.read_min_rate_kib, "KiB per second a slow upload must keep up")
      ->envname("FA_READ_MIN_RATE_KIB");
  app.add_option("--keep-alive-s", config.keep_alive_s, "an idle connection is closed after this")
      ->envname("FA_KEEP_ALIVE_S");
  app.add_option("--drain-s", config.drain_s, "SIGTERM: requests still in flight after this are cut")
      ->envname("FA_DRAIN_S");
  std::string token_file, tls_cert, tls_key;
  app.add_option("--write-token-file", token_file,
                 "file with the token PUT/DELETE /v1/maps need (Authorization: Bearer); without it maps are "
                 "read-only")
      ->envname("FA_WRITE_TOKEN_FILE");
  app.add_flag("--allow-anonymous-writes", config.allow_anonymous_writes,
               "without a token file, let anyone PUT/DELETE maps (trusted networks only)")
      ->envname("FA_ALLOW_ANONYMOUS_WRITES");
  app.add_option("--tls-cert", tls_cert, "PEM certificate chain: serve HTTPS (with --tls-key)")
      ->envname("FA_TLS_CERT");
  app.add_option("--tls-key", tls_key, "PEM private key of --tls-cert")->envname("FA_TLS_KEY");
  app.add_option("--log-level", config.log_level, "trace|debug|info|warn|error|critical|off")
      ->envname("FA_LOG_LEVEL");
  app.add_flag("--no-access-log", no_access_log, "do not log one line per request")
      ->envname("FA_NO_ACCESS_LOG");
  CLI11_PARSE(app, argc, argv);
  config.weights = weights;
  config.lead_weights = lead_weights;
  config.maps = maps;
  config.access_log = !no_access_log;
  config.write_token_file = token_file;
  config.tls_cert = tls_cert;
  config.tls_key = tls_key;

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
    if (!config.lead_weights.empty())
      spdlog::info("lead weights {} sha256 {}", config.lead_weights.string(), service.leadWeightsSha256());
    spdlog::info("maps from {}", fs::absolute(config.maps).string());
    service.bind();
    std::thread watcher([&] {
      int sig = 0;
      sigwait(&signals, &sig);
      spdlog::info("signal {}: no new connections; finishing the requests in flight",
                   sig == SIGTERM ? "SIGTERM" : "SIGINT");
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
