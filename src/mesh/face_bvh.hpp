#pragma once

// Internal to the mesh module: a bounding-volume hierarchy over a mesh's faces for distance
// queries bounded by a radius (the distance field's nodes) and for the faces near a box (the
// hand-object collision's candidates, through SurfaceLocator::faces_overlapping).

#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "graspmap/mesh/triangle_mesh.hpp"

namespace graspmap {
struct OrientedBox;
struct Ball;
}  // namespace graspmap

namespace graspmap::detail {

/// Axis-aligned boxes over the faces, split at the median centroid along the longest axis down to
/// leaves of a few faces. Built in O(n log n); 2 x faces / kLeafFaces nodes of 56 bytes.
/// Immutable; the mesh must outlive it.
class FaceBvh {
 public:
  explicit FaceBvh(const TriangleMesh& mesh);

  /// The smallest distance from p to a face, if below `radius`; else `radius`. Exactly the
  /// minimum of closest_point_on_triangle distances (branch and bound prunes only boxes at or
  /// beyond the best distance found), so it equals a scan of every face.
  double distance_below(const Eigen::Vector3d& p, double radius) const;
  /// Improves `best` to the nearest face point to p: a face replaces it when nearer, or as near
  /// with a lower index (the SurfaceLocator's tie rule). `best.distance` is the search's bound
  /// (infinity for none; a face at exactly the bound is taken when its index is lower than
  /// `best.face`).
  void nearest(const Eigen::Vector3d& p, SurfacePoint& best) const;
  /// Calls visit(context, f) for every face f whose bounding box (of its three corners) meets
  /// the closed box [low, high] and, if `oriented` is given, whose corners are not all beyond
  /// one face of that box (tested along its axes; nodes likewise by their boxes' projections),
  /// each once, in the hierarchy's order, until a call returns true; returns whether one did.
  /// Exact for [low, high]; `oriented` adds tests along three more axes, within rounding (the
  /// caller's box should carry a margin). With `skip`, faces with every corner inside that ball
  /// are left out, and nodes whose boxes lie inside it are not descended.
  bool visit_overlapping(const Eigen::Vector3d& low, const Eigen::Vector3d& high,
                         const OrientedBox* oriented, const Ball* skip,
                         bool (*visit)(void* context, std::uint32_t face), void* context) const;

 private:
  static constexpr std::uint32_t kLeafFaces = 8;
  struct Node {
    Eigen::Vector3d low, high;
    std::uint32_t first = 0;  ///< leaf: first face in order_; inner: the right child (left = +1)
    std::uint32_t count = 0;  ///< faces of a leaf; 0 for an inner node
  };
  std::uint32_t build(std::uint32_t first, std::uint32_t last,
                      const std::vector<Eigen::Vector3d>& centroids);

  const TriangleMesh* mesh_;
  std::vector<std::uint32_t> order_;
  std::vector<Node> nodes_;
};

}  // namespace graspmap::detail
