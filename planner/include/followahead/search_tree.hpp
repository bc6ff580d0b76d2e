#pragma once

#include <cstdint>
#include <vector>

#include "followahead/pose.hpp"

namespace followahead {

enum class NodeStatus : std::uint8_t {
  Ok = 0,         ///< collision-free and the person is in sight
  Collision = 1,  ///< pruned: the move from the parent hits an obstacle; never expanded, never a goal
  Occluded = 2,   ///< the person is out of sight: value -1, never expanded
};

const char* toString(NodeStatus status);

/// One search node: a (robot, person) state at depth * time_step after the root. Plain data; index-linked.
struct Node {
  Pose2D robot;
  Pose2D human;
  double value = 0.0;             ///< w of eq. 4: own value plus the values backpropagated from descendants
  double own_value = 0.0;         ///< Q(o_parent, a) (or rollout value, or -1 when occluded)
  std::int32_t parent = -1;       ///< index into the pool; -1 for the root
  std::int32_t first_child = -1;  ///< children are stored contiguously from here
  std::uint32_t visits = 0;       ///< n of eq. 4
  std::uint8_t child_count = 0;
  std::int8_t action = -1;  ///< index into SearchConfig::action_turns; -1 for the root
  std::uint8_t depth = 0;
  NodeStatus status = NodeStatus::Ok;
  bool expanded = false;
};

/// The flat node pool of one search: nodes in creation order, the root at index 0, siblings contiguous.
/// reserve() once from the budget; clear() keeps the capacity, so a reused tree allocates nothing.
class SearchTree {
 public:
  void reserve(std::size_t nodes) { nodes_.reserve(nodes); }
  void clear() { nodes_.clear(); }
  std::size_t size() const { return nodes_.size(); }
  bool empty() const { return nodes_.empty(); }
  std::size_t capacity() const { return nodes_.capacity(); }

  Node& operator[](std::size_t i) { return nodes_[i]; }
  const Node& operator[](std::size_t i) const { return nodes_[i]; }
  const std::vector<Node>& nodes() const { return nodes_; }

  /// Appends a node and returns its index.
  std::int32_t add(const Node& node) {
    nodes_.push_back(node);
    return static_cast<std::int32_t>(nodes_.size() - 1);
  }

  /// Indices root .. node, in that order, appended to `out` (cleared first).
  void pathTo(std::int32_t node, std::vector<std::int32_t>& out) const;

 private:
  std::vector<Node> nodes_;
};

}  // namespace followahead
