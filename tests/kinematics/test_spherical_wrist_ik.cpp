#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <string>

#include "graspmap/core/error.hpp"
#include "graspmap/core/random.hpp"
#include "graspmap/kinematics/arm_model.hpp"
#include "kinematics_fixtures.hpp"
#include "test_support.hpp"

namespace graspmap {
namespace {

/// tests/data/arms/irb_like.urdf (the ABB IRB 120's geometry, axes z, y, y, x, y, x, frames not
/// turned but the flange's, whose z is axis 6); `joint6_shift` moves joint 6's axis off the wrist point (sideways, m).
std::shared_ptr<const KinematicModel> irb_like_arm(double joint6_shift = 0.0) {
  const std::filesystem::path file = test::project_dir() / "tests/data/arms/irb_like.urdf";
  if (joint6_shift == 0.0)
    return std::make_shared<const KinematicModel>(KinematicModel::load(file));
  std::ifstream in(file);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string origin = R"(<origin xyz="0 0 0"/>)";
  const std::size_t at = text.find(origin, text.find(R"(<joint name="j6")"));
  EXPECT_NE(at, std::string::npos);
  text.replace(at, origin.size(), R"(<origin xyz="0 )" + std::to_string(joint6_shift) + R"( 0"/>)");
  const std::filesystem::path dir = test::temp_dir("irb_like_shifted");
  std::ofstream(dir / "arm.urdf") << text;
  return std::make_shared<const KinematicModel>(KinematicModel::load(dir / "arm.urdf"));
}

/// tests/data/arms/puma_like.urdf (a PUMA 560 in Craig's modified DH convention with a turned
/// mount, joint 3 about -z, a continuous joint 6 and a tool offset): other frames than the IRB's.
std::shared_ptr<const KinematicModel> puma_like_arm() {
  return std::make_shared<const KinematicModel>(
      KinematicModel::load(test::project_dir() / "tests/data/arms/puma_like.urdf"));
}

ArmModel irb_like() {
  return ArmModel(KinematicChain(irb_like_arm(), "base", "flange"));
}
ArmModel puma_like() {
  return ArmModel(KinematicChain(puma_like_arm(), "world", "tool"));
}

TEST(SphericalWristIk, GeometryOfAnIrbLikeArm) {
  const ArmModel arm = irb_like();
  ASSERT_NE(arm.spherical_wrist_solver(), nullptr) << arm.analytic_unavailable_reason();
  EXPECT_EQ(arm.ur_solver(), nullptr);
  EXPECT_EQ(arm.solver().name(), "spherical-wrist-analytic");
  EXPECT_TRUE(arm.solver().exact());
  EXPECT_NE(arm.solver_reason().find("axes 4-6 meeting"), std::string::npos);
  EXPECT_NE(arm.solver_reason().find("Pieper"), std::string::npos);
  const SphericalWristGeometry& g = arm.spherical_wrist_solver()->geometry();
  // Axes 2 and 3 along y, 0.27 apart; the wrist point 0.302 forward and 0.07 above axis 3, in
  // the plane of axis 1 (no shoulder offset).
  EXPECT_LT((g.a - Eigen::Vector3d::UnitY()).norm(), 1e-12);
  EXPECT_NEAR(g.upper_arm, 0.27, 1e-12);
  EXPECT_NEAR(g.forearm, std::hypot(0.302, 0.07), 1e-12);
  EXPECT_NEAR(g.wrist_offset, 0.0, 1e-12);
  EXPECT_LT((g.wrist - Eigen::Vector3d(0.302, 0, 0.29 + 0.27 + 0.07)).norm(), 1e-12);
  // The flange is turned so that its z is axis 6: the wrist point 0.072 behind it along z.
  EXPECT_LT((g.wrist_in_tip - Eigen::Vector3d(0, 0, -0.072)).norm(), 1e-12);
  // Reach ball: centred at the shoulder (axes 1 and 2 meet there), radius upper arm + forearm +
  // the flange's distance from the wrist point.
  EXPECT_LT((arm.reach_center() - Eigen::Vector3d(0, 0, 0.29)).norm(), 1e-12);
  EXPECT_NEAR(arm.reach_radius(), 0.27 + std::hypot(0.302, 0.07) + 0.072, 1e-12);
}

TEST(SphericalWristIk, OtherConventionsAreAnalysed) {
  const ArmModel arm = puma_like();
  ASSERT_NE(arm.spherical_wrist_solver(), nullptr) << arm.analytic_unavailable_reason();
  const SphericalWristGeometry& g = arm.spherical_wrist_solver()->geometry();
  EXPECT_NEAR(g.upper_arm, 0.4318, 1e-12);
  EXPECT_NEAR(g.forearm, std::hypot(0.0203, 0.4318), 1e-12);
  EXPECT_NEAR(std::abs(g.wrist_offset), 0.15005, 1e-12);  // d3, the shoulder offset
  EXPECT_EQ(g.a_sign3, -1.0);                             // joint 3 turns about -z
  // Axes 1 and 2 meet at the mount's origin; the wrist is d3 off the plane of axis 1 along a.
  EXPECT_LT((arm.reach_center() - Eigen::Vector3d(0.1, -0.2, 0.6)).norm(), 1e-12);
  EXPECT_NEAR(arm.reach_radius(),
              std::hypot(0.15005, 0.4318 + std::hypot(0.0203, 0.4318)) +
                  Eigen::Vector3d(0.01, 0.02, 0.0562).norm(),
              1e-12);
}

TEST(SphericalWristIk, ForwardKinematicsFramesAreSolved) {
  const ArmModel irb = irb_like();
  test::check_closed_form_on_fk_frames(*irb.spherical_wrist_solver(), irb.reach_center(),
                                       irb.reach_radius(), test::scaled_count(100000), 41);
  const ArmModel puma = puma_like();
  test::check_closed_form_on_fk_frames(*puma.spherical_wrist_solver(), puma.reach_center(),
                                       puma.reach_radius(), test::scaled_count(100000), 42);
}

// At the wrist's singular set (axis 6 along axis 4: q5 = 0 on the IRB) q4 and q6 trade off: the
// solver takes q4 = 0 and still reproduces the frame (rounding puts the subproblem's root a hair
// below zero there; it is taken as the tangency it is).
TEST(SphericalWristIk, WristSingularityIsSolved) {
  const ArmModel arm = irb_like();
  IkScratch scratch;
  Rng rng(43);
  for (int trial = 0; trial < 2000; ++trial) {
    JointVector q = test::random_joints(arm.chain(), rng);
    q[4] = 0.0;
    const Eigen::Isometry3d target = arm.chain().forward(q);
    const auto solution = arm.solver().solve(target, scratch);
    ASSERT_TRUE(solution.has_value()) << "trial " << trial << " q " << q.transpose();
    EXPECT_TRUE(test::solves(arm.chain(), *solution, target, arm.solver().tolerance()));
  }
}

TEST(SphericalWristIk, SeedReturnsTheSeedForItsOwnFrame) {
  const ArmModel arm = puma_like();
  test::expect_seed_returns_itself(arm.chain(), arm.solver(), 500, 5);
}

// The 100,000-frame comparison is bench_kinematics --agreement (docs/BENCHMARKS.md).
TEST(SphericalWristIk, AgreesWithTheNumericSolver) {
  for (const bool irb : {true, false}) {
    const ArmModel arm = irb ? irb_like() : puma_like();
    test::check_exact_solver_against_numeric(
        *arm.spherical_wrist_solver(), arm.numeric_solver(), arm.reach_center(), arm.reach_radius(),
        test::scaled_count(600), irb ? "IRB-like" : "PUMA-like");
  }
}

TEST(SphericalWristIk, OutOfReachIsUnreachable) {
  const ArmModel arm = puma_like();
  IkScratch scratch;
  Eigen::Isometry3d target = Eigen::Isometry3d::Identity();
  target.translation() = arm.reach_center() + Eigen::Vector3d(0, 0, arm.reach_radius() + 0.01);
  EXPECT_FALSE(arm.solver().reachable(target, scratch));
  EXPECT_FALSE(arm.solver().solve(target, scratch).has_value());
}

TEST(SphericalWristIk, OtherChainsAreRefusedWithTheReason) {
  std::string why_not;
  EXPECT_FALSE(
      SphericalWristIkSolver::analyse(KinematicChain(irb_like_arm(), "base", "l5"), &why_not));
  EXPECT_NE(why_not.find("5 joints"), std::string::npos) << why_not;
  EXPECT_THROW(SphericalWristIkSolver{KinematicChain(irb_like_arm(), "base", "l5")}, InputError);
  // Joint 6's axis 1 cm beside the wrist point: no spherical wrist, numeric IK.
  const ArmModel offset(KinematicChain(irb_like_arm(0.01), "base", "flange"));
  EXPECT_EQ(offset.analytic_solver(), nullptr);
  EXPECT_EQ(offset.solver().name(), "numeric-dls");
  EXPECT_NE(offset.analytic_unavailable_reason().find(
                "not a spherical-wrist 6-joint arm: joint 6's axis misses the point where joints "
                "4 and 5 meet by 0.01 m"),
            std::string::npos)
      << offset.analytic_unavailable_reason();
  // The UR5's axes 4-6 do not meet (joint 5's offset d5 lies between them): the UR solver's.
  const auto ur5 = test::require_shared_data(
      "arms/example-robot-data/robots/ur_description/urdf/ur5_robot.urdf");
  if (ur5.empty()) return;
  const ArmModel ur = ArmModel::load(ur5, "base_link", "tool0");
  EXPECT_FALSE(SphericalWristIkSolver::analyse(ur.chain(), &why_not));
  EXPECT_NE(why_not.find("joint 6's axis misses"), std::string::npos) << why_not;
  EXPECT_EQ(ur.solver().name(), "ur-analytic");
}

}  // namespace
}  // namespace graspmap
