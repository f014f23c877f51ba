#pragma once

#include <vector>

#include "graspmap/hand/hand_model.hpp"
#include "graspmap/kinematics/kinematic_model.hpp"

namespace graspmap::hand_detail {

/// The shapes of a link the hand's geometry source selects (URDF collision or visual).
inline const std::vector<LinkShape>& link_shapes(const HandModel& hand, std::size_t link) {
  const Link& l = hand.model().links()[link];
  return hand.geometry_source() == HandGeometrySource::Visual ? l.visual : l.collision;
}

}  // namespace graspmap::hand_detail
