#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

#include <Eigen/Core>

#include "graspmap/mesh/triangle_mesh.hpp"

namespace graspmap {

namespace detail {
class FaceBvh;
}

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

  const TriangleMesh& mesh() const { return *mesh_; }

 private:
  friend class SignedDistanceField;  // builds its nodes' distances in hierarchy_
  std::optional<SurfacePoint> search(const Eigen::Vector3d& p, double radius) const;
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
