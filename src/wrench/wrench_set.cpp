#include "graspmap/wrench/wrench_set.hpp"

#include <array>
#include <cmath>
#include <numbers>

#include "graspmap/core/error.hpp"

namespace graspmap {

namespace {

Wrench contact_wrench(const Eigen::Vector3d& arm, const Eigen::Vector3d& force, double inv_rho) {
  Wrench w;
  w.head<3>() = force;
  w.tail<3>() = arm.cross(force) * inv_rho;
  return w;
}

}  // namespace

GwsNorm parse_gws(std::string_view name) {
  if (name == "l1") return GwsNorm::L1;
  if (name == "linf") return GwsNorm::Linf;
  throw InputError("unknown grasp wrench space '" + std::string(name) + "' (choose l1 or linf)");
}

std::string to_string(GwsNorm gws) {
  return gws == GwsNorm::L1 ? "l1" : "linf";
}

void primitive_wrenches(std::span<const Contact> contacts, const FrictionModel& friction,
                        const TorqueReference& reference, std::vector<Wrench>& out) {
  out.clear();
  const int m = friction.edges;
  const double inv_rho = 1.0 / reference.rho;
  // The pyramid's angles are the same for every contact: compute cos/sin once per call.
  constexpr int kStackEdges = 64;
  std::array<double, kStackEdges> cosines{}, sines{};
  const bool on_stack = m <= kStackEdges;
  for (int j = 0; on_stack && j < m; ++j) {
    const double angle = 2.0 * std::numbers::pi * j / m;
    cosines[j] = std::cos(angle);
    sines[j] = std::sin(angle);
  }
  for (const Contact& contact : contacts) {
    const Eigen::Vector3d n = -contact.normal;
    Eigen::Vector3d t1, t2;
    tangent_basis(n, t1, t2);
    const Eigen::Vector3d arm = contact.point - reference.center;
    for (int j = 0; j < m; ++j) {
      const double angle = 2.0 * std::numbers::pi * j / m;
      const double c = on_stack ? cosines[j] : std::cos(angle);
      const double s = on_stack ? sines[j] : std::sin(angle);
      out.push_back(contact_wrench(arm, n + friction.mu * (c * t1 + s * t2), inv_rho));
    }
  }
}

void normal_wrenches(std::span<const Contact> contacts, const TorqueReference& reference,
                     std::vector<Wrench>& out) {
  out.clear();
  const double inv_rho = 1.0 / reference.rho;
  for (const Contact& contact : contacts)
    out.push_back(contact_wrench(contact.point - reference.center, -contact.normal, inv_rho));
}

}  // namespace graspmap
