#pragma once

#include <cstddef>
#include <filesystem>
#include <string>

namespace followahead::server {

/// Start-up settings of fa-server (flags, or FA_* environment variables in main.cpp). Plain data.
struct ServerConfig {
  std::string host = "127.0.0.1";
  int port = 8080;                     ///< 0 = any free port (the bound one is logged and returned)
  std::filesystem::path weights;       ///< Q-net weights JSON; required
  std::filesystem::path lead_weights;  ///< method lead's leaf net (fa-train --actions lead); empty: `weights`
  std::filesystem::path maps = "examples/maps";  ///< map folder: <id>.yaml (+ image), <id>.bt, <id>.ot
  std::size_t map_cache_mb =
      512;               ///< byte budget of the map cache (LRU); a map larger than it is still served
  int threads = 0;       ///< planner threads; 0 = hardware concurrency
  int queue = -1;        ///< plans allowed to wait for a planner; -1 = 4 x threads
  int http_threads = 0;  ///< I/O threads serving every connection; 0 = 1 per 4 cores, at least 1
  std::size_t max_body_kb = 4096;  ///< larger bodies answer 413
  /// Largest PNG/PGM map upload, in pixels (= cells): 2^24 is 4096 x 4096, 205 m square at 5 cm, the same
  /// bound as an OctoMap's 2D slice. A few KiB of PNG can declare gigapixels; this caps what one PUT costs.
  long long max_map_pixels = 1LL << 24;
  int max_expansions = 20000;      ///< larger options.expansions answer 422
  std::string log_level = "info";  ///< trace | debug | info | warn | error | off
  bool access_log = true;

  // The transport (server/src/transport.hpp: what a slow client gets).
  int max_connections = 10000;      ///< open connections; capped by the file-descriptor limit at start
  double read_deadline_s = 10.0;    ///< a request's headers + body: this + 1 s per read_min_rate_kib received
  double read_min_rate_kib = 16.0;  ///< KiB per second
  double keep_alive_s = 60.0;       ///< an idle connection is closed after this
  double drain_s = 20.0;            ///< SIGTERM: connections still busy after this are closed

  // Who may change maps (PUT/DELETE /v1/maps/{id}).
  std::filesystem::path write_token_file;  ///< the token writes must present as Bearer; empty: none
  bool allow_anonymous_writes = false;     ///< without a token file: writes need no credential

  // TLS (PEM files); both or neither.
  std::filesystem::path tls_cert;
  std::filesystem::path tls_key;

  /// Throws std::invalid_argument naming the field.
  void validate() const;
  int effectiveThreads() const;
  int effectiveQueue() const;
  int effectiveHttpThreads() const;
};

}  // namespace followahead::server
