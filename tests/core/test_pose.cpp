#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "graspmap/core/error.hpp"
#include "graspmap/core/pose.hpp"

namespace graspmap {
namespace {

TEST(Pose, QuaternionOrderIsXyzw) {
  // 90 degrees about z: q = (0, 0, sin 45, cos 45) in [qx qy qz qw] order maps x to y.
  const double s = std::sqrt(0.5);
  const std::vector<double> v = {1, 2, 3, 0, 0, s, s};
  const Eigen::Isometry3d pose = pose_from_xyz_quat(v);
  EXPECT_TRUE((pose.translation() - Eigen::Vector3d(1, 2, 3)).norm() < 1e-15);
  EXPECT_TRUE((pose.linear() * Eigen::Vector3d::UnitX() - Eigen::Vector3d::UnitY()).norm() < 1e-12);
  const auto back = pose_to_xyz_quat(pose);
  for (int i = 0; i < 7; ++i) EXPECT_NEAR(back[i], v[i], 1e-12);
}

TEST(Pose, NormalisesAndRejectsBadQuaternions) {
  const Eigen::Isometry3d pose = pose_from_xyz_quat(std::vector<double>{0, 0, 0, 0, 0, 0, 2});
  EXPECT_TRUE(pose.linear().isIdentity(1e-15));
  EXPECT_THROW(pose_from_xyz_quat(std::vector<double>{0, 0, 0, 0, 0, 0, 0}), InputError);
  EXPECT_THROW(pose_from_xyz_quat(std::vector<double>{0, 0, NAN, 0, 0, 0, 1}), InputError);
  EXPECT_THROW(pose_from_xyz_quat(std::vector<double>{0, 0, 0}), InputError);
}

}  // namespace
}  // namespace graspmap
