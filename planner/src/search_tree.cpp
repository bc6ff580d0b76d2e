#include "followahead/search_tree.hpp"

#include <algorithm>

namespace followahead {

const char* toString(NodeStatus status) {
  switch (status) {
    case NodeStatus::Ok:
      return "ok";
    case NodeStatus::Collision:
      return "collision";
    case NodeStatus::Occluded:
      return "occluded";
  }
  return "unknown";
}

void SearchTree::pathTo(std::int32_t node, std::vector<std::int32_t>& out) const {
  out.clear();
  for (std::int32_t i = node; i >= 0; i = nodes_[static_cast<std::size_t>(i)].parent) {
    out.push_back(i);
  }
  std::reverse(out.begin(), out.end());
}

}  // namespace followahead
