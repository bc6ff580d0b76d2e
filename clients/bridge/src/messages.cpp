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

// An optional finite number: absent or null leaves `out` unset.
bool readOptionalNumber(const json& j, const char* key, std::optional<double>& out, std::string& why) {
  auto it = j.find(key);
  if (it == j.end() || it->is_null()) return true;
  double v = 0;
  if (!readNumber(j, key, v, why)) return false;
  out = v;
  return true;
}

// A track id: a string or an integer (trackers use both); absent or null leaves `out` empty.
bool readId(const json& j, std::string& out, std::string& why) {
  auto id = j.find("id");
  if (id == j.end() || id->is_null()) return true;
  if (id->is_string()) {
    out = id->get<std::string>();
  } else if (id->is_number_integer()) {
    out = std::to_string(id->get<long long>());
  } else {
    why = "\"id\" is not a string or an integer";
    return false;
  }
  return true;
}

Input parsePeople(const json& j) {
  PeopleInput p;
  std::string why;
  if (!readNumber(j, "t", p.stamp, why) || !readFrame(j, p.frame, why)) return ParseError{"people: " + why};
  auto poses = j.find("poses");
  if (poses == j.end() || !poses->is_array()) return ParseError{"people: missing \"poses\" (an array)"};
  for (std::size_t i = 0; i < poses->size(); ++i) {
    const json& e = (*poses)[i];
    PersonDetection d;
    if (!e.is_object() || !readNumber(e, "x", d.x, why) || !readNumber(e, "y", d.y, why) ||
        !readOptionalNumber(e, "theta", d.theta, why)) {
      return ParseError{"people: poses/" + std::to_string(i) + ": " + (why.empty() ? "not an object" : why)};
    }
    p.people.push_back(d);
  }
  return p;
}

Input parseMap(const json& j) {
  MapInput m;
  std::string why;
  auto& g = m.grid;
  double w = 0, h = 0;
  if (!readNumber(j, "resolution", g.resolution, why) || !readNumber(j, "width", w, why) ||
      !readNumber(j, "height", h, why) || !readFrame(j, m.frame, why)) {
    return ParseError{"map: " + why};
  }
  std::optional<double> t;
  if (!readOptionalNumber(j, "t", t, why)) return ParseError{"map: " + why};
  m.stamp = t.value_or(0.0);
  if (w != std::floor(w) || h != std::floor(h) || w < 1 || h < 1 || w > 1e5 || h > 1e5) {
    return ParseError{"map: \"width\" and \"height\" must be integers in 1..100000"};
  }
  g.width = static_cast<int>(w);
  g.height = static_cast<int>(h);
  auto origin = j.find("origin");
  if (origin == j.end() || !origin->is_object() || !readNumber(*origin, "x", g.origin.x, why) ||
      !readNumber(*origin, "y", g.origin.y, why) || !readNumber(*origin, "theta", g.origin.theta, why)) {
    return ParseError{"map: origin: " + (why.empty() ? "missing (an object with x, y, theta)" : why)};
  }
  auto data = j.find("data");
  if (data == j.end() || !data->is_array()) return ParseError{"map: missing \"data\" (an array)"};
  g.data.reserve(data->size());
  for (const auto& v : *data) {
    if (!v.is_number_integer() || v.get<long long>() < -1 || v.get<long long>() > 100) {
      return ParseError{"map: data: every cell is an integer in -1..100"};
    }
    g.data.push_back(static_cast<std::int8_t>(v.get<int>()));
  }
  return m;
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
    if (!readOptionalNumber(j, "theta", p.theta, why) || !readId(j, p.id, why))
      return ParseError{"person: " + why};
    return p;
  }
  if (type == "people") return parsePeople(j);
  if (type == "map") return parseMap(j);
  if (type == "target") {
    TargetInput t;
    if (!readId(j, t.id, why) || !readOptionalNumber(j, "x", t.x, why) ||
        !readOptionalNumber(j, "y", t.y, why)) {
      return ParseError{"target: " + why};
    }
    if (t.x.has_value() != t.y.has_value()) return ParseError{"target: a point needs both \"x\" and \"y\""};
    return t;
  }
  if (type == "sync") {
    auto id = j.find("id");
    return SyncInput{id == j.end() ? json(nullptr) : *id};
  }
  return ParseError{"unknown type '" + type + "'"};
}

std::string goalJson(const Goal& g) {
  return json{{"type", "goal"}, {"seq", g.seq},  {"t", g.stamp},         {"frame", g.frame},
              {"x", g.pose.x},  {"y", g.pose.y}, {"theta", g.pose.theta}}
      .dump();
}

std::string holdJson(double t, const std::string& reason) {
  return json{{"type", "hold"}, {"t", t}, {"reason", reason}}.dump();
}

std::string stateJson(double t, const State& s) {
  return json{{"type", "state"},
              {"t", t},
              {"state", toString(s.mode)},
              {"reason", s.reason},
              {"target", s.target.empty() ? json(nullptr) : json(s.target)},
              {"others", s.others},
              {"text", s.text()}}
      .dump();
}

std::string errorJson(long line, const std::string& message) {
  return json{{"type", "error"}, {"line", line}, {"message", message}}.dump(-1, ' ', false,
                                                                            json::error_handler_t::replace);
}

std::string syncJson(const SyncInput& s) { return json{{"type", "sync"}, {"id", s.id}}.dump(); }

}  // namespace followahead::bridge
