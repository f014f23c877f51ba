#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <type_traits>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "graspmap/mesh/triangle_mesh.hpp"

namespace graspmap {

namespace detail {
class FaceBvh;
}

/// A box at any orientation: its centre, its axes (the columns of an orthonormal matrix) and its
/// half extents along them.
struct OrientedBox {
  Eigen::Vector3d center = Eigen::Vector3d::Zero();
  Eigen::Matrix3d axes = Eigen::Matrix3d::Identity();
  Eigen::Vector3d half = Eigen::Vector3d::Zero();
};

/// A ball: its centre and radius.
struct Ball {
  Eigen::Vector3d center = Eigen::Vector3d::Zero();
  double radius = 0.0;
};

/// A mesh's face hierarchy on its own (the kind SurfaceLocator builds, without its grid): the
/// second mesh of SurfaceLocator::find_face_pair, such as a hand link's mesh in the link's frame.
/// Keeps its mesh; immutable and thread-safe.
class FaceHierarchy {
 public:
  /// `leaf_faces`: faces per leaf of the hierarchy (fewer for a small mesh met by many pairs).
  explicit FaceHierarchy(std::shared_ptr<const TriangleMesh> mesh, std::uint32_t leaf_faces = 8);
  ~FaceHierarchy();

  const TriangleMesh& mesh() const { return *mesh_; }

 private:
  friend class SurfaceLocator;
  std::shared_ptr<const TriangleMesh> mesh_;
  std::shared_ptr<const detail::FaceBvh> hierarchy_;
};

/// The point of triangle (a, b, c) nearest to p (exact; Ericson, Real-Time Collision
/// Detection 5.1.5).
Eigen::Vector3d closest_point_on_triangle(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                                          const Eigen::Vector3d& b, const Eigen::Vector3d& c);

/// Exact nearest-point queries on a mesh's surface, accelerated by a uniform grid of faces built
/// once, and a bounding-volume hierarchy of the faces for the queries the grid would answer
/// slowly: points further than a few cells from the surface (on a fine mesh the cells are a
/// fraction of a millimetre, and the shells of cells to search grew with the cube of the
/// distance in cells) and points far outside the grid. Immutable and thread-safe; the mesh must
/// outlive it.
class SurfaceLocator {
 public:
  explicit SurfaceLocator(const TriangleMesh& mesh);

