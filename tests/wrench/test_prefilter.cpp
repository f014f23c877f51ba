// The cone-angle prefilter never rejects a force-closure grasp.
#include <gtest/gtest.h>

#include <cstdio>

#include "graspmap/core/random.hpp"
#include "graspmap/mesh/builtin_objects.hpp"
#include "graspmap/wrench/contact_sampling.hpp"
#include "graspmap/wrench/prefilter.hpp"
#include "graspmap/wrench/quality.hpp"
#include "test_support.hpp"
#include "wrench_test_helpers.hpp"

namespace graspmap {
namespace {

// Contacts on one flat face share the outward normal n: inward normals are -n and d = n, so
// angle(-n, d) = pi >= pi/2 + atan(mu) for every finite mu: rejected. The octahedron grasp has
// d = 0 (normals cancel) and must be kept.
TEST(Prefilter, RejectsContactsOnOneFaceAndKeepsBalancedOnes) {
  std::vector<Contact> same_face;
  for (int i = 0; i < 4; ++i)
    same_face.push_back({Eigen::Vector3d(0.01 * i, 0.0, 0.03), Eigen::Vector3d::UnitZ(), 0});
  EXPECT_FALSE(passes_cone_angle_test(same_face, 0.5));
  EXPECT_FALSE(passes_cone_angle_test(same_face, 100.0));
  EXPECT_TRUE(passes_cone_angle_test(
      test::sphere_contacts({{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}}, 0.04), 0.5));
  EXPECT_FALSE(passes_cone_angle_test({}, 0.5));
  // Two contacts on faces 100 degrees apart (normals at +-50 degrees from z): d is along z, each
  // inward normal makes 180 - 50 = 130 degrees with d; kept iff 130 < 90 + atan(mu), i.e.
  // mu > tan(40 degrees) = 0.8391.
  const double a = 50.0 * std::numbers::pi / 180.0;
  const std::vector<Contact> wedge = {
      {Eigen::Vector3d::Zero(), Eigen::Vector3d(std::sin(a), 0, std::cos(a)), 0},
      {Eigen::Vector3d::Zero(), Eigen::Vector3d(-std::sin(a), 0, std::cos(a)), 0}};
  EXPECT_FALSE(passes_cone_angle_test(wedge, 0.83));
  EXPECT_TRUE(passes_cone_angle_test(wedge, 0.85));
}

// Necessary condition: if every inward normal makes an angle >= pi/2 + atan(mu) with d, every
// force in every cone (within atan(mu) of its normal) makes an angle >= pi/2 with d, so f . d <= 0
// and no force along d can be resisted. Empirically on 100,000 random grasps of 2-5 contacts
// over the built-in objects: no force-closure grasp (decided by the exact fast backend without
// the prefilter) is rejected.
TEST(Prefilter, NeverRejectsAForceClosureGrasp) {
  const std::size_t total = test::scaled_count(100000, 50);
  const auto& names = builtin_object_names();
  std::size_t grasps = 0, rejected = 0, force_closure = 0;
  for (std::size_t o = 0; o < names.size(); ++o) {
    const TriangleMesh mesh = make_builtin_object(names[o]);
    const QualityEvaluator exact(TorqueReference::of(mesh),
                                 {.friction = {},
                                  .metrics = {.epsilon = false, .ows = false, .volume = false},
                                  .prefilter = false});
    QualityWorkspace workspace;
    for (std::size_t i = 0; i < total / names.size(); ++i) {
      Rng rng = Rng::stream(99 + o, i);
      const auto contacts = random_contacts(mesh, 2 + i % 4, rng);
      const bool kept = passes_cone_angle_test(contacts, 0.5);
      const bool closure = exact.evaluate(contacts, workspace).force_closure;
      ++grasps;
      rejected += !kept;
      force_closure += closure;
      if (closure) {
        ASSERT_TRUE(kept) << names[o] << " grasp " << i;
      }
    }
  }
  std::printf("prefilter: %zu grasps, %zu force closure, %zu rejected (%.1f %%)\n", grasps,
              force_closure, rejected,
              100.0 * static_cast<double>(rejected) / static_cast<double>(grasps));
  EXPECT_GT(rejected, grasps / 10) << "the prefilter should reject a fair share";
  EXPECT_GT(force_closure, grasps / 20);
}

}  // namespace
}  // namespace graspmap
