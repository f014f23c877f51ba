#pragma once

// The paper's Table 2 and workspace sweep (section 3): time per reachable grasp of the original
// planner (uniform sampling, arm IK after the fact) and of the improved one (grasp-map sampler +
// capability filter, the same IK check), on the same scene in one run.

#include <filesystem>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "graspmap/bench/benchmark_options.hpp"
#include "graspmap/bench/diversity_comparison.hpp"
#include "graspmap/bench/paper_figures.hpp"
#include "graspmap/capability/reachability_sphere_map.hpp"
#include "graspmap/grasp_map/grasp_map_cache.hpp"
#include "graspmap/grasp_map/grasp_map_sampler_options.hpp"
#include "graspmap/planner/reachability_stages.hpp"
#include "graspmap/planner/standard_planner.hpp"
#include "graspmap/planner/workspace_placement.hpp"

namespace graspmap {

/// The grasp maps are built with `seed`, both measured planners run with seed + 1 (as in
/// `bench table1`, whose cached maps are shared); the original runs again with seed + 2 for the
/// family recall.
struct ReachabilityBenchmarkOptions : BenchmarkOptions {
  std::size_t grasps = 1000;  ///< reachable grasps per planner and placement
  /// Per-object overrides of `grasps` (by object name as in `objects`): fast planners (sphere,
  /// banana) need more grasps than slow ones for the same statistical error in the time.
  std::map<std::string, std::size_t> object_grasps;
  std::size_t grasps_for(const std::string& object) const {
    const auto it = object_grasps.find(object);
    return it == object_grasps.end() ? grasps : it->second;
  }
  int threads = 0;                 ///< 0 = all cores
  std::uint64_t max_attempts = 0;  ///< per planner and placement; 0 = the planner's default
  /// Where the capability map and the grasp maps are kept between runs (created if missing).
  std::filesystem::path cache_dir = kDefaultGraspMapCacheDir;
  /// The arm the objects are put in front of; null: the default arm (the shipped iiwa 14). Its
  /// workspace centre comes from its own capability map (workspace_centre), so any arm works.
  std::shared_ptr<const ArmModel> arm;
  std::string arm_label = "default";  ///< "default" or the URDF path, recorded in the cached map
  /// A capability map of the arm to use instead of the cached one (not rebuilt).
  std::filesystem::path capmap;
  MapSettings capmap_settings;  ///< of the cached map (5 cm, 200 points, 8 rolls)
  /// Grasps of the original planner folded into each object's grasp map (built once, cached).
  std::size_t map_grasps = 200;
  /// The improved planner's grasp-map sampler (validated when the maps are loaded).
  GraspMapSamplerOptions sampler;
  /// Called with a line of progress for a person.
  std::function<void(const std::string&)> on_progress;
};

struct SweepOptions {
  std::string object = "mug";
  int positions = 5;     ///< from the workspace centre (first) to its border (last)
  int orientations = 4;  ///< rotations about the vertical axis, evenly over a full turn
  /// The border: where the mean reachability index around the object falls below this fraction
  /// of the centre's (workspace_border).
  double border_fraction = 0.1;
};

/// One placement of one object, both planners.
struct ReachabilityRow {
  std::string object;
  Eigen::Isometry3d object_in_base = Eigen::Isometry3d::Identity();
  Eigen::Vector3d centre_in_base = Eigen::Vector3d::Zero();  ///< where the object's centre is
  int position = 0;                                          ///< sweep index (0 = centre)
  double yaw = 0.0;                                          ///< rad about the vertical axis
  double distance_from_centre = 0.0;                         ///< m
  double mean_reachability = 0.0;  ///< around the object (workspace_centre's measure)
  PlanResult original;
  PlanResult improved;
  PlanResult second_original;  ///< the original planner again with seed + 2 (family recall)
  bool has_paper = false;
  PaperFigures paper{};
  /// Time per reachable grasp of the original over the improved planner (0 when either found
  /// none).
  double speedup() const;
  double quality_ratio() const;  ///< improved over original mean quality (0 when undefined)
  DiversityComparison diversity() const;
};

/// The scene the benchmark puts objects in, as JSON (arm, map, centre, hand reach).
struct ReachabilityScene {
  std::shared_ptr<const ArmModel> arm;
  std::shared_ptr<const CapabilityMap> capability;
  std::filesystem::path capability_file;
  double hand_radius = 0.0;  ///< hand_reach(hand)
  WorkspacePoint centre;
};

/// The capability map of `arm` in `cache_dir` for `settings` (file named by the arm's model
/// hash, built with its analytic IK when it has one, else the warm-started numeric one): loaded
/// when a matching file is there (same arm and header), else built on all cores and written
/// atomically. `arm_label` ("default" or the URDF path) is recorded in the map.
std::shared_ptr<const CapabilityMap> cached_capability_map(
    const std::filesystem::path& cache_dir, const ArmModel& arm, const MapSettings& settings,
    std::filesystem::path* file = nullptr,
    const std::function<void(const std::string&)>& on_progress = {},
    const std::string& arm_label = "default");

/// Table 2: every object at the centre of the workspace, both planners.
std::vector<ReachabilityRow> run_table2(const ReachabilityBenchmarkOptions& options,
                                        ReachabilityScene* scene = nullptr);
/// The sweep: `sweep.object` at positions from the centre to the border times orientations.
std::vector<ReachabilityRow> run_sweep(const ReachabilityBenchmarkOptions& options,
                                       const SweepOptions& sweep,
                                       ReachabilityScene* scene = nullptr);

/// A Markdown table: time per reachable grasp and mean quality of both planners, speed-up and
/// quality ratio, the paper's figures and ratios beside them; then each run's funnel.
std::string table2_markdown(const std::vector<ReachabilityRow>& rows);
/// The sweep as a Markdown table (speed-up per position and orientation).
std::string sweep_markdown(const std::vector<ReachabilityRow>& rows);
/// The sweep's heat map: one CSV line per placement, "x,y,z,yaw,distance,speedup,...".
std::string sweep_csv(const std::vector<ReachabilityRow>& rows);

}  // namespace graspmap
