#pragma once

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <numbers>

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

}  // namespace graspmap::test
