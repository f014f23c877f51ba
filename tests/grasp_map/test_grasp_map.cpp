#include "graspmap/grasp_map/grasp_map.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>

#include "graspmap/core/error.hpp"
#include "graspmap_fixtures.hpp"

namespace graspmap {
namespace {

using test::grid_mesh;
using test::random_grasps;
using test::test_parameters;
using test::TestGrasp;

TEST(GraspMap, StatisticsDerivedByHand) {
  const TriangleMesh mesh = grid_mesh(2);  // 8 faces
  GraspMap map(mesh, test_parameters());
  // Dyadic qualities, so every mean below is exact in binary and in 2^-32 fixed point.
  map.add_grasp(std::vector<std::size_t>{0, 1, 2}, 0.5);
  map.add_grasp(std::vector<std::size_t>{0, 0, 3}, 0.25);  // face 0 twice: counted once
  map.add_grasp(std::vector<std::size_t>{1}, 1.0);
  EXPECT_EQ(map.grasps(), 3u);
  EXPECT_EQ(map.frequency(), (std::vector<std::uint64_t>{2, 2, 1, 1, 0, 0, 0, 0}));
  EXPECT_EQ(map.min_quality()[0], 0.25);
  EXPECT_EQ(map.max_quality()[0], 0.5);
  EXPECT_EQ(map.mean_quality(0), 0.375);  // (0.5 + 0.25) / 2
  EXPECT_EQ(map.mean_quality(1), 0.75);   // (0.5 + 1) / 2
  EXPECT_EQ(map.mean_quality(3), 0.25);
  EXPECT_EQ(map.mean_quality(4), 0.0);
  EXPECT_EQ(map.min_quality()[4], 0.0);
  EXPECT_EQ(map.quality_sum_fixed()[0], std::int64_t{3} << 30);  // 0.75 * 2^32
  EXPECT_DOUBLE_EQ(map.coverage(), 4.0 / 8.0);
}

TEST(GraspMap, CandidatesCountEachFaceOncePerCandidate) {
  GraspMap map(grid_mesh(1), test_parameters());  // 2 faces
  map.add_candidate(std::vector<std::size_t>{0, 0, 0, 1});
  map.add_candidate(std::vector<std::size_t>{1, 1});
  EXPECT_EQ(map.candidates(), 2u);
  EXPECT_EQ(map.face_candidates(), (std::vector<std::uint64_t>{1, 2}));
  EXPECT_EQ(map.grasps(), 0u);
}

// The map's statistics against a separate, direct computation: for each face, the grasps that
// touch it (std::set), with the mean in long double.
TEST(GraspMap, AgreesWithDirectComputation) {
  const TriangleMesh mesh = grid_mesh(4);  // 32 faces
  const std::vector<TestGrasp> grasps = random_grasps(2000, mesh.num_faces(), 4, 7);
  GraspMap map(mesh, test_parameters());
  for (const TestGrasp& g : grasps) map.add_grasp(g.faces, g.quality);
  for (std::size_t f = 0; f < mesh.num_faces(); ++f) {
    std::uint64_t count = 0;
    long double sum = 0;
    double lo = INFINITY, hi = -INFINITY;
    for (const TestGrasp& g : grasps) {
      const std::set<std::size_t> faces(g.faces.begin(), g.faces.end());
      if (!faces.count(f)) continue;
      ++count;
      sum += g.quality;
      lo = std::min(lo, g.quality);
      hi = std::max(hi, g.quality);
    }
    ASSERT_EQ(map.frequency()[f], count) << "face " << f;
    ASSERT_GT(count, 0u);
    EXPECT_EQ(map.min_quality()[f], lo);
    EXPECT_EQ(map.max_quality()[f], hi);
    // Each quantised quality is within 2^-33 of the true one, so the mean is too.
    EXPECT_NEAR(map.mean_quality(f), static_cast<double>(sum / count), 0x1.0p-33 + 1e-15);
  }
}

// Adding grasps one by one, in another order, or in two sittings gives the same map bit for bit.
TEST(GraspMap, IncrementalEqualsBatchExactly) {
  const TriangleMesh mesh = grid_mesh(4);
  const std::vector<TestGrasp> grasps = random_grasps(3000, mesh.num_faces(), 4, 11);
  GraspMap batch(mesh, test_parameters());
  for (const TestGrasp& g : grasps) batch.add_grasp(g.faces, g.quality);

  GraspMap reversed(mesh, test_parameters());
  for (auto g = grasps.rbegin(); g != grasps.rend(); ++g) reversed.add_grasp(g->faces, g->quality);
  EXPECT_TRUE(reversed == batch);

  // A map of the first 1000 grasps, later extended by the rest in a shuffled order.
  GraspMap extended(mesh, test_parameters());
  for (std::size_t i = 0; i < 1000; ++i) extended.add_grasp(grasps[i].faces, grasps[i].quality);
  EXPECT_FALSE(extended == batch);
  std::vector<std::size_t> order(grasps.size() - 1000);
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = 1000 + i;
  Rng rng(3);
  for (std::size_t i = order.size() - 1; i > 0; --i) std::swap(order[i], order[rng.below(i + 1)]);
  for (std::size_t i : order) extended.add_grasp(grasps[i].faces, grasps[i].quality);
  EXPECT_TRUE(extended == batch);
  EXPECT_EQ(extended.quality_sum_fixed(), batch.quality_sum_fixed());
}

// Two maps of disjoint runs merge into exactly the map of both runs' grasps, in either order.
TEST(GraspMap, MergeEqualsCombinedBuild) {
  const TriangleMesh mesh = grid_mesh(4);
  const GraspMap first = test::random_map(mesh, 800, 1);
  const GraspMap second = test::random_map(mesh, 1300, 2);
  GraspMap combined(mesh, test_parameters());
  combined.add_run({2, 3 * 1300});
  combined.add_run({1, 3 * 800});
  for (std::uint64_t seed : {1, 2}) {
    const std::size_t count = seed == 1 ? 800 : 1300;
    for (const TestGrasp& g : random_grasps(count, mesh.num_faces(), 4, seed)) {
      combined.add_grasp(g.faces, g.quality);
      combined.add_candidate(g.faces);
    }
    for (const TestGrasp& r : random_grasps(count, mesh.num_faces(), 4, seed + 1000))
      combined.add_candidate(r.faces);
  }
  GraspMap merged = first;
  merged.merge(second);
  EXPECT_TRUE(merged == combined);
  GraspMap merged_other_way = second;
  merged_other_way.merge(first);
  EXPECT_TRUE(merged_other_way == combined);
  EXPECT_EQ(merged.grasps(), 2100u);
  EXPECT_EQ(merged.attempts(), 3u * 2100u);
  ASSERT_EQ(merged.runs().size(), 2u);
  EXPECT_EQ(merged.runs()[0].seed, 1u);  // runs are kept in seed order
}

TEST(GraspMap, MergeRefusesOtherMeshParametersOrSharedSeed) {
  const TriangleMesh mesh = grid_mesh(3);
  GraspMap map = test::random_map(mesh, 50, 1);
  const GraspMap before = map;

  const GraspMap other_mesh = test::random_map(grid_mesh(3, 0.5), 50, 2);
  try {
    map.merge(other_mesh);
    FAIL() << "merged maps of different meshes";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("different meshes"), std::string::npos) << e.what();
  }
  EXPECT_THROW(map.merge(test::random_map(grid_mesh(4), 50, 2)), InputError);

