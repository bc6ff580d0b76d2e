#include "followahead/io/weights_io.hpp"

#include <charconv>
#include <cmath>
#include <fstream>
#include <limits>
#include <random>
#include <sstream>
#include <system_error>

#include <nlohmann/json.hpp>

namespace followahead::io {
namespace {

using nlohmann::json;

constexpr int kFormatVersion = 1;

[[noreturn]] void fail(const std::string& pointer, const std::string& what) {
  throw WeightsError("weights JSON " + (pointer.empty() ? std::string("/") : pointer) + ": " + what);
}

const char* typeName(const json& j) { return j.type_name(); }

const json& member(const json& obj, const std::string& pointer, const char* key) {
  const auto it = obj.find(key);
  if (it == obj.end()) {
    fail(pointer + "/" + key, "missing");
  }
  return *it;
}

double number(const json& j, const std::string& pointer) {
  if (!j.is_number()) {
    fail(pointer, std::string("expected a number, got ") + typeName(j));
  }
  const double v = j.get<double>();
  if (!std::isfinite(v)) {
    fail(pointer, "not a finite number");
  }
  return v;
}

float floatNumber(const json& j, const std::string& pointer) {
  const double v = number(j, pointer);
  if (std::abs(v) > static_cast<double>(std::numeric_limits<float>::max())) {
    fail(pointer, "outside the range of a 32-bit float");
  }
  return static_cast<float>(v);
}

const json& array(const json& j, const std::string& pointer) {
  if (!j.is_array()) {
    fail(pointer, std::string("expected an array, got ") + typeName(j));
  }
  return j;
}

Eigen::VectorXf floatVector(const json& j, const std::string& pointer) {
  array(j, pointer);
  Eigen::VectorXf v(static_cast<Eigen::Index>(j.size()));
  for (std::size_t i = 0; i < j.size(); ++i) {
    v(static_cast<Eigen::Index>(i)) = floatNumber(j[i], pointer + "/" + std::to_string(i));
  }
  return v;
}

void onlyKeys(const json& obj, const std::string& pointer, std::initializer_list<const char*> keys) {
  for (const auto& [key, value] : obj.items()) {
    bool known = false;
    for (const char* k : keys) {
      known = known || key == k;
    }
    if (!known) {
      fail(pointer + "/" + key, "unknown field");
    }
  }
}

// The double nearest to the shortest decimal that reads back as `f` (0.1f is written "0.1", not
// "0.10000000149011612"); falls back to the exact value in the (theoretical) case of a double-rounding miss,
// so the round trip is always bit for bit.
double shortFloat(float f) {
  char buf[32];
  const auto written = std::to_chars(buf, buf + sizeof buf, f);
  double d = 0.0;
  const auto read = std::from_chars(buf, written.ptr, d);
  if (written.ec != std::errc() || read.ec != std::errc() || static_cast<float>(d) != f) {
    return static_cast<double>(f);
  }
  return d;
}

json vectorJson(const Eigen::VectorXf& v) {
  json out = json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) {
    out.push_back(shortFloat(v(i)));
  }
  return out;
}

}  // namespace

