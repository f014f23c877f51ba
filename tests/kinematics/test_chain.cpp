#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "graspmap/core/error.hpp"
#include "graspmap/core/random.hpp"
#include "graspmap/kinematics/arm_model.hpp"
#include "graspmap/kinematics/kinematic_chain.hpp"
#include "graspmap/kinematics/kinematic_model.hpp"
#include "kinematics_fixtures.hpp"
#include "test_support.hpp"

namespace graspmap {
namespace {

namespace fs = std::filesystem;

/// A small test robot: revolute j1 (z), prismatic j2 (x), revolute j3 (y) mimicking j1 with
/// multiplier 2 and offset 0.1, a fixed tool 0.2 m along z, and a side branch.
std::shared_ptr<const KinematicModel> mimic_robot() {
  const fs::path dir = test::temp_dir("mimic_robot");
  std::ofstream(dir / "robot.urdf") << R"(<robot name="m">
  <link name="base"/><link name="l1"/><link name="l2"/><link name="l3"/><link name="tool"/>
  <link name="side"/>
  <joint name="j1" type="revolute"><parent link="base"/><child link="l1"/>
    <origin xyz="0 0 0.5" rpy="0 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-2" upper="2" effort="1" velocity="1"/></joint>
  <joint name="j2" type="prismatic"><parent link="l1"/><child link="l2"/>
    <origin xyz="0.3 0 0" rpy="0.3 0 0"/><axis xyz="1 0 0"/>
    <limit lower="0" upper="0.4" effort="1" velocity="1"/></joint>
  <joint name="j3" type="revolute"><parent link="l2"/><child link="l3"/>
    <origin xyz="0 0 0.1" rpy="0 0 0"/><axis xyz="0 1 0"/>
    <limit lower="-5" upper="5" effort="1" velocity="1"/>
    <mimic joint="j1" multiplier="2" offset="0.1"/></joint>
  <joint name="tool_joint" type="fixed"><parent link="l3"/><child link="tool"/>
    <origin xyz="0 0 0.2" rpy="0 0 0"/></joint>
  <joint name="side_joint" type="continuous"><parent link="l1"/><child link="side"/>
    <axis xyz="1 0 0"/></joint>
</robot>)";
  return std::make_shared<const KinematicModel>(KinematicModel::load(dir / "robot.urdf"));
}

// Forward kinematics by hand: T = Tz(0.5) Rz(a) Tx(0.3) Rx(0.3) Tx(d) Tz(0.1) Ry(2a + 0.1) Tz(0.2).
TEST(KinematicChain, ForwardKinematicsWithPrismaticAndMimicJointsByHand) {
  const auto model = mimic_robot();
  const KinematicChain chain(model, "base", "tool");
  ASSERT_EQ(chain.dof(), 2);  // j3 follows j1
  EXPECT_EQ(chain.variable_names(), (std::vector<std::string>{"j1", "j2"}));
  JointVector q(2);
  q << 0.7, 0.25;
  const Eigen::Isometry3d expected =
      Eigen::Translation3d(0, 0, 0.5) * Eigen::AngleAxisd(0.7, Eigen::Vector3d::UnitZ()) *
      Eigen::Translation3d(0.3, 0, 0) * Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitX()) *
      Eigen::Translation3d(0.25, 0, 0) * Eigen::Translation3d(0, 0, 0.1) *
      Eigen::AngleAxisd(2 * 0.7 + 0.1, Eigen::Vector3d::UnitY()) * Eigen::Translation3d(0, 0, 0.2);
  EXPECT_LT((chain.forward(q).matrix() - expected.matrix()).norm(), 1e-12);

  // forward_links ends at the tip and agrees with the whole-tree link_frames.
  std::vector<Eigen::Isometry3d> frames;
  chain.forward_links(q, frames);
  ASSERT_EQ(frames.size(), 5u);
  EXPECT_EQ(chain.path_links().back(), "tool");
  EXPECT_LT((frames.back().matrix() - expected.matrix()).norm(), 1e-12);
  Eigen::VectorXd all = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(model->joints().size()));
  all[static_cast<Eigen::Index>(model->joint_index("j1"))] = 0.7;
  all[static_cast<Eigen::Index>(model->joint_index("j2"))] = 0.25;
  all[static_cast<Eigen::Index>(model->joint_index("j3"))] = 99.0;  // ignored: j3 is a mimic
  std::vector<Eigen::Isometry3d> tree;
  model->link_frames(all, tree);
  EXPECT_LT((tree[model->link_index("tool")].matrix() - expected.matrix()).norm(), 1e-12);
  for (std::size_t i = 0; i < frames.size(); ++i) {
    EXPECT_LT((tree[model->link_index(chain.path_links()[i])].matrix() - frames[i].matrix()).norm(),
              1e-12);
  }
  // Reach bound: |0.5| + |(0.3, 0, 0)| + |(0, 0, 0.1)| + 0.2 + prismatic travel 0.4.
  EXPECT_NEAR(chain.reach_bound(), 0.5 + 0.3 + 0.1 + 0.2 + 0.4, 1e-12);
  const KinematicChain side(model, "l1", "side");
  EXPECT_TRUE(std::isinf(side.upper()[0]));
}

