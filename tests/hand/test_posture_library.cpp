#include <gtest/gtest.h>

#include <vector>

#include "graspmap/core/random.hpp"
#include "graspmap/hand/hand_model.hpp"
#include "posture_library.hpp"

namespace graspmap {
namespace {

using hand_detail::PostureLibrary;

void expect_same_as_brute_force(const PostureLibrary& library, const std::vector<double>& query,
                                std::size_t wanted) {
  std::vector<std::size_t> indexed(wanted), scanned(wanted);
  std::vector<double> indexed_distance(wanted), scanned_distance(wanted);
  std::vector<float> scratch;
  library.nearest(query, indexed, indexed_distance, scratch);
  library.nearest_brute_force(query, scanned, scanned_distance);
  EXPECT_EQ(indexed, scanned);
  EXPECT_EQ(indexed_distance, scanned_distance);  // bit for bit: the same sums
  for (std::size_t b = 1; b < wanted; ++b) EXPECT_LE(scanned_distance[b - 1], scanned_distance[b]);
}

TEST(PostureLibrary, IndexedNearestEqualsTheFullScan) {
  const auto hand = HandModel::load_default();
  const PostureLibrary library(*hand, 4096, 0x68616e64);
  Rng rng(41);
  for (int trial = 0; trial < 300; ++trial) {
    // Queries: library signatures with noise (the planner's typical case: near some posture)
    // and far-off random ones.
    const std::size_t k = rng.below(library.size());
    std::vector<double> query(library.signature(k).begin(), library.signature(k).end());
    const double noise = trial % 3 == 0 ? 0.0 : trial % 3 == 1 ? 0.01 : 0.2;
    for (double& v : query) v += rng.uniform(-noise, noise);
    for (std::size_t wanted : {1, 2, 6, 24}) expect_same_as_brute_force(library, query, wanted);
  }
}

TEST(PostureLibrary, ExactDuplicatesGoToTheLowerIndex) {
  // A query equal to a library signature finds that posture at distance 0 (or a lower-index
  // posture with the same signature).
  const auto hand = HandModel::load_default();
  const PostureLibrary library(*hand, 500, 7);
  for (std::size_t k : {0u, 17u, 499u}) {
    const std::vector<double> query(library.signature(k).begin(), library.signature(k).end());
    std::vector<std::size_t> best(3);
    std::vector<double> distance(3);
    std::vector<float> scratch;
    library.nearest(query, best, distance, scratch);
    EXPECT_EQ(distance[0], 0.0);
    EXPECT_LE(best[0], k);
    expect_same_as_brute_force(library, query, 3);
  }
}

TEST(PostureLibrary, TinyLibrariesWork) {
  const auto hand = HandModel::load_default();
  for (std::size_t size : {1u, 2u, 5u}) {
    const PostureLibrary library(*hand, size, 3);
    const std::vector<double> query(library.signature_dim(), 0.05);
    expect_same_as_brute_force(library, query, size);
  }
}

}  // namespace
}  // namespace graspmap
