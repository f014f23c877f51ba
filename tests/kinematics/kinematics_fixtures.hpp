#pragma once

#include <cmath>
#include <numbers>

#include <Eigen/Geometry>

#include "graspmap/core/random.hpp"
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

}  // namespace graspmap::test
