#include "graspmap/wrench/prefilter.hpp"

#include <cmath>

namespace graspmap {

bool passes_cone_angle_test(std::span<const Contact> contacts, double mu) {
  if (contacts.empty()) return false;
  // Inward normals are -normal, so d = -mean(inward) = mean(outward normal).
  Eigen::Vector3d d = Eigen::Vector3d::Zero();
  for (const Contact& c : contacts) d += c.normal;
  const double length = d.norm();
  if (length < 1e-12 * static_cast<double>(contacts.size())) return true;
  d /= length;
  // angle(n, d) < pi/2 + atan(mu)  <=>  n . d > cos(pi/2 + atan(mu)) = -mu / sqrt(1 + mu^2).
  // The small slack keeps the test conservative under rounding.
  const double threshold = -mu / std::sqrt(1.0 + mu * mu) - 1e-12;
  for (const Contact& c : contacts)
    if (-c.normal.dot(d) > threshold) return true;
  return false;
}

}  // namespace graspmap
