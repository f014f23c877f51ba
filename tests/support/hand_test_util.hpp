#pragma once

#include <vector>

#include <Eigen/Geometry>

#include "graspmap/core/random.hpp"
#include "graspmap/hand/hand_configuration.hpp"
#include "graspmap/hand/hand_model.hpp"
#include "graspmap/wrench/contact.hpp"

namespace graspmap::test {

/// A random joint vector uniformly within the chain's limits.
inline JointVector random_joints(const KinematicChain& chain, Rng& rng) {
  JointVector q(chain.dof());
  for (int v = 0; v < q.size(); ++v) q[v] = rng.uniform(chain.lower()[v], chain.upper()[v]);
  return q;
}

/// A uniformly random rotation (normalised Gaussian quaternion) and a translation in a 10 cm cube.
inline Eigen::Isometry3d random_pose(Rng& rng) {
  Eigen::Quaterniond q(rng.normal(), rng.normal(), rng.normal(), rng.normal());
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear() = q.normalized().toRotationMatrix();
  pose.translation() =
      Eigen::Vector3d(rng.uniform(-0.05, 0.05), rng.uniform(-0.05, 0.05), rng.uniform(-0.05, 0.05));
  return pose;
}

/// A unit vector at angle `angle` from `axis`, in a random direction around it.
inline Eigen::Vector3d tilted(const Eigen::Vector3d& axis, double angle, Rng& rng) {
  Eigen::Vector3d other =
      std::abs(axis.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
  const Eigen::Vector3d t1 = axis.cross(other).normalized();
  const Eigen::Vector3d t2 = axis.cross(t1);
  const double phi = rng.uniform(0.0, 2.0 * 3.14159265358979323846);
  return (std::cos(angle) * axis + std::sin(angle) * (std::cos(phi) * t1 + std::sin(phi) * t2))
      .normalized();
}

/// A known-feasible grasp: random finger joints and palm pose, contacts where the fingertip
/// spheres touch a surface whose inward normal is the pad direction tilted by up to
/// `max_tilt` rad (so the pad pushes within any friction cone wider than max_tilt).
struct SyntheticGrasp {
  Eigen::Isometry3d palm;
  std::vector<JointVector> joints;
  std::vector<Contact> contacts;
};

inline SyntheticGrasp synthetic_grasp(const HandModel& hand, Rng& rng, double max_tilt) {
  SyntheticGrasp g;
  g.palm = random_pose(rng);
  for (const Finger& finger : hand.fingers()) {
    const JointVector q = random_joints(finger.chain, rng);
    g.joints.push_back(q);
    const Eigen::Isometry3d tip = g.palm * finger.chain.forward(q);
    const Eigen::Vector3d center = tip * finger.tip.center;
    const Eigen::Vector3d pad = tip.linear() * finger.tip.pointing;
    const Eigen::Vector3d inward = tilted(pad, rng.uniform(0.0, max_tilt), rng);
    g.contacts.push_back(Contact{center + finger.tip.radius * inward, -inward, 0});
  }
  return g;
}

}  // namespace graspmap::test
