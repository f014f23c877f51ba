#include "graspmap/capability/voxel_grid.hpp"

#include <string>

#include "graspmap/core/error.hpp"

namespace graspmap {

VoxelGrid::VoxelGrid(const Eigen::Vector3d& origin, double edge, const std::array<int, 3>& dims)
    : origin_(origin), edge_(edge), inverse_edge_(1.0 / edge), dims_(dims) {
  if (!(edge > 0.0) || !std::isfinite(edge))
    throw InputError("voxel edge must be positive, got " + std::to_string(edge));
  if (!origin.allFinite()) throw InputError("voxel grid origin is not finite");
  for (int d : dims)
    if (d < 1 || d > 4096)
      throw InputError("voxel grid dimension out of range: " + std::to_string(d));
}

VoxelGrid VoxelGrid::enclosing_cube(const Eigen::Vector3d& center, double half_width, double edge) {
  if (!(edge > 0.0) || !std::isfinite(edge))
    throw InputError("voxel edge must be positive, got " + std::to_string(edge));
  if (!(half_width > 0.0) || !std::isfinite(half_width))
    throw InputError("workspace half-width must be positive");
  const double cells = std::ceil(2.0 * half_width / edge - 1e-9);
  if (cells > 4096)
    throw InputError("voxel edge too small for the workspace: over 4096 voxels per axis");
  const int n = static_cast<int>(cells);
  const Eigen::Vector3d origin = center - Eigen::Vector3d::Constant(0.5 * n * edge);
  return VoxelGrid(origin, edge, {n, n, n});
}

Eigen::Vector3d VoxelGrid::center(std::size_t index) const {
  const auto c = cell(index);
  return origin_ + edge_ * Eigen::Vector3d(c[0] + 0.5, c[1] + 0.5, c[2] + 0.5);
}

std::array<int, 3> VoxelGrid::cell(std::size_t index) const {
  const auto nz = static_cast<std::size_t>(dims_[2]);
  const auto ny = static_cast<std::size_t>(dims_[1]);
  return {static_cast<int>(index / (ny * nz)), static_cast<int>((index / nz) % ny),
          static_cast<int>(index % nz)};
}

}  // namespace graspmap
