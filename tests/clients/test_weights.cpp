#include <filesystem>

#include "process.hpp"

namespace fa_test {

// The bundled weights: the closed-loop tests judge the product as shipped (mcts_drl with the trained net).
std::filesystem::path testWeights(const std::filesystem::path&) {
  return std::filesystem::path(FA_SOURCE_DIR) / "models" / "qnet-default.json";
}

}  // namespace fa_test
