#pragma once

// A folder of grasp maps keyed by what they depend on, so benchmarks (Table 1, Table 2) build a
// map once and reuse it in later runs.

#include <filesystem>
#include <string>

#include "graspmap/grasp_map/grasp_map.hpp"
#include "graspmap/grasp_map/grasp_map_builder.hpp"
#include "graspmap/planner/standard_planner.hpp"

namespace graspmap {

/// The cache folder the benchmarks use when none is given (relative to the working directory),
/// shared by `bench table1` and `bench table2` so each map is built once for both.
inline constexpr const char* kDefaultGraspMapCacheDir = "graspmap-cache";

/// What cached_grasp_map did.
struct GraspMapCacheInfo {
  std::filesystem::path file;  ///< the cache file (reused or written)
  bool built = false;          ///< true: the map was built (and stored); false: loaded
  /// Why an existing cache file was not used ("corrupted file ...", "holds seed 2, not 1"); empty
  /// when the file was reused or did not exist.
  std::string rebuild_reason;
  double build_seconds = 0.0;  ///< wall time of the build (0 when reused)
  /// The legacy format version (1-4) of a cache file upgraded in place to the current one; 0
  /// when none was.
  int upgraded_from = 0;
  /// What the build took over from an interrupted earlier build's checkpoint (0 when it started
  /// afresh or the map was reused).
  std::uint64_t resumed_attempts = 0;
  std::size_t resumed_grasps = 0;
};

/// The checkpoint of the build of cache file `file`: `file` with ".checkpoint" appended.
std::filesystem::path grasp_map_cache_checkpoint(const std::filesystem::path& file);

/// The text the cache is keyed by: the mesh (content hash, faces), the map parameters (hand and
/// its fingerprint, friction, metric) and every other planner setting that changes which grasps
/// the original planner accepts (backend, OWS samples, robustness, configurator tolerances and
/// starts, finger assignment, collision check), the map's grasp count, seed and attempt limit.
/// Not the thread count: maps do not depend on it. Not the planner's code either: clear the
/// cache after changing the planner.
std::string grasp_map_cache_key(const PlanningContext& context,
                                const GraspMapBuildOptions& options);

/// `cache_dir / LABEL-HASH.h5`, HASH = FNV-1a 64 of grasp_map_cache_key (hex); LABEL (e.g. the
/// object's name) is only for people, with characters other than [A-Za-z0-9._-] replaced.
std::filesystem::path grasp_map_cache_path(const PlanningContext& context,
                                           const GraspMapBuildOptions& options,
                                           const std::filesystem::path& cache_dir,
                                           const std::string& label = "map");

/// The original planner's grasp map of `context` for `options` (grasps, seed, max_attempts; the
/// progress callback is called while building): loaded from grasp_map_cache_path when that file
/// holds exactly this map (same mesh and parameters, one run with this seed, at most the asked
/// grasps), else built with build_grasp_map and written there atomically (a damaged, truncated
/// or stale file is rebuilt and replaced; one of a legacy format, written by an older graspmap
/// into this folder, is trusted and upgraded in place, upgrade_grasp_map). Creates `cache_dir`;
/// FileError when it cannot. A build checkpoints its progress every options.checkpoint_seconds
/// in grasp_map_cache_checkpoint(file) (options.checkpoint is not used), keyed by
/// grasp_map_cache_key, and resumes from it: a build killed or stopped (options.stop_requested:
/// Cancelled after a last checkpoint) continues where it was when called again, and gives the
/// same map bit for bit as one uninterrupted build. The checkpoint goes once the map is stored.
GraspMap cached_grasp_map(const PlanningContext& context, const GraspMapBuildOptions& options,
                          const std::filesystem::path& cache_dir, const std::string& label = "map",
                          GraspMapCacheInfo* info = nullptr);

}  // namespace graspmap