QNetWeights parseWeightsJson(const std::string& text) {
  json root;
  try {
    root = json::parse(text);
  } catch (const json::parse_error& e) {
    throw WeightsError(std::string("weights JSON is not valid JSON (byte ") + std::to_string(e.byte) +
                       "): " + e.what());
  } catch (const json::exception& e) {
    // e.g. a number too large for a double ("1e999"): nlohmann reports it before any pointer exists.
    throw WeightsError(std::string("weights JSON is not valid JSON: ") + e.what());
  }
  if (!root.is_object()) {
    fail("", std::string("expected an object, got ") + typeName(root));
  }
  onlyKeys(root, "",
           {"version", "observation", "input_mean", "input_scale", "action_turns", "action_steps",
            "step_length", "time_step", "layers", "metadata"});
  const json& version = member(root, "", "version");
  if (!version.is_number_integer() || version.get<int>() != kFormatVersion) {
    fail("/version", "must be the integer " + std::to_string(kFormatVersion));
  }
  QNetWeights w;
  const json& obs = member(root, "", "observation");
  if (obs == "robot_frame_pose") {
    w.observation = ObservationKind::RobotFramePose;
  } else if (obs == "robot_frame_pose_sincos") {
    w.observation = ObservationKind::RobotFramePoseSinCos;
  } else {
    fail("/observation", "must be \"robot_frame_pose\" or \"robot_frame_pose_sincos\"");
  }
  w.input_mean = floatVector(member(root, "", "input_mean"), "/input_mean");
  w.input_scale = floatVector(member(root, "", "input_scale"), "/input_scale");
  const json& turns = array(member(root, "", "action_turns"), "/action_turns");
  if (turns.empty()) {
    fail("/action_turns", "needs at least one action");
  }
  for (std::size_t i = 0; i < turns.size(); ++i) {
    w.action_turns.push_back(number(turns[i], "/action_turns/" + std::to_string(i)));
  }
  if (root.contains("action_steps")) {
    const json& steps = array(root.at("action_steps"), "/action_steps");
    if (steps.size() != turns.size()) {
      fail("/action_steps", "has " + std::to_string(steps.size()) + " entries, action_turns has " +
                                std::to_string(turns.size()));
    }
    for (std::size_t i = 0; i < steps.size(); ++i) {
      const double v = number(steps[i], "/action_steps/" + std::to_string(i));
      if (v < 0.0) {
        fail("/action_steps/" + std::to_string(i), "must be >= 0");
      }
      w.action_steps.push_back(v);
    }
  }
  w.step_length = number(member(root, "", "step_length"), "/step_length");
  w.time_step = number(member(root, "", "time_step"), "/time_step");
  if (w.step_length <= 0.0) {
    fail("/step_length", "must be > 0");
  }
  if (w.time_step <= 0.0) {
    fail("/time_step", "must be > 0");
  }
  const json& layers = array(member(root, "", "layers"), "/layers");
  if (layers.empty()) {
    fail("/layers", "needs at least one layer");
  }
  for (std::size_t l = 0; l < layers.size(); ++l) {
    const std::string lp = "/layers/" + std::to_string(l);
    const json& layer = layers[l];
    if (!layer.is_object()) {
      fail(lp, std::string("expected an object, got ") + typeName(layer));
    }
    onlyKeys(layer, lp, {"weight", "bias", "activation"});
    DenseLayer dense;
    const json& rows = array(member(layer, lp, "weight"), lp + "/weight");
    if (rows.empty()) {
      fail(lp + "/weight", "needs at least one row");
    }
    std::size_t cols = 0;
    for (std::size_t r = 0; r < rows.size(); ++r) {
      const std::string rp = lp + "/weight/" + std::to_string(r);
      const json& row = array(rows[r], rp);
      if (r == 0) {
        cols = row.size();
        if (cols == 0) {
          fail(rp, "a row needs at least one number");
        }
        dense.weight.resize(static_cast<Eigen::Index>(rows.size()), static_cast<Eigen::Index>(cols));
      } else if (row.size() != cols) {
        fail(rp, "has " + std::to_string(row.size()) + " numbers, row 0 has " + std::to_string(cols));
      }
      for (std::size_t c = 0; c < cols; ++c) {
        dense.weight(static_cast<Eigen::Index>(r), static_cast<Eigen::Index>(c)) =
            floatNumber(row[c], rp + "/" + std::to_string(c));
      }
    }
    dense.bias = floatVector(member(layer, lp, "bias"), lp + "/bias");
    const json& act = member(layer, lp, "activation");
    if (act == "identity") {
      dense.activation = Activation::Identity;
    } else if (act == "tanh") {
      dense.activation = Activation::Tanh;
    } else if (act == "relu") {
      dense.activation = Activation::Relu;
    } else {
      fail(lp + "/activation", "must be \"identity\", \"tanh\" or \"relu\"");
    }
    w.layers.push_back(std::move(dense));
  }
  if (const auto it = root.find("metadata"); it != root.end()) {
    if (!it->is_object()) {
      fail("/metadata", std::string("expected an object, got ") + typeName(*it));
    }
    for (const auto& [key, value] : it->items()) {
      if (!value.is_string()) {
        fail("/metadata/" + key, "values are strings (write numbers as text)");
      }
      w.metadata[key] = value.get<std::string>();
    }
  }
  return w;
}

QNetWeights readWeightsFile(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    throw WeightsError("cannot open weights file " + path.string());
  }
  std::ostringstream text;
  text << in.rdbuf();
  try {
    return parseWeightsJson(text.str());
  } catch (const WeightsError& e) {
    throw WeightsError(path.string() + ": " + e.what());
  }
}

std::string weightsToJson(const QNetWeights& w) {
  json root;
  root["version"] = kFormatVersion;
  root["observation"] = observationName(w.observation);
  root["input_mean"] = vectorJson(w.input_mean);
  root["input_scale"] = vectorJson(w.input_scale);
  root["action_turns"] = w.action_turns;
  root["step_length"] = w.step_length;
  if (!w.action_steps.empty()) {
    root["action_steps"] = w.action_steps;
  }
  root["time_step"] = w.time_step;
  json layers = json::array();
  for (const DenseLayer& layer : w.layers) {
    json rows = json::array();
    for (Eigen::Index r = 0; r < layer.weight.rows(); ++r) {
      rows.push_back(vectorJson(layer.weight.row(r).transpose()));
    }
    layers.push_back({{"weight", std::move(rows)},
                      {"bias", vectorJson(layer.bias)},
                      {"activation", activationName(layer.activation)}});
  }
  root["layers"] = std::move(layers);
  root["metadata"] = w.metadata;
  // dump() prints doubles in their shortest round-trip form; with shortFloat every float reads back bit for
  // bit.
  return root.dump(1) + "\n";
}

void writeWeightsFile(const QNetWeights& weights, const std::filesystem::path& path) {
  const std::string text = weightsToJson(weights);
  const std::filesystem::path dir = path.has_parent_path() ? path.parent_path() : std::filesystem::path(".");
  std::random_device rd;
  // Built with append: GCC 12 reports a false -Wrestrict for `"." + std::string&&`.
  std::string tmp_name = ".";
  tmp_name += path.filename().string();
  tmp_name += ".tmp";
  tmp_name += std::to_string(rd());
  const std::filesystem::path tmp = dir / tmp_name;
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) {
      throw WeightsError("cannot create " + tmp.string());
    }
    out.write(text.data(), static_cast<std::streamsize>(text.size()));
    out.close();
    if (!out) {
      std::error_code ignored;
      std::filesystem::remove(tmp, ignored);
      throw WeightsError("cannot write " + tmp.string());
    }
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    std::filesystem::remove(tmp, ec);
    throw WeightsError("cannot rename " + tmp.string() + " to " + path.string() + ": " + ec.message());
  }
}

const char* activationName(Activation activation) {
  switch (activation) {
    case Activation::Identity:
      return "identity";
    case Activation::Tanh:
      return "tanh";
    case Activation::Relu:
      return "relu";
  }
  return "unknown";
}

const char* observationName(ObservationKind kind) {
  return kind == ObservationKind::RobotFramePose ? "robot_frame_pose" : "robot_frame_pose_sincos";
}

}  // namespace followahead::io
