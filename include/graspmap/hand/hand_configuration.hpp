#pragma once

#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "graspmap/hand/hand_model.hpp"
#include "graspmap/kinematics/kinematic_chain.hpp"

namespace graspmap {

/// A hand pose and finger joint angles that put every fingertip on its contact.
struct HandConfiguration {
  Eigen::Isometry3d palm_in_object = Eigen::Isometry3d::Identity();
  std::vector<JointVector> finger_joints;  ///< one per finger, chain order
  std::vector<Eigen::Vector3d>
      fingertip_points;              ///< contact points of the fingertip spheres, object frame
  double max_position_error = 0.0;   ///< m, worst fingertip-to-contact distance
  double max_direction_error = 0.0;  ///< rad beyond the friction cone (0 if inside)
  /// Joint values by joint name (all movable joints incl. mimic), for output, in URDF joint order.
  std::vector<std::pair<std::string, double>> named_joints(const HandModel& hand) const;
  /// Joint positions indexed like hand.model().joints() (mimic joints filled in, fixed ones 0),
  /// the input KinematicModel::link_frames takes.
  void model_positions(const HandModel& hand, Eigen::VectorXd& positions) const;
};

/// A configuration of the hand alone, palm at the origin: "zero" (every joint at 0, clamped to
/// its limits), "middle" (mid-range; 0 for continuous joints), "lower" or "upper" (the limits;
/// continuous joints at -pi / pi). InputError for another name.
HandConfiguration named_posture(const HandModel& hand, const std::string& name);

/// Where fingertip sphere `finger` touches when its centre is at `center` and the contact's
/// outward normal is `normal`: centre - radius * normal.
Eigen::Vector3d fingertip_contact_point(const FingertipGeometry& tip, const Eigen::Vector3d& center,
                                        const Eigen::Vector3d& normal);

}  // namespace graspmap
