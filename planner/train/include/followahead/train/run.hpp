#pragma once

#include <cstdio>
#include <filesystem>
#include <string>

#include "followahead/qnet.hpp"
#include "followahead/train/dataset.hpp"
#include "followahead/train/evaluate.hpp"
#include "followahead/train/trainer.hpp"

namespace followahead::train {

/// One fa-train run: generate, train, evaluate, write the weights (+ curve CSV and PNG).
struct RunOptions {
  std::filesystem::path out;        ///< weights JSON
  std::filesystem::path curve_csv;  ///< empty: none
  std::filesystem::path curve_png;  ///< empty: none
  DatasetConfig data;
  TrainConfig train;
  EvalConfig eval;
  std::string command_line;  ///< stored in the metadata
  bool quiet = false;        ///< no progress output
};

/// SHA-256 (lower-case hex) of the network's numbers, independent of the JSON text and the metadata: the
/// IEEE-754 binary32 little-endian bytes of input_mean, input_scale, then per layer the weight matrix in
/// column-major order (outputs x inputs, i.e. W(0,0), W(1,0), ...) followed by the bias. Recomputing it after
/// io::readWeightsFile gives the same value because floats round-trip exactly through the JSON.
std::string weightsSha256(const QNetWeights& weights);

/// Throws std::runtime_error with a clear message when `path`'s folder does not exist or is not writable,
/// or `path` is a folder. Run before any long work, so a bad --out fails in milliseconds.
void checkWritableOutput(const std::filesystem::path& path);

/// Runs everything and writes the files (atomically). Progress and the evaluation go to `log`.
TrainResult runTraining(const RunOptions& options, std::FILE* log = stderr);

/// "2026-12-13T08:30:00Z" (UTC, now).
std::string isoTimestampUtc();

}  // namespace followahead::train
