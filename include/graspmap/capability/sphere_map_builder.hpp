#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <span>
#include <vector>

#include <Eigen/Core>

#include "graspmap/capability/reachability_oracle.hpp"
#include "graspmap/capability/reachability_sphere_map.hpp"

namespace graspmap {

/// Samples the reachability of one voxel's sphere: the model part shared by all build threads
/// (directions, the roll rotations of every point, the reach ball).
class VoxelSampler {
 public:
  explicit VoxelSampler(const MapHeader& header);

  /// True when no point of the voxel's sphere lies inside the reach ball: no IK needed.
  bool outside_reach(const Eigen::Vector3d& voxel_center) const;
  /// Fills `bits` (one bit per point, words_per_voxel words) for the voxel centred at
  /// `voxel_center`. Returns the number of oracle calls made.
  std::uint64_t sample(const ReachabilityOracle& oracle, const Eigen::Vector3d& voxel_center,
                       std::span<std::uint64_t> bits) const;

 private:
  double radius_;  ///< of the inscribed sphere: half the voxel edge
  ReachSphere reach_;
  int rolls_;
  std::vector<Eigen::Vector3d> directions_;
  std::vector<Eigen::Matrix3d> rotations_;  ///< point i, roll k at i * rolls + k
};

struct BuildOptions {
  int threads = 0;  ///< 0: one per hardware thread
  /// Where progress is saved while building; empty: no checkpoints. A matching checkpoint found
  /// there at the start is resumed.
  std::filesystem::path checkpoint;
  double checkpoint_seconds = 30.0;
  bool progress = false;  ///< progress bar with time left on stderr
  /// Polled between voxel batches; returning true stops the build after a final checkpoint
  /// (lets tests interrupt a build and a CLI stop on a signal).
  std::function<bool(std::size_t voxels_done)> stop_requested;
};

struct BuildReport {
  std::size_t resumed_voxels = 0;  ///< taken from the checkpoint
  std::size_t sampled_voxels = 0;  ///< sampled by this run
  std::size_t skipped_voxels = 0;  ///< wholly outside the reach sphere
  std::uint64_t oracle_calls = 0;
  std::size_t checkpoints_written = 0;
  double seconds = 0.0;
  bool interrupted = false;
};

/// Builds the reachability sphere map of `oracle`, multithreaded over voxels. The result depends
/// only on the oracle and the settings, never on the thread count, the batch order or on
/// interruptions and resumption.
ReachabilitySphereMap build_sphere_map(const ReachabilityOracle& oracle,
                                       const MapSettings& settings,
                                       const BuildOptions& options = {},
                                       BuildReport* report = nullptr);

/// The number of build threads for a request (0 = hardware concurrency, at least 1).
int resolve_thread_count(int requested);

}  // namespace graspmap
