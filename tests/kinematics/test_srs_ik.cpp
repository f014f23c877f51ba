#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include <filesystem>
#include <fstream>

#include "graspmap/core/error.hpp"
#include "graspmap/core/random.hpp"
#include "graspmap/kinematics/arm_model.hpp"
#include "kinematics_fixtures.hpp"
#include "test_support.hpp"

namespace graspmap {
namespace {

constexpr double kPi = std::numbers::pi;

void expect_solution(const KinematicChain& chain, const JointVector& q,
                     const Eigen::Isometry3d& target, const IkTolerance& tolerance) {
  ASSERT_EQ(q.size(), chain.dof());
  EXPECT_TRUE(chain.within_limits(q));
  const FrameError error = frame_error(chain.forward(q), target);
  EXPECT_LE(error.position, tolerance.position);
  EXPECT_LE(error.angle, tolerance.orientation);
}

TEST(SrsIk, GeometryOfDefaultArm) {
  const ArmModel arm = ArmModel::default_arm();
  ASSERT_NE(arm.srs_solver(), nullptr);
  const SrsGeometry& g = arm.srs_solver()->geometry();
  EXPECT_NEAR(g.upper_arm, 0.42, 1e-12);
  EXPECT_NEAR(g.forearm, 0.40, 1e-12);
  EXPECT_LT((g.base_to_shoulder.translation() - Eigen::Vector3d(0, 0, 0.36)).norm(), 1e-12);
  EXPECT_LT((g.wrist_to_tip.translation() - Eigen::Vector3d(0, 0, 0.126)).norm(), 1e-12);
  for (const double sign : g.axis_sign) EXPECT_EQ(sign, 1.0);
}

// The exact check: every FK(q) with q within limits is reachable, so the analytic solver must
// say so and return a solution that FK verifies. Any false negative here is a solver bug.
TEST(SrsIk, ForwardKinematicsOfRandomJointsIsReachable) {
  const ArmModel arm = ArmModel::default_arm();
  const SrsIkSolver& solver = *arm.srs_solver();
  IkScratch scratch;
  Rng rng(2024);
  const std::size_t count = test::scaled_count(10000);
  for (std::size_t trial = 0; trial < count; ++trial) {
    const JointVector q = test::random_joints(arm.chain(), rng);
    const Eigen::Isometry3d target = arm.chain().forward(q);
    ASSERT_TRUE(solver.reachable(target, scratch)) << "trial " << trial << " q " << q.transpose();
    const auto solution = solver.solve(target, scratch);
    ASSERT_TRUE(solution.has_value()) << "trial " << trial;
    expect_solution(arm.chain(), *solution, target, solver.tolerance());
  }
}

// Seeded: the solution nearest the seed on the arm-angle circle of the seed's own target is the
// seed itself (same configuration, same arm angle).
TEST(SrsIk, SeedReturnsTheSeedForItsOwnFrame) {
  const ArmModel arm = ArmModel::default_arm();
  const SrsIkSolver& solver = *arm.srs_solver();
  IkScratch scratch;
  Rng rng(5);
  for (int trial = 0; trial < 200; ++trial) {
    const JointVector q = test::random_joints(arm.chain(), rng);
    const auto solution = solver.solve(arm.chain().forward(q), scratch, &q);
    ASSERT_TRUE(solution.has_value());
    EXPECT_LT((*solution - q).norm(), 1e-6) << "trial " << trial;
  }
}

// joints_at over the whole arm-angle circle keeps the flange on the target: the self-motion.
TEST(SrsIk, SelfMotionKeepsTheFlangeFixed) {
  const ArmModel arm = ArmModel::default_arm();
  const SrsIkSolver& solver = *arm.srs_solver();
  Rng rng(9);
  for (int trial = 0; trial < 50; ++trial) {
    const JointVector q = test::random_joints(arm.chain(), rng);
    const Eigen::Isometry3d target = arm.chain().forward(q);
    for (int configuration = 0; configuration < 8; ++configuration) {
      for (double psi = -kPi; psi < kPi; psi += 0.3) {
        const auto joints = solver.joints_at(target, configuration, psi);
        ASSERT_TRUE(joints.has_value());
        const FrameError error = frame_error(arm.chain().forward(*joints), target);
        EXPECT_LT(error.position, 1e-9);
        EXPECT_LT(error.angle, 1e-9);
      }
    }
  }
}

// The feasible arm-angle sets against a dense scan of psi: inside a set every joint is within
// its limits, and scan points within limits lie inside the set (away from the set's ends).
TEST(SrsIk, ArmAngleIntervalsMatchADenseScan) {
  const ArmModel arm = ArmModel::default_arm();
  const SrsIkSolver& solver = *arm.srs_solver();
  Rng rng(77);
  const int steps = 1800;
  const std::size_t count = test::scaled_count(160);
  std::size_t feasible_points = 0, infeasible_points = 0;
  for (std::size_t trial = 0; trial < count; ++trial) {
    Eigen::Isometry3d target = Eigen::Isometry3d::Identity();
    target.linear() = test::random_rotation(rng);
    target.translation() =
        Eigen::Vector3d(rng.uniform(-0.9, 0.9), rng.uniform(-0.9, 0.9), rng.uniform(-0.5, 1.3));
    std::array<ArmAngleSet, 8> sets;
    solver.feasible_arm_angles(target, sets);
    for (int configuration = 0; configuration < 8; ++configuration) {
      const ArmAngleSet& set = sets[static_cast<std::size_t>(configuration)];
      for (int k = 0; k < steps; ++k) {
        const double psi = -kPi + (k + 0.5) * 2 * kPi / steps;
        const auto q = solver.joints_at(target, configuration, psi);
        const bool feasible = q && arm.chain().within_limits(*q);
        double distance_to_end = 1e9;
        bool inside = false;
        for (int i = 0; i < set.count; ++i) {
          const auto& interval = set.intervals[static_cast<std::size_t>(i)];
          if (psi >= interval.lo && psi <= interval.hi) inside = true;
          distance_to_end =
              std::min({distance_to_end, std::abs(psi - interval.lo), std::abs(psi - interval.hi)});
        }
        if (distance_to_end < 1e-9) continue;
        ++(feasible ? feasible_points : infeasible_points);
        EXPECT_EQ(feasible, inside)
            << "trial " << trial << " configuration " << configuration << " psi " << psi;
      }
    }
  }
}

/// An SRS arm in other conventions: the base frame turned and shifted before joint 1, joint 4
/// and 6 turning about -y, asymmetric limits, fixed links between joints, and a tool frame
/// turned and offset beyond the flange. analyse() must find the same structure.
std::shared_ptr<const KinematicModel> unusual_srs_arm() {
  const std::filesystem::path dir = test::temp_dir("unusual_srs");
  std::ofstream(dir / "arm.urdf") << R"(<robot name="srs">
  <link name="world"/><link name="l0"/><link name="l1"/><link name="l2"/><link name="l3"/>
  <link name="l3b"/><link name="l4"/><link name="l5"/><link name="l6"/><link name="l7"/>
  <link name="tool"/>
  <joint name="mount" type="fixed"><parent link="world"/><child link="l0"/>
    <origin xyz="0.1 -0.2 0.05" rpy="0.3 -0.2 0.5"/></joint>
  <joint name="a1" type="revolute"><parent link="l0"/><child link="l1"/>
    <origin xyz="0 0 0.3" rpy="0 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-2.5" upper="2.9" effort="1" velocity="1"/></joint>
  <joint name="a2" type="revolute"><parent link="l1"/><child link="l2"/>
    <origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="0 1 0"/>
    <limit lower="-1.2" upper="2.0" effort="1" velocity="1"/></joint>
  <joint name="a3" type="continuous"><parent link="l2"/><child link="l3"/>
    <origin xyz="0 0 0.2" rpy="0 0 0"/><axis xyz="0 0 -1"/></joint>
  <joint name="fixed_link" type="fixed"><parent link="l3"/><child link="l3b"/>
    <origin xyz="0 0 0.15" rpy="0 0 0"/></joint>
  <joint name="a4" type="revolute"><parent link="l3b"/><child link="l4"/>
    <origin xyz="0 0 0.1" rpy="0 0 0"/><axis xyz="0 -1 0"/>
    <limit lower="-2.0" upper="1.5" effort="1" velocity="1"/></joint>
  <joint name="a5" type="revolute"><parent link="l4"/><child link="l5"/>
    <origin xyz="0 0 0.2" rpy="0 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-2.9" upper="2.9" effort="1" velocity="1"/></joint>
  <joint name="a6" type="revolute"><parent link="l5"/><child link="l6"/>
    <origin xyz="0 0 0.2" rpy="0 0 0"/><axis xyz="0 -1 0"/>
    <limit lower="-1.9" upper="2.1" effort="1" velocity="1"/></joint>
  <joint name="a7" type="revolute"><parent link="l6"/><child link="l7"/>
    <origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-3.0" upper="3.0" effort="1" velocity="1"/></joint>
  <joint name="tool_mount" type="fixed"><parent link="l7"/><child link="tool"/>
    <origin xyz="0.02 0.03 0.15" rpy="0.1 0.2 -0.3"/></joint>
</robot>)";
  return std::make_shared<const KinematicModel>(KinematicModel::load(dir / "arm.urdf"));
}

TEST(SrsIk, OtherConventionsAreAnalysedAndSolved) {
  const KinematicChain chain(unusual_srs_arm(), "world", "tool");
  std::string why_not;
  const auto geometry = SrsIkSolver::analyse(chain, &why_not);
  ASSERT_TRUE(geometry.has_value()) << why_not;
  // Shoulder 0.3 above the mount, elbow 0.2 + 0.15 + 0.1 further, wrist 0.2 + 0.2 beyond it.
  EXPECT_NEAR(geometry->upper_arm, 0.45, 1e-12);
  EXPECT_NEAR(geometry->forearm, 0.40, 1e-12);
  const std::array<double, 7> signs{1, 1, -1, -1, 1, -1, 1};
  EXPECT_EQ(geometry->axis_sign, signs);
  const SrsIkSolver solver(chain);
  IkScratch scratch;
  Rng rng(99);
  const std::size_t count = test::scaled_count(3000);
  for (std::size_t trial = 0; trial < count; ++trial) {
    const JointVector q = test::random_joints(chain, rng);
    const Eigen::Isometry3d target = chain.forward(q);
    ASSERT_TRUE(solver.reachable(target, scratch)) << "trial " << trial;
    const auto solution = solver.solve(target, scratch);
    ASSERT_TRUE(solution.has_value()) << "trial " << trial;
    expect_solution(chain, *solution, target, solver.tolerance());
  }
  // Random frames: reachable() agrees with solve(), and a dense psi scan of the asymmetric
  // limits finds no feasible arm angle the closed-form sets miss.
  std::size_t reachable = 0;
  for (std::size_t trial = 0; trial < count / 10; ++trial) {
    Eigen::Isometry3d target = Eigen::Isometry3d::Identity();
    target.linear() = test::random_rotation(rng);
    target.translation() =
        geometry->base_to_shoulder.translation() +
        Eigen::Vector3d(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1));
    const bool yes = solver.reachable(target, scratch);
    reachable += yes;
    EXPECT_EQ(yes, solver.solve(target, scratch).has_value());
    std::array<ArmAngleSet, 8> sets;
    solver.feasible_arm_angles(target, sets);
    for (int configuration = 0; configuration < 8; ++configuration) {
      for (int k = 0; k < 720; ++k) {
        const double psi = -kPi + (k + 0.5) * 2 * kPi / 720;
        const auto joints = solver.joints_at(target, configuration, psi);
        if (!joints || !chain.within_limits(*joints)) continue;
        bool inside = false;
        for (int i = 0; i < sets[static_cast<std::size_t>(configuration)].count; ++i) {
          const auto& interval =
              sets[static_cast<std::size_t>(configuration)].intervals[static_cast<std::size_t>(i)];
          inside = inside || (psi >= interval.lo - 1e-9 && psi <= interval.hi + 1e-9);
        }
        EXPECT_TRUE(inside) << "trial " << trial << " configuration " << configuration;
      }
    }
  }
  EXPECT_GT(reachable, 0u);
}

