#include "followahead/server/router.hpp"

namespace followahead::server {
namespace {

// Matches `path` against `pattern` segment by segment, collecting the parameters.
bool matches(std::string_view pattern, std::string_view path, std::vector<std::string>& params) {
  params.clear();
  std::size_t p = 0, q = 0;
  while (p < pattern.size()) {
    if (pattern[p] == '{') {
      const std::size_t close = pattern.find('}', p);
      const std::string_view name = pattern.substr(p + 1, close - p - 1);
      if (name.size() > 3 && name.substr(name.size() - 3) == "...") {  // the rest, possibly empty
        params.emplace_back(path.substr(q));
        return true;
      }
      const std::size_t end = std::min(path.find('/', q), path.size());
      if (end == q) return false;  // a parameter is never empty
      params.emplace_back(path.substr(q, end - q));
      q = end;
      p = close + 1;
      continue;
    }
    if (q >= path.size() || pattern[p] != path[q]) return false;
    ++p;
    ++q;
  }
  return q == path.size();
}

}  // namespace

Router& Router::add(std::string method, std::string pattern, Work work, RouteHandler handler, bool writes) {
  std::string label = pattern;
  if (const auto dots = label.find("...}"); dots != std::string::npos) label.erase(dots, 3);
  routes_.push_back(
      {std::move(method), std::move(pattern), std::move(label), work, writes, std::move(handler)});
  return *this;
}

Router::Match Router::match(std::string_view method, std::string_view path) const {
  Match m;
  std::vector<std::string> params;
  const std::string_view wanted = method == "HEAD" ? std::string_view("GET") : method;
  for (const Route& r : routes_) {
    if (!matches(r.pattern, path, params)) continue;
    if (m.allow.empty()) m.label = r.label;
    if (m.allow.find(r.method) == std::string::npos) m.allow += (m.allow.empty() ? "" : ", ") + r.method;
    if (m.route == nullptr && r.method == wanted) {
      m.route = &r;
      m.params = params;
      m.label = r.label;
    }
  }
  return m;
}

}  // namespace followahead::server