  GraspMapParameters other = test_parameters();
  other.mu = 0.7;
  GraspMap other_mu(mesh, other);
  try {
    map.merge(other_mu);
    FAIL() << "merged maps of different mu";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("mu 0.5 vs 0.7"), std::string::npos) << e.what();
  }
  other = test_parameters();
  other.hand_fingerprint ^= 1;
  EXPECT_THROW(map.merge(GraspMap(mesh, other)), InputError);
  other = test_parameters();
  other.metric = "epsilon";
  EXPECT_THROW(map.merge(GraspMap(mesh, other)), InputError);
  other = test_parameters();
  other.gws = "linf";
  EXPECT_THROW(map.merge(GraspMap(mesh, other)), InputError);
  other = test_parameters();
  other.ows = "normal";
  EXPECT_THROW(map.merge(GraspMap(mesh, other)), InputError);

  EXPECT_THROW(map.merge(test::random_map(mesh, 20, 1)), InputError);  // seed 1 twice
  EXPECT_TRUE(map == before);  // a refused merge changes nothing
}

TEST(GraspMap, RefusesTheWrongMesh) {
  const GraspMap map = test::random_map(grid_mesh(3), 10, 1);
  EXPECT_NO_THROW(map.check_mesh(grid_mesh(3)));
  EXPECT_THROW(map.check_mesh(grid_mesh(3, 0.01)), InputError);  // same size, other content
  EXPECT_THROW(map.check_mesh(grid_mesh(2)), InputError);
}

