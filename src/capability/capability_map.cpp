#include "graspmap/capability/capability_map.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>

#include "graspmap/capability/sphere_map_builder.hpp"
#include "graspmap/core/error.hpp"
#include "graspmap/core/parallel_for.hpp"

namespace graspmap {

CapabilityMap CapabilityMap::fit(const ReachabilitySphereMap& spheres, int threads) {
  if (!spheres.complete())
    throw InputError("cannot fit shapes to an incomplete reachability sphere map");
  const std::size_t voxels = spheres.grid().size();
  std::vector<Shape> shapes(voxels);
  std::vector<float> index(voxels, 0.0f);
  std::vector<float> sfe(voxels, 0.0f);
  constexpr std::size_t kBatch = 64;
  parallel_for((voxels + kBatch - 1) / kBatch, resolve_thread_count(threads),
               [&](std::size_t batch, std::size_t) {
                 const std::size_t end = std::min(voxels, (batch + 1) * kBatch);
                 for (std::size_t v = batch * kBatch; v < end; ++v) {
                   if (spheres.status(v) != ReachabilitySphereMap::Status::sampled) continue;
                   const auto mask = spheres.reachable_mask(v);
                   const ShapeFit fitted = fit_shape(spheres.directions(), mask);
                   shapes[v] = fitted.shape;
                   sfe[v] = static_cast<float>(fitted.sfe);
                   index[v] = static_cast<float>(spheres.reachability_index(v));
                 }
               });
  return CapabilityMap(spheres.header(), std::move(shapes), std::move(index), std::move(sfe));
}

CapabilityMap::CapabilityMap(MapHeader header, std::vector<Shape> shapes, std::vector<float> index,
                             std::vector<float> sfe)
    : header_(std::move(header)),
      half_edge_(0.5 * header_.grid.edge()),
      inverse_edge_(1.0 / header_.grid.edge()),
      shapes_(std::move(shapes)),
      index_(std::move(index)),
      sfe_(std::move(sfe)) {
  const std::size_t voxels = header_.grid.size();
  if (shapes_.size() != voxels || index_.size() != voxels || sfe_.size() != voxels)
    throw InputError("capability map: per-voxel data does not match the voxel grid");
  for (std::size_t v = 0; v < voxels; ++v) {
    const Shape& shape = shapes_[v];
    if (static_cast<int>(shape.kind) > static_cast<int>(ShapeKind::band))
      throw InputError("capability map: unknown shape type " +
                       std::to_string(static_cast<int>(shape.kind)));
    // Empty voxels and spheres have no axis of their own but carry the default one (z, angle 0)
    // all the same: a NaN there reached `capmap query`'s output, exports and h5py readers.
    const bool valid_axis = shape.axis.allFinite() && std::abs(shape.axis.norm() - 1.0) <= 1e-6;
    const bool valid_angle = shape.angle >= 0.0 && shape.angle <= std::numbers::pi + 1e-9;
    if (!(valid_axis && valid_angle))
      throw InputError("capability map: voxel " + std::to_string(v) +
                       ": the shape axis is not a unit vector or its angle is out of range");
    if (!(index_[v] >= 0.0f && index_[v] <= 100.0f) || !(sfe_[v] >= 0.0f) ||
        !std::isfinite(sfe_[v]))
      throw InputError("capability map: voxel " + std::to_string(v) +
                       ": its reachability index or shape fit error is not a finite percentage");
  }
  build_cells();
}

void CapabilityMap::build_cells() {
  constexpr float kInfinity = std::numeric_limits<float>::infinity();
  cells_.resize(shapes_.size());
  for (std::size_t v = 0; v < shapes_.size(); ++v) {
    const Shape& shape = shapes_[v];
    QueryCell& cell = cells_[v];
    for (int c = 0; c < 3; ++c) cell.axis[c] = static_cast<float>(shape.axis[c]);
    cell.absolute = 0;
    cell.sin_angle = static_cast<float>(std::sin(shape.angle));
    cell.cos_angle = static_cast<float>(std::cos(shape.angle));
    cell.kind = static_cast<std::uint32_t>(shape.kind);
    cell.low = -kInfinity;
    cell.high = kInfinity;
    switch (shape.kind) {
      case ShapeKind::empty:
        cell.low = kInfinity;
        break;
      case ShapeKind::sphere:
        break;
      case ShapeKind::cone:
        cell.low = static_cast<float>(std::cos(shape.angle));
        break;
      case ShapeKind::cylinder:
        cell.absolute = 1;
        cell.low = static_cast<float>(std::cos(shape.angle));
        break;
      case ShapeKind::band:
        cell.absolute = 1;
        cell.high = static_cast<float>(std::sin(shape.angle));
        break;
    }
  }
}

double CapabilityMap::cell_margin(const QueryCell& cell, const Eigen::Vector3d& z) {
  // sin(clamp(a - phi, -M, M)) for the shape's angle a and z's angle phi from the shape's border
  // reference (cone: from the axis, cylinder: from the nearer end of it, band: from the equator),
  // without acos: sin(a - phi) = sin a cos phi - cos a sin phi, and |a - phi| > pi / 2 exactly
  // when cos(a - phi) = cos a cos phi + sin a sin phi < 0 (then the clamp decides by the sign).
  const double sin_m = std::sin(kInterpolationMargin);
  const auto kind = static_cast<ShapeKind>(cell.kind);
  if (kind == ShapeKind::empty) return -sin_m;
  if (kind == ShapeKind::sphere) return sin_m;
  const double c =
      std::clamp(z.x() * cell.axis[0] + z.y() * cell.axis[1] + z.z() * cell.axis[2], -1.0, 1.0);
  const double s = std::sqrt(std::max(0.0, 1.0 - c * c));
  double cos_phi = c, sin_phi = s;
  if (kind == ShapeKind::cylinder) {
    cos_phi = std::abs(c);
  } else if (kind == ShapeKind::band) {
    cos_phi = s;
    sin_phi = std::abs(c);
  }
  const double sin_margin = cell.sin_angle * cos_phi - cell.cos_angle * sin_phi;
  const double cos_margin = cell.cos_angle * cos_phi + cell.sin_angle * sin_phi;
  if (cos_margin < 0.0) return sin_margin >= 0.0 || cos_phi < cell.cos_angle ? sin_m : -sin_m;
  return std::clamp(sin_margin, -sin_m, sin_m);
}

bool CapabilityMap::reachable(const Eigen::Isometry3d& tip_in_base) const {
  const Eigen::Vector3d z = tip_in_base.linear().col(2);
  const VoxelGrid& grid = header_.grid;
  // Position of q in voxel-centre coordinates: centre (i, j, k) at integer (i, j, k).
  const Eigen::Vector3d u =
      (tip_in_base.translation() + half_edge_ * z - grid.origin()) * inverse_edge_ -
      Eigen::Vector3d::Constant(0.5);
  const auto& dims = grid.dims();
  // Entirely outside the grid's centres (beyond one voxel, or NaN): nothing reachable.
  if (!(u.x() >= -1.0 && u.y() >= -1.0 && u.z() >= -1.0 && u.x() < dims[0] && u.y() < dims[1] &&
        u.z() < dims[2]))
    return false;
  const double fx = std::floor(u.x()), fy = std::floor(u.y()), fz = std::floor(u.z());
  const int bx = static_cast<int>(fx), by = static_cast<int>(fy), bz = static_cast<int>(fz);
  const double tx = u.x() - fx, ty = u.y() - fy, tz = u.z() - fz;
  const std::array<double, 2> wx{1.0 - tx, tx}, wy{1.0 - ty, ty}, wz{1.0 - tz, tz};
  const bool interior =
      bx >= 0 && by >= 0 && bz >= 0 && bx + 1 < dims[0] && by + 1 < dims[1] && bz + 1 < dims[2];
  const std::size_t sy = static_cast<std::size_t>(dims[2]);
  const std::size_t sx = static_cast<std::size_t>(dims[1]) * sy;
  std::array<const QueryCell*, 8> cells{};
  std::array<double, 8> weights{};
  int inside = 0, voting = 0;
  for (int n = 0; n < 8; ++n) {
    const int ix = n >> 2, iy = (n >> 1) & 1, iz = n & 1;
    const auto un = static_cast<std::size_t>(n);
    weights[un] = wx[static_cast<std::size_t>(ix)] * wy[static_cast<std::size_t>(iy)] *
                  wz[static_cast<std::size_t>(iz)];
    if (weights[un] <= 0.0) continue;
    const int cx = bx + ix, cy = by + iy, cz = bz + iz;
    if (interior ||
        (cx >= 0 && cy >= 0 && cz >= 0 && cx < dims[0] && cy < dims[1] && cz < dims[2])) {
      cells[un] = &cells_[static_cast<std::size_t>(cx) * sx + static_cast<std::size_t>(cy) * sy +
                          static_cast<std::size_t>(cz)];
      inside += cell_contains(*cells[un], z);
    }
    ++voting;
  }
  if (inside == 0) return false;
  if (inside == voting) return true;
  double blend = 0.0;
  for (std::size_t n = 0; n < 8; ++n) {
    if (weights[n] <= 0.0) continue;
    blend += weights[n] *
             (cells[n] != nullptr ? cell_margin(*cells[n], z) : -std::sin(kInterpolationMargin));
  }
  return blend >= 0.0;
}

CapabilityAnswer CapabilityMap::query(const Eigen::Isometry3d& tip_in_base) const {
  CapabilityAnswer answer;
  const Eigen::Vector3d z = tip_in_base.linear().col(2);
  answer.voxel = header_.grid.locate(tip_in_base.translation() + half_edge_ * z);
  if (answer.voxel < 0) return answer;
  const Shape& shape = shapes_[static_cast<std::size_t>(answer.voxel)];
  answer.shape = shape.kind;
  answer.cosine = z.dot(shape.axis);
  answer.reachable = reachable(tip_in_base);
  return answer;
}

double CapabilityMap::mean_sfe() const {
  double sum = 0.0;
  std::size_t count = 0;
  for (std::size_t v = 0; v < shapes_.size(); ++v) {
    if (shapes_[v].kind == ShapeKind::empty) continue;
    sum += sfe_[v];
    ++count;
  }
  return count == 0 ? 0.0 : sum / static_cast<double>(count);
}

std::size_t CapabilityMap::nonempty_voxels() const {
  std::size_t count = 0;
  for (const Shape& shape : shapes_) count += shape.kind != ShapeKind::empty;
  return count;
}

double CapabilityMap::reachability_index_at(const Eigen::Vector3d& position) const {
  const std::int64_t voxel = voxel_at(position);
  return voxel < 0 ? 0.0 : index_[static_cast<std::size_t>(voxel)];
}

std::int64_t CapabilityMap::most_reachable_voxel() const {
  std::int64_t best = -1;
  double best_distance = 0.0;
  for (std::size_t v = 0; v < shapes_.size(); ++v) {
    if (shapes_[v].kind == ShapeKind::empty) continue;
    const double distance = (header_.grid.center(v) - header_.reach.center).norm();
    if (best < 0 || index_[v] > index_[static_cast<std::size_t>(best)] ||
        (index_[v] == index_[static_cast<std::size_t>(best)] && distance < best_distance)) {
      best = static_cast<std::int64_t>(v);
      best_distance = distance;
    }
  }
  return best;
}

}  // namespace graspmap
