#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>

#include "graspmap/core/error.hpp"
#include "graspmap/core/random.hpp"
#include "graspmap/kinematics/arm_model.hpp"
#include "kinematics_fixtures.hpp"
#include "test_support.hpp"

namespace graspmap {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr const char* kUr5 = "arms/example-robot-data/robots/ur_description/urdf/ur5_robot.urdf";

/// A UR10 written as a standard DH chain (every joint about its frame's z, frames turned by the DH
/// twists; UR10 DH: d1 0.1273, a2 -0.612, a3 -0.5723, d4 0.163941, d5 0.1157, d6 0.0922), unlike
/// the UR5 URDF's frames, with a turned and shifted mount, joint 3 about -z, asymmetric limits, a
/// continuous joint and a tool frame off the flange. analyse() must find the same structure.
std::shared_ptr<const KinematicModel> ur10_like_arm() {
  const std::filesystem::path dir = test::temp_dir("ur10_like");
  std::ofstream(dir / "arm.urdf") << R"(<robot name="ur10_like">
  <link name="world"/><link name="base"/><link name="l1"/><link name="l2"/><link name="l3"/>
  <link name="l4"/><link name="l5"/><link name="l6"/><link name="tool"/>
  <joint name="mount" type="fixed"><parent link="world"/><child link="base"/>
    <origin xyz="0.1 -0.2 0.3" rpy="0.2 -0.1 0.4"/></joint>
  <joint name="j1" type="revolute"><parent link="base"/><child link="l1"/>
    <origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-6.2" upper="6.0" effort="1" velocity="1"/></joint>
  <joint name="j2" type="revolute"><parent link="l1"/><child link="l2"/>
    <origin xyz="0 0 0.1273" rpy="1.5707963267948966 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-3.0" upper="0.5" effort="1" velocity="1"/></joint>
  <joint name="j3" type="continuous"><parent link="l2"/><child link="l3"/>
    <origin xyz="-0.612 0 0" rpy="0 0 0"/><axis xyz="0 0 -1"/></joint>
  <joint name="j4" type="revolute"><parent link="l3"/><child link="l4"/>
    <origin xyz="-0.5723 0 0" rpy="0 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-6.28" upper="6.28" effort="1" velocity="1"/></joint>
  <joint name="j5" type="revolute"><parent link="l4"/><child link="l5"/>
    <origin xyz="0 0 0.163941" rpy="1.5707963267948966 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-2.0" upper="2.5" effort="1" velocity="1"/></joint>
  <joint name="j6" type="revolute"><parent link="l5"/><child link="l6"/>
    <origin xyz="0 0 0.1157" rpy="-1.5707963267948966 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-6.28" upper="6.28" effort="1" velocity="1"/></joint>
  <joint name="tool_mount" type="fixed"><parent link="l6"/><child link="tool"/>
    <origin xyz="0.01 0.02 0.0922" rpy="0.3 0.1 -0.2"/></joint>
</robot>)";
  return std::make_shared<const KinematicModel>(KinematicModel::load(dir / "arm.urdf"));
}

/// The shared 6-joint closed-form check (kinematics_fixtures.hpp) on a UR arm.
void check_forward_kinematics_frames(const ArmModel& arm, std::size_t count, std::uint64_t seed) {
  test::check_closed_form_on_fk_frames(*arm.ur_solver(), arm.reach_center(), arm.reach_radius(),
                                       count, seed);
}

TEST(UrIk, GeometryOfTheShippedUr5) {
  GRASPMAP_REQUIRE_SHARED(urdf, kUr5);
  const ArmModel arm = ArmModel::load(urdf, "base_link", "tool0");
  ASSERT_NE(arm.ur_solver(), nullptr) << arm.analytic_unavailable_reason();
  EXPECT_EQ(arm.srs_solver(), nullptr);
  EXPECT_EQ(arm.solver().name(), "ur-analytic");
  EXPECT_NE(arm.solver_reason().find("Hawkins"), std::string::npos);
  const UrGeometry& g = arm.ur_solver()->geometry();
  // The UR5's DH parameters, read from the URDF's joint origins: a2 = 0.425, a3 = 0.39225,
  // d4 = 0.13585 - 0.1197 + 0.093 = 0.10915 (the offsets along the parallel axes).
  EXPECT_NEAR(g.upper_arm, 0.425, 1e-12);
  EXPECT_NEAR(g.forearm, 0.39225, 1e-12);
  EXPECT_NEAR(std::abs(g.wrist_offset), 0.10915, 1e-12);
  // tool0 at q = 0: x = a2 + a3, y = d4 + d6, z = d1 - d5.
  const Eigen::Vector3d home(0.425 + 0.39225, 0.10915 + 0.0823, 0.089159 - 0.09465);
  EXPECT_LT((g.home.translation() - home).norm(), 1e-9);
  // Reach ball: centre on the base axis at shoulder height; radius sqrt(d4^2 + (a2 + a3 +
  // d5)^2) + d6.
  EXPECT_LT((arm.reach_center() - Eigen::Vector3d(0, 0, 0.089159)).norm(), 1e-9);
  EXPECT_NEAR(arm.reach_radius(), std::hypot(0.10915, 0.425 + 0.39225 + 0.09465) + 0.0823, 1e-9);
}

