#include "followahead/bridge/messages.hpp"

#include <cmath>

namespace followahead::bridge {
namespace {

using nlohmann::json;

// Reads a required finite number; on failure sets `why`.
bool readNumber(const json& j, const char* key, double& out, std::string& why) {
  auto it = j.find(key);
  if (it == j.end()) {
    why = std::string("missing \"") + key + "\"";
    return false;
  }
  if (!it->is_number()) {
    why = std::string("\"") + key + "\" is not a number";
    return false;
  }
  out = it->get<double>();
  if (!std::isfinite(out)) {
    why = std::string("\"") + key + "\" is not finite";
    return false;
  }
  return true;
}

bool readFrame(const json& j, std::string& frame, std::string& why) {
  auto it = j.find("frame");
  if (it == j.end() || it->is_null()) return true;
  if (!it->is_string()) {
    why = "\"frame\" is not a string";
    return false;
  }
  frame = it->get<std::string>();
  return true;
}

}  // namespace

Input parseInput(std::string_view text) {
  json j = json::parse(text.begin(), text.end(), nullptr, false);
  if (j.is_discarded()) return ParseError{"not valid JSON"};
  if (!j.is_object()) return ParseError{"not a JSON object"};
  auto type_it = j.find("type");
  if (type_it == j.end() || !type_it->is_string()) return ParseError{"missing \"type\""};
  const std::string type = type_it->get<std::string>();
  std::string why;
  if (type == "odom") {
    OdomInput o;
    if (!readNumber(j, "t", o.stamp, why) || !readNumber(j, "x", o.pose.x, why) ||
        !readNumber(j, "y", o.pose.y, why) || !readNumber(j, "theta", o.pose.theta, why) ||
        !readFrame(j, o.frame, why)) {
      return ParseError{"odom: " + why};
    }
    return o;
  }
  if (type == "person") {
    PersonInput p;
    if (!readNumber(j, "t", p.stamp, why) || !readNumber(j, "x", p.x, why) || !readNumber(j, "y", p.y, why) ||
        !readFrame(j, p.frame, why)) {
      return ParseError{"person: " + why};
    }
    if (auto th = j.find("theta"); th != j.end() && !th->is_null()) {
      double v = 0;
      if (!readNumber(j, "theta", v, why)) return ParseError{"person: " + why};
      p.theta = v;
    }
    if (auto id = j.find("id"); id != j.end() && !id->is_null()) {
      if (id->is_string()) {
        p.id = id->get<std::string>();
      } else if (id->is_number_integer()) {
        p.id = std::to_string(id->get<long long>());
      } else {
        return ParseError{"person: \"id\" is not a string or an integer"};
      }
    }
    return p;
  }
  if (type == "sync") {
    auto id = j.find("id");
    return SyncInput{id == j.end() ? json(nullptr) : *id};
  }
  return ParseError{"unknown type '" + type + "'"};
}

std::string goalJson(const Goal& g) {
  return json{{"type", "goal"}, {"seq", g.seq}, {"t", g.stamp}, {"frame", g.frame},
              {"x", g.pose.x}, {"y", g.pose.y}, {"theta", g.pose.theta}}
      .dump();
}

std::string holdJson(double t, const std::string& reason) {
  return json{{"type", "hold"}, {"t", t}, {"reason", reason}}.dump();
}

std::string stateJson(double t, const State& s) {
  return json{{"type", "state"}, {"t", t}, {"state", toString(s.mode)}, {"reason", s.reason}, {"text", s.text()}}
      .dump();
}

std::string errorJson(long line, const std::string& message) {
  return json{{"type", "error"}, {"line", line}, {"message", message}}.dump(-1, ' ', false,
                                                                          json::error_handler_t::replace);
}

std::string syncJson(const SyncInput& s) { return json{{"type", "sync"}, {"id", s.id}}.dump(); }

}  // namespace followahead::bridge
