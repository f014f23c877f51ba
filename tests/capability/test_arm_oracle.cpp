#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <filesystem>
#include <numbers>
#include <optional>
#include <string>
#include <tuple>
#include <vector>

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

/// The oracle's answers one frame at a time (the default session), counting the queries.
class IndependentPanda final : public ReachabilityOracle {
 public:
  explicit IndependentPanda(const ArmReachabilityOracle& arm) : arm_(arm) {}
  bool reachable(const Eigen::Isometry3d& tip) const override { return arm_.reachable(tip); }
  ReachSphere reach() const override { return arm_.reach(); }
  OracleDescription description() const override { return arm_.description(); }

 private:
  const ArmReachabilityOracle& arm_;
};

// The Panda's session starts each frame's q7 sweep at the q7 that solved a neighbouring point or
// roll (the build's warm start): the voxels' bits and IK calls are those of independent
// queries, on voxels from the shoulder to the rim of the reach at the real resolution.
TEST(ArmReachabilityOracle, PandaWarmSessionAnswersAsIndependentQueries) {
  GRASPMAP_REQUIRE_SHARED(urdf, "arms/example-robot-data/robots/panda_description/urdf/panda.urdf");
  const ArmReachabilityOracle oracle(ArmModel::load(urdf, "panda_link0", "panda_link8"),
                                     urdf.string());
  const IndependentPanda independent(oracle);
  MapSettings settings;  // 5 cm, 200 points, 8 rolls
  const MapHeader header = MapHeader::for_oracle(oracle, settings);
  const VoxelSampler sampler(header);
  std::vector<std::uint64_t> warm(4), cold(4);
  const int voxels = test::kSanitized ? 2 : 8;
  std::size_t reachable = 0;
  for (int i = 0; i < voxels; ++i) {
    // Along a diagonal from the shoulder outwards, past the reach's rim.
    const double t = (i + 0.5) / voxels;
    const Eigen::Vector3d centre =
        header.reach.center + 1.05 * t * header.reach.radius * Eigen::Vector3d(0.6, 0.48, -0.64);
    if (sampler.outside_reach(centre)) continue;
    EXPECT_EQ(sampler.sample(oracle, centre, warm), sampler.sample(independent, centre, cold))
        << "voxel " << i;
    EXPECT_EQ(warm, cold) << "voxel " << i;
    for (const std::uint64_t word : warm)
      reachable += static_cast<std::size_t>(std::popcount(word));
  }
  EXPECT_GT(reachable, 0u);
}

// A 10 cm map of each shipped arm: the default iiwa (SRS), the UR5 (UR-type) and the Panda (q7
// swept; example-robot-data's URDFs). Fewer points and rolls than the real maps keep it a few
// seconds; agreement with the exact IK must still be high, inside the reach sphere as well.
// The map rolls the tip about its z axis, which samples every roll only when the last joint
// turns the tip about z. By hand: the shipped arms' tips (iiwa flange, UR5 tool0, Panda link8)
// and the IRB-like flange lie along their last axis; the IRB-like l6 frame is not turned, its
// axis 6 is x, so z is a right angle off; the PUMA-like tool is mounted on l6 (whose z is axis 6)
// at rpy (0.3, 0.1, -0.2): its z is R e_z, whose z-component is cos 0.1 cos 0.3.
TEST(ArmReachabilityOracle, TipRollAxisOffsetByHand) {
  EXPECT_NEAR(tip_roll_axis_offset(ArmModel::default_arm().chain()), 0.0, 1e-7);
  const std::filesystem::path data = test::project_dir() / "tests/data/arms";
  EXPECT_NEAR(
      tip_roll_axis_offset(ArmModel::load(data / "irb_like.urdf", "base", "flange").chain()), 0.0,
      1e-7);
  EXPECT_NEAR(tip_roll_axis_offset(ArmModel::load(data / "irb_like.urdf", "base", "l6").chain()),
              std::numbers::pi / 2, 1e-9);
  EXPECT_NEAR(
      tip_roll_axis_offset(ArmModel::load(data / "puma_like.urdf", "world", "tool").chain()),
      std::acos(std::cos(0.1) * std::cos(0.3)), 1e-9);
  for (const auto& [urdf, base, tip] :
       {std::tuple{"arms/example-robot-data/robots/ur_description/urdf/ur5_robot.urdf", "base_link",
                   "tool0"},
        {"arms/example-robot-data/robots/panda_description/urdf/panda.urdf", "panda_link0",
         "panda_link8"}}) {
    const std::filesystem::path file = test::require_shared_data(urdf);
    if (file.empty()) continue;  // a developer machine without the shared data
    EXPECT_NEAR(tip_roll_axis_offset(ArmModel::load(file, base, tip).chain()), 0.0, 1e-7) << tip;
  }
}