  /// The nearest surface point to p (ties broken by the lower face index).
  SurfacePoint closest(const Eigen::Vector3d& p) const;
  /// The nearest surface point if it is within `radius` of p, else nothing (cheaper).
  std::optional<SurfacePoint> closest_within(const Eigen::Vector3d& p, double radius) const;
  /// Whether some face is nearer to p than `radius`: exactly `closest(p).distance < radius`
  /// (the same point-triangle distances), answered in the face hierarchy, which prunes every
  /// node beyond `radius` and stops at the first face below it. For a point well off the
  /// surface, such as a fingertip sphere's centre, far cheaper than finding the nearest face,
  /// which must look at every node nearer than it (on a fine mesh a growing number).
  bool any_face_within(const Eigen::Vector3d& p, double radius) const;
  /// Appends to `faces` the index of every face whose bounding box meets `box` (closed), each
  /// once, from the locator's face hierarchy: the faces a shape inside `box` can touch.
  void faces_overlapping(const Eigen::AlignedBox3d& box, std::vector<std::uint32_t>& faces) const;
  /// Calls visit(face) for the same faces, in the same order, until it returns true; returns
  /// whether it did (a search that stops at the first face meeting a test).
  template <typename Visit>
  bool find_face_overlapping(const Eigen::AlignedBox3d& box, Visit&& visit) const {
    return visit_overlapping(box, nullptr, {}, nullptr, thunk<Visit>, context_of(visit));
  }
  /// The same for an oriented box: the faces whose bounding boxes meet its world box and whose
  /// corners are not all beyond one of its faces (within rounding: give it a margin). The faces
  /// a shape inside `box` can touch, far fewer than its world box's for a slanted box.
  template <typename Visit>
  bool find_face_overlapping(const OrientedBox& box, Visit&& visit) const {
    const Eigen::Vector3d reach = box.axes.cwiseAbs() * box.half;
    return visit_overlapping(Eigen::AlignedBox3d(box.center - reach, box.center + reach), &box, {},
                             nullptr, thunk<Visit>, context_of(visit));
  }
  /// The same, leaving out the faces that lie wholly inside `skip` (every corner within its
  /// radius; whole nodes of such faces are not descended): a fingertip's contact patch, where no
  /// face can give an intersection point outside the patch.
  template <typename Visit>
  bool find_face_overlapping(const OrientedBox& box, const Ball& skip, Visit&& visit) const {
    const Eigen::Vector3d reach = box.axes.cwiseAbs() * box.half;
    return visit_overlapping(Eigen::AlignedBox3d(box.center - reach, box.center + reach), &box, {},
                             &skip, thunk<Visit>, context_of(visit));
  }
  /// The same for a shape held by `box` and by the union of the balls `near` (a sphere: one
  /// ball; a cylinder: balls along its axis): of those faces, the ones whose bounding boxes come
  /// within a ball's radius of its centre (the exact distance to each box; hierarchy nodes
  /// further from every ball are not descended), less those wholly inside `skip` if given. A
  /// fingertip pressed onto a fine mesh has thousands of faces in its box but few near the
  /// shape itself: the search then follows the faces it can touch, not its box.
  template <typename Visit>
  bool find_face_overlapping(const OrientedBox& box, std::span<const Ball> near, const Ball* skip,
                             Visit&& visit) const {
    const Eigen::Vector3d reach = box.axes.cwiseAbs() * box.half;
    if (near.empty()) {
      return visit_overlapping(Eigen::AlignedBox3d(box.center - reach, box.center + reach), &box,
                               {}, skip, thunk<Visit>, context_of(visit));
    }
    Eigen::AlignedBox3d around;
    for (const Ball& ball : near) {
      const Eigen::Vector3d radius = Eigen::Vector3d::Constant(ball.radius);
      around.extend(Eigen::AlignedBox3d(ball.center - radius, ball.center + radius));
    }
    const Eigen::AlignedBox3d world =
        Eigen::AlignedBox3d(box.center - reach, box.center + reach).intersection(around);
    if (world.isEmpty()) return false;
    return visit_overlapping(world, &box, near, skip, thunk<Visit>, context_of(visit));
  }
  /// Calls visit(face, other_face) for pairs of a face of this mesh and a face of `other`'s, a
  /// point x of this mesh's frame being R x + T in other's, until it returns true; returns
  /// whether it did. Every pair of faces that come within `margin` of each other (within
  /// rounding: give it one) is visited, each once; pairs further apart may be too, but not those
  /// whose boxes in other's frame are further apart than `margin`. Both hierarchies are descended
  /// at once, so the cost follows the pairs near each other, not the faces near the other mesh.
  /// With `skip` (in this mesh's frame), the pairs whose two faces both lie wholly inside that
  /// ball (every corner within its radius) are left out: a fingertip's patch, where a pair whose
  /// intersection points are corners of its faces can give none outside.
  template <typename Visit>
  bool find_face_pair(const FaceHierarchy& other, const Eigen::Matrix3d& R,
                      const Eigen::Vector3d& T, double margin, const Ball* skip,
                      Visit&& visit) const {
    return visit_pairs(other, R, T, margin, skip, pair_thunk<Visit>, context_of(visit));
  }

  const TriangleMesh& mesh() const { return *mesh_; }

 private:
  friend class SignedDistanceField;  // builds its nodes' distances in hierarchy_
  std::optional<SurfacePoint> search(const Eigen::Vector3d& p, double radius) const;
  bool visit_overlapping(const Eigen::AlignedBox3d& box, const OrientedBox* oriented,
                         std::span<const Ball> near, const Ball* skip,
                         bool (*visit)(void*, std::uint32_t), void* context) const;
  /// The callable as the type-erased context (a const one too: thunk restores its type).
  template <typename Visit>
  static void* context_of(Visit& visit) {
    return const_cast<void*>(static_cast<const void*>(std::addressof(visit)));
  }
  template <typename Visit>
  static bool thunk(void* context, std::uint32_t face) {
    return static_cast<bool>((*static_cast<std::remove_reference_t<Visit>*>(context))(face));
  }
  bool visit_pairs(const FaceHierarchy& other, const Eigen::Matrix3d& R, const Eigen::Vector3d& T,
                   double margin, const Ball* skip,
                   bool (*visit)(void*, std::uint32_t, std::uint32_t), void* context) const;
  template <typename Visit>
  static bool pair_thunk(void* context, std::uint32_t face, std::uint32_t other_face) {
    return static_cast<bool>(
        (*static_cast<std::remove_reference_t<Visit>*>(context))(face, other_face));
  }
  std::int64_t cell_index(std::int64_t x, std::int64_t y, std::int64_t z) const {
    return (z * dims_[1] + y) * dims_[0] + x;
  }

  const TriangleMesh* mesh_;
  Eigen::Vector3d origin_;
  double cell_ = 1.0;
  std::int64_t dims_[3] = {1, 1, 1};
  std::vector<std::uint32_t>
      cell_start_;  ///< CSR layout: faces of cell i at [start[i], start[i+1])
  std::vector<std::uint32_t> cell_faces_;
  std::shared_ptr<const detail::FaceBvh> hierarchy_;
};

}  // namespace graspmap