TEST(SrsIk, NonSrsChainsAreRefusedWithTheReason) {
  const auto model = unusual_srs_arm();
  // Six joints only.
  std::string why_not;
  EXPECT_FALSE(SrsIkSolver::analyse(KinematicChain(model, "world", "l6"), &why_not));
  EXPECT_NE(why_not.find("6 joints"), std::string::npos) << why_not;
  try {
    SrsIkSolver solver{KinematicChain(model, "world", "l6")};
    ADD_FAILURE() << "a 6-joint chain was accepted";
  } catch (const InputError& error) {
    EXPECT_NE(std::string(error.what()).find("not a 7-DOF SRS arm"), std::string::npos);
  }
}

TEST(SrsIk, OutOfReachIsUnreachable) {
  const ArmModel arm = ArmModel::default_arm();
  const SrsIkSolver& solver = *arm.srs_solver();
  IkScratch scratch;
  // The wrist centre can be at most d_se + d_ew = 0.82 m from the shoulder (0, 0, 0.36); a
  // flange pointing away from the shoulder at 0.83 + 0.126 m from it is out of reach.
  Eigen::Isometry3d target = Eigen::Isometry3d::Identity();
  target.linear() = Eigen::AngleAxisd(kPi / 2, Eigen::Vector3d::UnitY()).matrix();  // z -> +x
  target.translation() = Eigen::Vector3d(0.83 + 0.126, 0, 0.36);
  EXPECT_FALSE(solver.reachable(target, scratch));
  EXPECT_FALSE(solver.solve(target, scratch).has_value());
  // At 0.81 m (elbow bent acos((0.81^2 - 0.42^2 - 0.4^2) / (2 0.42 0.4)) = 17.6 deg) it is
  // reachable.
  target.translation() = Eigen::Vector3d(0.81 + 0.126, 0, 0.36);
  EXPECT_TRUE(solver.reachable(target, scratch));
  const auto q = solver.solve(target, scratch);
  ASSERT_TRUE(q.has_value());
  expect_solution(arm.chain(), *q, target, solver.tolerance());
  EXPECT_NEAR(std::abs((*q)[3]),
              std::acos((0.81 * 0.81 - 0.42 * 0.42 - 0.4 * 0.4) / (2 * 0.42 * 0.4)), 1e-9);
  // The elbow limit (120 deg) bounds the wrist's distance from below:
  // d^2 >= 0.42^2 + 0.4^2 + 2 0.42 0.4 cos(120 deg) = 0.1684, d >= 0.4104 m.
  target.translation() = Eigen::Vector3d(0.40 + 0.126, 0, 0.36);
  EXPECT_FALSE(solver.reachable(target, scratch));
  target.translation() = Eigen::Vector3d(0.42 + 0.126, 0, 0.36);
  EXPECT_TRUE(solver.reachable(target, scratch));
}

}  // namespace
}  // namespace graspmap
