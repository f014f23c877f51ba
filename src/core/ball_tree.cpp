#include "graspmap/core/ball_tree.hpp"

#include <algorithm>
#include <limits>
#include <numeric>

#include <Eigen/Geometry>

#include "graspmap/core/error.hpp"

namespace graspmap {

BallTree::BallTree(std::span<const Eigen::Vector3d> points, std::size_t leaf_size) {
  if (leaf_size == 0) throw InputError("ball tree: leaf_size must be at least 1");
  if (points.size() >= std::numeric_limits<std::uint32_t>::max())
    throw InputError("ball tree: too many points (" + std::to_string(points.size()) + ")");
  if (points.empty()) return;
  order_.resize(points.size());
  std::iota(order_.begin(), order_.end(), 0u);
  // Median splits halve the points: depth ~ log2(n / leaf_size), far below
  // kMaxTreeDepth (depth_first.hpp), the deepest tree visit descends.
  build(points, 0, static_cast<std::uint32_t>(points.size()), leaf_size);
}

void BallTree::build(std::span<const Eigen::Vector3d> points, std::uint32_t begin,
                     std::uint32_t end, std::size_t leaf_size) {
  Eigen::AlignedBox3d bounds;
  for (std::uint32_t i = begin; i < end; ++i) bounds.extend(points[order_[i]]);
  Node node;
  node.center = bounds.center();
  for (std::uint32_t i = begin; i < end; ++i)
    node.radius = std::max(node.radius, (points[order_[i]] - node.center).norm());
  node.begin = begin;
  node.end = end;
  const auto index = static_cast<std::uint32_t>(nodes_.size());
  nodes_.push_back(node);
  const auto first = order_.begin() + begin, last = order_.begin() + end;
  if (end - begin <= leaf_size || node.radius == 0.0) {
    std::sort(first, last);
    return;
  }
  int axis = 0;
  bounds.sizes().maxCoeff(&axis);
  const std::uint32_t middle = begin + (end - begin) / 2;
  // Ties broken by index: the same tree for the same points, whatever the library's sort does.
  std::nth_element(first, order_.begin() + middle, last, [&](std::uint32_t a, std::uint32_t b) {
    return points[a][axis] < points[b][axis] || (points[a][axis] == points[b][axis] && a < b);
  });
  build(points, begin, middle, leaf_size);
  nodes_[index].second = static_cast<std::uint32_t>(nodes_.size());
  build(points, middle, end, leaf_size);
}

}  // namespace graspmap
