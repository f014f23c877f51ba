#pragma once

// Table 2 and the sweep over several seeds (`--repeats`): one run's ratios of a few dozen grasps
// move by 0.1-0.2 between seeds (docs/BENCHMARKS.md), so a goal like "quality ratio at least 0.9
// at every placement" is decided on the grasps of all runs together, with the runs' spread
// stated beside it.

#include <cstdint>
#include <string>
#include <vector>

#include "graspmap/bench/reachability_benchmark.hpp"

namespace graspmap {

/// One placement (object, position, yaw) over the runs of several seeds. Means and ratios are
/// of the runs' grasps taken together (each run's mean weighted by its grasps), so the pooled
/// figure is what one run with all those grasps would give.
struct PooledPlacement {
  std::string object;
  int position = 0;
  double yaw = 0.0;                   ///< rad
  double distance_from_centre = 0.0;  ///< m
  std::size_t runs = 0;
  std::uint64_t original_grasps = 0, improved_grasps = 0;
  double original_mean_quality = 0.0, improved_mean_quality = 0.0;
  /// Improved over original pooled mean quality (0 when either planner found no grasp).
  double quality_ratio = 0.0;
  /// The 5th and 95th percentiles of quality_ratio over resamples of the runs (drawn with
  /// replacement, a fixed stream: the same runs give the same interval). With one run both are
  /// quality_ratio.
  double quality_ratio_low = 0.0, quality_ratio_high = 0.0;
  double min_run_quality_ratio = 0.0;  ///< the lowest single run's ratio
  /// Original over improved attempts per grasp, all runs' attempts and grasps summed.
  double attempt_ratio = 0.0;
  /// Original over improved wall time per grasp, all runs summed.
  double speedup = 0.0;
  double min_run_speedup = 0.0;
  double cluster_ratio = 0.0;  ///< mean over the runs of improved / original palm-pose clusters
};

/// `runs[i]` is one run's rows (run_table2 or run_sweep with its own seed); every run must have
/// the same placements in the same order (InputError otherwise, and for no runs).
std::vector<PooledPlacement> pool_placements(const std::vector<std::vector<ReachabilityRow>>& runs);

/// A Markdown table of the pooled placements.
std::string pooled_markdown(const std::vector<PooledPlacement>& pooled);

}  // namespace graspmap
