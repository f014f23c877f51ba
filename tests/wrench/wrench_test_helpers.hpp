#pragma once

#include <cmath>
#include <vector>

#include <Eigen/Geometry>

#include "graspmap/wrench/quality.hpp"

namespace graspmap::test {

/// Contacts on a sphere of radius r about the origin at the given directions (outward normal =
/// direction), with the torque reference of that sphere (c = 0, rho = r).
inline std::vector<Contact> sphere_contacts(const std::vector<Eigen::Vector3d>& directions,
                                            double radius) {
  std::vector<Contact> contacts;
  for (const Eigen::Vector3d& d : directions) {
    const Eigen::Vector3d u = d.normalized();
    contacts.push_back({radius * u, u, 0});
  }
  return contacts;
}

inline QualityResult evaluate(const std::vector<Contact>& contacts,
                              const TorqueReference& reference, const FrictionModel& friction,
                              QualityBackend backend, Metrics metrics = {},
                              std::shared_ptr<const ObjectWrenchSpace> ows = nullptr) {
  const QualityEvaluator evaluator(
      reference, {.friction = friction, .backend = backend, .metrics = metrics}, std::move(ows));
  QualityWorkspace workspace;
  return evaluator.evaluate(contacts, workspace);
}

inline constexpr QualityBackend kBackends[] = {QualityBackend::Fast, QualityBackend::Qhull};

}  // namespace graspmap::test
