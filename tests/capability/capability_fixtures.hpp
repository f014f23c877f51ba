#pragma once

#include "synthetic_oracle.hpp"

namespace graspmap::test {

/// The synthetic arm most tests build maps of: reach ball of radius 0.45 m around (0.1, 0, 0.3),
/// tip z-axis within 60 degrees of a tilted axis. Its capability map is known: every voxel wholly
/// inside the ball is that exact cone.
inline DirectionConeOracle tilted_cone_oracle() {
  ReachSphere reach;
  reach.center = Eigen::Vector3d(0.1, 0.0, 0.3);
  reach.radius = 0.45;
  return DirectionConeOracle(reach, Eigen::Vector3d(0.3, -0.2, 1.0),
                             60.0 * 3.14159265358979 / 180.0);
}

}  // namespace graspmap::test
