#include "graspmap/kinematics/ik_solver.hpp"

namespace graspmap {

FrameError frame_error(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  FrameError error;
  error.position = (a.translation() - b.translation()).norm();
  error.angle = Eigen::AngleAxisd(a.linear().transpose() * b.linear()).angle();
  return error;
}

}  // namespace graspmap