TEST(GraspMap, RefusesBadGrasps) {
  GraspMap map(grid_mesh(1), test_parameters());
  const GraspMap empty = map;
  EXPECT_THROW(map.add_grasp(std::vector<std::size_t>{0, 2}, 0.5), InputError);
  EXPECT_THROW(map.add_grasp(std::vector<std::size_t>{0}, NAN), InputError);
  EXPECT_THROW(map.add_grasp(std::vector<std::size_t>{0}, -0.1), InputError);
  EXPECT_THROW(map.add_grasp(std::vector<std::size_t>{0}, INFINITY), InputError);
  EXPECT_THROW(map.add_grasp(std::vector<std::size_t>{}, 0.5), InputError);
  EXPECT_THROW(map.add_candidate(std::vector<std::size_t>{5}), InputError);
  EXPECT_TRUE(map == empty);  // nothing half-added
  EXPECT_THROW(GraspMap(0, 1, test_parameters()), InputError);
}

TEST(GraspMap, QualitySumOverflowIsAnError) {
  GraspMap map(grid_mesh(1), test_parameters());
  // 2^30 quantises to 2^62; the second such grasp reaches 2^63, one past int64.
  map.add_grasp(std::vector<std::size_t>{0}, 1073741824.0);
  EXPECT_THROW(map.add_grasp(std::vector<std::size_t>{0}, 1073741824.0), InputError);
  EXPECT_EQ(map.frequency()[0], 1u);
}

TEST(GraspMap, RestoreRefusesInconsistentStatistics) {
  GraspMap map(grid_mesh(1), test_parameters());
  using U = std::vector<std::uint64_t>;
  using D = std::vector<double>;
  using I = std::vector<std::int64_t>;
  const std::int64_t half = std::int64_t{1} << 31;  // 0.5 in fixed point
  EXPECT_NO_THROW(map.restore(1, 1, {}, U{1, 0}, U{1, 0}, D{0.5, 0}, D{0.5, 0}, I{half, 0}));
  EXPECT_EQ(map.mean_quality(0), 0.5);
  EXPECT_THROW(map.restore(1, 1, {}, U{1}, U{1, 0}, D{0.5, 0}, D{0.5, 0}, I{half, 0}), InputError);
  EXPECT_THROW(map.restore(1, 1, {}, U{2, 0}, U{1, 0}, D{0.5, 0}, D{0.5, 0}, I{half, 0}),
               InputError);  // frequency > grasps
  EXPECT_THROW(map.restore(1, 1, {}, U{1, 0}, U{1, 0}, D{0.6, 0}, D{0.5, 0}, I{half, 0}),
               InputError);  // min > max
  EXPECT_THROW(map.restore(1, 1, {}, U{1, 0}, U{1, 0}, D{0.5, 0}, D{0.5, 0}, I{2 * half, 0}),
               InputError);  // sum above frequency * max
  EXPECT_THROW(map.restore(1, 1, {}, U{1, 0}, U{1, 0}, D{0.5, 0.1}, D{0.5, 0}, I{half, 0}),
               InputError);  // statistics on a face of no grasp
}

}  // namespace
}  // namespace graspmap
