#include "graspmap/capability/capability_map.hpp"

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
      shapes_(std::move(shapes)),
      index_(std::move(index)),
      sfe_(std::move(sfe)) {
  const std::size_t voxels = header_.grid.size();
  if (shapes_.size() != voxels || index_.size() != voxels || sfe_.size() != voxels)
    throw InputError("capability map: per-voxel data does not match the voxel grid");
  for (const Shape& shape : shapes_) {
    if (static_cast<int>(shape.kind) > static_cast<int>(ShapeKind::band))
      throw InputError("capability map: unknown shape type " +
                       std::to_string(static_cast<int>(shape.kind)));
    const bool has_axis = shape.kind != ShapeKind::empty && shape.kind != ShapeKind::sphere;
    const bool valid_axis = shape.axis.allFinite() && std::abs(shape.axis.norm() - 1.0) <= 1e-6;
    const bool valid_angle = shape.angle >= 0.0 && shape.angle <= std::numbers::pi + 1e-9;
    if (has_axis && !(valid_axis && valid_angle))
      throw InputError(
          "capability map: a shape axis is not a unit vector or its angle is out of range");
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
