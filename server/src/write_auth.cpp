#include "followahead/server/write_auth.hpp"

#include <openssl/crypto.h>
#include <openssl/evp.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cctype>
#include <fstream>
#include <iterator>
#include <stdexcept>

namespace followahead::server {
namespace {

std::array<unsigned char, 32> sha256(const std::string& bytes) {
  std::array<unsigned char, 32> out{};
  unsigned int n = 0;
  if (EVP_Digest(bytes.data(), bytes.size(), out.data(), &n, EVP_sha256(), nullptr) != 1 || n != out.size())
    throw std::runtime_error("sha256 failed");
  return out;
}

// RFC 6750's b64token: ALPHA / DIGIT / "-" / "." / "_" / "~" / "+" / "/", then "="s.
bool isTokenChar(char c) {
  return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '-' || c == '.' ||
         c == '_' || c == '~' || c == '+' || c == '/' || c == '=';
}

constexpr const char* kChallenge = "Bearer realm=\"fa-server\"";

}  // namespace

WriteAuth::WriteAuth(const ServerConfig& config)
    : folder_writable_(::access(config.maps.c_str(), W_OK) == 0), folder_(config.maps.string()) {
  if (config.write_token_file.empty()) {
    mode_ = config.allow_anonymous_writes ? Mode::Anonymous : Mode::ReadOnly;
    return;
  }
  const std::string path = config.write_token_file.string();
  std::ifstream in(config.write_token_file, std::ios::binary);
  if (!in) throw std::runtime_error("write token file " + path + " cannot be opened");
  std::string token((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  while (!token.empty() &&
         (token.back() == '\n' || token.back() == '\r' || token.back() == ' ' || token.back() == '\t'))
    token.pop_back();
  if (token.empty()) throw std::runtime_error("write token file " + path + " is empty");
  if (token.size() > 4096) throw std::runtime_error("write token file " + path + " holds more than a token");
  for (char c : token)
    if (!isTokenChar(c))
      throw std::runtime_error(
          "write token file " + path +
          ": a token is letters, digits and -._~+/= only (one line, e.g. openssl rand -hex 32)");
  mode_ = Mode::Token;
  token_sha256_ = sha256(token);
  source_ = path;
  struct stat st {};
  if (::stat(path.c_str(), &st) == 0 && (st.st_mode & 077) != 0)
    source_ += " (readable by others: chmod 600 it)";
  if (token.size() < 16) source_ += " (shorter than 16 characters: a guessable token)";
}

std::optional<Problem> WriteAuth::check(const Request& request) const {
  if (!folder_writable_ && mode_ != Mode::ReadOnly)
    return Problem{ProblemKind::Forbidden,
                   "the maps folder " + folder_ + " is read-only here: maps cannot be changed",
                   {},
                   {}};
  switch (mode_) {
    case Mode::Anonymous:
      return std::nullopt;
    case Mode::ReadOnly:
      return Problem{ProblemKind::Forbidden,
                     "this server takes no map writes: start it with --write-token-file (or, on a trusted "
                     "network, --allow-anonymous-writes)",
                     {},
                     {}};
    case Mode::Token:
      break;
  }
  const std::string* header = request.header("authorization");
  Problem missing{ProblemKind::Unauthorized,
                  "writes need the server's write token: Authorization: Bearer <token>",
                  {},
                  {{"WWW-Authenticate", kChallenge}}};
  if (header == nullptr) return missing;
  // "Bearer" is case-insensitive (RFC 9110 auth-scheme); one or more spaces before the token.
  const std::string& h = *header;
  std::string scheme = h.substr(0, 6);
  for (auto& c : scheme) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (h.size() < 8 || scheme != "bearer" || h[6] != ' ') return missing;
  std::size_t start = 6;
  while (start < h.size() && h[start] == ' ') ++start;
  std::size_t end = h.size();
  while (end > start && (h[end - 1] == ' ' || h[end - 1] == '\t')) --end;
  const std::string given = h.substr(start, end - start);
  const auto digest = sha256(given);
  if (CRYPTO_memcmp(digest.data(), token_sha256_.data(), digest.size()) == 0) return std::nullopt;
  return Problem{ProblemKind::Unauthorized,
                 "the bearer token is not this server's write token",
                 {},
                 {{"WWW-Authenticate", std::string(kChallenge) + ", error=\"invalid_token\""}}};
}

std::string WriteAuth::describe() const {
  if (!folder_writable_ && mode_ != Mode::ReadOnly)
    return "map writes: off (the maps folder " + folder_ + " is not writable; PUT/DELETE answer 403)";
  switch (mode_) {
    case Mode::ReadOnly:
      return "map writes: off (no --write-token-file; PUT/DELETE answer 403)";
    case Mode::Anonymous:
      return "map writes: anyone (--allow-anonymous-writes)";
    case Mode::Token:
      return "map writes: with the bearer token of " + source_;
  }
  return {};
}

}  // namespace followahead::server
