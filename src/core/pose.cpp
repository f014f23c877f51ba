#include "graspmap/core/pose.hpp"

#include <cmath>

#include "graspmap/core/error.hpp"

namespace graspmap {

Eigen::Isometry3d pose_from_xyz_quat(std::span<const double> v) {
  if (v.size() != 7)
    throw InputError("a pose needs 7 numbers: x y z qx qy qz qw, got " + std::to_string(v.size()));
  for (double x : v)
    if (!std::isfinite(x)) throw InputError("a pose contains NaN or infinity");
  Eigen::Quaterniond q(v[6], v[3], v[4], v[5]);
  const double norm = q.norm();
  if (norm < 1e-9) throw InputError("a pose's quaternion is zero");
  q.coeffs() /= norm;
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear() = q.toRotationMatrix();
  pose.translation() = Eigen::Vector3d(v[0], v[1], v[2]);
  return pose;
}

std::array<double, 7> pose_to_xyz_quat(const Eigen::Isometry3d& pose) {
  Eigen::Quaterniond q(pose.rotation());
  if (q.w() < 0) q.coeffs() = -q.coeffs();
  const Eigen::Vector3d t = pose.translation();
  return {t.x(), t.y(), t.z(), q.x(), q.y(), q.z(), q.w()};
}

}  // namespace graspmap
