#pragma once

// Where to put an object in front of an arm: the centre of the reachable workspace and the way
// out to its border (Table 2 and the workspace sweep of the paper's section 3).

#include <Eigen/Geometry>

#include "graspmap/capability/capability_map.hpp"
#include "graspmap/mesh/triangle_mesh.hpp"

namespace graspmap {

/// A candidate object position and how reachable its surroundings are.
struct WorkspacePoint {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  /// Mean reachability index (0-100) of the voxels whose centres lie within the hand's reach of
  /// `position` (voxels outside the map count as 0).
  double mean_index = 0.0;
};

/// The mean reachability index around `position` (see WorkspacePoint::mean_index).
double mean_reachability(const CapabilityMap& map, const Eigen::Vector3d& position,
                         double hand_radius);

/// The centre of the reachable workspace for a hand of reach `hand_radius` (hand_reach()): the
/// voxel centre at or above `min_height` (objects stand above the arm's mounting plane) whose
/// surroundings, the ball the flange can be in while the hand touches an object there, have the
/// highest mean reachability index. A single voxel's index would reward one lucky voxel; the
/// ball average rewards the place from which most hand poses are reachable. Ties: lowest voxel.
/// InputError for an empty map or no voxel above min_height.
WorkspacePoint workspace_centre(const CapabilityMap& map, double hand_radius,
                                double min_height = 0.0);

/// The horizontal direction from the arm's reach centre (the shoulder) out through `centre`
/// (the base x-axis when the centre is straight above the shoulder).
Eigen::Vector3d outward_direction(const CapabilityMap& map, const Eigen::Vector3d& centre);

/// The border of the workspace seen from `centre`: walking outward (outward_direction) in steps
/// of a voxel edge, the farthest point whose mean index is still at least `fraction` of the
/// centre's, before it first drops below. Beyond it few grasps are reachable at all.
WorkspacePoint workspace_border(const CapabilityMap& map, const WorkspacePoint& centre,
                                double hand_radius, double fraction = 0.25);

/// The pose (object in the arm's base frame) that puts the mesh's centre at `position`, the mesh
/// rotated by `yaw` about the base's vertical z-axis (the object's own z stays vertical).
Eigen::Isometry3d object_pose_at(const TriangleMesh& mesh, const Eigen::Vector3d& position,
                                 double yaw = 0.0);

}  // namespace graspmap
