#pragma once

#include <cstddef>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "graspmap/mesh/surface_locator.hpp"
#include "graspmap/mesh/triangle_mesh.hpp"

namespace graspmap {

struct DistanceFieldOptions {
  double spacing = 0.003;  ///< m between grid nodes
  /// Distances are exact up to this far from the surface (m) and clamped to +-band beyond it
  /// (no gradient there); the grid covers the object's bounds grown by the band. It must exceed
  /// the clearance the caller asks for (the hand's link radii plus a margin).
  double band = 0.015;
  /// When the object's grid would have more nodes than this, the spacing grows until it fits
  /// (large objects get a coarser field, never an unbounded build).
  std::size_t max_nodes = 2'000'000;
  /// Throws InputError for values out of range.
  void validate() const;
};

/// Signed distance to an object's surface on a regular grid, trilinearly interpolated: negative
/// inside a closed mesh, positive outside (an open mesh has no inside: the field is the unsigned
/// distance), clamped to +-band. Built once per object (exact nearest distances within the band,
/// one bounded query per node in a hierarchy of the faces: O(nodes log faces + faces log faces);
/// inside/outside by ray parity along z);
/// immutable and thread-safe afterwards. It guides the hand configurator away from the object;
/// it certifies nothing (the exact collision check does).
class SignedDistanceField {
 public:
  explicit SignedDistanceField(const TriangleMesh& mesh, DistanceFieldOptions options = {});
  /// The field of the locator's mesh, its node distances queried in the locator's face
  /// hierarchy instead of a hierarchy of its own (the same values; one build less on a big mesh).
  explicit SignedDistanceField(const SurfaceLocator& locator, DistanceFieldOptions options = {});

  /// Interpolated signed distance at p (m), in [-band, band]; `band` outside the grid.
  double distance(const Eigen::Vector3d& p) const;
  /// Interpolated signed distance and its gradient (the trilinear interpolant's derivative;
  /// zero outside the grid).
  double distance(const Eigen::Vector3d& p, Eigen::Vector3d& gradient) const;

  /// The stored value at the grid node nearest to p (`band` outside the grid): one memory read,
  /// for screens. Inside the band a node holds the exact distance, so this is within
  /// spacing * sqrt(3) / 2 of the true distance where both lie inside it.
  /// Inline: the hand sampler's screen reads it for every library sample it scans.
  double node_distance(const Eigen::Vector3d& p) const {
    const Eigen::Vector3d u = (p - origin_) / spacing_ + Eigen::Vector3d::Constant(0.5);
    std::size_t i[3];
    for (int k = 0; k < 3; ++k) {
      // Negated comparison: NaN coordinates land here too.
      if (!(u[k] >= 0.0 && u[k] < static_cast<double>(dims_[k]))) return band_;
      i[k] = static_cast<std::size_t>(u[k]);
    }
    return values_[node(i[0], i[1], i[2])];
  }
  double spacing() const { return spacing_; }
  double band() const { return band_; }
  bool is_signed() const { return signed_; }
  const Eigen::AlignedBox3d& grid_bounds() const { return bounds_; }
  std::size_t num_nodes() const { return values_.size(); }
  /// Nodes along x, y and z; node (x, y, z) lies at grid_bounds().min() + spacing * (x, y, z).
  std::size_t dims(int axis) const { return dims_[axis]; }
  /// The stored signed distance at node (x, y, z), each below dims().
  double node_value(std::size_t x, std::size_t y, std::size_t z) const {
    return values_[node(x, y, z)];
  }

 private:
  void build(const TriangleMesh& mesh, const detail::FaceBvh& hierarchy,
             DistanceFieldOptions options);
  std::size_t node(std::size_t x, std::size_t y, std::size_t z) const {
    return (z * dims_[1] + y) * dims_[0] + x;
  }

  Eigen::Vector3d origin_;
  Eigen::AlignedBox3d bounds_;
  double spacing_ = 0.0;
  double band_ = 0.0;
  bool signed_ = false;
  std::size_t dims_[3] = {1, 1, 1};
  std::vector<float> values_;
};

}  // namespace graspmap
