#pragma once

// The paper's Table 1: the original planner against the grasp-map planner, per object, in one
// run.

#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "graspmap/bench/benchmark_options.hpp"
#include "graspmap/bench/diversity_comparison.hpp"
#include "graspmap/bench/paper_figures.hpp"
#include "graspmap/grasp_map/grasp_map_cache.hpp"
#include "graspmap/grasp_map/grasp_map_sampler.hpp"
#include "graspmap/planner/standard_planner.hpp"

namespace graspmap {

/// The maps are built with `seed`, both measured planners run with seed + 1: the measured grasps
/// are not the ones the map was made of. The original planner runs a second time with seed + 2
/// for the family recall (DiversityComparison).
struct Table1Options : BenchmarkOptions {
  std::size_t map_grasps = 20000;  ///< grasps of the original planner per map (the paper's n)
  std::size_t grasps = 1000;       ///< grasps measured per object and planner
  int threads = 1;
  std::filesystem::path cache_dir = kDefaultGraspMapCacheDir;
  GraspMapSamplerOptions sampler;
  /// A line for a person: which map is built or reused, each planner's result.
  std::function<void(const std::string&)> on_note;
  /// (task, done, total) while a map is built ("sphere: grasp map") or a planner runs
  /// ("sphere: original", "sphere: grasp map planner"); called from the planning thread.
  std::function<void(const std::string&, std::size_t, std::size_t)> on_progress;
  /// True stops the run (Cancelled is thrown); a map build stopped so keeps its checkpoint
  /// (cached_grasp_map), and the next run resumes it.
  std::function<bool()> stop_requested;
};

struct Table1Row {
  std::string object;
  std::size_t faces = 0;
  GraspMapCacheInfo map_file;
  std::uint64_t map_grasps = 0;
  std::uint64_t map_attempts = 0;
  double map_coverage = 0.0;   ///< fraction of faces in at least one of the map's grasps
  PlanResult original;         ///< uniform face sampling (the paper's original planner)
  PlanResult with_map;         ///< the grasp-map sampler, everything else the same
  PlanResult second_original;  ///< the original planner again, seed + 2 (for the family recall)
  bool has_paper = false;
  PaperFigures paper{};

  /// Original time per grasp / grasp-map time per grasp (> 1: the map is faster); 0 if either
  /// planner found no grasp.
  double speedup() const;
  /// Grasp-map mean quality / original mean quality; 0 if either found no grasp.
  double quality_ratio() const;
  /// Original attempts per grasp / grasp-map attempts per grasp: the speed-up in work, free of
  /// the machine's load.
  double attempt_ratio() const;
  DiversityComparison diversity() const;
};

/// Builds or reuses (cached_grasp_map) each object's map, then runs the original and the
/// grasp-map planner for `grasps` grasps each. Objects are built-in names or mesh files.
std::vector<Table1Row> run_table1_benchmark(const Table1Options& options);

/// The measured table beside the paper's (ms per grasp, mean quality, speed-up and quality
/// ratio), then the maps and the attempts per grasp, then both planners' diversity and the
/// family recall.
std::string table1_markdown(const std::vector<Table1Row>& rows, const Table1Options& options);

}  // namespace graspmap
