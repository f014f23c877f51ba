#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <vector>

#include "graspmap/planner/grasp_candidate.hpp"
#include "graspmap/planner/planner_stage.hpp"

namespace graspmap {

struct PlannerOptions {
  std::size_t count = 10;          ///< grasps wanted
  std::uint64_t seed = 1;          ///< attempt k draws from Rng::stream(seed, k)
  int threads = 0;                 ///< 0 = all cores
  std::uint64_t max_attempts = 0;  ///< 0 = max(200000, 20000 * count)
  /// Called from the planning thread with (grasps found so far, attempts made) after each round.
  std::function<void(std::size_t, std::uint64_t)> on_progress;
};

struct PlanResult {
  std::vector<Grasp> grasps;       ///< in attempt order; identical for any thread count
  std::vector<StageCount> funnel;  ///< all attempts up to the last accepted one (or all made)
  std::uint64_t attempts = 0;      ///< attempts counted in the funnel
  /// Attempts processed, including those of the last round after the last grasp needed (they
  /// cost wall time but count nowhere); at most 2 * attempts + 32.
  std::uint64_t attempts_run = 0;
  double seconds = 0.0;    ///< wall time of plan()
  bool exhausted = false;  ///< stopped at max_attempts with fewer grasps than asked for
  double time_per_grasp_ms() const;
  double mean_quality() const;
};

/// The generate-and-test grasp planner: runs attempts through a pipeline of stages until enough
/// candidates pass every stage. Attempt k is processed with its own random stream, and results
/// are merged in attempt order, so the output depends only on the seed and options, never on the
/// number of threads. The stages are injected: the grasp-map sampler and the capability filter
/// are new stages, not edits of this loop.
class GraspPlanner {
 public:
  /// The first stage must generate the contacts (e.g. ContactGenerationStage).
  explicit GraspPlanner(std::vector<std::shared_ptr<const PlannerStage>> stages);

  PlanResult plan(const PlannerOptions& options) const;
  const std::vector<std::shared_ptr<const PlannerStage>>& stages() const { return stages_; }

 private:
  std::vector<std::shared_ptr<const PlannerStage>> stages_;
  std::vector<std::size_t> counter_offsets_;  ///< per stage, into AttemptRecord::counts (+ end)
};

}  // namespace graspmap
