#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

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
  ASSERT_NE(arm.analytic_solver(), nullptr);
  const SrsGeometry& g = arm.analytic_solver()->geometry();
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
  const SrsIkSolver& solver = *arm.analytic_solver();
  IkScratch scratch;
  Rng rng(2024);
  const std::size_t count = test::scaled_count(20000);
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
  const SrsIkSolver& solver = *arm.analytic_solver();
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
  const SrsIkSolver& solver = *arm.analytic_solver();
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
  const SrsIkSolver& solver = *arm.analytic_solver();
  Rng rng(77);
  const int steps = 3600;
  const std::size_t count = test::scaled_count(300);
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
        EXPECT_EQ(feasible, inside)
            << "trial " << trial << " configuration " << configuration << " psi " << psi;
      }
    }
  }
}

TEST(SrsIk, OutOfReachIsUnreachable) {
  const ArmModel arm = ArmModel::default_arm();
  const SrsIkSolver& solver = *arm.analytic_solver();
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
