#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "followahead/train/trainer.hpp"

namespace followahead::train {

/// "iteration,loss,eval_return\n" then one row per point; eval_return is empty where it was not run.
std::string curveCsv(const std::vector<CurvePoint>& curve);

/// A PNG (encoded bytes) of the curve: loss (log scale) on top, circle-walk drl return below with the random
/// policy's return as a dashed reference line; axes, ticks, labels. Throws std::runtime_error on failure.
std::string curvePng(const std::vector<CurvePoint>& curve, double random_return, int width = 900,
                     int height = 640);

/// Writes `bytes` to `path` through a temporary file in the same folder and a rename, so a reader never
/// sees a partial file. Throws std::runtime_error naming the path.
void writeFileAtomic(const std::filesystem::path& path, const std::string& bytes);

}  // namespace followahead::train
