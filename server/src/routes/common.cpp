#include <charconv>
#include <cmath>

#include "followahead/api/codec.hpp"
#include "routes.hpp"

namespace followahead::server::routes {

std::string mapIdOf(const Request& request) {
  const std::string& id = request.params.at(0);
  if (!api::validMapId(id))
    throw ProblemError(ProblemKind::BadParameter,
                       "'" + id + "' is not a map id (^[A-Za-z0-9][A-Za-z0-9._-]{0,63}$)",
                       {{"", "bad map id"}});
  return id;
}

std::optional<double> numberParam(const Request& request, const char* name, std::optional<double> fallback,
                                  Problem& bad) {
  const auto text = request.param(name);
  if (!text) {
    if (!fallback) bad.errors.push_back({"", std::string("query parameter '") + name + "' is required"});
    return fallback;
  }
  double v = 0;
  auto [end, ec] = std::from_chars(text->data(), text->data() + text->size(), v);
  if (ec != std::errc() || end != text->data() + text->size() || !std::isfinite(v)) {
    bad.errors.push_back({"", std::string("query parameter '") + name + "' is not a finite number"});
    return std::nullopt;
  }
  return v;
}

void throwIfBad(Problem& bad) {
  if (bad.errors.empty()) return;
  bad.kind = ProblemKind::BadParameter;
  bad.detail = bad.errors.front().detail;
  throw ProblemError(std::move(bad));
}

void requireJsonBody(const Request& request, const char* what) {
  if (!request.mediaTypeIs("application/json")) {
    const std::string* ct = request.header("content-type");
    throw ProblemError(
        ProblemKind::UnsupportedMediaType,
        std::string(what) + " takes application/json, not '" + (ct ? *ct : std::string()) + "'");
  }
}

}  // namespace followahead::server::routes
