#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <variant>

#include <nlohmann/json.hpp>

#include "followahead/bridge/bridge_core.hpp"

// The JSON messages of the NDJSON and UDP adapters (one object per line / per datagram).
//   in:  {"type":"odom","t":12.3,"x":1,"y":2,"theta":0.1,"frame":"map"}          frame optional (= map)
//        {"type":"person","t":12.3,"x":3,"y":2,"theta":0.0,"id":"7","frame":"map"}  theta, id, frame optional
//        {"type":"people","t":12.3,"frame":"map","poses":[{"x":1,"y":2,"theta":0.1},{"x":3,"y":1}]}
//                                    several people without ids (a PoseArray); theta, frame optional
//        {"type":"target","id":"p2"}  follow this track; {"type":"target","x":1,"y":2} the one nearest to the
//                                    point; {"type":"target"} (no id, or "") lock on the nearest again
//        {"type":"map","t":..,"frame":"map","resolution":0.05,"width":W,"height":H,"origin":{"x":..,"y":..,
//         "theta":..},"data":[-1|0..100, ...]}   the robot's map (--upload-map); t, frame optional; does not
//                                    move the clock
//        {"type":"sync","id":...}    answered with the same object once every earlier line is processed
//   out: {"type":"goal","seq":1,"t":12.5,"frame":"map","x":..,"y":..,"theta":..}
//        {"type":"hold","t":..,"reason":"service unreachable"}
//        {"type":"state","t":..,"state":"holding","reason":"...","target":"p2"|null,"others":1,"text":"holding:
//        ..."}
//        {"type":"error","line":N,"message":"..."}    a malformed or refused input (it is skipped)
namespace followahead::bridge {

struct SyncInput {
  nlohmann::json id;
};

struct ParseError {
  std::string message;
};

/// Pick the followed person: by track id, or nearest to a map-frame point; neither = lock on the nearest.
struct TargetInput {
  std::string id;
  std::optional<double> x, y;
};

using Input = std::variant<OdomInput, PersonInput, PeopleInput, TargetInput, MapInput, SyncInput, ParseError>;

/// Never throws: anything that is not one of the input messages above is a ParseError saying why.
Input parseInput(std::string_view text);

std::string goalJson(const Goal& goal);
std::string holdJson(double t, const std::string& reason);
std::string stateJson(double t, const State& state);
std::string errorJson(long line, const std::string& message);
std::string syncJson(const SyncInput& sync);

}  // namespace followahead::bridge
