#include "graspmap/planner/planner_pipeline.hpp"

#include "graspmap/core/error.hpp"

namespace graspmap {

PlannerPipeline& PlannerPipeline::generate(std::shared_ptr<const PlannerStage> stage) {
  return add(StageSlot::Generate, std::move(stage));
}

PlannerPipeline& PlannerPipeline::add(StageSlot slot, std::shared_ptr<const PlannerStage> stage) {
  if (!stage) throw InputError("a planner stage is missing");
  auto& stages = slots_[static_cast<std::size_t>(slot)];
  if (slot == StageSlot::Generate) stages.clear();  // one generator: the first stage
  stages.push_back(std::move(stage));
  return *this;
}

std::vector<std::shared_ptr<const PlannerStage>> PlannerPipeline::stages() const {
  if (slot(StageSlot::Generate).empty())
    throw InputError("a planner pipeline needs a stage that generates the contacts");
  std::vector<std::shared_ptr<const PlannerStage>> all;
  for (const auto& stages : slots_) all.insert(all.end(), stages.begin(), stages.end());
  return all;
}

}  // namespace graspmap