/// Central differences of forward kinematics: the independent check of the Jacobian.
ChainJacobian numeric_jacobian(const KinematicChain& chain, const JointVector& q) {
  const double h = 1e-6;
  ChainJacobian jac(6, chain.dof());
  const Eigen::Isometry3d t0 = chain.forward(q);
  for (int i = 0; i < chain.dof(); ++i) {
    JointVector plus = q, minus = q;
    plus[i] += h;
    minus[i] -= h;
    const Eigen::Isometry3d tp = chain.forward(plus), tm = chain.forward(minus);
    jac.col(i).head<3>() = (tp.translation() - tm.translation()) / (2 * h);
    // Angular velocity: vee of dR/dq R^T.
    const Eigen::Matrix3d w = (tp.linear() - tm.linear()) / (2 * h) * t0.linear().transpose();
    jac.col(i).tail<3>() =
        Eigen::Vector3d(w(2, 1) - w(1, 2), w(0, 2) - w(2, 0), w(1, 0) - w(0, 1)) / 2;
  }
  return jac;
}

TEST(KinematicChain, JacobianMatchesFiniteDifferences) {
  const auto model = mimic_robot();
  const KinematicChain mimic(model, "base", "tool");
  const ArmModel arm = ArmModel::default_arm();
  Rng rng(3);
  for (const KinematicChain* chain : {&mimic, &arm.chain()}) {
    for (int trial = 0; trial < 100; ++trial) {
      const JointVector q = test::random_joints(*chain, rng);
      ChainJacobian jac;
      Eigen::Isometry3d tip;
      chain->jacobian(q, jac, &tip);
      EXPECT_LT((jac - numeric_jacobian(*chain, q)).norm(), 1e-7);
      EXPECT_LT((tip.matrix() - chain->forward(q).matrix()).norm(), 1e-12);
    }
  }
}

// Points on every link of the path, moved by finite differences of forward_links.
TEST(KinematicChain, PointJacobianMatchesFiniteDifferences) {
  const auto model = mimic_robot();
  const KinematicChain mimic(model, "base", "tool");
  const ArmModel arm = ArmModel::default_arm();
  Rng rng(4);
  for (const KinematicChain* chain : {&mimic, &arm.chain()}) {
    std::vector<Eigen::Isometry3d> frames, moved;
    for (int trial = 0; trial < 30; ++trial) {
      const JointVector q = test::random_joints(*chain, rng);
      chain->forward_links(q, frames);
      for (std::size_t link = 0; link < frames.size(); ++link) {
        const Eigen::Vector3d local(rng.uniform(-0.1, 0.1), rng.uniform(-0.1, 0.1),
                                    rng.uniform(-0.1, 0.1));
        PointJacobian jac;
        chain->point_jacobian(frames, link, frames[link] * local, jac);
        ASSERT_EQ(jac.cols(), chain->dof());
        for (int v = 0; v < chain->dof(); ++v) {
          const double h = 1e-6;
          JointVector plus = q, minus = q;
          plus[v] += h;
          minus[v] -= h;
          chain->forward_links(plus, moved);
          const Eigen::Vector3d forward = moved[link] * local;
          chain->forward_links(minus, moved);
          const Eigen::Vector3d numeric = (forward - moved[link] * local) / (2.0 * h);
          EXPECT_LT((jac.col(v) - numeric).norm(), 1e-7) << "link " << link << " joint " << v;
        }
      }
    }
    PointJacobian jac;
    EXPECT_THROW(chain->point_jacobian(frames, frames.size(), Eigen::Vector3d::Zero(), jac),
                 InputError);
    frames.pop_back();
    EXPECT_THROW(chain->point_jacobian(frames, 0, Eigen::Vector3d::Zero(), jac), InputError);
  }
}