TEST(ArmReachabilityOracle, TenCentimetreMapsOfTheShippedArms) {
  struct Arm {
    std::string label, urdf, base, tip, solver;
  };
  const std::vector<Arm> arms{
      {"default", "", "", "", "srs-analytic"},
      {"ur5", "arms/example-robot-data/robots/ur_description/urdf/ur5_robot.urdf", "base_link",
       "tool0", "ur-analytic"},
      {"panda", "arms/example-robot-data/robots/panda_description/urdf/panda.urdf", "panda_link0",
       "panda_link8", "panda-analytic-2"}};
  for (const Arm& arm : arms) {
    std::optional<ArmReachabilityOracle> oracle;
    if (arm.urdf.empty()) {
      oracle.emplace(ArmModel::default_arm(), arm.label);
    } else {
      const std::filesystem::path urdf = test::require_shared_data(arm.urdf);
      if (urdf.empty()) continue;  // a developer machine without the shared data
      oracle.emplace(ArmModel::load(urdf, arm.base, arm.tip), urdf.string());
    }
    EXPECT_EQ(oracle->description().solver, arm.solver);
    MapSettings settings;
    settings.voxel_edge = 0.1;
    settings.points = test::kSanitized ? 20 : 50;
    settings.rolls = test::kSanitized ? 2 : 4;
    BuildReport report;
    const CapabilityMap map =
        CapabilityMap::fit(build_sphere_map(*oracle, settings, BuildOptions{}, &report));
    EXPECT_GT(map.nonempty_voxels(), 1000u) << arm.label;
    const MapEvaluation evaluation = evaluate_map(map, *oracle, test::scaled_count(20000), 3);
    EXPECT_GT(evaluation.cube.agreement(), 0.9) << arm.label;
    EXPECT_GT(evaluation.reach_sphere.agreement(), 0.8) << arm.label;
    // The blend of neighbouring voxels beats the single voxel's shape inside the reach sphere
    // (iiwa at 10 cm, 200 points, 8 rolls: 92.6 % -> 97.3 %, docs/BENCHMARKS.md).
    std::uint64_t voxel_agree = 0, blend_agree = 0;
    Rng rng(17);
    const std::uint64_t frames = test::scaled_count(20000);
    for (std::uint64_t s = 0; s < frames; ++s) {
      Eigen::Isometry3d tip = Eigen::Isometry3d::Identity();
      tip.translation() =
          oracle->reach().center +
          oracle->reach().radius * 0.57 *
              Eigen::Vector3d(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1));
      tip.linear() = random_rotation(rng);
      const bool exact = oracle->reachable(tip);
      voxel_agree += map.reachable_in_voxel(tip) == exact;
      blend_agree += map.reachable(tip) == exact;
    }
    EXPECT_GT(blend_agree, voxel_agree) << arm.label;
    EXPECT_GT(evaluation.cube.ik_reachable, evaluation.cube.samples / 20) << arm.label;
  }
}

}  // namespace
}  // namespace graspmap
