#include <gtest/gtest.h>

#include <algorithm>
#include <set>
#include <vector>

#include "graspmap/core/ball_tree.hpp"
#include "graspmap/core/depth_first.hpp"
#include "graspmap/core/error.hpp"
#include "graspmap/core/random.hpp"

namespace graspmap {
namespace {

std::vector<Eigen::Vector3d> random_points(std::size_t count, std::uint64_t seed) {
  Rng rng(seed);
  std::vector<Eigen::Vector3d> points;
  for (std::size_t i = 0; i < count; ++i)
    points.emplace_back(rng.uniform(), 0.2 * rng.uniform(), rng.uniform() - 0.5);
  return points;
}

TEST(BallTree, EveryBallHoldsItsPointsAndLeavesPartitionThem) {
  const auto points = random_points(1000, 4);
  const BallTree tree(points, 8);
  std::vector<int> seen(points.size(), 0);
  for (const BallTree::Node& node : tree.nodes()) {
    ASSERT_LT(node.begin, node.end);
    for (std::uint32_t i = node.begin; i < node.end; ++i)
      EXPECT_LE((points[tree.order()[i]] - node.center).norm(), node.radius + 1e-12);
    if (node.second == 0) {
      EXPECT_LE(node.end - node.begin, 8u);
      EXPECT_TRUE(
          std::is_sorted(tree.order().begin() + node.begin, tree.order().begin() + node.end));
      for (std::uint32_t i = node.begin; i < node.end; ++i) ++seen[tree.order()[i]];
    } else {
      // The children split the node's points: the first right after it, the second where told.
      const BallTree::Node& first = tree.nodes()[&node - tree.nodes().data() + 1];
      const BallTree::Node& second = tree.nodes()[node.second];
      EXPECT_EQ(first.begin, node.begin);
      EXPECT_EQ(first.end, second.begin);
      EXPECT_EQ(second.end, node.end);
    }
  }
  for (int count : seen) EXPECT_EQ(count, 1);
}

TEST(BallTree, VisitFindsExactlyThePointsOfABruteForceRangeQuery) {
  const auto points = random_points(2000, 9);
  const BallTree tree(points, 16);
  Rng rng(11);
  std::size_t total = 0, leaves_visited = 0, all_leaves = 0;
  for (const BallTree::Node& node : tree.nodes()) all_leaves += node.second == 0;
  for (int query = 0; query < 50; ++query) {
    const Eigen::Vector3d q(rng.uniform(), 0.2 * rng.uniform(), rng.uniform() - 0.5);
    const double range = 0.02 + 0.2 * rng.uniform();
    std::set<std::uint32_t> expected, found;
    for (std::uint32_t i = 0; i < points.size(); ++i)
      if ((points[i] - q).norm() <= range) expected.insert(i);
    tree.visit([&](const Eigen::Vector3d& center,
                   double radius) { return (center - q).norm() <= radius + range; },
               [&](std::uint32_t begin, std::uint32_t end) {
                 ++leaves_visited;
                 for (std::uint32_t i = begin; i < end; ++i)
                   if ((points[tree.order()[i]] - q).norm() <= range) found.insert(tree.order()[i]);
               });
    EXPECT_EQ(found, expected);
    total += expected.size();
  }
  EXPECT_GT(total, 0u);
  // The point of the tree: small queries visit a small part of the leaves.
  EXPECT_LT(leaves_visited, 50 * all_leaves / 2);
}

TEST(BallTree, DegenerateInputs) {
  EXPECT_TRUE(BallTree(std::span<const Eigen::Vector3d>{}).empty());
  int visits = 0;
  BallTree().visit([](const Eigen::Vector3d&, double) { return true; },
                   [&](std::uint32_t, std::uint32_t) { ++visits; });
  EXPECT_EQ(visits, 0);
  // Coincident points: one leaf of them all, whatever the leaf size.
  const std::vector<Eigen::Vector3d> same(40, Eigen::Vector3d(1, 2, 3));
  const BallTree tree(same, 4);
  ASSERT_EQ(tree.nodes().size(), 1u);
  EXPECT_EQ(tree.nodes()[0].radius, 0.0);
  EXPECT_EQ(tree.nodes()[0].end, 40u);
  EXPECT_THROW(BallTree(same, 0), InputError);
}

/// A node of the hand-built hierarchies below: its second child's index, 0 for a leaf.
struct TestNode {
  std::uint32_t second = 0;
};
bool is_test_leaf(const TestNode& node) {
  return node.second == 0;
}
std::uint32_t second_of(const TestNode& node) {
  return node.second;
}

std::vector<std::uint32_t> leaves_visited(const std::vector<TestNode>& nodes, auto keep,
                                          auto first_first) {
  std::vector<std::uint32_t> leaves;
  visit_depth_first(
      std::span<const TestNode>(nodes), is_test_leaf, second_of,
      [&](const TestNode& node) { return keep(static_cast<std::uint32_t>(&node - nodes.data())); },
      [&](const TestNode& node) {
        leaves.push_back(static_cast<std::uint32_t>(&node - nodes.data()));
      },
      first_first);
  return leaves;
}

TEST(VisitDepthFirst, PrunesOrdersAndStops) {
  // 0 -> (1, 4), 1 -> (2, 3), 4 -> (5, 6); 2, 3, 5 and 6 are leaves.
  const std::vector<TestNode> nodes{{4}, {3}, {}, {}, {6}, {}, {}};
  const auto all = [](std::uint32_t) { return true; };
  EXPECT_EQ(leaves_visited(nodes, all, StoredChildOrder{}),
            (std::vector<std::uint32_t>{2, 3, 5, 6}));
  EXPECT_EQ(leaves_visited(
                nodes, [](std::uint32_t index) { return index != 1; }, StoredChildOrder{}),
            (std::vector<std::uint32_t>{5, 6}));
  EXPECT_EQ(leaves_visited(nodes, all, [](const TestNode&, const TestNode&) { return false; }),
            (std::vector<std::uint32_t>{6, 5, 3, 2}));
  // A leaf callback returning true ends the search, and the call says so.
  std::vector<std::uint32_t> seen;
  const auto stop_at = [&](std::uint32_t last) {
    seen.clear();
    return visit_depth_first(
        std::span<const TestNode>(nodes), is_test_leaf, second_of,
        [](const TestNode&) { return true; },
        [&](const TestNode& node) {
          seen.push_back(static_cast<std::uint32_t>(&node - nodes.data()));
          return seen.back() == last;
        });
  };
  EXPECT_TRUE(stop_at(3));
  EXPECT_EQ(seen, (std::vector<std::uint32_t>{2, 3}));
  EXPECT_FALSE(stop_at(1));  // an inner node: no leaf stops it
  EXPECT_EQ(seen, (std::vector<std::uint32_t>{2, 3, 5, 6}));
  EXPECT_FALSE(visit_depth_first(
      std::span<const TestNode>(), is_test_leaf, second_of, [](const TestNode&) { return true; },
      [](const TestNode&) { return true; }));
}

TEST(VisitDepthFirst, DescendsAHierarchyOfTheDeepestSupportedDepth) {
  // Inner nodes 0..D-1 in a chain of first children down to the leaf D, each inner node's
  // second child a leaf stored after its first child's subtree (inner k's at 2D - k): in the
  // stored order every second child waits on the stack while the chain is descended, the
  // fullest the stack can be (D + 1 indices).
  constexpr auto depth = static_cast<std::uint32_t>(kMaxTreeDepth);
  std::vector<TestNode> nodes(2 * depth + 1);
  for (std::uint32_t k = 0; k < depth; ++k) nodes[k].second = 2 * depth - k;
  std::vector<std::uint32_t> expected;
  for (std::uint32_t index = depth; index <= 2 * depth; ++index) expected.push_back(index);
  EXPECT_EQ(leaves_visited(
                nodes, [](std::uint32_t) { return true; }, StoredChildOrder{}),
            expected);
}

}  // namespace
}  // namespace graspmap
