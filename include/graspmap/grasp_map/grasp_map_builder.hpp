#pragma once

// Building grasp maps by running the planner (the only part of the module that needs it).

#include <cstdint>
#include <filesystem>
#include <functional>

#include "graspmap/grasp_map/grasp_map.hpp"
#include "graspmap/planner/grasp_planner.hpp"
#include "graspmap/planner/standard_planner.hpp"

namespace graspmap {

struct GraspMapBuildOptions {
  std::size_t grasps = 20000;      ///< accepted grasps folded into the map (the paper's n)
  std::uint64_t seed = 1;          ///< the planner's seed; a map holds each seed once
  int threads = 0;                 ///< 0 = all cores; the map does not depend on it
  std::uint64_t max_attempts = 0;  ///< 0 = the planner's default
  /// (grasps found, attempts made), from the planning thread (PlannerOptions::on_progress).
  std::function<void(std::size_t, std::uint64_t)> on_progress;
  /// PlannerOptions::stop_requested: true stops the build (Cancelled is thrown).
  std::function<bool()> stop_requested;
};

/// The parameters that tie a map to the planner set-up it was built with.
GraspMapParameters grasp_map_parameters(const PlanningContext& context);

/// InputError unless `map` was built for this context's mesh and with its parameters (hand,
/// friction, metric): for `plan --map`, so a map of another hand is not used by mistake.
void check_grasp_map_context(const GraspMap& map, const PlanningContext& context);

/// The map stored in `file`, for the planner of `context` (`plan --map`, the Python Planner's
/// map=): FileError naming the file when it is unreadable or was built for another mesh or other
/// planner parameters (hand, friction, metric), whose statistics would mislead the planner.
GraspMap load_grasp_map_for(const std::filesystem::path& file, const PlanningContext& context);

/// Folds one planner run into `map`: every accepted grasp (the faces of its contacts and its
/// quality), the run's seed and attempts, and the candidates drawn per face. The candidates are
/// re-drawn by replaying the planner's first stage (contact generation) on the stream of each
/// attempt the run counted (Rng::stream(seed, attempt), as GraspPlanner documents), so the
/// planner needs no counting hook and the counts do not depend on the thread count. The replay
/// is checked against the accepted grasps' faces (Error if the stage is not deterministic).
void add_plan_result(GraspMap& map, const PlanResult& result, const GraspPlanner& planner,
                     std::uint64_t seed, int threads = 0);

/// Runs the standard planner with the context's contact sampling (uniform by default: the
/// paper's original planner) and returns the map of its grasps. `exhausted` plans (fewer grasps
/// than asked) still give a map.
GraspMap build_grasp_map(const PlanningContext& context, const GraspMapBuildOptions& options);

}  // namespace graspmap