TEST(UrIk, Ur5ForwardKinematicsFramesAreSolved) {
  GRASPMAP_REQUIRE_SHARED(urdf, kUr5);
  const ArmModel arm = ArmModel::load(urdf, "base_link", "tool0");
  ASSERT_NE(arm.ur_solver(), nullptr);
  check_forward_kinematics_frames(arm, test::scaled_count(100000), 21);
}

TEST(UrIk, OtherConventionsAreAnalysedAndSolved) {
  const ArmModel arm(KinematicChain(ur10_like_arm(), "world", "tool"));
  ASSERT_NE(arm.ur_solver(), nullptr) << arm.analytic_unavailable_reason();
  const UrGeometry& g = arm.ur_solver()->geometry();
  EXPECT_NEAR(g.upper_arm, 0.612, 1e-12);
  EXPECT_NEAR(g.forearm, 0.5723, 1e-12);
  EXPECT_NEAR(std::abs(g.wrist_offset), 0.163941, 1e-12);
  const std::array<double, 3> signs{1, -1, 1};  // joint 3 turns about -z
  EXPECT_EQ(g.a_sign, signs);
  check_forward_kinematics_frames(arm, test::scaled_count(100000), 22);
}

// Seeded: for the seed's own frame the solution nearest the seed is the seed.
TEST(UrIk, SeedReturnsTheSeedForItsOwnFrame) {
  const ArmModel arm(KinematicChain(ur10_like_arm(), "world", "tool"));
  test::expect_seed_returns_itself(arm.chain(), arm.solver(), 500, 5);
}

// Random frames in the reach ball: whatever the numeric solver finds (verified by FK) the
// analytic one must find too (an analytic false negative would be a bug), and the numeric one
// finds most of the analytic positives. The 100,000-frame comparison is bench_kinematics
// --agreement (docs/BENCHMARKS.md).
TEST(UrIk, AgreesWithTheNumericSolver) {
  for (const bool shipped : {true, false}) {
    std::optional<ArmModel> arm;
    if (shipped) {
      const auto urdf = test::require_shared_data(kUr5);
      if (urdf.empty()) continue;
      arm.emplace(ArmModel::load(urdf, "base_link", "tool0"));
    } else {
      arm.emplace(KinematicChain(ur10_like_arm(), "world", "tool"));
    }
    test::check_exact_solver_against_numeric(
        *arm->ur_solver(), arm->numeric_solver(), arm->reach_center(), arm->reach_radius(),
        test::scaled_count(600), shipped ? "UR5" : "UR10-like");
  }
}

TEST(UrIk, OutOfReachIsUnreachable) {
  const ArmModel arm(KinematicChain(ur10_like_arm(), "world", "tool"));
  IkScratch scratch;
  Eigen::Isometry3d target = Eigen::Isometry3d::Identity();
  target.translation() = arm.reach_center() + Eigen::Vector3d(arm.reach_radius() + 0.01, 0, 0);
  EXPECT_FALSE(arm.solver().reachable(target, scratch));
  EXPECT_FALSE(arm.solver().solve(target, scratch).has_value());
}

TEST(UrIk, OtherChainsAreRefusedWithTheReason) {
  const auto model = ur10_like_arm();
  std::string why_not;
  EXPECT_FALSE(UrIkSolver::analyse(KinematicChain(model, "world", "l5"), &why_not));
  EXPECT_NE(why_not.find("5 joints"), std::string::npos) << why_not;
  EXPECT_THROW(UrIkSolver{KinematicChain(model, "world", "l5")}, InputError);
  // Joint 4 tilted by 0.01 rad: no longer parallel to joints 2 and 3.
  const std::filesystem::path dir = test::temp_dir("ur_tilted");
  std::ifstream in(std::filesystem::path(model->source()));
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string j4 = R"(<origin xyz="-0.5723 0 0" rpy="0 0 0"/>)";
  ASSERT_NE(text.find(j4), std::string::npos);
  text.replace(text.find(j4), j4.size(), R"(<origin xyz="-0.5723 0 0" rpy="0.01 0 0"/>)");
  std::ofstream(dir / "tilted.urdf") << text;
  const auto tilted =
      std::make_shared<const KinematicModel>(KinematicModel::load(dir / "tilted.urdf"));
  const ArmModel arm(KinematicChain(tilted, "world", "tool"));
  EXPECT_EQ(arm.analytic_solver(), nullptr);
  EXPECT_EQ(arm.solver().name(), "numeric-dls");
  EXPECT_NE(arm.analytic_unavailable_reason().find("not UR-type: joint 4 is not parallel"),
            std::string::npos)
      << arm.analytic_unavailable_reason();
  EXPECT_NE(arm.analytic_unavailable_reason().find("not SRS: the chain has 6 joints"),
            std::string::npos);
}

}  // namespace
}  // namespace graspmap
