#pragma once

#include <span>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "graspmap/mesh/triangle_mesh.hpp"
#include "graspmap/wrench/contact.hpp"

namespace graspmap {

using Wrench = Eigen::Matrix<double, 6, 1>;

/// Which grasp wrench space the measures are taken on (Ferrari and Canny's two norms). With W_i the
/// wrenches of contact i's pyramid edges (unit normal force each):
enum class GwsNorm {
  L1,    ///< conv(W_1 u ... u W_k): the contacts' normal forces sum to at most 1
  Linf,  ///< conv({0} u W_1) + ... + conv({0} u W_k) (Minkowski sum): each at most 1
};
/// "l1" or "linf" (InputError otherwise).
GwsNorm parse_gws(std::string_view name);
std::string to_string(GwsNorm gws);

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

/// The wrench of a unit inward normal force at every contact, [-n ; (p - c) x (-n) / rho], one
/// per contact, into `out` after clearing it (the normal-force object wrench space).
void normal_wrenches(std::span<const Contact> contacts, const TorqueReference& reference,
                     std::vector<Wrench>& out);

}  // namespace graspmap
