#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "graspmap/core/random.hpp"

namespace graspmap {

using Face = std::array<std::uint32_t, 3>;

/// A point on a mesh's surface and the face it lies on: what the surface sampler draws
/// (sample_surface) and the surface locator finds (SurfaceLocator::closest). A Contact
/// (wrench/contact.hpp) is not one of these: it is the grasp analysis's input, a point with the
/// outward normal the finger pushes against, and may come from a grasp file rather than a mesh.
struct SurfacePoint {
  Eigen::Vector3d point;
  std::size_t face = 0;
  double distance = 0.0;  ///< from the query point, for the locator's answers (0 when sampled)
};

/// An immutable triangle mesh in metres with the per-face and global properties the planner needs.
///
/// Faces are oriented counter-clockwise seen from outside, so normals point outward. Every derived
/// quantity (normals, areas, centre, rho, topology) is computed once in the constructor; a mesh is
/// safe to share read-only between threads. Faces may carry a part label (the built-in objects name
/// their parts, e.g. the mug's "handle"), used by tests and by grasp-map analysis.
class TriangleMesh {
 public:
  TriangleMesh() = default;
  /// Throws InputError on an empty mesh, a face index out of range or a non-finite coordinate.
  /// `face_parts`, when given, has one entry per face indexing into `part_names`.
  TriangleMesh(std::vector<Eigen::Vector3d> vertices, std::vector<Face> faces,
               std::vector<std::uint16_t> face_parts = {},
               std::vector<std::string> part_names = {});

  std::size_t num_vertices() const { return vertices_.size(); }
  std::size_t num_faces() const { return faces_.size(); }
  const std::vector<Eigen::Vector3d>& vertices() const { return vertices_; }
  const std::vector<Face>& faces() const { return faces_; }
  const Face& face(std::size_t f) const { return faces_[f]; }
  const Eigen::Vector3d& corner(std::size_t f, int k) const { return vertices_[faces_[f][k]]; }

  /// Outward unit normal (zero for a degenerate face, which cleaned meshes do not have).
  const Eigen::Vector3d& normal(std::size_t f) const { return normals_[f]; }
  double area(std::size_t f) const { return areas_[f]; }
  const std::vector<double>& areas() const { return areas_; }
  Eigen::Vector3d face_centroid(std::size_t f) const;

  double total_area() const { return total_area_; }
  /// Enclosed volume by the divergence theorem; meaningful for closed meshes.
  double volume() const { return volume_; }
  /// Volume centroid for a closed mesh with positive volume, else the area centroid.
  const Eigen::Vector3d& center() const { return center_; }
  bool center_is_volume_centroid() const { return center_is_volume_centroid_; }
  /// Largest distance from center() to a vertex: the torque scale of wrenches.
  double rho() const { return rho_; }
  const Eigen::AlignedBox3d& bounds() const { return bounds_; }

  /// Every edge is shared by exactly two faces.
  bool closed() const { return closed_; }
  /// Every shared edge is traversed in opposite directions by its two faces.
  bool consistently_oriented() const { return consistently_oriented_; }

  /// Part label of a face (0 when the mesh has no labels) and the label names.
  std::uint16_t face_part(std::size_t f) const { return face_parts_.empty() ? 0 : face_parts_[f]; }
  const std::vector<std::uint16_t>& face_parts() const { return face_parts_; }
  const std::vector<std::string>& part_names() const { return part_names_; }
  /// Index of a part name, or -1.
  int part_index(const std::string& name) const;

  /// Uniform point on face f from two uniforms u, v in [0, 1).
  Eigen::Vector3d point_on_face(std::size_t f, double u, double v) const;
  Eigen::Vector3d sample_point(std::size_t f, Rng& rng) const {
    const double u = rng.uniform();
    return point_on_face(f, u, rng.uniform());
  }

  /// 64-bit FNV-1a hash of the vertex coordinates and face indices: identifies a mesh's content
  /// (used to tie grasp maps to their mesh).
  std::uint64_t content_hash() const;

  /// A copy with every vertex mapped by `transform` (normals follow; a reflection is refused).
  TriangleMesh transformed(const Eigen::Isometry3d& transform) const;

 private:
  void compute_properties();

  std::vector<Eigen::Vector3d> vertices_;
  std::vector<Face> faces_;
  std::vector<std::uint16_t> face_parts_;
  std::vector<std::string> part_names_;

  std::vector<Eigen::Vector3d> normals_;
  std::vector<double> areas_;
  double total_area_ = 0.0;
  double volume_ = 0.0;
  Eigen::Vector3d center_ = Eigen::Vector3d::Zero();
  bool center_is_volume_centroid_ = false;
  double rho_ = 0.0;
  Eigen::AlignedBox3d bounds_;
  bool closed_ = false;
  bool consistently_oriented_ = false;
};

/// The mesh's principal axes: the eigenvectors of the area-weighted covariance of its face
/// centroids, as columns, longest first (Identity for a mesh without area).
Eigen::Matrix3d principal_axes(const TriangleMesh& mesh);
/// Extents of the mesh along its principal axes (the eigenvectors of the area-weighted covariance
/// of the surface), largest first: extents[0] is the object's length whatever its orientation.
Eigen::Vector3d principal_extents(const TriangleMesh& mesh);

}  // namespace graspmap
