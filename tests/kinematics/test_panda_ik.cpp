#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <numbers>

#include "graspmap/core/error.hpp"
#include "graspmap/core/random.hpp"
#include "graspmap/kinematics/arm_model.hpp"
#include "kinematics_fixtures.hpp"
#include "test_support.hpp"

namespace graspmap {
namespace {

constexpr const char* kPanda = "arms/example-robot-data/robots/panda_description/urdf/panda.urdf";

ArmModel panda(const std::filesystem::path& urdf) {
  return ArmModel::load(urdf, "panda_link0", "panda_link8");
}

/// Random joints with joint `joint` (0-based) on its lower (even trial) or upper limit: frames
/// at the border of the reachable set, where the sweep's feasible q7 intervals are narrow.
Eigen::Isometry3d frame_with_a_joint_on_its_limit(const KinematicChain& chain, Rng& rng,
                                                  std::size_t trial, int joint) {
  JointVector q = test::random_joints(chain, rng);
  q[joint] = trial % 2 == 0 ? chain.lower()[joint] : chain.upper()[joint];
  return chain.forward(q);
}

TEST(PandaIk, GeometryOfTheShippedPanda) {
  GRASPMAP_REQUIRE_SHARED(urdf, kPanda);
  const ArmModel arm = panda(urdf);
  ASSERT_NE(arm.panda_solver(), nullptr) << arm.analytic_unavailable_reason();
  EXPECT_EQ(arm.solver().name(), "panda-analytic-2");
  EXPECT_NE(arm.solver_reason().find("He and Liu"), std::string::npos);
  const PandaGeometry& g = arm.panda_solver()->geometry();
  // From the URDF's origins: shoulder at d1 = 0.333, wrist point d3 + d5 = 0.316 + 0.384 above
  // it (the elbow offsets +-0.0825 cancel at q = 0).
  EXPECT_LT((g.shoulder - Eigen::Vector3d(0, 0, 0.333)).norm(), 1e-12);
  EXPECT_LT((g.wrist - Eigen::Vector3d(0, 0, 1.033)).norm(), 1e-12);
  // The longest |W - S|: the two elbow links (0.316 up, 0.0825 out; 0.384 up, 0.0825 back)
  // in line, sqrt(0.316^2 + 0.0825^2) + sqrt(0.384^2 + 0.0825^2), at q4 = -(atan(0.0825/0.316)
  // + atan(0.0825/0.384)), inside joint 4's limits [-3.0718, -0.0698]; checked by FK (the
  // origin of panda_link6 is W). The shortest is at the lower limit.
  EXPECT_NEAR(g.max_reach, std::hypot(0.316, 0.0825) + std::hypot(0.384, 0.0825), 1e-12);
  const KinematicChain to_wrist(arm.chain().shared_model(), "panda_link0", "panda_link6");
  JointVector q = to_wrist.zero();
  q[3] = -(std::atan(0.0825 / 0.316) + std::atan(0.0825 / 0.384));
  EXPECT_NEAR(g.max_reach, (to_wrist.forward(q).translation() - g.shoulder).norm(), 1e-12);
  q[3] = -3.0718;
  EXPECT_NEAR(g.min_reach, (to_wrist.forward(q).translation() - g.shoulder).norm(), 1e-12);
  // The flange is sqrt(0.088^2 + 0.107^2) from W whatever q7 is (it lies on axis 7).
  EXPECT_NEAR(arm.reach_radius(), g.max_reach + std::hypot(0.088, 0.107), 1e-12);
}

// The closed form for a fixed q7 on frames reachable by construction: every solution reproduces
// the target, the sampled joints are among them, and the sweep finds the frame reachable.
TEST(PandaIk, ForwardKinematicsFramesAreSolved) {
  GRASPMAP_REQUIRE_SHARED(urdf, kPanda);
  const ArmModel arm = panda(urdf);
  const PandaIkSolver& solver = *arm.panda_solver();
  const KinematicChain& chain = arm.chain();
  IkScratch scratch;
  Rng rng(41);
  const std::size_t count = test::scaled_count(100000);
  std::size_t swept = 0;
  for (std::size_t trial = 0; trial < count; ++trial) {
    const JointVector q = test::random_joints(chain, rng);
    const Eigen::Isometry3d target = chain.forward(q);
    ASSERT_LE((target.translation() - arm.reach_center()).norm(), arm.reach_radius() + 1e-12);
    const PandaSolutions all = solver.solutions_at(target, q[6]);
    bool found_q = false;
    for (int k = 0; k < all.count; ++k) {
      JointVector s(7);
      for (int i = 0; i < 7; ++i)
        s[i] = all.q[static_cast<std::size_t>(k)][static_cast<std::size_t>(i)];
      const FrameError error = frame_error(chain.forward(s), target);
      ASSERT_LT(error.position, 1e-9) << "trial " << trial << " solution " << k;
      ASSERT_LT(error.angle, 1e-9) << "trial " << trial << " solution " << k;
      bool same = true;
      for (int i = 0; i < 7; ++i)
        same = same && std::abs(std::remainder(s[i] - q[i], 2 * std::numbers::pi)) < 1e-6;
      found_q = found_q || same;
    }
    ASSERT_TRUE(found_q) << "trial " << trial << " q " << q.transpose();
    if (trial % 10 == 0) {
      const bool yes = solver.reachable(target, scratch);
      swept += yes;
      if (yes) {
        const auto solution = solver.solve(target, scratch);
        ASSERT_TRUE(solution.has_value());
        EXPECT_TRUE(test::solves(chain, *solution, target, solver.tolerance()));
      }
    }
  }
  // The sweep of q7 misses a frame only when its feasible q7 are narrower than the spacing.
  const std::size_t checked = (count + 9) / 10;
  EXPECT_GE(static_cast<double>(swept), 0.99 * static_cast<double>(checked))
      << swept << " of " << checked;
}

// Frames of joint vectors with joint 2, 4 or 7 on a limit: their feasible q7 form narrow intervals
// (bounded by that limit), most narrower than the sweep's spacing (0.09 rad): the numeric
// solver's misses of the plain sweep were such frames. The refinement (golden-section search of
// the limit violation next to the best sample, the q7 limits tried themselves) finds them.
TEST(PandaIk, FramesWithAJointOnItsLimitAreFound) {
  GRASPMAP_REQUIRE_SHARED(urdf, kPanda);
  const ArmModel arm = panda(urdf);
  const PandaIkSolver& solver = *arm.panda_solver();
  const KinematicChain& chain = arm.chain();
  IkScratch scratch;
  Rng rng(43);
  const std::size_t count = test::scaled_count(3000);
  std::size_t found = 0;
  for (std::size_t trial = 0; trial < count; ++trial) {
    const Eigen::Isometry3d target =
        frame_with_a_joint_on_its_limit(chain, rng, trial, std::array<int, 3>{1, 3, 6}[trial % 3]);
    const bool yes = solver.reachable(target, scratch);
    found += yes;
    if (yes && trial % 5 == 0) {
      const auto solution = solver.solve(target, scratch);
      ASSERT_TRUE(solution.has_value()) << trial;
      EXPECT_TRUE(test::solves(chain, *solution, target, solver.tolerance()));
    }
  }
  EXPECT_GE(static_cast<double>(found), 0.995 * static_cast<double>(count))
      << found << " of " << count;
}

// solutions_below (the sweep's pruned closed form) returns exactly the solutions of
// solutions_at whose joints are all within the bound of their limits, bit for bit, on frames of
// the reach ball and on frames with a joint on its limit, at q7 over the whole range.
TEST(PandaIk, PrunedSolutionsAreTheFullSolutionsWithinTheBound) {
  GRASPMAP_REQUIRE_SHARED(urdf, kPanda);
  const ArmModel arm = panda(urdf);
  const PandaIkSolver& solver = *arm.panda_solver();
  const KinematicChain& chain = arm.chain();
  const auto violation = [&](int i, double x) {
    const double lo = chain.lower()[i], hi = chain.upper()[i], mid = 0.5 * (lo + hi);
    const double turned = mid + std::remainder(x - mid, 2 * std::numbers::pi);
    return std::max(lo - turned, turned - hi);
  };
  Rng rng(47);
  const std::size_t count = test::scaled_count(4000);
  std::size_t kept = 0, dropped = 0;
  for (std::size_t trial = 0; trial < count; ++trial) {
    Eigen::Isometry3d target;
    if (trial % 2 == 0) {
      target = test::random_frame_in_ball(arm.reach_center(), arm.reach_radius(), rng);
    } else {
      target = frame_with_a_joint_on_its_limit(chain, rng, trial / 2,
                                               std::array<int, 3>{1, 3, 5}[(trial / 2) % 3]);
    }
    const double q7 = rng.uniform(chain.lower()[6], chain.upper()[6]);
    const PandaSolutions all = solver.solutions_at(target, q7);
    for (const double bound : {1e-9, 0.05, 0.25}) {
      const PandaSolutions some = solver.solutions_below(target, q7, bound);
      int expected = 0;
      for (int k = 0; k < all.count; ++k) {
        const auto& q = all.q[static_cast<std::size_t>(k)];
        bool within = true;
        for (int i = 0; i < 6; ++i)
          within = within && !(violation(i, q[static_cast<std::size_t>(i)]) > bound);
        if (!within) {
          ++dropped;
          continue;
        }
        ++kept;
        ASSERT_LT(expected, some.count) << "trial " << trial << " bound " << bound;
        const auto e = static_cast<std::size_t>(expected);
        EXPECT_EQ(some.configuration[e], all.configuration[static_cast<std::size_t>(k)]);
        for (std::size_t i = 0; i < 7; ++i)
          ASSERT_EQ(some.q[e][i], q[i]) << "trial " << trial << " joint " << i;
        ++expected;
      }
      EXPECT_EQ(some.count, expected) << "trial " << trial << " bound " << bound;
    }
  }
  // Both kinds occur (the Panda's joint 4 keeps one elbow sign of two, joint 6 a 217-degree range).
  EXPECT_GT(kept, count / 4);
  EXPECT_GT(dropped, count);
}

// The sweep started at a hint (the warm start of map building) tries the same q7 samples in
// another order: the same answer as reachable() on every frame, whatever the hint, and the q7 it
// reports carries a solution within the limits.
TEST(PandaIk, SweepFromAHintGivesTheSameAnswer) {
  GRASPMAP_REQUIRE_SHARED(urdf, kPanda);
  const ArmModel arm = panda(urdf);
  const PandaIkSolver& solver = *arm.panda_solver();
  const KinematicChain& chain = arm.chain();
  IkScratch scratch;
  Rng rng(53);
  const std::size_t count = test::scaled_count(3000);
  std::size_t reachable = 0;
  for (std::size_t trial = 0; trial < count; ++trial) {
    Eigen::Isometry3d target =
        test::random_frame_in_ball(arm.reach_center(), arm.reach_radius(), rng);
    if (trial % 3 == 0) {  // near the border
      target = frame_with_a_joint_on_its_limit(chain, rng, trial / 3,
                                               std::array<int, 3>{1, 3, 6}[(trial / 3) % 3]);
    }
    const bool expected = solver.reachable(target, scratch);
    reachable += expected;
    for (int h = 0; h < 3; ++h) {
      const double hint = rng.uniform(-std::numbers::pi, std::numbers::pi);
      double q7 = 100.0;
      ASSERT_EQ(solver.reachable_near(target, hint, &q7), expected) << trial << " hint " << hint;
      if (!expected) continue;
      ASSERT_GE(q7, chain.lower()[6]);
      ASSERT_LE(q7, chain.upper()[6]);
      const PandaSolutions at = solver.solutions_below(target, q7, 1e-9);
      EXPECT_GT(at.count, 0) << trial;
    }
  }
  EXPECT_GT(reachable, count / 4);
  EXPECT_LT(reachable, count);
  // A frame of the 5 cm map (voxel 40225, point 136, roll 0) whose sweep finds nothing and whose
  // least violation (0.009093, joint 5 / joint 2) is the same to the last bit at two samples,
  // q7 = 0.6235 and 1.0702: the refinement next to the first finds the feasible q7 = 0.6024, next
  // to the second nothing. A hint near the second must still refine next to the first.
  Eigen::Isometry3d tied = Eigen::Isometry3d::Identity();
  tied.matrix().topRows<3>() << 0, 0.47389703483112688, 0.88058026345033757, 0.52798549341374157,
      0.77020950369539198, 0.56162613970110387, -0.3022472491549496, -0.19244381877112621,
      -0.63779096921898948, 0.67823128767604202, -0.3650000000000001, -0.25787500000000008;
  ASSERT_TRUE(solver.reachable(tied, scratch));
  for (const double hint : {0.5, 0.9, 1.1, 1.5, -2.0}) {
    double q7 = 100.0;
    EXPECT_TRUE(solver.reachable_near(tied, hint, &q7)) << "hint " << hint;
    EXPECT_NEAR(q7, 0.6024, 1e-3) << "hint " << hint;
  }
}

// The hint for a frame rolled about the flange's z-axis is the solved q7 turned by the roll:
// exactly the q7 of the same configuration for the rolled frame.
TEST(PandaIk, HintFollowsTheRollAboutTheFlangeAxis) {
  GRASPMAP_REQUIRE_SHARED(urdf, kPanda);
  const ArmModel arm = panda(urdf);
  const PandaIkSolver& solver = *arm.panda_solver();
  const KinematicChain& chain = arm.chain();
  Rng rng(59);
  for (int trial = 0; trial < 200; ++trial) {
    JointVector q = test::random_joints(chain, rng);
    const Eigen::Isometry3d solved = chain.forward(q);
    const double q7 = q[6];
    q[6] = rng.uniform(chain.lower()[6], chain.upper()[6]);
    const double hint = solver.q7_hint(solved, q7, chain.forward(q));
    EXPECT_NEAR(std::remainder(hint - q[6], 2 * std::numbers::pi), 0.0, 1e-9) << trial;
  }
}

TEST(PandaIk, SeedReturnsTheSeedForItsOwnFrame) {
  GRASPMAP_REQUIRE_SHARED(urdf, kPanda);
  const ArmModel arm = panda(urdf);
  test::expect_seed_returns_itself(arm.chain(), arm.solver(), 200, 5);
}

// Random frames in the reach ball against the numeric solver. The sweep is not exact, so the
// numeric solver may find a few frames it misses; it never claims a frame without a verified
// solution. The 100,000-frame comparison is bench_kinematics --agreement (docs/BENCHMARKS.md).
TEST(PandaIk, AgreesWithTheNumericSolver) {
  GRASPMAP_REQUIRE_SHARED(urdf, kPanda);
  const ArmModel arm = panda(urdf);
  const IkSolver& analytic = *arm.panda_solver();
  IkScratch scratch(Rng::stream(3, 0));
  Rng rng(33);
  const std::size_t count = test::scaled_count(400);
  std::size_t analytic_yes = 0, numeric_yes = 0, numeric_only = 0;
  for (std::size_t trial = 0; trial < count; ++trial) {
    const Eigen::Isometry3d target =
        test::random_frame_in_ball(arm.reach_center(), arm.reach_radius(), rng);
    const bool a = analytic.reachable(target, scratch);
    const auto a_solution = analytic.solve(target, scratch);
    EXPECT_EQ(a, a_solution.has_value()) << "trial " << trial;
    if (a_solution) {
      EXPECT_TRUE(test::solves(arm.chain(), *a_solution, target, analytic.tolerance()));
    }
    const auto n = arm.numeric_solver().solve(target, scratch);
    analytic_yes += a;
    numeric_yes += n.has_value();
    numeric_only += n.has_value() && !a;
    if (n) {
      EXPECT_TRUE(test::solves(arm.chain(), *n, target, arm.numeric_solver().tolerance()));
    }
  }
  EXPECT_GT(analytic_yes, count / 20);
  EXPECT_LT(analytic_yes, count);
  EXPECT_LE(static_cast<double>(numeric_only), 0.01 * static_cast<double>(numeric_yes) + 1.0)
      << numeric_only << " of " << numeric_yes;
}

TEST(PandaIk, TheIiwaStaysSrsAndOtherChainsAreRefused) {
  // The iiwa has the Panda layout too (its wrist is spherical); the exact SRS solver wins.
  EXPECT_NE(ArmModel::default_arm().srs_solver(), nullptr);
  const ArmModel iiwa = ArmModel::default_arm();
  std::string why_not;
  EXPECT_TRUE(PandaIkSolver::analyse(iiwa.chain(), &why_not)) << why_not;
  EXPECT_FALSE(PandaIkSolver::analyse(
      KinematicChain(iiwa.chain().shared_model(), "base_link", "link_6"), &why_not));
  EXPECT_NE(why_not.find("6 joints"), std::string::npos) << why_not;
}

}  // namespace
}  // namespace graspmap
