#include <gtest/gtest.h>

#include <algorithm>
#include <set>
#include <vector>

#include "graspmap/core/ball_tree.hpp"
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

}  // namespace
}  // namespace graspmap
