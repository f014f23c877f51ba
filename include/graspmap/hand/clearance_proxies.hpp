#pragma once

#include <cstddef>
#include <vector>

#include <Eigen/Core>

#include "graspmap/hand/hand_model.hpp"

namespace graspmap {

/// A sphere that stands in for part of a hand link when the configurator keeps the hand off the
/// object: a cheap, slightly generous cover of the link's collision geometry.
struct ClearanceProxy {
  int finger = -1;            ///< the finger whose chain carries the link; -1 = rigid with the palm
  std::size_t path_link = 0;  ///< index into that finger chain's path links (unused for the palm)
  Eigen::Vector3d center = Eigen::Vector3d::Zero();  ///< in the link frame (palm frame if -1)
  double radius = 0.0;
};

/// Spheres covering every link shape of the hand's collision geometry (cylinders by spheres
/// along the axis at most one radius apart, boxes and meshes by a grid of spheres of half the
/// smallest extent, spheres by themselves), except on each fingertip link the spheres that reach
/// into the fingertip's contact patch (within the fingertip radius plus their own of the
/// fingertip sphere's centre): the fingertip is meant to touch there.
std::vector<ClearanceProxy> clearance_proxies(const HandModel& hand);

}  // namespace graspmap
