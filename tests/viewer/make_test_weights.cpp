// Writes the viewer tests' random Q-net weights to argv[1] (a ctest fixture for the browser test).
#include <iostream>

#include "followahead/io/weights_io.hpp"
#include "test_weights.hpp"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: viewer_test_weights OUT.json\n";
    return 2;
  }
  try {
    followahead::io::writeWeightsFile(followahead::testing::randomTestWeights(), argv[1]);
  } catch (const std::exception& e) {
    std::cerr << "viewer_test_weights: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
