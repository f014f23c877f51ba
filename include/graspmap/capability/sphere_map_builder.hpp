#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <optional>
#include <span>
#include <vector>

#include <Eigen/Core>

#include "graspmap/capability/reachability_oracle.hpp"
#include "graspmap/capability/reachability_sphere_map.hpp"
#include "graspmap/core/work_group.hpp"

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

/// The same map built by the ranks of `group` together: rank 0 resumes the checkpoint and lists
/// the voxels still to sample; rounds of consecutive listed voxels are split into one contiguous
/// share per rank (sampled on options.threads threads there) and the bitsets gathered on rank 0,
/// which alone writes the checkpoint (every checkpoint_seconds, and when stopped), so a rerun
/// under another number of ranks resumes. Each voxel's bits depend only on the voxel, so the map
/// is the one build_sphere_map gives in one process. Rank 0 gets the map, the others nullopt;
/// every rank's report says whether the build was interrupted.
std::optional<ReachabilitySphereMap> build_sphere_map(const ReachabilityOracle& oracle,
                                                      const MapSettings& settings,
                                                      const BuildOptions& options, WorkGroup& group,
                                                      BuildReport* report = nullptr);

/// How two sphere maps (or two oracles' samples of the same voxels) agree per (voxel, sphere
/// point): the bits the capability map is fitted from. Points outside the reach ball count as
/// unreachable in both.
struct SphereBitCounts {
  std::uint64_t voxels = 0;
  std::uint64_t both = 0;  ///< reachable in both
  std::uint64_t neither = 0;
  std::uint64_t only_first = 0;   ///< reachable in the first only
  std::uint64_t only_second = 0;  ///< reachable in the second only
  std::uint64_t total() const { return both + neither + only_first + only_second; }
  double agreement() const {
    return total() ? static_cast<double>(both + neither) / static_cast<double>(total()) : 0.0;
  }
  void add(std::span<const std::uint64_t> first, std::span<const std::uint64_t> second, int points);
};

/// Compares the sampled voxels of two sphere maps of the same grid, points and rolls
/// (InputError otherwise; the arms and solvers may differ). Voxels not sampled in both are
/// left out.
SphereBitCounts compare_sphere_maps(const ReachabilitySphereMap& first,
                                    const ReachabilitySphereMap& second);

/// What a build of the whole map would cost, from a sample of its voxels.
struct BuildEstimate {
  std::size_t voxels_to_sample = 0;  ///< voxels of the map not wholly outside the reach
  std::size_t voxels_timed = 0;
  std::uint64_t oracle_calls = 0;  ///< made for the timed voxels
  double seconds = 0.0;            ///< wall time of the timed voxels
  double cpu_seconds = 0.0;        ///< process CPU time of the timed voxels
  int threads = 1;
  /// With a reference oracle: the timed voxels' bits against the reference's bits of the same
  /// voxels (first: the timed oracle), sampled after the clock stopped.
  SphereBitCounts against_reference;
  /// The whole map's sampling time extrapolated from the timed voxels: wall time, and CPU
  /// time divided over the threads (the wall time on otherwise idle cores).
  double extrapolated_seconds() const;
  double extrapolated_cpu_seconds_per_thread() const;
};

/// Samples `voxels` of the map's voxels inside the reach, drawn uniformly without replacement
/// (seeded), on `threads` threads, and extrapolates the build's sampling time. Builds no map.
/// With `reference`, the same voxels are also sampled by it (untimed) and the bits compared.
BuildEstimate estimate_build(const ReachabilityOracle& oracle, const MapSettings& settings,
                             std::size_t voxels, std::uint64_t seed = 1, int threads = 0,
                             const ReachabilityOracle* reference = nullptr);

/// The number of build threads for a request (0 = hardware concurrency, at least 1).
int resolve_thread_count(int requested);

}  // namespace graspmap
