#pragma once

#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace graspmap {

/// `n` unit vectors spread evenly over the sphere by the golden-angle spiral:
/// z_i = 1 - dz/2 - i dz with dz = 2/n, radius sqrt(1 - z_i^2), longitude i * pi * (3 - sqrt 5).
/// InputError when n < 1.
std::vector<Eigen::Vector3d> golden_spiral_directions(int n);

/// The TCP orientations sampled for one sphere point: `rolls` rotations whose z-axis is
/// `approach` (unit) and whose x-axis turns about it in steps of 2 pi / rolls.
///
/// Convention (recorded in map files as the "tcp_convention" attribute): helper a = (1,0,0) if
/// |approach.x| < 0.9 else (0,1,0); x0 = normalize(a x z), y0 = z x x0; roll k rotates (x0, y0)
/// about z by 2 pi k / rolls.
std::vector<Eigen::Matrix3d> tcp_rotations(const Eigen::Vector3d& approach, int rolls);

/// One-line statement of the convention above, stored with every map.
const char* tcp_convention_text();

}  // namespace graspmap
