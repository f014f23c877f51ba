#pragma once

// Internal to the hand module: the hand links' geometry as FCL shapes, shared by the hand-object
// and the finger-finger collision checks (and by the hand tests' FCL reference).

#include <array>
#include <memory>
#include <vector>

#include <fcl/geometry/bvh/BVH_model.h>
#include <Eigen/Geometry>

#include "graspmap/hand/hand_model.hpp"
#include "graspmap/mesh/surface_locator.hpp"
#include "graspmap/mesh/triangle_mesh.hpp"

namespace graspmap::hand_detail {

using Bvh = fcl::BVHModel<fcl::OBBRSSd>;

/// FCL's OBBRSS hierarchy of `mesh`, its vertices scaled by `scale`.
std::shared_ptr<Bvh> make_bvh(const TriangleMesh& mesh, const Eigen::Vector3d& scale);

/// One FCL shape of a hand link.
struct CollisionShape {
  std::size_t link = 0;
  LinkShape::Kind kind = LinkShape::Kind::Box;
  Eigen::Isometry3d origin = Eigen::Isometry3d::Identity();  ///< shape in link frame
  std::shared_ptr<fcl::CollisionGeometryd> geometry;
  /// A mesh shape's triangles (scaled, in the shape's frame, FCL's vertices and triangles in
  /// FCL's order) in a face hierarchy, for the descent of both hierarchies at once against the
  /// object's (HandObjectCollision); null for primitives.
  std::shared_ptr<const FaceHierarchy> faces;
  double bounding_radius = 0.0;
  /// A box in the shape's frame holding the whole shape (centre and half extents).
  Eigen::Vector3d local_center = Eigen::Vector3d::Zero();
  Eigen::Vector3d local_half = Eigen::Vector3d::Zero();
  int finger = -1;  ///< the finger whose tip link carries this shape, or -1
};

/// Balls along a cylinder's axis that together hold it (FCL's cylinder: axis z, centred on
/// the origin; `pose` takes it into the world), each grown by `margin`: at most 16, spaced at
/// most half the radius apart where 16 allow it, each of radius hypot(radius, spacing / 2), so
/// every point of the cylinder lies in the ball of the axis section it projects into. Returns
/// how many of `balls` it filled. The hand-object check's bound for a cylinder's faces.
std::size_t cylinder_balls(const Eigen::Isometry3d& pose, double radius, double length,
                           double margin, std::array<Ball, 16>& balls);

/// Every link's geometry (the descriptor's source) as FCL shapes, meshes loaded once; with
/// `face_hierarchies`, each mesh shape's `faces` too (only the hand-object check descends them).
std::vector<CollisionShape> collision_shapes(const HandModel& hand, bool face_hierarchies = false);

}  // namespace graspmap::hand_detail
