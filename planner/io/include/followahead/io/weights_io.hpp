#pragma once

#include <filesystem>
#include <stdexcept>
#include <string>

#include "followahead/qnet.hpp"

namespace followahead::io {

class WeightsError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// The weights JSON format (schemas/qnet-weights.schema.json). Parsing checks the structure and numbers;
/// QNet's constructor checks the shapes. Throws WeightsError with the JSON pointer of the bad field.
QNetWeights parseWeightsJson(const std::string& text);
QNetWeights readWeightsFile(const std::filesystem::path& path);
std::string weightsToJson(const QNetWeights& weights);
/// Writes atomically: a temporary file in the same folder, then rename. Throws WeightsError.
void writeWeightsFile(const QNetWeights& weights, const std::filesystem::path& path);
/// Lower-case hex SHA-256 of a byte string (for the weights file's identity in logs and /v1/info).
std::string sha256Hex(const std::string& bytes);
/// The names the weights format gives an activation and an observation ("tanh", "robot_frame_pose", ...).
const char* activationName(Activation activation);
const char* observationName(ObservationKind kind);

}  // namespace followahead::io
