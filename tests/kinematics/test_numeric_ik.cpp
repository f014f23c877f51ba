#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <span>
#include <vector>

#include "graspmap/core/error.hpp"
#include "graspmap/core/random.hpp"
#include "graspmap/kinematics/arm_model.hpp"
#include "graspmap/kinematics/fk_seed_table.hpp"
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

namespace graspmap {
namespace {

// The FK seed table with one cell holding everything: its nearest entries must be the global
// nearest by the documented distance, recomputed here from the documented samples
// (Rng::stream(seed, i), uniform within the limits).
TEST(FkSeedTable, NearestAreTheClosestSamplesByFrameDistance) {
  const ArmModel arm = ArmModel::default_arm();
  const KinematicChain& chain = arm.chain();
  FkSeedTableOptions options;
  options.samples = 3000;
  options.cell = 100.0;  // one cell: no neighbourhood effects
  options.seed = 9;
  const FkSeedTable table(chain, options, 2);
  EXPECT_EQ(table.size(), 3000u);
  std::vector<JointVector> samples;
  for (std::size_t i = 0; i < options.samples; ++i) {
    Rng rng = Rng::stream(options.seed, i);
    JointVector q(chain.dof());
    for (int j = 0; j < chain.dof(); ++j) q[j] = rng.uniform(chain.lower()[j], chain.upper()[j]);
    samples.push_back(q);
  }
  const auto distance = [&](const JointVector& q, const Eigen::Isometry3d& target) {
    const Eigen::Isometry3d f = chain.forward(q);
    const double angle = frame_error(f, target).angle;
    return (f.translation() - target.translation()).squaredNorm() +
           0.09 * 2.0 * (1.0 - std::cos(angle));
  };
  Rng rng(5);
  for (int trial = 0; trial < 20; ++trial) {
    const Eigen::Isometry3d target = chain.forward(test::random_joints(chain, rng));
    std::vector<JointVector> out(3);
    ASSERT_EQ(table.nearest(target, out), 3u);
    std::vector<double> all;
    for (const JointVector& q : samples) all.push_back(distance(q, target));
    std::sort(all.begin(), all.end());
    for (int k = 0; k < 3; ++k)  // float storage: agree to 1e-5
      EXPECT_NEAR(distance(out[static_cast<std::size_t>(k)], target),
                  all[static_cast<std::size_t>(k)], 1e-5)
          << trial << " " << k;
  }
  // The same table whatever the thread count.
  const FkSeedTable again(chain, options, 1);
  const Eigen::Isometry3d target = chain.forward(test::random_joints(chain, rng));
  std::vector<JointVector> a(4), b(4);
  ASSERT_EQ(table.nearest(target, a), again.nearest(target, b));
  for (int k = 0; k < 4; ++k)
    EXPECT_EQ(a[static_cast<std::size_t>(k)], b[static_cast<std::size_t>(k)]);
  // Far from every sample: nothing (the table never invents seeds).
  Eigen::Isometry3d far = Eigen::Isometry3d::Identity();
  far.translation() = Eigen::Vector3d(500.0, 0.0, 0.0);
  EXPECT_EQ(table.nearest(far, a), 0u);
  EXPECT_THROW(FkSeedTable(chain, FkSeedTableOptions{.samples = 0}), InputError);
}

// solve_from: seeds from the table put the descent near the answer; every answer is FK-checked
// (here again independently); unreachable frames give nothing; a seed of the wrong size is an
// error.
TEST(NumericIk, SolveFromSeedsIsVerifiedAndRefusesBadSeeds) {
  const ArmModel arm = ArmModel::default_arm();
  const KinematicChain& chain = arm.chain();
  const NumericIkSolver& solver = arm.numeric_solver();
  const FkSeedTable table(chain, FkSeedTableOptions{.samples = 20000});
  IkScratch scratch(Rng::stream(3, 0));
  Rng rng(8);
  const std::size_t count = test::scaled_count(300);
  std::size_t found = 0;
  std::vector<JointVector> seeds(3);
  for (std::size_t trial = 0; trial < count; ++trial) {
    const Eigen::Isometry3d target = chain.forward(test::random_joints(chain, rng));
    const std::size_t n = table.nearest(target, seeds);
    const auto q = solver.solve_from(target, scratch, std::span<const JointVector>(seeds).first(n),
                                     1, 40, true);
    if (!q) continue;
    ++found;
    EXPECT_TRUE(verified(chain, *q, target, solver.tolerance())) << trial;
  }
  // Three table seeds and one restart of 40 iterations: measured 100 %.
  EXPECT_GE(static_cast<double>(found), 0.95 * static_cast<double>(count));
  Eigen::Isometry3d far = Eigen::Isometry3d::Identity();
  far.translation() = Eigen::Vector3d(3.0, 0.0, 0.0);
  EXPECT_FALSE(solver.solve_from(far, scratch, {}, 3, 40, true).has_value());
  const JointVector wrong = JointVector::Zero(3);
  EXPECT_THROW(solver.solve_from(far, scratch, std::span<const JointVector>(&wrong, 1), 0),
               InputError);
}

}  // namespace
}  // namespace graspmap
