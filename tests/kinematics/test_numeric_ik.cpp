#include <gtest/gtest.h>

#include <cmath>

#include "graspmap/core/error.hpp"
#include "graspmap/core/random.hpp"
#include "graspmap/kinematics/arm_model.hpp"
#include "kinematics_fixtures.hpp"
#include "test_support.hpp"

namespace graspmap {
namespace {

bool verified(const KinematicChain& chain, const JointVector& q, const Eigen::Isometry3d& target,
              const IkTolerance& tolerance) {
  const FrameError error = frame_error(chain.forward(q), target);
  return chain.within_limits(q) && error.position <= tolerance.position &&
         error.angle <= tolerance.orientation;
}

// FK of random joints is reachable; the numeric solver (seeded restarts) must find a solution
// for nearly all of them, and every solution it returns must pass the FK check.
TEST(NumericIk, FindsVerifiedSolutionsForReachableFrames) {
  const ArmModel arm = ArmModel::default_arm();
  const NumericIkSolver& solver = arm.numeric_solver();
  IkScratch scratch(Rng::stream(1, 0));
  Rng rng(41);
  const std::size_t count = test::scaled_count(400);
  std::size_t found = 0;
  for (std::size_t trial = 0; trial < count; ++trial) {
    const Eigen::Isometry3d target = arm.chain().forward(test::random_joints(arm.chain(), rng));
    const auto q = solver.solve(target, scratch);
    if (!q) continue;
    ++found;
    EXPECT_TRUE(verified(arm.chain(), *q, target, solver.tolerance())) << "trial " << trial;
  }
  // Measured 100 % with the default options; 97 % leaves room for the restarts' luck.
  EXPECT_GE(static_cast<double>(found), 0.97 * static_cast<double>(count));
}

TEST(NumericIk, ConvergesFromANearbySeedInOneDescent) {
  const ArmModel arm = ArmModel::default_arm();
  NumericIkOptions options;
  options.restarts = 0;
  const NumericIkSolver solver(arm.chain(), options);
  IkScratch scratch;
  Rng rng(8);
  for (int trial = 0; trial < 100; ++trial) {
    const JointVector q = arm.chain().clamp_to_limits(test::random_joints(arm.chain(), rng) * 0.8);
    JointVector seed = q;
    for (int i = 0; i < seed.size(); ++i) seed[i] += rng.uniform(-0.05, 0.05);
    const Eigen::Isometry3d target = arm.chain().forward(q);
    const auto solution = solver.solve(target, scratch, &seed);
    ASSERT_TRUE(solution.has_value()) << "trial " << trial;
    EXPECT_TRUE(verified(arm.chain(), *solution, target, solver.tolerance()));
  }
}

// Nothing outside the reach ball can be reached; the solver must say no (after its restarts)
// rather than return a wrong answer.
TEST(NumericIk, RefusesFramesOutOfReach) {
  const ArmModel arm = ArmModel::default_arm();
  NumericIkOptions options;
  options.restarts = 3;
  const NumericIkSolver solver(arm.chain(), options);
  IkScratch scratch;
  Eigen::Isometry3d far = Eigen::Isometry3d::Identity();
  far.translation() = arm.reach_center() + Eigen::Vector3d(arm.reach_radius() + 0.05, 0, 0);
  EXPECT_FALSE(solver.solve(far, scratch).has_value());
}

// Agreement with the exact analytic solver on frames reachable by construction and on random
// frames: numeric positives must be analytic positives (an analytic false negative would be a
// bug); numeric may miss some (it is not exact). The full 100,000-frame comparison is in
// bench_kinematics --agreement.
TEST(NumericIk, AgreesWithAnalyticSolver) {
  const ArmModel arm = ArmModel::default_arm();
  const SrsIkSolver& analytic = *arm.srs_solver();
  const NumericIkSolver& numeric = arm.numeric_solver();
  IkScratch scratch(Rng::stream(2, 0));
  Rng rng(13);
  const std::size_t count = test::scaled_count(300);
  std::size_t analytic_yes = 0, numeric_yes = 0;
  for (std::size_t trial = 0; trial < count; ++trial) {
    Eigen::Isometry3d target = Eigen::Isometry3d::Identity();
    target.linear() = test::random_rotation(rng);
    target.translation() =
        arm.reach_center() +
        Eigen::Vector3d(rng.uniform(-0.9, 0.9), rng.uniform(-0.9, 0.9), rng.uniform(-0.9, 0.9));
    const bool a = analytic.reachable(target, scratch);
    const auto n = numeric.solve(target, scratch);
    analytic_yes += a;
    numeric_yes += n.has_value();
    if (n) {
      EXPECT_TRUE(verified(arm.chain(), *n, target, numeric.tolerance()));
      EXPECT_TRUE(a) << "numeric found a solution the analytic solver says does not exist, trial "
                     << trial;
    }
    if (a) {
      const auto q = analytic.solve(target, scratch);
      ASSERT_TRUE(q.has_value());
      EXPECT_TRUE(verified(arm.chain(), *q, target, analytic.tolerance()));
    }
  }
  EXPECT_GT(analytic_yes, count / 10);  // the sample contains reachable frames...
  EXPECT_LT(analytic_yes, count);       // ...and unreachable ones
  EXPECT_GE(static_cast<double>(numeric_yes), 0.9 * static_cast<double>(analytic_yes));
}

TEST(NumericIk, WorksOnTheRealIiwaUrdf) {
  GRASPMAP_REQUIRE_SHARED(urdf, "arms/iiwa14/kuka_lbr_iiwa_support/urdf/lbr_iiwa_14_r820.urdf");
  const ArmModel arm = ArmModel::load(urdf, "base_link", "tool0");
  IkScratch scratch;
  Rng rng(17);
  int found = 0;
  for (int trial = 0; trial < 50; ++trial) {
    const Eigen::Isometry3d target = arm.chain().forward(test::random_joints(arm.chain(), rng));
    const auto q = arm.solver().solve(target, scratch);
    if (!q) continue;
    ++found;
    EXPECT_TRUE(verified(arm.chain(), *q, target, arm.solver().tolerance()));
  }
  EXPECT_GE(found, 48);
}

TEST(NumericIk, BadOptionsAreRefused) {
  const ArmModel arm = ArmModel::default_arm();
  NumericIkOptions options;
  options.max_iterations = 0;
  EXPECT_THROW(NumericIkSolver(arm.chain(), options), InputError);
}

}  // namespace
}  // namespace graspmap
