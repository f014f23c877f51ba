#pragma once

#include <span>
#include <vector>

#include <Eigen/Core>

#include "graspmap/mesh/triangle_mesh.hpp"
#include "graspmap/wrench/contact.hpp"

namespace graspmap {

using Wrench = Eigen::Matrix<double, 6, 1>;

/// Where torques are taken and how they are scaled: w = [f ; (p - c) x f / rho].
struct TorqueReference {
  Eigen::Vector3d center = Eigen::Vector3d::Zero();  ///< c, the object's volume centroid
  double rho =
      1.0;  ///< largest distance from c to a vertex; makes torques commensurate with forces

  static TorqueReference of(const TriangleMesh& mesh) { return {mesh.center(), mesh.rho()}; }
};

/// Appends the m primitive wrenches of every contact (contact-major: contact i, edge j at index
/// i*m + j) to `out` after clearing it. The vector keeps its capacity, so a caller that reuses it
/// allocates only while it grows.
void primitive_wrenches(std::span<const Contact> contacts, const FrictionModel& friction,
                        const TorqueReference& reference, std::vector<Wrench>& out);

}  // namespace graspmap
