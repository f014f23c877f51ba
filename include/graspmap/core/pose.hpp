#pragma once

#include <array>
#include <span>

#include <Eigen/Geometry>

namespace graspmap {

/// Pose from the file and command-line convention [x, y, z, qx, qy, qz, qw] (ROS order).
/// The quaternion is normalised; a zero, NaN or infinite quaternion is an InputError.
Eigen::Isometry3d pose_from_xyz_quat(std::span<const double> values);

/// The inverse of pose_from_xyz_quat: [x, y, z, qx, qy, qz, qw] with qw >= 0.
std::array<double, 7> pose_to_xyz_quat(const Eigen::Isometry3d& pose);

}  // namespace graspmap
