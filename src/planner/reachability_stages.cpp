#include "graspmap/planner/reachability_stages.hpp"

#include "graspmap/core/error.hpp"

namespace graspmap {

namespace {
struct ArmScratch final : StageScratch {
  IkScratch ik;
};
}  // namespace

CapabilityFilterStage::CapabilityFilterStage(std::shared_ptr<const CapabilityMap> map,
                                             ArmScene scene, std::shared_ptr<const HandModel> hand)
    : map_(std::move(map)), scene_(std::move(scene)), hand_(std::move(hand)) {
  if (!map_ || !hand_) throw InputError("the capability filter needs a capability map and a hand");
}

bool CapabilityFilterStage::process(GraspCandidate& candidate, StageScratch*, Rng&) const {
  if (!candidate.palm_estimate)
    throw Error("the capability filter needs a palm estimate stage before it");
  return map_->reachable(scene_.flange_in_base(*candidate.palm_estimate, *hand_));
}

ArmIkStage::ArmIkStage(ArmScene scene, std::shared_ptr<const HandModel> hand)
    : scene_(std::move(scene)), hand_(std::move(hand)) {
  if (!scene_.arm || !hand_) throw InputError("the arm check needs an arm and a hand");
}

std::unique_ptr<StageScratch> ArmIkStage::make_scratch() const {
  return std::make_unique<ArmScratch>();
}

bool ArmIkStage::process(GraspCandidate& candidate, StageScratch* scratch, Rng& rng) const {
  if (!candidate.hand) throw Error("the arm check needs a configured hand before it");
  auto& ik = static_cast<ArmScratch*>(scratch)->ik;
  ik.reseed(Rng::stream(rng.next(), 0));  // numeric restarts draw from the attempt's stream
  const Eigen::Isometry3d target = scene_.flange_in_base(candidate.hand->palm_in_object, *hand_);
  candidate.arm_joints = scene_.arm->solver().solve(target, ik);
  return candidate.arm_joints.has_value();
}

}  // namespace graspmap
