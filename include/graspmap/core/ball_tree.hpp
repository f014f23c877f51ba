#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include <Eigen/Core>

#include "graspmap/core/depth_first.hpp"

namespace graspmap {

/// A static hierarchy of bounding balls over a point set: each node's ball holds every point
/// below it, so a test that rejects a ball rejects all of its points at once. Built by median
/// splits along the longest side of the points' bounds, down to leaves of at most `leaf_size`
/// points. Immutable after construction, shared by threads.
class BallTree {
 public:
  struct Node {
    Eigen::Vector3d center;
    double radius = 0.0;      ///< the largest distance from `center` to a point below
    std::uint32_t begin = 0;  ///< the node's points: order()[begin, end)
    std::uint32_t end = 0;
    std::uint32_t second = 0;  ///< the second child's node index; 0 for a leaf (the first
                               ///< child, when there is one, is the next node)
  };

  BallTree() = default;
  /// InputError for leaf_size 0 or more than 2^32 - 1 points.
  explicit BallTree(std::span<const Eigen::Vector3d> points, std::size_t leaf_size = 16);

  /// Point indices, each leaf's contiguous and ascending.
  std::span<const std::uint32_t> order() const { return order_; }
  std::span<const Node> nodes() const { return nodes_; }
  bool empty() const { return nodes_.empty(); }

  /// Calls `leaf(begin, end)` for every leaf whose ball, and every ancestor's, passes
  /// `keep(center, radius)`; leaves in index order. `keep` must be conservative for the caller's
  /// purpose: a point of a rejected ball is never visited.
  template <class Keep, class Leaf>
  void visit(Keep&& keep, Leaf&& leaf) const {
    visit_depth_first(
        nodes(), [](const Node& node) { return node.second == 0; },
        [](const Node& node) { return node.second; },
        [&](const Node& node) { return keep(node.center, node.radius); },
        [&](const Node& node) { leaf(node.begin, node.end); });
  }

 private:
  void build(std::span<const Eigen::Vector3d> points, std::uint32_t begin, std::uint32_t end,
             std::size_t leaf_size);

  std::vector<std::uint32_t> order_;
  std::vector<Node> nodes_;
};

}  // namespace graspmap
