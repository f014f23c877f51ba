#pragma once

#include <cmath>
#include <cstdint>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "graspmap/capability/reachability_sphere_map.hpp"
#include "graspmap/capability/shape_fit.hpp"

namespace graspmap {

/// Answer of one capability-map query, with what it was decided from.
struct CapabilityAnswer {
  bool reachable = false;
  std::int64_t voxel = -1;  ///< -1: outside the map
  ShapeKind shape = ShapeKind::empty;
  double cosine = 0.0;  ///< dot(TCP z-axis, shape axis)
};

/// The capability map: every voxel of a reachability sphere map replaced by its best-fitting
/// shape. Immutable after construction; queries are lock-free and safe from any thread.
///
/// A query takes the arm's tip (flange) frame in the base frame. The frame is looked up in the
/// voxel whose sphere holds a sample TCP with the same position and z-axis: the voxel containing
/// p + (edge / 2) z, since the map's TCPs sit at centre - (edge / 2) z. The shape test is then the
/// inner product of z with the shape axis against the opening angle (cone: dot >= cos a,
/// cylinder: |dot| >= cos a, band: |dot| <= sin a).
class CapabilityMap {
 public:
  CapabilityMap() = default;
  /// Fits every sampled voxel of a complete sphere map, on `threads` threads (0 = all cores).
  static CapabilityMap fit(const ReachabilitySphereMap& spheres, int threads = 0);
  /// From stored shapes (one per voxel of header.grid); InputError on inconsistent sizes.
  CapabilityMap(MapHeader header, std::vector<Shape> shapes, std::vector<float> index,
                std::vector<float> sfe);

  const MapHeader& header() const { return header_; }
  const VoxelGrid& grid() const { return header_.grid; }
  std::size_t size() const { return shapes_.size(); }
  const Shape& shape(std::size_t voxel) const { return shapes_[voxel]; }
  float reachability_index(std::size_t voxel) const { return index_[voxel]; }
  float sfe(std::size_t voxel) const { return sfe_[voxel]; }
  const std::vector<Shape>& shapes() const { return shapes_; }
  const std::vector<float>& reachability_indices() const { return index_; }
  const std::vector<float>& sfes() const { return sfe_; }

  /// Mean SFE over voxels with at least one reachable point (the paper's 8.33 for Justin).
  double mean_sfe() const;
  std::size_t nonempty_voxels() const;

  /// The fast test: is the tip frame reachable according to the map? The shapes of the 8 voxels
  /// whose centres surround q = p + (edge / 2) z are blended: each voxel's signed angular margin
  /// of z (inside its shape: positive, the angle to the shape's border; empty voxels -M, full
  /// spheres +M, every margin clamped to [-M, M], M = kInterpolationMargin), as its sine,
  /// weighted trilinearly by q's position between the centres; reachable when the blend is >= 0.
  /// When the 8 voxels agree (the usual case) their common answer is returned without computing
  /// margins. Voxels outside the grid count as empty.
  bool reachable(const Eigen::Isometry3d& tip_in_base) const;
  /// The clamp M of the blended margins, radians (chosen by measurement, docs/BENCHMARKS.md).
  static constexpr double kInterpolationMargin = 0.3;
  /// The single-voxel test (the map's query before the blend): only the shape of the voxel
  /// holding q = p + (edge / 2) z decides.
  bool reachable_in_voxel(const Eigen::Isometry3d& tip_in_base) const {
    const Eigen::Vector3d z = tip_in_base.linear().col(2);
    const std::int64_t voxel = header_.grid.locate(tip_in_base.translation() + half_edge_ * z);
    if (voxel < 0) return false;
    return cell_contains(cells_[static_cast<std::size_t>(voxel)], z);
  }
  /// The decision of reachable(), with the voxel holding q, its shape and the inner product.
  CapabilityAnswer query(const Eigen::Isometry3d& tip_in_base) const;

  /// The voxel containing `position` (-1 outside), and its reachability index (0 outside).
  std::int64_t voxel_at(const Eigen::Vector3d& position) const {
    return header_.grid.locate(position);
  }
  double reachability_index_at(const Eigen::Vector3d& position) const;
  /// The voxel of the highest reachability index (ties: nearest the reach centre, then lowest
  /// index): a definition of "the centre of the reachable workspace". -1 for an empty map.
  std::int64_t most_reachable_voxel() const;

 private:
  /// The shape test flattened for speed: inside iff low <= (absolute ? |dot| : dot) <= high.
  struct QueryCell {
    float axis[3];
    float low;
    float high;
    std::uint32_t absolute;
    float sin_angle;  ///< of the shape's opening angle
    float cos_angle;
    std::uint32_t kind;  ///< ShapeKind
  };
  static bool cell_contains(const QueryCell& cell, const Eigen::Vector3d& z) {
    const float cosine = static_cast<float>(z.x()) * cell.axis[0] +
                         static_cast<float>(z.y()) * cell.axis[1] +
                         static_cast<float>(z.z()) * cell.axis[2];
    const float measure = cell.absolute ? std::abs(cosine) : cosine;
    return measure >= cell.low && measure <= cell.high;
  }
  /// sin of the signed angular margin of z in the cell's shape clamped to +-kInterpolationMargin.
  static double cell_margin(const QueryCell& cell, const Eigen::Vector3d& z);
  void build_cells();

  MapHeader header_;
  double half_edge_ = 0.0;
  double inverse_edge_ = 1.0;
  std::vector<Shape> shapes_;
  std::vector<float> index_;
  std::vector<float> sfe_;
  std::vector<QueryCell> cells_;
};

/// The capability test as the grasp planner needs it: hand frames in the robot's base frame and
/// the fixed transform from the hand frame to the arm's flange (tip).
class HandReachabilityQuery {
 public:
  /// `flange_in_hand`: the pose of the arm's flange frame in the hand frame. The map must outlive
  /// the query.
  HandReachabilityQuery(const CapabilityMap& map, const Eigen::Isometry3d& flange_in_hand)
      : map_(&map), flange_in_hand_(flange_in_hand) {}

  bool reachable(const Eigen::Isometry3d& hand_in_base) const {
    return map_->reachable(hand_in_base * flange_in_hand_);
  }
  CapabilityAnswer query(const Eigen::Isometry3d& hand_in_base) const {
    return map_->query(hand_in_base * flange_in_hand_);
  }
  const Eigen::Isometry3d& flange_in_hand() const { return flange_in_hand_; }

 private:
  const CapabilityMap* map_;
  Eigen::Isometry3d flange_in_hand_;
};

}  // namespace graspmap
