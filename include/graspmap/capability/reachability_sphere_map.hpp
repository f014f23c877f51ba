#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "graspmap/capability/reachability_oracle.hpp"
#include "graspmap/capability/voxel_grid.hpp"

namespace graspmap {

/// The parameters a map is sampled with.
struct MapSettings {
  double voxel_edge = 0.05;  ///< metres
  int points = 200;          ///< points per reachability sphere
  int rolls = 8;             ///< TCP rotations about the approach axis per point
  /// Extra room around the reach sphere, in voxels, so the cube encloses the whole workspace.
  int margin_voxels = 1;
  void validate() const;  ///< InputError for values out of range
};

/// Everything that identifies how a map was made: arm, solver, grid and sampling.
struct MapHeader {
  OracleDescription arm;
  ReachSphere reach;
  VoxelGrid grid;
  int points = 0;
  int rolls = 0;
  std::string tcp_convention;

  /// Header of a new map of `settings` for `oracle`: the cube around the reach sphere.
  static MapHeader for_oracle(const ReachabilityOracle& oracle, const MapSettings& settings);
  /// Empty when the two describe the same arm, solver, grid and sampling; else what differs.
  std::string difference(const MapHeader& other) const;
};

/// Per voxel, which of its sphere points (TCP frames at the point, z-axis towards the voxel
/// centre, any of `rolls` rotations about z) the arm reaches. The reachability sphere map of the
/// paper, before shape fitting.
class ReachabilitySphereMap {
 public:
  enum class Status : std::uint8_t { pending = 0, sampled = 1, outside_reach = 2 };

  ReachabilitySphereMap() = default;
  explicit ReachabilitySphereMap(MapHeader header);

  const MapHeader& header() const { return header_; }
  const VoxelGrid& grid() const { return header_.grid; }
  int points() const { return header_.points; }
  /// TCP z-axis of point i: the point sits at centre - (edge / 2) * direction(i).
  const std::vector<Eigen::Vector3d>& directions() const { return directions_; }
  std::size_t words_per_voxel() const { return words_per_voxel_; }

  Status status(std::size_t voxel) const { return static_cast<Status>(status_[voxel]); }
  const std::vector<std::uint8_t>& statuses() const { return status_; }
  bool complete() const;
  std::size_t count(Status status) const;

  bool point_reachable(std::size_t voxel, int point) const {
    return (bits_[voxel * words_per_voxel_ + static_cast<std::size_t>(point) / 64] >>
            (static_cast<unsigned>(point) % 64)) &
           1u;
  }
  std::span<const std::uint64_t> bitset(std::size_t voxel) const {
    return {bits_.data() + voxel * words_per_voxel_, words_per_voxel_};
  }
  const std::vector<std::uint64_t>& bits() const { return bits_; }
  int reachable_count(std::size_t voxel) const;
  /// Reachability index D = 100 * reachable points / points.
  double reachability_index(std::size_t voxel) const {
    return 100.0 * reachable_count(voxel) / header_.points;
  }
  /// 0/1 per point, for shape fitting.
  std::vector<std::uint8_t> reachable_mask(std::size_t voxel) const;

  /// Records a sampled voxel (bits has words_per_voxel() words) or a skipped one.
  void set_sampled(std::size_t voxel, std::span<const std::uint64_t> bits);
  void set_outside_reach(std::size_t voxel);
  /// Restores raw state read from a file (sizes checked: InputError on mismatch).
  void restore(std::vector<std::uint8_t> status, std::vector<std::uint64_t> bits);

  bool operator==(const ReachabilitySphereMap& other) const {
    return header_.difference(other.header_).empty() && status_ == other.status_ &&
           bits_ == other.bits_;
  }

 private:
  MapHeader header_;
  std::vector<Eigen::Vector3d> directions_;
  std::size_t words_per_voxel_ = 0;
  std::vector<std::uint8_t> status_;
  std::vector<std::uint64_t> bits_;
};

}  // namespace graspmap
