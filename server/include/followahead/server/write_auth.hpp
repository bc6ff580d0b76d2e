#pragma once

#include <array>
#include <optional>
#include <string>

#include "followahead/server/http.hpp"
#include "followahead/server/problem.hpp"
#include "followahead/server/server_config.hpp"

namespace followahead::server {

/// Who may change maps. Read from the configuration once, at start:
///   - a token file (--write-token-file): writes must carry `Authorization: Bearer <token>`; the token is
///     compared in constant time (SHA-256 of both, CRYPTO_memcmp), so neither its bytes nor its length leak;
///   - no token file: writes are refused (403) unless --allow-anonymous-writes;
///   - a maps folder the server cannot write (a read-only mount): writes are refused (403) whatever the
///   token.
/// Immutable after construction; thread-safe.
class WriteAuth {
 public:
  enum class Mode { ReadOnly, Token, Anonymous };

  /// Throws std::runtime_error for a token file that cannot be read, is empty or holds more than a token.
  explicit WriteAuth(const ServerConfig& config);

  Mode mode() const { return mode_; }
  /// PUT/DELETE can succeed at all (with the token when one is configured).
  bool writable() const { return mode_ != Mode::ReadOnly && folder_writable_; }
  /// nullopt when `request` may write; else the 401 or 403 problem (with WWW-Authenticate for 401).
  std::optional<Problem> check(const Request& request) const;
  /// One line for the start-up log.
  std::string describe() const;

 private:
  Mode mode_ = Mode::ReadOnly;
  std::array<unsigned char, 32> token_sha256_{};
  std::string source_;
  bool folder_writable_ = true;
  std::string folder_;
};

}  // namespace followahead::server
