#include "followahead/bridge/ros2_names.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <stdexcept>

namespace followahead::bridge::ros2 {
namespace {

bool alnumOrUnderscore(char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_'; }

// rcl's rules for an expanded name: starts with '/', tokens of [A-Za-z0-9_] not starting with a digit,
// no empty token, no trailing '/' (except the root itself).
void checkExpanded(const std::string& name, const char* what, const std::string& given) {
  auto bad = [&](const std::string& why) {
    throw std::invalid_argument(std::string(what) + " '" + given + "' is not a valid ROS 2 name: " + why);
  };
  if (name.empty() || name.front() != '/') bad("it must start with '/'");
  if (name == "/") return;
  if (name.back() == '/') bad("it must not end with '/'");
  std::size_t start = 1;
  while (start <= name.size()) {
    std::size_t end = name.find('/', start);
    if (end == std::string::npos) end = name.size();
    const std::string token = name.substr(start, end - start);
    if (token.empty()) bad("it contains '//'");
    if (std::isdigit(static_cast<unsigned char>(token.front()))) bad("a token starts with a digit");
    for (char c : token) {
      if (!alnumOrUnderscore(c)) bad(std::string("it contains '") + c + "'");
    }
    start = end + 1;
  }
}

}  // namespace

std::string canonicalNamespace(const std::string& ns) {
  std::string out = ns;
  if (out.empty() || out.front() != '/') out.insert(out.begin(), '/');
  while (out.size() > 1 && out.back() == '/') out.pop_back();
  checkExpanded(out, "namespace", ns);
  return out;
}

void checkNodeName(const std::string& node) {
  const bool ok = !node.empty() && !std::isdigit(static_cast<unsigned char>(node.front())) &&
                  std::all_of(node.begin(), node.end(), alnumOrUnderscore);
  if (!ok) throw std::invalid_argument("node name '" + node + "' is not a valid ROS 2 node name");
}

std::string resolveTopic(const std::string& name, const std::string& ns, const std::string& node) {
  const std::string space = canonicalNamespace(ns);
  checkNodeName(node);
  const std::string prefix = space == "/" ? "" : space;
  std::string out;
  if (name.empty()) {
    throw std::invalid_argument("topic '' is not a valid ROS 2 name: it is empty");
  } else if (name.front() == '/') {
    out = name;
  } else if (name.front() == '~') {
    // "~" alone, "~/x", and ROS 1's "~x" (accepted so one parameter file serves both).
    std::string rest = name.substr(1);
    if (!rest.empty() && rest.front() == '/') rest.erase(0, 1);
    out = prefix + "/" + node + (rest.empty() ? "" : "/" + rest);
  } else {
    out = prefix + "/" + name;
  }
  checkExpanded(out, "topic", name);
  return out;
}

Time fromNanoseconds(std::int64_t ns) {
  std::int64_t sec = ns / 1000000000;
  std::int64_t rem = ns % 1000000000;
  if (rem < 0) {
    rem += 1000000000;
    --sec;
  }
  return {static_cast<std::int32_t>(sec), static_cast<std::uint32_t>(rem)};
}

Time fromSeconds(double s) { return fromNanoseconds(static_cast<std::int64_t>(std::llround(s * 1e9))); }

}  // namespace followahead::bridge::ros2
