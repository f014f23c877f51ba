#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <vector>

#include "graspmap/capability/arm_reachability_oracle.hpp"
#include "graspmap/capability/sphere_map_builder.hpp"
#include "graspmap/core/error.hpp"
#include "test_support.hpp"

namespace graspmap {
namespace {

struct SharedArm {
  const char* label;
  const char* urdf;
  const char* base;
  const char* tip;
};
const SharedArm kArms[] = {
    {"panda", "arms/example-robot-data/robots/panda_description/urdf/panda.urdf", "panda_link0",
     "panda_link8"},
    {"ur5", "arms/example-robot-data/robots/ur_description/urdf/ur5_robot.urdf", "base_link",
     "tool0"}};

using Choice = ArmReachabilityOracle::SolverChoice;

// The warm-started numeric map agrees with the analytic one (same arm, same voxels) per (voxel,
// sphere point) as well as the cold numeric one does, or better: 3 random voxels of the 5 cm map
// with the real 200 points and 8 rolls (the warm settings were chosen for these; at 10 cm with
// 50 points and 4 rolls the UR5's warm map missed 3 of 300 points the cold one found:
// docs/BENCHMARKS.md). docs/BENCHMARKS.md has 150 voxels per arm (no bit differs).
TEST(WarmNumericReachability, AgreesWithTheAnalyticMapAsWellAsTheColdOne) {
  MapSettings settings;
  settings.voxel_edge = 0.05;
  settings.points = 200;
  settings.rolls = 8;
  for (const SharedArm& arm : kArms) {
    const std::filesystem::path urdf = test::require_shared_data(arm.urdf);
    if (urdf.empty()) continue;  // a developer machine without the shared data
    const ArmModel model = ArmModel::load(urdf, arm.base, arm.tip);
    const ArmReachabilityOracle analytic(model, urdf.string(), Choice::analytic);
    const ArmReachabilityOracle warm(model, urdf.string(), Choice::numeric);
    const ArmReachabilityOracle cold(model, urdf.string(), Choice::numeric_cold);
    EXPECT_EQ(warm.description().solver, "numeric-dls-warm");
    EXPECT_EQ(cold.description().solver, "numeric-dls");
    const std::size_t voxels = test::kSanitized ? 1 : 3;
    const SphereBitCounts w =
        estimate_build(warm, settings, voxels, 4, 2, &analytic).against_reference;
    const SphereBitCounts c =
        estimate_build(cold, settings, voxels, 4, 2, &analytic).against_reference;
    EXPECT_EQ(w.voxels, voxels);
    EXPECT_EQ(w.total(), voxels * 200u);
    EXPECT_GT(w.both, w.total() / 4) << arm.label;  // not a map of nothing
    EXPECT_LE(w.only_first + w.only_second, c.only_first + c.only_second) << arm.label;
    EXPECT_GE(w.agreement(), 0.995) << arm.label;
  }
}

// Warm starts come only from the voxel's own queries and a table built from a fixed seed: the
// map is the same on one thread and on two.
TEST(WarmNumericReachability, MapIsTheSameForOneAndTwoThreads) {
  GRASPMAP_REQUIRE_SHARED(urdf, kArms[0].urdf);
  const ArmReachabilityOracle warm(ArmModel::load(urdf, kArms[0].base, kArms[0].tip), urdf.string(),
                                   Choice::numeric);
  MapSettings settings;
  settings.voxel_edge = test::kSanitized ? 0.4 : 0.25;
  settings.points = 30;
  settings.rolls = 4;
  BuildOptions one;
  one.threads = 1;
  BuildOptions two;
  two.threads = 2;
  const ReachabilitySphereMap a = build_sphere_map(warm, settings, one);
  const ReachabilitySphereMap b = build_sphere_map(warm, settings, two);
  EXPECT_TRUE(a == b);
  const SphereBitCounts same = compare_sphere_maps(a, b);
  EXPECT_EQ(same.only_first + same.only_second, 0u);
  EXPECT_GT(same.both, 0u);
  // Auto picks the warm numeric solver only for a chain without an analytic one.
  EXPECT_EQ(ArmReachabilityOracle::choice_for_map_solver("numeric-dls-warm"), "numeric");
  EXPECT_EQ(ArmReachabilityOracle::choice_for_map_solver("numeric-dls"), "numeric-cold");
  EXPECT_EQ(ArmReachabilityOracle::choice_for_map_solver("panda-analytic-2"), "auto");
}

TEST(WarmNumericReachability, BadOptionsAndMismatchedMapsAreErrors) {
  WarmStartOptions bad;
  bad.max_iterations = 0;
  EXPECT_THROW(ArmReachabilityOracle(ArmModel::default_arm(), "default", Choice::numeric, bad),
               InputError);
  EXPECT_THROW(ArmReachabilityOracle::choice_from_name("numeric-warm"), InputError);
  MapSettings coarse;
  coarse.voxel_edge = 0.5;
  coarse.points = 8;
  coarse.rolls = 1;
  const ArmReachabilityOracle iiwa(ArmModel::default_arm(), "default");
  const ReachabilitySphereMap a = build_sphere_map(iiwa, coarse);
  coarse.points = 9;
  const ReachabilitySphereMap b = build_sphere_map(iiwa, coarse);
  EXPECT_THROW(compare_sphere_maps(a, b), InputError);
  const SphereBitCounts self = compare_sphere_maps(a, a);
  EXPECT_EQ(self.agreement(), 1.0);
  EXPECT_EQ(self.total(), self.voxels * 8u);
}

}  // namespace
}  // namespace graspmap
