#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <span>
#include <vector>

#include "graspmap/planner/grasp_candidate.hpp"
#include "graspmap/planner/planner_pipeline.hpp"
#include "graspmap/planner/planner_stage.hpp"

namespace graspmap {

/// What one planner round drew and accepted, for samplers that learn while planning.
struct PlannerRound {
  std::uint64_t first_attempt = 0;  ///< attempt number of candidate_faces[0]
  /// Per attempt of the round that the funnel counts (attempt first_attempt + i, in order): the
  /// faces of the contacts the first stage drew; empty when it drew none (it rejected).
  std::span<const std::vector<std::size_t>> candidate_faces;
  std::span<const Grasp> grasps;  ///< the grasps the round added to the result, in attempt order
};

struct PlannerOptions {
  std::size_t count = 10;          ///< grasps wanted
  std::uint64_t seed = 1;          ///< attempt k draws from Rng::stream(seed, k)
  int threads = 0;                 ///< 0 = all cores
  std::uint64_t max_attempts = 0;  ///< 0 = max(200000, 20000 * count)
  /// Called from the planning thread with (grasps found so far, attempts made) after each round.
  std::function<void(std::size_t, std::uint64_t)> on_progress;
  /// Called from the planning thread after each round, before the next one starts: no attempt
  /// runs meanwhile, so a stage's sampler may change its distribution here, and the rounds'
  /// sizes and contents do not depend on the thread count, so neither does what it learns.
  /// Setting it makes the planner keep each attempt's contact faces.
  std::function<void(const PlannerRound&)> on_round;
  /// Polled from the worker threads before every task of a few attempts (so it must be
  /// thread-safe and cheap, e.g. an atomic flag's load); once it returns true, plan() stops
  /// within those attempts and throws Cancelled (core/cancelled.hpp). A round can run for seconds
  /// on hard objects, so polling once per round would not let a user interrupt promptly.
  std::function<bool()> stop_requested;

  /// max_attempts, or its default for `count`.
  std::uint64_t attempt_limit() const;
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
/// number of threads. The stages are injected (composed by slot in a PlannerPipeline): the
/// grasp-map sampler and the capability filter are new stages, not edits of this loop. The
/// planner resets the candidate before each attempt (GraspCandidate::reset).
class GraspPlanner {
 public:
  /// The first stage must generate the contacts (e.g. ContactGenerationStage).
  explicit GraspPlanner(std::vector<std::shared_ptr<const PlannerStage>> stages);
  explicit GraspPlanner(const PlannerPipeline& pipeline) : GraspPlanner(pipeline.stages()) {}

  PlanResult plan(const PlannerOptions& options) const;
  /// The grasps that attempts [first, last) of `seed` accept, in attempt order, without their
  /// funnels: the same grasps plan() finds among those attempts, so a build can split a plan's
  /// attempts over processes and take the first grasps of the concatenation (grasp maps over
  /// MPI). `threads` and `stop_requested` as in PlannerOptions.
  std::vector<Grasp> run_attempts(std::uint64_t seed, std::uint64_t first, std::uint64_t last,
                                  int threads = 0,
                                  const std::function<bool()>& stop_requested = {}) const;
  const std::vector<std::shared_ptr<const PlannerStage>>& stages() const { return stages_; }

 private:
  std::vector<std::shared_ptr<const PlannerStage>> stages_;
  std::vector<std::size_t> counter_offsets_;  ///< per stage, into AttemptRecord::counts (+ end)
};

}  // namespace graspmap
