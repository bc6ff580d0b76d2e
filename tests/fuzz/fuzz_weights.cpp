// Fuzzes the weights loader: io::parseWeightsJson, then QNet construction and one evaluation.
// Property besides "no crash": whatever parses must write back (weightsToJson) and parse again to the same
// shapes, since fa-server and the trainer exchange weights only through this format.
#include <cstdlib>
#include <stdexcept>

#include "followahead/io/weights_io.hpp"
#include "followahead/qnet.hpp"
#include "fuzz_common.hpp"

using namespace followahead;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  QNetWeights w;
  try {
    w = io::parseWeightsJson(fuzz::bytes(data, size));
  } catch (const io::WeightsError&) {
    return 0;
  }
  const QNetWeights again = io::parseWeightsJson(io::weightsToJson(w));  // must not throw
  if (again.layers.size() != w.layers.size() || again.action_turns != w.action_turns ||
      again.input_mean.size() != w.input_mean.size() || again.metadata != w.metadata) {
    std::abort();
  }
  for (std::size_t l = 0; l < w.layers.size(); ++l) {
    if (again.layers[l].weight != w.layers[l].weight || again.layers[l].bias != w.layers[l].bias)
      std::abort();
  }
  try {
    const QNet net(std::move(w));
    QNet::Workspace ws;
    std::vector<float> q(static_cast<std::size_t>(net.actionCount()));
    net.evaluateOne({0.0, 0.0, 0.0}, {1.5, 0.2, 0.1}, q.data(), ws);
  } catch (const std::invalid_argument&) {
  }
  return 0;
}
