#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "graspmap/core/error.hpp"
#include "graspmap/mesh/builtin_objects.hpp"
#include "graspmap/mesh/mesh_simplification.hpp"
#include "graspmap/mesh/surface_locator.hpp"
#include "surface_distance.hpp"

namespace graspmap {
namespace {

class SimplifyBuiltin : public ::testing::TestWithParam<const char*> {};

TEST_P(SimplifyBuiltin, HitsTheTargetAndStaysClosed) {
  const TriangleMesh original = make_builtin_object(GetParam());
  const std::size_t target = original.num_faces() / 4;
  const SimplifiedMesh simplified = simplify_mesh(original, {.target_faces = target});
  const TriangleMesh& mesh = simplified.mesh;
  // meshoptimizer stops at or just under the target (each collapse removes two faces).
  EXPECT_EQ(simplified.folded_faces, 0u);
  EXPECT_LE(mesh.num_faces(), target);
  EXPECT_GE(mesh.num_faces(), target - target / 100 - 2);
  EXPECT_TRUE(mesh.closed());
  EXPECT_TRUE(mesh.consistently_oriented());
  EXPECT_EQ(simplified.original_faces, original.num_faces());
  EXPECT_EQ(simplified.original_hash, original.content_hash());
  EXPECT_NEAR(mesh.volume(), original.volume(), 0.03 * original.volume());
  // Every kept vertex is an original vertex, exactly.
  const SurfaceLocator on_original(original);
  for (const Eigen::Vector3d& v : mesh.vertices()) EXPECT_EQ(on_original.closest(v).distance, 0.0);
  // The reported deviation bounds the brute-force distance of the original's vertices.
  EXPECT_GT(simplified.max_deviation, 0.0);
  EXPECT_LT(simplified.max_deviation, 0.003);
  for (std::size_t i = 0; i < original.num_vertices(); i += 7)
    EXPECT_LE(test::brute_force_distance(mesh, original.vertices()[i]),
              simplified.max_deviation + 1e-12);
}

INSTANTIATE_TEST_SUITE_P(Objects, SimplifyBuiltin, ::testing::Values("sphere", "mug", "banana"));

// meshoptimizer 0.18 leaves zero-volume folds (two faces on the same vertices, opposite
// orientations) on this sphere (a few pairs at 10,240 faces). Dropping them keeps the copy closed.
TEST(Simplify, FoldsAreDroppedAndTheCopyStaysClosed) {
  const TriangleMesh original = make_builtin_object("sphere", 256);
  const SimplifiedMesh simplified = simplify_mesh(original, {.target_faces = 10240});
  EXPECT_GT(simplified.folded_faces, 0u);
  EXPECT_EQ(simplified.folded_faces % 2, 0u);
  const std::size_t collapsed = simplified.mesh.num_faces() + simplified.folded_faces;
  EXPECT_LE(collapsed, 10240u);
  EXPECT_GE(collapsed, 10240u - 100u);
  EXPECT_TRUE(simplified.mesh.closed());
  EXPECT_TRUE(simplified.mesh.consistently_oriented());
  EXPECT_NEAR(simplified.mesh.volume(), original.volume(), 0.01 * original.volume());
}

TEST(Simplify, ErrorBoundLimitsTheDeviation) {
  const TriangleMesh original = make_builtin_object("sphere", 96);
  const SimplifiedMesh coarse = simplify_mesh(original, {.max_error = 5e-4});
  EXPECT_LT(coarse.mesh.num_faces(), original.num_faces() / 2);
  EXPECT_LE(coarse.estimated_error, 5e-4 * 1.001);
  // The bound is on meshoptimizer's quadric estimate; the measured deviation stays near it.
  EXPECT_LE(coarse.max_deviation, 5e-4 * 2.0);
  EXPECT_TRUE(coarse.mesh.closed());
  // With both bounds, the first reached stops it (here the error bound, far above 100 faces).
  const SimplifiedMesh both = simplify_mesh(original, {.target_faces = 100, .max_error = 5e-4});
  EXPECT_GT(both.mesh.num_faces(), 400u);
  EXPECT_LE(both.estimated_error, 5e-4 * 1.001);
}

TEST(Simplify, SameInputSameMesh) {
  const TriangleMesh original = make_builtin_object("mug");
  const SimplifiedMesh a = simplify_mesh(original, {.target_faces = 1000});
  const SimplifiedMesh b = simplify_mesh(original, {.target_faces = 1000});
  EXPECT_EQ(a.mesh.content_hash(), b.mesh.content_hash());
}

TEST(Simplify, RefusesBadOptions) {
  const TriangleMesh original = make_builtin_object("sphere");
  EXPECT_THROW(simplify_mesh(original, {}), InputError);
  EXPECT_THROW(simplify_mesh(original, {.target_faces = 3}), InputError);
  EXPECT_THROW(simplify_mesh(original, {.target_faces = original.num_faces()}), InputError);
  EXPECT_THROW(simplify_mesh(original, {.max_error = -1e-3}), InputError);
  EXPECT_THROW(simplify_mesh(original, {.max_error = std::nan("")}), InputError);
  EXPECT_THROW(simplify_mesh(original, {.max_error = std::numeric_limits<double>::infinity()}),
               InputError);
}

}  // namespace
}  // namespace graspmap
