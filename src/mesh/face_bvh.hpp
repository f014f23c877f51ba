#pragma once

// Internal to the mesh module: a bounding-volume hierarchy over a mesh's faces for distance
// queries bounded by a radius (the distance field's nodes), for the faces near a box (the
// hand-object collision's candidates, through SurfaceLocator::faces_overlapping) and for the
// pairs of faces of two meshes near each other (a hand link's mesh against the object, through
// SurfaceLocator::find_face_pair).

#include <cstdint>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "graspmap/mesh/triangle_mesh.hpp"

namespace graspmap {
struct OrientedBox;
struct Ball;
}  // namespace graspmap

namespace graspmap::detail {

/// Axis-aligned boxes over the faces, split at the median centroid along the longest axis down to
/// leaves of a few faces. Built in O(n log n); 2 x faces / leaf_faces nodes of 56 bytes.
/// Immutable; the mesh must outlive it.
class FaceBvh {
 public:
  static constexpr std::uint32_t kLeafFaces = 8;
  explicit FaceBvh(const TriangleMesh& mesh, std::uint32_t leaf_faces = kLeafFaces);

  /// The smallest distance from p to a face, if below `radius`; else `radius`. Exactly the
  /// minimum of closest_point_on_triangle distances (branch and bound prunes only boxes at or
  /// beyond the best distance found), so it equals a scan of every face.
  double distance_below(const Eigen::Vector3d& p, double radius) const;
  /// Improves `best` to the nearest face point to p: a face replaces it when nearer, or as near
  /// with a lower index (the SurfaceLocator's tie rule). `best.distance` is the search's bound
  /// (infinity for none; a face at exactly the bound is taken when its index is lower than
  /// `best.face`).
  void nearest(const Eigen::Vector3d& p, SurfacePoint& best) const;
  /// Whether some face is nearer to p than `radius` (closest_point_on_triangle's distance,
  /// strictly below): the same as distance_below(p, radius) < radius, but the search stops at
  /// the first such face, and prunes every box beyond `radius` (not only beyond the best face).
  bool any_below(const Eigen::Vector3d& p, double radius) const;
  /// Calls visit(context, f) for every face f whose bounding box (of its three corners) meets
  /// the closed box [low, high] and, if `oriented` is given, whose corners are not all beyond
  /// one face of that box (tested along its axes; nodes likewise by their boxes' projections),
  /// each once, in the hierarchy's order, until a call returns true; returns whether one did.
  /// Exact for [low, high]; `oriented` adds tests along three more axes, within rounding (the
  /// caller's box should carry a margin). With `near` (`near_count` balls), faces whose boxes
  /// are further than every ball's radius from its centre are left out too, and nodes whose
  /// boxes are are not descended (the exact distance from a centre to a box, not a box around
  /// the ball). With `skip`, faces
  /// with every corner inside that ball are left out, and nodes whose boxes lie inside it are
  /// not descended.
  bool visit_overlapping(const Eigen::Vector3d& low, const Eigen::Vector3d& high,
                         const OrientedBox* oriented, const Ball* near, std::size_t near_count,
                         const Ball* skip, bool (*visit)(void* context, std::uint32_t face),
                         void* context) const;
  /// Calls visit(context, f, g) for pairs of a face f of this mesh and a face g of `other`'s, a
  /// point x of this mesh's frame being R x + T in other's, until a call returns true; returns
  /// whether one did. Both hierarchies are descended at once (the larger node of a pair split
  /// first), a pair of nodes dropped when one of the six axes of their two boxes separates them
  /// by more than `margin`, and a pair of faces when their boxes in other's frame are further
  /// apart than `margin` along one of its axes: every pair of faces within `margin` of each
  /// other (within rounding) is visited, once. With `skip` (in this mesh's frame), pairs whose
  /// two faces have every corner inside that ball are left out, and pairs of nodes whose boxes
  /// both lie inside it are not descended.
  bool visit_pairs(const FaceBvh& other, const Eigen::Matrix3d& R, const Eigen::Vector3d& T,
                   double margin, const Ball* skip,
                   bool (*visit)(void* context, std::uint32_t face, std::uint32_t other_face),
                   void* context) const;

 private:
  struct Node {
    Eigen::Vector3d low, high;
    std::uint32_t first = 0;  ///< leaf: first face in order_; inner: the right child (left = +1)
    std::uint32_t count = 0;  ///< faces of a leaf; 0 for an inner node
  };
  /// visit_depth_first's leaf test and second child (an inner node's right child).
  static bool is_leaf(const Node& node) { return node.count > 0; }
  static std::uint32_t right_child(const Node& node) { return node.first; }
  std::uint32_t build(std::uint32_t first, std::uint32_t last,
                      const std::vector<Eigen::Vector3d>& centroids);

  const TriangleMesh* mesh_;
  std::uint32_t leaf_faces_ = kLeafFaces;
  std::vector<std::uint32_t> order_;
  std::vector<Node> nodes_;
};

}  // namespace graspmap::detail
