#include "followahead/bridge/ros2_params.hpp"

#include <functional>
#include <map>
#include <stdexcept>
#include <type_traits>

#include <yaml-cpp/yaml.h>

#include "followahead/bridge/ros2_names.hpp"

namespace followahead::bridge::ros2 {
namespace {

std::vector<std::string> tokens(const std::string& path) {
  std::vector<std::string> out;
  std::size_t start = 0;
  while (start <= path.size()) {
    std::size_t end = path.find('/', start);
    if (end == std::string::npos) end = path.size();
    if (end > start) out.push_back(path.substr(start, end - start));
    start = end + 1;
  }
  return out;
}

bool match(const std::vector<std::string>& pat, std::size_t i, const std::vector<std::string>& name,
           std::size_t j) {
  if (i == pat.size()) return j == name.size();
  if (pat[i] == "**") {
    for (std::size_t k = j; k <= name.size(); ++k) {
      if (match(pat, i + 1, name, k)) return true;
    }
    return false;
  }
  if (j == name.size()) return false;
  return (pat[i] == "*" || pat[i] == name[j]) && match(pat, i + 1, name, j + 1);
}

// "FROM:=TO" (or "NODE:FROM:=TO", kept only when NODE is this node: returned with its node part).
std::pair<std::string, std::string> rule(const std::string& word, const char* flag) {
  const auto at = word.find(":=");
  if (at == std::string::npos || at == 0) {
    throw std::invalid_argument(std::string("--ros-args ") + flag + " wants NAME:=VALUE, got '" + word + "'");
  }
  return {word.substr(0, at), word.substr(at + 2)};
}

// One parameter's YAML value into its setting; false if the type is wrong.
template <class T>
bool assign(const YAML::Node& v, T& field) {
  if (!v.IsScalar()) return false;
  try {
    if constexpr (std::is_same_v<T, std::string>) {
      field = v.Scalar();  // a track id written as a number (track_id: 7) is still an id
    } else {
      field = v.as<T>();
    }
    return true;
  } catch (const YAML::Exception&) {
    return false;
  }
}

}  // namespace

bool nodeKeyMatches(const std::string& key, const std::string& fully_qualified_node) {
  return match(tokens(key), 0, tokens(fully_qualified_node), 0);
}

RosArguments parseRosArguments(const std::vector<std::string>& words) {
  RosArguments out;
  auto value = [&](std::size_t& i) -> const std::string& {
    if (i + 1 >= words.size()) throw std::invalid_argument("--ros-args " + words[i] + " wants a value");
    return words[++i];
  };
  for (std::size_t i = 0; i < words.size(); ++i) {
    const std::string& w = words[i];
    if (w == "-r" || w == "--remap") {
      auto [from, to] = rule(value(i), "-r");
      if (from == "__node" || from == "__name") {
        out.node_name = to;
      } else if (from == "__ns") {
        out.ros_namespace = to;
      } else {
        out.remaps.emplace_back(from, to);
      }
    } else if (w == "-p" || w == "--param") {
      out.params.push_back(rule(value(i), "-p"));
    } else if (w == "--params-file") {
      out.params_files.push_back(value(i));
    } else if (w == "-e" || w == "--enclave" || w == "--log-level" || w == "--log-config-file" ||
               w == "--log-file-name") {
      value(i);  // security enclaves and rcl logging: nothing here uses them
    } else if (w.rfind("--enable-", 0) == 0 || w.rfind("--disable-", 0) == 0) {
      // --disable-rosout-logs and the like
    } else {
      throw std::invalid_argument("--ros-args: '" + w +
                                  "' is not understood (fa-bridge takes -r, -p, "
                                  "--params-file)");
    }
  }
  return out;
}

std::vector<std::string> applyRosArguments(const RosArguments& args, BridgeSettings& s,
                                           const std::set<std::string>& explicit_keys) {
  if (!args.node_name.empty() && !explicit_keys.count("node_name")) s.ros.node_name = args.node_name;
  if (!args.ros_namespace.empty() && !explicit_keys.count("namespace"))
    s.ros.ros_namespace = args.ros_namespace;
  const std::string ns = canonicalNamespace(s.ros.ros_namespace);
  checkNodeName(s.ros.node_name);
  const std::string node = (ns == "/" ? "" : ns) + "/" + s.ros.node_name;

  std::map<std::string, Setting*> rows;
  auto table = settingTable(s);
  for (auto& row : table) {
    if (row.scope != Setting::Scope::Streams && row.scope != Setting::Scope::Ros1) rows[row.key()] = &row;
  }
  std::vector<std::string> warnings;
  auto set = [&](const std::string& key, const YAML::Node& v, const std::string& where) {
    auto it = rows.find(key);
    if (it == rows.end()) {
      warnings.push_back("unknown parameter " + key + " (" + where + "): ignored");
      return;
    }
    if (explicit_keys.count(key)) return;
    std::visit(
        [&](auto* field) {
          using T = std::remove_pointer_t<decltype(field)>;
          if (!assign(v, *field)) {
            throw std::invalid_argument("parameter " + key + " (" + where + ") must be " +
                                        settingTypeName<T>());
          }
        },
        it->second->value);
  };
  for (const auto& file : args.params_files) {
    YAML::Node doc;
    try {
      doc = YAML::LoadFile(file);
    } catch (const YAML::Exception& e) {
      throw std::invalid_argument("--params-file " + file + ": " + e.what());
    }
    // Node keys may nest ("/robot1": {"fa_bridge": {"ros__parameters": ...}}): walk to each ros__parameters.
    std::function<void(const YAML::Node&, const std::string&)> walk = [&](const YAML::Node& n,
                                                                          const std::string& path) {
      if (!n.IsMap()) return;
      for (const auto& kv : n) {
        const std::string key = kv.first.as<std::string>();
        if (key == "ros__parameters") {
          if (!nodeKeyMatches(path, node) || !kv.second.IsMap()) continue;
          for (const auto& p : kv.second) set(p.first.as<std::string>(), p.second, file);
        } else {
          walk(kv.second, path + "/" + key);
        }
      }
    };
    walk(doc, "");
  }
  for (const auto& [name, value] : args.params) {
    // "NODE:name:=value" applies to that node only.
    std::string key = name;
    if (const auto colon = name.find(':'); colon != std::string::npos) {
      if (name.substr(0, colon) != s.ros.node_name) continue;
      key = name.substr(colon + 1);
    }
    YAML::Node v;
    try {
      v = YAML::Load(value);
    } catch (const YAML::Exception& e) {
      throw std::invalid_argument("-p " + name + ": " + e.what());
    }
    set(key, v, "-p");
  }
  return warnings;
}

std::string remapTopic(const std::string& fully_qualified, const RosArguments& args, const std::string& ns,
                       const std::string& node) {
  for (const auto& [from_in, to] : args.remaps) {
    std::string from = from_in;
    if (const auto colon = from.find(':'); colon != std::string::npos) {
      if (from.substr(0, colon) != node) continue;
      from = from.substr(colon + 1);
    }
    if (resolveTopic(from, ns, node) == fully_qualified) return resolveTopic(to, ns, node);
  }
  return fully_qualified;
}

}  // namespace followahead::bridge::ros2
