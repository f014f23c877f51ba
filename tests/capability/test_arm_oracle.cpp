#include <gtest/gtest.h>

#include <cmath>

#include "graspmap/capability/arm_reachability_oracle.hpp"
#include "graspmap/capability/capability_map.hpp"
#include "graspmap/capability/map_evaluation.hpp"
#include "graspmap/capability/sphere_map_builder.hpp"
#include "test_support.hpp"

namespace graspmap {
namespace {

const ArmReachabilityOracle& default_arm() {
  static const ArmReachabilityOracle oracle(ArmModel::default_arm(), "default");
  return oracle;
}

JointVector random_joints(const KinematicChain& chain, Rng& rng) {
  JointVector q = chain.zero();
  for (int j = 0; j < chain.dof(); ++j) q[j] = rng.uniform(chain.lower()[j], chain.upper()[j]);
  return q;
}

TEST(ArmReachabilityOracle, DescribesTheDefaultArm) {
  const OracleDescription description = default_arm().description();
  EXPECT_EQ(description.arm, "default");
  EXPECT_EQ(description.base_link, "base_link");
  EXPECT_EQ(description.tip_link, "flange");
  EXPECT_EQ(description.solver, "srs-analytic");
  EXPECT_EQ(description.model_hash.size(), 16u);
  // iiwa 14: shoulder 0.36 above the base, reach d_se + d_ew + d_wf = 0.42 + 0.40 + 0.126.
  const ReachSphere reach = default_arm().reach();
  EXPECT_NEAR((reach.center - Eigen::Vector3d(0, 0, 0.36)).norm(), 0.0, 1e-9);
  EXPECT_NEAR(reach.radius, 0.946, 1e-9);
}

TEST(ArmReachabilityOracle, ForwardKinematicsFramesAreReachableAndInsideTheReach) {
  // Independent check of the wiring: a frame produced by forward kinematics from joints within
  // the limits is reachable by definition, and lies in the reach ball.
  const KinematicChain& chain = default_arm().arm().chain();
  Rng rng(17);
  const ReachSphere reach = default_arm().reach();
  for (std::size_t s = 0; s < test::scaled_count(2000); ++s) {
    const Eigen::Isometry3d tip = chain.forward(random_joints(chain, rng));
    EXPECT_LE((tip.translation() - reach.center).norm(), reach.radius + 1e-9);
    EXPECT_TRUE(default_arm().reachable(tip)) << s;
  }
  Eigen::Isometry3d far = Eigen::Isometry3d::Identity();
  far.translation() = reach.center + Eigen::Vector3d(0.0, 0.0, reach.radius + 0.01);
  EXPECT_FALSE(default_arm().reachable(far));
}

TEST(ArmReachabilityOracle, CoarseMapOfTheDefaultArmAgreesWithIk) {
  // A coarse map (20 cm voxels, 40 points, 2 rolls) already agrees with exact IK on most frames
  // of its cube; the figures for the real resolutions are in docs/BENCHMARKS.md.
  MapSettings settings;
  settings.voxel_edge = 0.2;
  settings.points = 40;
  settings.rolls = 2;
  const CapabilityMap map = CapabilityMap::fit(build_sphere_map(default_arm(), settings));
  EXPECT_GT(map.nonempty_voxels(), 200u);
  const MapEvaluation evaluation = evaluate_map(map, default_arm(), test::scaled_count(20000), 3);
  EXPECT_GT(evaluation.cube.agreement(), 0.9);
  EXPECT_GT(evaluation.cube.ik_reachable, evaluation.cube.samples / 20);
}

}  // namespace
}  // namespace graspmap
