#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "graspmap/core/random.hpp"
#include "graspmap/kinematics/arm_model.hpp"
#include "graspmap/kinematics/kinematic_chain.hpp"
#include "graspmap/kinematics/kinematic_model.hpp"
#include "kinematics_fixtures.hpp"
#include "test_support.hpp"

namespace graspmap {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

TEST(KinematicModel, DefaultArmHasTheIiwaParameters) {
  const ArmModel arm = ArmModel::default_arm();
  const KinematicChain& chain = arm.chain();
  ASSERT_EQ(chain.dof(), 7);
  const double limits_deg[7] = {170, 120, 170, 120, 170, 120, 175};
  for (int i = 0; i < 7; ++i) {
    EXPECT_NEAR(chain.upper()[i], limits_deg[i] * kDeg, 1e-8) << "joint " << i + 1;
    EXPECT_NEAR(chain.lower()[i], -limits_deg[i] * kDeg, 1e-8) << "joint " << i + 1;
  }
  // At q = 0 the arm is straight up: flange at d_bs + d_se + d_ew + d_wf = 1.306 m.
  const Eigen::Isometry3d zero = chain.forward(chain.zero());
  EXPECT_LT((zero.translation() - Eigen::Vector3d(0, 0, 1.306)).norm(), 1e-12);
  EXPECT_LT((zero.linear() - Eigen::Matrix3d::Identity()).norm(), 1e-12);
  EXPECT_NEAR(chain.reach_bound(), 1.306, 1e-12);
  // Elbow at 90 deg (joint 4, axis +y): the forearm and flange turn towards +x:
  // shoulder (0,0,0.36) + upper arm 0.42 up, then 0.4 + 0.126 along +x.
  JointVector q = chain.zero();
  q[3] = 90 * kDeg;
  const Eigen::Vector3d bent = chain.forward(q).translation();
  EXPECT_LT((bent - Eigen::Vector3d(0.526, 0, 0.78)).norm(), 1e-12);
  EXPECT_NE(arm.analytic_solver(), nullptr) << arm.analytic_unavailable_reason();
}

TEST(KinematicModel, CollisionGeometryIsKept) {
  const ArmModel arm = ArmModel::default_arm();
  const KinematicModel& model = arm.model();
  const Link& link4 = model.links()[model.link_index("link_4")];
  ASSERT_EQ(link4.collision.size(), 1u);
  EXPECT_EQ(link4.collision[0].kind, LinkShape::Kind::Cylinder);
  EXPECT_GT(link4.collision[0].radius, 0.0);
  EXPECT_GT(link4.collision[0].length, 0.0);
}

// The ROS-Industrial URDF (kuka_lbr_iiwa_support) and the default arm describe the same robot
// with two differences in convention, both checked exactly here:
//  - joint a4 turns about -y there and +y here: q_real = (q1, q2, q3, -q4, q5, q6, q7);
//  - joint a2 sits delta = 0.43624 mm behind joint a1's axis (origin x = -delta in link_1) and
//    joint a4 delta in front of it (x = +delta in link_3), which the ideal model has at zero.
//    Translations do not change orientations, so the flange orientations agree exactly, and the
//    positions differ by delta * (R3 x - R1 x), R1 = Rz(q1) the frame of link_1 and
//    R3 = Rz(q1) Ry(q2) Rz(q3) that of link_3 (both offsets are carried unrotated by their own
//    joints' motions). This is at most 2 delta = 0.87 mm.
// Base and tip: base_link -> tool0 (the flange, 0.126 m beyond joint a7) there, base_link ->
// flange here; both base frames coincide (joint a1 at the origin, z up).
TEST(KinematicModel, RealIiwaUrdfAgreesWithDefaultArm) {
  GRASPMAP_REQUIRE_SHARED(urdf, "arms/iiwa14/kuka_lbr_iiwa_support/urdf/lbr_iiwa_14_r820.urdf");
  auto real_model = std::make_shared<const KinematicModel>(KinematicModel::load(urdf));
  // Its collision meshes resolved through package://kuka_lbr_iiwa_support/ to existing files.
  const Link& link1 = real_model->links()[real_model->link_index("link_1")];
  ASSERT_EQ(link1.collision.size(), 1u);
  EXPECT_EQ(link1.collision[0].kind, LinkShape::Kind::Mesh);
  EXPECT_TRUE(std::filesystem::is_regular_file(link1.collision[0].mesh_file));
  EXPECT_EQ(link1.collision[0].mesh_file.filename(), "link_1.stl");

  const KinematicChain real(real_model, "base_link", "tool0");
  const ArmModel arm = ArmModel::default_arm();
  const KinematicChain& ideal = arm.chain();
  ASSERT_EQ(real.dof(), 7);
  for (int i = 0; i < 7; ++i) {
    // The file writes radians with 4 decimals (175 deg = 3.05433 as 3.0541).
    EXPECT_NEAR(real.lower()[i], ideal.lower()[i], 3e-4) << "joint " << i + 1;
    EXPECT_NEAR(real.upper()[i], ideal.upper()[i], 3e-4) << "joint " << i + 1;
  }
  const double delta = 0.00043624;
  Rng rng(11);
  for (int trial = 0; trial < 1000; ++trial) {
    const JointVector q = test::random_joints(ideal, rng);
    JointVector q_real = q;
    q_real[3] = -q[3];
    const Eigen::Isometry3d a = ideal.forward(q);
    const Eigen::Isometry3d b = real.forward(q_real);
    const Eigen::Matrix3d r1 = Eigen::AngleAxisd(q[0], Eigen::Vector3d::UnitZ()).matrix();
    const Eigen::Matrix3d r3 = r1 * Eigen::AngleAxisd(q[1], Eigen::Vector3d::UnitY()).matrix() *
                               Eigen::AngleAxisd(q[2], Eigen::Vector3d::UnitZ()).matrix();
    const Eigen::Vector3d predicted = delta * (r3.col(0) - r1.col(0));
    EXPECT_LT((b.translation() - a.translation() - predicted).norm(), 1e-12);
    EXPECT_LT((b.linear() - a.linear()).norm(), 1e-12);
    EXPECT_LE((b.translation() - a.translation()).norm(), 2 * delta + 1e-12);
  }
}

TEST(KinematicModel, RealIiwaIsNotExactlySrsAndSaysWhy) {
  GRASPMAP_REQUIRE_SHARED(urdf, "arms/iiwa14/kuka_lbr_iiwa_support/urdf/lbr_iiwa_14_r820.urdf");
  const ArmModel arm = ArmModel::load(urdf, "base_link", "tool0");
  EXPECT_EQ(arm.analytic_solver(), nullptr);
  EXPECT_NE(arm.analytic_unavailable_reason().find("0.000436"), std::string::npos)
      << arm.analytic_unavailable_reason();
  EXPECT_EQ(arm.solver().name(), "numeric-dls");
}

}  // namespace
}  // namespace graspmap
