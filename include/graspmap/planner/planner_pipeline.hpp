#pragma once

#include <array>
#include <cstddef>
#include <memory>
#include <vector>

#include "graspmap/planner/planner_stage.hpp"

namespace graspmap {

/// The places a stage can take in the generate-and-test pipeline, in the order attempts pass
/// them (the split of MoveIt Grasps into generator, filters and scorer, with the hand
/// configuration between the tests of the contacts and those of the configured hand).
enum class StageSlot : std::size_t {
  Generate,   ///< draws the contacts (exactly one stage)
  Prefilter,  ///< cheap necessary conditions on the contacts (cone angles, the arm's reach)
  Filter,     ///< tests of the contact set: force closure, robustness, the finger-pair tables
  Configure,  ///< finds the hand configuration (its ConfigurationChecks run inside it)
  Check,      ///< tests of the configured hand (e.g. the arm's inverse kinematics)
  Score,      ///< measures what only accepted grasps need (the quality)
};
inline constexpr std::size_t kStageSlots = 6;

/// Composes a pipeline by slot, so that a stage added later (the capability prefilter, an arm
/// check) goes where it belongs without knowing the other stages or their positions. Within a
/// slot, stages run in the order they were added.
class PlannerPipeline {
 public:
  /// Sets the Generate slot's stage (replacing one set before).
  PlannerPipeline& generate(std::shared_ptr<const PlannerStage> stage);
  PlannerPipeline& prefilter(std::shared_ptr<const PlannerStage> stage) {
    return add(StageSlot::Prefilter, std::move(stage));
  }
  PlannerPipeline& filter(std::shared_ptr<const PlannerStage> stage) {
    return add(StageSlot::Filter, std::move(stage));
  }
  PlannerPipeline& configure(std::shared_ptr<const PlannerStage> stage) {
    return add(StageSlot::Configure, std::move(stage));
  }
  PlannerPipeline& check(std::shared_ptr<const PlannerStage> stage) {
    return add(StageSlot::Check, std::move(stage));
  }
  PlannerPipeline& score(std::shared_ptr<const PlannerStage> stage) {
    return add(StageSlot::Score, std::move(stage));
  }
  /// Appends `stage` to `slot` (for Generate: sets it). InputError for a null stage.
  PlannerPipeline& add(StageSlot slot, std::shared_ptr<const PlannerStage> stage);

  /// The stages of one slot, in the order added.
  const std::vector<std::shared_ptr<const PlannerStage>>& slot(StageSlot slot) const {
    return slots_[static_cast<std::size_t>(slot)];
  }
  /// All stages in slot order, for GraspPlanner. InputError without a Generate stage.
  std::vector<std::shared_ptr<const PlannerStage>> stages() const;

 private:
  std::array<std::vector<std::shared_ptr<const PlannerStage>>, kStageSlots> slots_;
};

}  // namespace graspmap
