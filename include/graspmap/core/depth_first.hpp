#pragma once

// The one depth-first descent of the library's static binary hierarchies (BallTree; the mesh
// module's FaceBvh): nodes in one array in depth-first order, each inner node's first child
// right after it and its second child at an index the node records. An explicit stack, no
// recursion and no allocation.

#include <cstddef>
#include <cstdint>
#include <span>
#include <type_traits>

namespace graspmap {

/// The deepest hierarchy visit_depth_first descends (a leaf this many levels below the root): a
/// step pops one index and pushes two, so the stack never holds more than depth + 1 of them. A
/// median split halves the items, so fewer than 2^32 items give at most 33 levels.
inline constexpr int kMaxTreeDepth = 63;

/// The children in their stored order: the first child searched first.
struct StoredChildOrder {
  template <class Node>
  constexpr bool operator()(const Node&, const Node&) const {
    return true;
  }
};

/// Depth-first from the root (index 0) over `nodes`, a hierarchy at most kMaxTreeDepth deep:
/// - `is_leaf(node)`: whether the node is a leaf;
/// - `second(node)`: the index of an inner node's second child (its first child is the next
///   node);
/// - `keep(node)`: false skips the node and everything below it (asked when the node is
///   reached, so a bound that tightens during the search prunes with its latest value);
/// - `leaf(node)`: called for every kept leaf; when it returns bool, true stops the search;
/// - `first_first(first, second)`: whether an inner node's first child is searched before its
///   second (default: always, so leaves come in index order).
/// Returns whether a leaf call stopped the search.
template <class Node, class IsLeaf, class Second, class Keep, class Leaf,
          class FirstFirst = StoredChildOrder>
bool visit_depth_first(std::span<const Node> nodes, IsLeaf&& is_leaf, Second&& second, Keep&& keep,
                       Leaf&& leaf, FirstFirst&& first_first = {}) {
  if (nodes.empty()) return false;
  std::uint32_t stack[kMaxTreeDepth + 1];
  int top = 0;
  stack[top++] = 0;
  while (top > 0) {
    const std::uint32_t index = stack[--top];
    const Node& node = nodes[index];
    if (!keep(node)) continue;
    if (is_leaf(node)) {
      if constexpr (std::is_same_v<std::invoke_result_t<Leaf&, const Node&>, bool>) {
        if (leaf(node)) return true;
      } else {
        leaf(node);
      }
      continue;
    }
    // The child searched first goes on the stack last.
    const std::uint32_t first_child = index + 1;
    const std::uint32_t second_child = second(node);
    if (first_first(nodes[first_child], nodes[second_child])) {
      stack[top++] = second_child;
      stack[top++] = first_child;
    } else {
      stack[top++] = first_child;
      stack[top++] = second_child;
    }
  }
  return false;
}

}  // namespace graspmap
