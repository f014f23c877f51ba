#include "graspmap/capability/sphere_sampling.hpp"

#include <cmath>
#include <numbers>

#include "graspmap/core/error.hpp"

namespace graspmap {

std::vector<Eigen::Vector3d> golden_spiral_directions(int n) {
  if (n < 1)
    throw InputError("a reachability sphere needs at least 1 point, got " + std::to_string(n));
  const double dz = 2.0 / n;
  const double golden_angle = std::numbers::pi * (3.0 - std::sqrt(5.0));
  std::vector<Eigen::Vector3d> directions;
  directions.reserve(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    const double z = 1.0 - dz / 2.0 - i * dz;
    const double radius = std::sqrt(std::max(0.0, 1.0 - z * z));
    const double longitude = i * golden_angle;
    directions.emplace_back(radius * std::cos(longitude), radius * std::sin(longitude), z);
  }
  return directions;
}

std::vector<Eigen::Matrix3d> tcp_rotations(const Eigen::Vector3d& approach, int rolls) {
  if (rolls < 1)
    throw InputError("the roll about the TCP axis needs at least 1 step, got " +
                     std::to_string(rolls));
  const Eigen::Vector3d z = approach.normalized();
  const Eigen::Vector3d helper =
      std::abs(z.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
  const Eigen::Vector3d x0 = helper.cross(z).normalized();
  const Eigen::Vector3d y0 = z.cross(x0);
  std::vector<Eigen::Matrix3d> rotations;
  rotations.reserve(static_cast<std::size_t>(rolls));
  for (int k = 0; k < rolls; ++k) {
    const double roll = 2.0 * std::numbers::pi * k / rolls;
    Eigen::Matrix3d rotation;
    rotation.col(0) = std::cos(roll) * x0 + std::sin(roll) * y0;
    rotation.col(1) = -std::sin(roll) * x0 + std::cos(roll) * y0;
    rotation.col(2) = z;
    rotations.push_back(rotation);
  }
  return rotations;
}

const char* tcp_convention_text() {
  return "TCP at c - (s/2) z with z = sphere direction i (golden spiral, from the point to the "
         "voxel centre c); x0 = normalize(a x z), a = (1,0,0) if |z.x| < 0.9 else (0,1,0); "
         "y0 = z x x0; roll k turns (x0, y0) about z by 2 pi k / r; the frame is the arm's tip "
         "(flange) frame";
}

}  // namespace graspmap
