#include "graspmap/wrench/contact.hpp"

#include <cmath>
#include <numbers>
#include <string>

#include "graspmap/core/error.hpp"

namespace graspmap {

void FrictionModel::validate() const {
  if (!std::isfinite(mu) || mu < 0.0)
    throw InputError("friction coefficient mu must be a finite number >= 0, got " +
                     std::to_string(mu));
  if (edges < 3 || edges > 1024)
    throw InputError("a friction pyramid needs 3 to 1024 edges, got " + std::to_string(edges));
}

void tangent_basis(const Eigen::Vector3d& inward_normal, Eigen::Vector3d& t1, Eigen::Vector3d& t2) {
  const Eigen::Vector3d a =
      std::abs(inward_normal.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
  t1 = a.cross(inward_normal).normalized();
  t2 = inward_normal.cross(t1);
}

void friction_pyramid(const Eigen::Vector3d& inward_normal, const FrictionModel& friction,
                      std::span<Eigen::Vector3d> edges) {
  Eigen::Vector3d t1, t2;
  tangent_basis(inward_normal, t1, t2);
  const int m = friction.edges;
  for (int j = 0; j < m; ++j) {
    const double angle = 2.0 * std::numbers::pi * j / m;
    edges[j] = inward_normal + friction.mu * (std::cos(angle) * t1 + std::sin(angle) * t2);
  }
}

}  // namespace graspmap
