#pragma once

#include <gtest/gtest.h>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <numbers>
#include <string>

#include <Eigen/Geometry>

#include "graspmap/core/error.hpp"
#include "graspmap/core/random.hpp"
#include "graspmap/kinematics/ik_solver.hpp"
#include "graspmap/kinematics/kinematic_chain.hpp"

namespace graspmap::test {

/// A joint vector uniform within the chain's limits (continuous joints over one turn).
inline JointVector random_joints(const KinematicChain& chain, Rng& rng) {
  JointVector q(chain.dof());
  for (int i = 0; i < chain.dof(); ++i) {
    const double lo = std::isfinite(chain.lower()[i]) ? chain.lower()[i] : -std::numbers::pi;
    const double hi = std::isfinite(chain.upper()[i]) ? chain.upper()[i] : std::numbers::pi;
    q[i] = rng.uniform(lo, hi);
  }
  return q;
}

/// A rotation uniform over SO(3) (normalised 4-D Gaussian quaternion).
inline Eigen::Matrix3d random_rotation(Rng& rng) {
  Eigen::Quaterniond q(rng.normal(), rng.normal(), rng.normal(), rng.normal());
  return q.normalized().toRotationMatrix();
}

/// A frame with its origin uniform in the ball (centre, radius) and a uniform orientation.
inline Eigen::Isometry3d random_frame_in_ball(const Eigen::Vector3d& centre, double radius,
                                              Rng& rng) {
  Eigen::Vector3d offset;
  do {
    offset = Eigen::Vector3d(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1));
  } while (offset.squaredNorm() > 1.0);
  Eigen::Isometry3d frame = Eigen::Isometry3d::Identity();
  frame.linear() = random_rotation(rng);
  frame.translation() = centre + radius * offset;
  return frame;
}

/// Whether q is a solution: within the limits, FK on the target within the tolerance.
inline bool solves(const KinematicChain& chain, const JointVector& q,
                   const Eigen::Isometry3d& target, const IkTolerance& tolerance) {
  if (q.size() != chain.dof() || !chain.within_limits(q)) return false;
  const FrameError error = frame_error(chain.forward(q), target);
  return error.position <= tolerance.position && error.angle <= tolerance.orientation;
}

/// The seed's own frame is solved by the seed (the analytic solvers' seeded choice), and a seed
/// of the wrong size is an InputError.
inline void expect_seed_returns_itself(const KinematicChain& chain, const IkSolver& solver,
                                       int trials, std::uint64_t seed) {
  IkScratch scratch;
  Rng rng(seed);
  for (int trial = 0; trial < trials; ++trial) {
    const JointVector q = random_joints(chain, rng);
    const auto solution = solver.solve(chain.forward(q), scratch, &q);
    ASSERT_TRUE(solution.has_value());
    EXPECT_LT((*solution - q).norm(), 1e-6) << "trial " << trial;
  }
  const JointVector short_seed = JointVector::Zero(chain.dof() - 1);
  EXPECT_THROW(solver.solve(chain.forward(chain.zero()), scratch, &short_seed), InputError);
}

/// The exact check of a 6-joint closed form (UR, spherical wrist) on one arm: FK of joints uniform
/// within the limits is reachable, solve() returns an FK-verified solution, every closed-form
/// solution reproduces the target, one of them is the sampled configuration itself, and the tip
/// lies in the reach ball.
template <class Solver>
void check_closed_form_on_fk_frames(const Solver& solver, const Eigen::Vector3d& reach_center,
                                    double reach_radius, std::size_t count, std::uint64_t seed) {
  const KinematicChain& chain = solver.chain();
  IkScratch scratch;
  Rng rng(seed);
  std::size_t eight = 0;
  for (std::size_t trial = 0; trial < count; ++trial) {
    const JointVector q = random_joints(chain, rng);
    const Eigen::Isometry3d target = chain.forward(q);
    ASSERT_LE((target.translation() - reach_center).norm(), reach_radius + 1e-12);
    ASSERT_TRUE(solver.reachable(target, scratch)) << "trial " << trial << " q " << q.transpose();
    const auto solution = solver.solve(target, scratch);
    ASSERT_TRUE(solution.has_value()) << "trial " << trial;
    ASSERT_TRUE(solves(chain, *solution, target, solver.tolerance())) << "trial " << trial;
    if (trial % 10 != 0) continue;  // the per-solution checks on a tenth of the frames
    const auto all = solver.all_solutions(target);
    // The sampled shoulder and wrist have both elbows (the same distance to axis 2, the law of
    // cosines' two signs); the other branches only where their elbow reaches.
    EXPECT_GE(all.count, 2) << "trial " << trial;
    eight += all.count == 8;
    bool found_q = false;
    for (int k = 0; k < all.count; ++k) {
      JointVector s(6);
      for (int i = 0; i < 6; ++i)
        s[i] = all.q[static_cast<std::size_t>(k)][static_cast<std::size_t>(i)];
      const FrameError error = frame_error(chain.forward(s), target);
      EXPECT_LT(error.position, 1e-9) << "trial " << trial << " solution " << k;
      EXPECT_LT(error.angle, 1e-9) << "trial " << trial << " solution " << k;
      bool same = true;
      for (int i = 0; i < 6; ++i)
        same = same && std::abs(std::remainder(s[i] - q[i], 2 * std::numbers::pi)) < 1e-6;
      found_q = found_q || same;
    }
    EXPECT_TRUE(found_q) << "trial " << trial << ": the sampled joints are not among the solutions";
  }
  EXPECT_GT(eight, count / 20);  // all 8 (two shoulders, elbows and wrists) on many frames
}

/// Random frames in the reach ball: whatever the numeric solver finds (verified by FK) the exact
/// analytic one must find too (an analytic false negative would be a bug), and the numeric one
/// finds most of the analytic positives.
inline void check_exact_solver_against_numeric(const IkSolver& analytic, const IkSolver& numeric,
                                               const Eigen::Vector3d& reach_center,
                                               double reach_radius, std::size_t count,
                                               const std::string& label) {
  const KinematicChain& chain = analytic.chain();
  IkScratch scratch(Rng::stream(3, 0));
  Rng rng(31);
  std::size_t analytic_yes = 0, numeric_yes = 0;
  for (std::size_t trial = 0; trial < count; ++trial) {
    const Eigen::Isometry3d target = random_frame_in_ball(reach_center, reach_radius, rng);
    const bool a = analytic.reachable(target, scratch);
    const auto a_solution = analytic.solve(target, scratch);
    EXPECT_EQ(a, a_solution.has_value()) << "trial " << trial;
    if (a_solution) {
      EXPECT_TRUE(solves(chain, *a_solution, target, analytic.tolerance()));
    }
    const auto n = numeric.solve(target, scratch);
    analytic_yes += a;
    numeric_yes += n.has_value();
    if (n) {
      EXPECT_TRUE(solves(chain, *n, target, numeric.tolerance()));
      EXPECT_TRUE(a) << "numeric found a solution the analytic solver says does not exist, trial "
                     << trial << " (" << label << ")";
    }
  }
  EXPECT_GT(analytic_yes, count / 10) << label;  // reachable frames in the sample...
  EXPECT_LT(analytic_yes, count) << label;       // ...and unreachable ones
  EXPECT_GE(static_cast<double>(numeric_yes), 0.9 * static_cast<double>(analytic_yes)) << label;
}

}  // namespace graspmap::test
