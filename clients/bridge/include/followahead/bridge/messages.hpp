#pragma once

#include <string>
#include <string_view>
#include <variant>

#include <nlohmann/json.hpp>

#include "followahead/bridge/bridge_core.hpp"

// The JSON messages of the NDJSON and UDP adapters (one object per line / per datagram).
//   in:  {"type":"odom","t":12.3,"x":1,"y":2,"theta":0.1,"frame":"map"}          frame optional (= map)
//        {"type":"person","t":12.3,"x":3,"y":2,"theta":0.0,"id":"7","frame":"map"}  theta, id, frame optional
//        {"type":"sync","id":...}    answered with the same object once every earlier line is processed
//   out: {"type":"goal","seq":1,"t":12.5,"frame":"map","x":..,"y":..,"theta":..}
//        {"type":"hold","t":..,"reason":"service unreachable"}
//        {"type":"state","t":..,"state":"holding","reason":"...","text":"holding: ..."}
//        {"type":"error","line":N,"message":"..."}    a malformed or refused input (it is skipped)
namespace followahead::bridge {

struct SyncInput {
  nlohmann::json id;
};

struct ParseError {
  std::string message;
};

using Input = std::variant<OdomInput, PersonInput, SyncInput, ParseError>;

/// Never throws: anything that is not one of the input messages above is a ParseError saying why.
Input parseInput(std::string_view text);

std::string goalJson(const Goal& goal);
std::string holdJson(double t, const std::string& reason);
std::string stateJson(double t, const State& state);
std::string errorJson(long line, const std::string& message);
std::string syncJson(const SyncInput& sync);

}  // namespace followahead::bridge