// The chain's specialised FK (principal axes, folded fixed transforms) against the whole-tree FK,
// which composes origin * AngleAxis(q, axis) joint by joint: two independent code paths.
TEST(KinematicChain, ForwardAgreesWithWholeTreeFrames) {
  const ArmModel arm = ArmModel::default_arm();
  const auto mimic = mimic_robot();
  std::vector<KinematicChain> chains{arm.chain(), KinematicChain(mimic, "base", "tool"),
                                     KinematicChain(mimic, "base", "side")};
  const fs::path allegro =
      test::shared_data_dir() /
      "hands/allegro/allegro_hand_description/allegro_hand_description_right.urdf";
  if (fs::exists(allegro)) {
    chains.emplace_back(std::make_shared<const KinematicModel>(KinematicModel::load(allegro)),
                        "base_link", "link_15.0_tip");
  }
  Rng rng(21);
  std::vector<Eigen::Isometry3d> frames;
  for (const KinematicChain& chain : chains) {
    const KinematicModel& model = chain.model();
    for (int trial = 0; trial < 200; ++trial) {
      const JointVector q = test::random_joints(chain, rng);
      Eigen::VectorXd all = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(model.joints().size()));
      for (int i = 0; i < chain.dof(); ++i) {
        all[static_cast<Eigen::Index>(chain.variable_joints()[static_cast<std::size_t>(i)])] = q[i];
      }
      model.link_frames(all, frames);
      const Eigen::Isometry3d base = frames[model.link_index(chain.base_link())];
      const Eigen::Isometry3d expected =
          base.inverse() * frames[model.link_index(chain.tip_link())];
      EXPECT_LT((chain.forward(q).matrix() - expected.matrix()).norm(), 1e-12) << chain.tip_link();
    }
  }
}

TEST(KinematicChain, FingerprintChangesWithTheModel) {
  const auto model = mimic_robot();
  const KinematicChain a(model, "base", "tool");
  const KinematicChain b(model, "base", "l3");
  const ArmModel arm = ArmModel::default_arm();
  EXPECT_EQ(a.fingerprint(), KinematicChain(model, "base", "tool").fingerprint());
  EXPECT_NE(a.fingerprint(), b.fingerprint());
  EXPECT_NE(a.fingerprint(), arm.chain().fingerprint());
  EXPECT_EQ(arm.chain().fingerprint(), ArmModel::default_arm().chain().fingerprint());
}

TEST(KinematicChain, LimitsAndClamping) {
  const ArmModel arm = ArmModel::default_arm();
  JointVector q = arm.chain().zero();
  EXPECT_TRUE(arm.chain().within_limits(q));
  q[1] = 2.2;  // beyond 120 deg
  EXPECT_FALSE(arm.chain().within_limits(q));
  EXPECT_DOUBLE_EQ(arm.chain().clamp_to_limits(q)[1], arm.chain().upper()[1]);
  EXPECT_FALSE(arm.chain().within_limits(JointVector::Zero(6)));  // wrong size
  EXPECT_THROW(arm.chain().forward(JointVector::Zero(6)), InputError);
  ChainJacobian jac;
  EXPECT_THROW(arm.chain().jacobian(JointVector::Zero(8), jac), InputError);
  IkScratch scratch;
  const JointVector short_seed = JointVector::Zero(3);
  const Eigen::Isometry3d target = arm.chain().forward(arm.chain().zero());
  EXPECT_THROW(arm.analytic_solver()->solve(target, scratch, &short_seed), InputError);
  EXPECT_THROW(arm.numeric_solver().solve(target, scratch, &short_seed), InputError);
}

// The Allegro hand (the hand module's real hand) loads through manifest.xml package paths.
TEST(KinematicModel, AllegroHandLoads) {
  GRASPMAP_REQUIRE_SHARED(
      urdf, "hands/allegro/allegro_hand_description/allegro_hand_description_right.urdf");
  const auto hand = std::make_shared<const KinematicModel>(KinematicModel::load(urdf));
  EXPECT_EQ(hand->joints().size(), 20u);
  std::size_t meshes = 0;
  for (const Link& link : hand->links()) {
    // Its collision shapes are boxes; the STL meshes are visual.
    for (const LinkShape& shape : link.visual) {
      if (shape.kind == LinkShape::Kind::Mesh) {
        EXPECT_TRUE(fs::is_regular_file(shape.mesh_file)) << shape.mesh_file;
        ++meshes;
      }
    }
  }
  EXPECT_GT(meshes, 0u);
  const KinematicChain finger(hand, "base_link", "link_3.0_tip");
  EXPECT_EQ(finger.dof(), 4);
}

}  // namespace
}  // namespace graspmap
