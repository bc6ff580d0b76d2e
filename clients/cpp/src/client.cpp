#include "followahead/client/client.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <random>
#include <sstream>
#include <stdexcept>
#include <thread>

#include <httplib.h>

#include "followahead/api/codec.hpp"
#include "followahead/client/json.hpp"

namespace followahead::client {
namespace {

using Clock = std::chrono::steady_clock;
using nlohmann::json;

double secondsSince(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

std::chrono::microseconds micros(double s) {
  return std::chrono::microseconds(static_cast<std::int64_t>(std::max(0.0, s) * 1e6));
}

// Retry-After as delay-seconds (RFC 9110); an HTTP-date is not honoured (the backoff applies instead).
std::optional<double> parseRetryAfter(const std::string& v) {
  if (v.empty()) return std::nullopt;
  char* end = nullptr;
  const double s = std::strtod(v.c_str(), &end);
  if (end == v.c_str() || *end != '\0' || !std::isfinite(s) || s < 0) return std::nullopt;
  return s;
}

}  // namespace

const char* toString(ErrorKind kind) {
  switch (kind) {
    case ErrorKind::Connection:
      return "connection";
    case ErrorKind::Timeout:
      return "timeout";
    case ErrorKind::Overloaded:
      return "overloaded";
    case ErrorKind::Problem:
      return "problem";
    case ErrorKind::Protocol:
      return "protocol";
    case ErrorKind::InvalidArgument:
      return "invalid_argument";
  }
  return "unknown";
}

std::string Error::message() const {
  std::ostringstream s;
  s << toString(kind);
  if (status) s << ' ' << status;
  if (!title.empty()) s << " (" << title << ')';
  if (!detail.empty()) s << ": " << detail;
  if (!errors.empty()) {
    s << " [";
    for (std::size_t i = 0; i < errors.size(); ++i) {
      s << (i ? "; " : "") << errors[i].pointer << ": " << errors[i].message;
    }
    s << ']';
  }
  if (retry_after) s << " (Retry-After " << *retry_after << " s)";
  if (attempts > 1) s << " after " << attempts << " attempts";
  return s.str();
}

void ClientConfig::validate() const {
  auto positive = [](double v, const char* name) {
    if (!(v > 0.0) || !std::isfinite(v))
      throw std::invalid_argument(std::string("ClientConfig.") + name + " must be > 0");
  };
  positive(connect_timeout, "connect_timeout");
  positive(read_timeout, "read_timeout");
  positive(write_timeout, "write_timeout");
  positive(backoff_initial, "backoff_initial");
  positive(backoff_max, "backoff_max");
  if (!(max_retry_after >= 0.0)) throw std::invalid_argument("ClientConfig.max_retry_after must be >= 0");
  if (max_attempts < 1) throw std::invalid_argument("ClientConfig.max_attempts must be >= 1");
  // A token is one header value: a line break would start another header (or end the request's headers).
  if (bearer_token.find_first_of("\r\n") != std::string::npos) {
    throw std::invalid_argument("ClientConfig.bearer_token must not contain a line break");
  }
  if (base_url.rfind("http://", 0) != 0 && base_url.rfind("https://", 0) != 0) {
    throw std::invalid_argument("ClientConfig.base_url must start with http:// or https://: '" + base_url +
                                "'");
  }
}

bool isValidMapId(const std::string& id) { return api::validMapId(id); }

struct Client::Impl {
  ClientConfig config;
  httplib::Client http;
  std::mt19937_64 rng;

  explicit Impl(ClientConfig c) : config(std::move(c)), http(config.base_url), rng(config.seed) {
    http.set_keep_alive(true);
    http.set_tcp_nodelay(true);
    http.set_write_timeout(micros(config.write_timeout));
    httplib::Headers headers{{"User-Agent", config.user_agent}, {"Accept", "application/json"}};
    if (!config.bearer_token.empty()) headers.emplace("Authorization", "Bearer " + config.bearer_token);
    http.set_default_headers(std::move(headers));
  }

  double jitteredBackoff(int retry) {
    const double b = std::min(config.backoff_max, config.backoff_initial * std::pow(2.0, retry));
    return std::uniform_real_distribution<double>(0.5 * b, b)(rng);
  }

