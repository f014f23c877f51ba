#pragma once

#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>

#include <Eigen/Core>

namespace graspmap {

/// A regular grid of cubic voxels: voxel (i, j, k) spans origin + [i, i+1) x [j, j+1) x [k, k+1)
/// times the edge length; its linear index is (i * ny + j) * nz + k.
class VoxelGrid {
 public:
  VoxelGrid() = default;
  /// InputError for a non-positive edge or empty dimensions.
  VoxelGrid(const Eigen::Vector3d& origin, double edge, const std::array<int, 3>& dims);

  /// The smallest grid of voxels of `edge` centred on `center` that covers the cube of half-width
  /// `half_width` around it.
  static VoxelGrid enclosing_cube(const Eigen::Vector3d& center, double half_width, double edge);

  const Eigen::Vector3d& origin() const { return origin_; }
  double edge() const { return edge_; }
  const std::array<int, 3>& dims() const { return dims_; }
  std::size_t size() const {
    return static_cast<std::size_t>(dims_[0]) * static_cast<std::size_t>(dims_[1]) *
           static_cast<std::size_t>(dims_[2]);
  }

  Eigen::Vector3d center(std::size_t index) const;
  std::array<int, 3> cell(std::size_t index) const;
  std::size_t index(const std::array<int, 3>& cell) const {
    return (static_cast<std::size_t>(cell[0]) * static_cast<std::size_t>(dims_[1]) +
            static_cast<std::size_t>(cell[1])) *
               static_cast<std::size_t>(dims_[2]) +
           static_cast<std::size_t>(cell[2]);
  }

  /// The voxel containing `point`, or -1 outside the grid (and for NaN).
  std::int64_t locate(const Eigen::Vector3d& point) const {
    const double fx = (point.x() - origin_.x()) * inverse_edge_;
    const double fy = (point.y() - origin_.y()) * inverse_edge_;
    const double fz = (point.z() - origin_.z()) * inverse_edge_;
    // The negated comparisons also reject NaN.
    if (!(fx >= 0.0 && fy >= 0.0 && fz >= 0.0 && fx < dims_[0] && fy < dims_[1] && fz < dims_[2]))
      return -1;
    return static_cast<std::int64_t>(
        index({static_cast<int>(fx), static_cast<int>(fy), static_cast<int>(fz)}));
  }

  bool operator==(const VoxelGrid& other) const {
    return origin_ == other.origin_ && edge_ == other.edge_ && dims_ == other.dims_;
  }

 private:
  Eigen::Vector3d origin_ = Eigen::Vector3d::Zero();
  double edge_ = 1.0;
  double inverse_edge_ = 1.0;
  std::array<int, 3> dims_{0, 0, 0};
};

}  // namespace graspmap
