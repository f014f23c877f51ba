#pragma once

// Building grasp maps by running the planner (the only part of the module that needs it).

#include <cstdint>
#include <filesystem>
#include <functional>

#include <optional>
#include <string>

#include "graspmap/core/work_group.hpp"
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
  /// PlannerOptions::stop_requested: true stops the build (Cancelled is thrown, after a last
  /// checkpoint when there is one).
  std::function<bool()> stop_requested;
  /// Where the build saves its progress (the attempts run, the grasps found among them) every
  /// checkpoint_seconds, and resumes from at the start when the file belongs to this build
  /// (mesh, map parameters, seed and checkpoint_key); empty: no checkpoints. Written by rank 0.
  std::filesystem::path checkpoint;
  double checkpoint_seconds = 30.0;
  /// The planner set-up beyond GraspMapParameters (sampler, tolerances, collision checks):
  /// a checkpoint written under another key is not resumed.
  std::string checkpoint_key;
};

/// What a build did, as rank 0 saw it.
struct GraspMapBuildReport {
  std::uint64_t resumed_attempts = 0;  ///< attempts taken from the checkpoint
  std::size_t resumed_grasps = 0;
  std::uint64_t attempts_run = 0;  ///< planner attempts run by this build, all ranks together
  std::size_t rounds = 0;
  std::size_t checkpoints_written = 0;
  int ranks = 1;
  WorkGroupTraffic traffic;  ///< rank 0's messages (every byte of the build passes through it)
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

/// The same map built by the ranks of `group` together: rounds of consecutive attempts, each
/// split into one contiguous share per rank (run on options.threads threads there), the shares'
/// grasps gathered on rank 0 in rank order, so in attempt order; the map holds the first
/// options.grasps of them and the candidates of every attempt up to the last one taken, counted
/// by the ranks again in shares. The result does not depend on the number of ranks, threads,
/// the rounds or a resumption from the checkpoint: the same map, bit for bit, as the planner
/// gives in one process. Rank 0 gets the map, the other ranks std::nullopt.
std::optional<GraspMap> build_grasp_map(const PlanningContext& context,
                                        const GraspMapBuildOptions& options, WorkGroup& group,
                                        GraspMapBuildReport* report = nullptr);

}  // namespace graspmap