  // Sends with retries. On success returns the 2xx response; every failure is an Error.
  Result<httplib::Response> send(const std::string& method, const std::string& path, const std::string& body,
                                 const std::string& content_type, const CallOptions& call) {
    const auto t0 = Clock::now();
    Error last;
    last.request_id = call.request_id;
    for (int attempt = 1; attempt <= config.max_attempts; ++attempt) {
      double remaining = call.deadline ? *call.deadline - secondsSince(t0) : config.read_timeout;
      if (remaining <= 0.0) {
        last.kind = ErrorKind::Timeout;
        last.detail = "call deadline passed before attempt " + std::to_string(attempt);
        return last;
      }
      const double read_timeout = std::min(config.read_timeout, remaining);
      http.set_connection_timeout(micros(std::min(config.connect_timeout, remaining)));
      http.set_read_timeout(micros(read_timeout));
      httplib::Headers headers;
      if (!call.request_id.empty()) headers.emplace("X-Request-ID", call.request_id);

      const auto ta = Clock::now();
      httplib::Result res = method == "GET"      ? http.Get(path, headers)
                            : method == "DELETE" ? http.Delete(path, headers)
                            : method == "PUT"    ? http.Put(path, headers, body, content_type)
                                                 : http.Post(path, headers, body, content_type);
      last.attempts = attempt;
      if (!res) {
        const double took = secondsSince(ta);
        const auto err = res.error();
        // A read that ran out its whole timeout means the server is too slow: not retried. A quick read
        // failure is a broken connection (e.g. a kept-alive socket the server closed): retried.
        const bool timed_out = err == httplib::Error::ConnectionTimeout ||
                               (err == httplib::Error::Read && took >= 0.9 * read_timeout);
        last.kind = timed_out ? ErrorKind::Timeout : ErrorKind::Connection;
        last.status = 0;
        last.detail = httplib::to_string(err) + " (" + config.base_url + path + ")";
        if (timed_out) return last;
        if (attempt < config.max_attempts) {
          double wait = jitteredBackoff(attempt - 1);
          if (call.deadline) wait = std::min(wait, *call.deadline - secondsSince(t0));
          if (wait > 0) std::this_thread::sleep_for(micros(wait));
        }
        continue;
      }
      if (res->has_header("X-Request-ID")) last.request_id = res->get_header_value("X-Request-ID");
      if (res->status >= 200 && res->status < 300) return std::move(res.value());

      last.status = res->status;
      last.type.clear();
      last.title.clear();
      last.detail.clear();
      last.errors.clear();
      json problem = json::parse(res->body, nullptr, false);
      if (!problem.is_discarded()) readProblem(problem, last);
      if (last.title.empty()) last.title = "HTTP " + std::to_string(res->status);
      if (res->status != 503) {
        last.kind = ErrorKind::Problem;
        return last;
      }
      last.kind = ErrorKind::Overloaded;
      last.retry_after = parseRetryAfter(res->get_header_value("Retry-After"));
      if (attempt == config.max_attempts) return last;
      const double wait = last.retry_after ? *last.retry_after : jitteredBackoff(attempt - 1);
      const double left = call.deadline ? *call.deadline - secondsSince(t0) : config.max_retry_after;
      if (wait > config.max_retry_after || wait >= left) return last;
      std::this_thread::sleep_for(micros(wait));
    }
    return last;
  }

  template <class T, class Parse>
  Result<T> parsed(Result<httplib::Response> res, Parse parse) {
    if (!res) return res.error();
    json j = json::parse(res->body, nullptr, false);
    if (j.is_discarded()) {
      Error e;
      e.kind = ErrorKind::Protocol;
      e.status = res->status;
      e.detail = "the answer is not JSON";
      return e;
    }
    auto out = parse(j);
    if (!out) {
      Error e = out.error();
      e.status = res->status;
      return e;
    }
    return std::move(*out);
  }
};

Client::Client(ClientConfig config) {
  config.validate();
  impl_ = std::make_unique<Impl>(std::move(config));
}
Client::~Client() = default;
Client::Client(Client&&) noexcept = default;
Client& Client::operator=(Client&&) noexcept = default;

const ClientConfig& Client::config() const { return impl_->config; }

Result<PlanAnswer> Client::plan(const PlanRequest& request, const CallOptions& call) {
  if (std::string why = checkRequest(request); !why.empty()) {
    Error e;
    e.kind = ErrorKind::InvalidArgument;
    e.detail = why;
    return e;
  }
  auto res = impl_->send("POST", "/v1/plan", api::toJson(request).dump(), "application/json", call);
  std::string request_id = res ? res->get_header_value("X-Request-ID") : std::string{};
  auto answer = impl_->parsed<PlanAnswer>(std::move(res), [](const json& j) { return parsePlanAnswer(j); });
  if (answer) answer->request_id = std::move(request_id);
  return answer;
}

Result<std::vector<MapInfo>> Client::listMaps(const CallOptions& call) {
  return impl_->parsed<std::vector<MapInfo>>(impl_->send("GET", "/v1/maps", {}, {}, call),
                                             [](const json& j) { return parseMapList(j); });
}

namespace {
Error badMapId(const std::string& id) {
  Error e;
  e.kind = ErrorKind::InvalidArgument;
  e.detail = "map id '" + id + "' does not match ^[A-Za-z0-9][A-Za-z0-9._-]{0,63}$";
  return e;
}
}  // namespace

Result<MapInfo> Client::getMap(const std::string& id, const CallOptions& call) {
  if (!isValidMapId(id)) return badMapId(id);
  return impl_->parsed<MapInfo>(impl_->send("GET", "/v1/maps/" + id, {}, {}, call),
                                [](const json& j) { return parseMapInfo(j); });
}

Result<MapInfo> Client::putMap(const std::string& id, const OccupancyGridMap& map, const CallOptions& call) {
  if (!isValidMapId(id)) return badMapId(id);
  return impl_->parsed<MapInfo>(
      impl_->send("PUT", "/v1/maps/" + id, api::toJson(map).dump(), "application/json", call),
      [](const json& j) { return parseMapInfo(j); });
}

Result<Done> Client::deleteMap(const std::string& id, const CallOptions& call) {
  if (!isValidMapId(id)) return badMapId(id);
  auto res = impl_->send("DELETE", "/v1/maps/" + id, {}, {}, call);
  if (!res) return res.error();
  return Done{};
}

Result<Done> Client::ready(const CallOptions& call) {
  auto res = impl_->send("GET", "/readyz", {}, {}, call);
  if (!res) return res.error();
  return Done{};
}

}  // namespace followahead::client
