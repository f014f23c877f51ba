#pragma once

#include <memory>
#include <string>
#include <vector>

#include "graspmap/core/random.hpp"
#include "graspmap/planner/grasp_candidate.hpp"

namespace graspmap {

/// Per-thread scratch memory of one stage (its "data" in the model/data split).
class StageScratch {
 public:
  virtual ~StageScratch() = default;
};

/// One step of the generate-and-test pipeline. A stage is an immutable model shared by all
/// threads; everything it mutates lives in the candidate or in its own StageScratch, which the
/// planner creates once per thread with make_scratch(). Stages draw randomness only from the
/// attempt's stream, so results do not depend on the thread that runs them.
class PlannerStage {
 public:
  virtual ~PlannerStage() = default;
  /// Short name for the funnel, e.g. "quality".
  virtual std::string name() const = 0;
  virtual std::unique_ptr<StageScratch> make_scratch() const { return nullptr; }
  /// Names of the events the stage counts per attempt (at most kMaxStageCounters), e.g. the
  /// configurations a check inside the hand configuration rejected. The stage adds to
  /// GraspCandidate::stage_counters[i] for counters()[i]; the planner sums them into the funnel
  /// (StageCount::counters) like its in/out counts.
  virtual std::vector<std::string> counters() const { return {}; }
  /// Updates the candidate; false rejects it (later stages do not see it).
  virtual bool process(GraspCandidate& candidate, StageScratch* scratch, Rng& rng) const = 0;
};

}  // namespace graspmap
