#include "graspmap/planner/reachability_stages.hpp"

#include <algorithm>

#include "graspmap/capability/arm_reachability_oracle.hpp"
#include "graspmap/capability/map_file.hpp"
#include "graspmap/core/error.hpp"

namespace graspmap {

namespace {
struct ArmScratch final : StageScratch {
  IkScratch ik;
};
struct EstimateScratch final : StageScratch {
  ConfiguratorScratch configurator;
  std::vector<Contact> assigned;
  std::vector<std::pair<double, std::uint16_t>> ranked;  ///< (-score, assignment)
};
}  // namespace

CapabilityFilterStage::CapabilityFilterStage(std::shared_ptr<const CapabilityMap> map,
                                             ArmScene scene,
                                             std::shared_ptr<const HandConfigurator> configurator,
                                             FingerAssignment assignment,
                                             std::shared_ptr<const FingerPairFilter> pairs)
    : map_(std::move(map)),
      scene_(std::move(scene)),
      configurator_(std::move(configurator)),
      pairs_(std::move(pairs)) {
  if (!map_ || !configurator_)
    throw InputError("the capability filter needs a capability map and a hand configurator");
  if (assignment.max_configurations < 1) throw InputError("max_configurations must be at least 1");
  wanted_ = static_cast<std::size_t>(assignment.max_configurations);
  assignments_ = finger_assignments(configurator_->hand().num_fingers(), assignment);
}

std::unique_ptr<StageScratch> CapabilityFilterStage::make_scratch() const {
  return std::make_unique<EstimateScratch>();
}

bool CapabilityFilterStage::process(GraspCandidate& candidate, StageScratch* scratch, Rng&) const {
  if (candidate.palm_estimate) return reachable(*candidate.palm_estimate);
  auto& state = *static_cast<EstimateScratch*>(scratch);
  // The open assignments (all of them when no prefilter screened any) in the configuration's
  // ranking. The contacts keep their drawn order, so indices stay those of finger_assignments().
  state.ranked.clear();
  const auto assign = [&](std::uint16_t k) {
    const auto& order = assignments_[k];
    state.assigned.resize(order.size());
    for (std::size_t finger = 0; finger < order.size(); ++finger)
      state.assigned[finger] = candidate.contacts[order[finger]];
  };
  const auto add = [&](std::uint16_t k) {
    double key = 0.0;
    if (pairs_) {
      assign(k);
      key = -pairs_->score(state.assigned);
    }
    state.ranked.emplace_back(key, k);
  };
  if (candidate.assignments_screened) {
    for (const std::uint16_t k : candidate.open_assignments) add(k);
  } else {
    for (std::size_t k = 0; k < assignments_.size(); ++k) add(static_cast<std::uint16_t>(k));
  }
  std::stable_sort(state.ranked.begin(), state.ranked.end(),
                   [](const auto& a, const auto& b) { return a.first < b.first; });
  candidate.open_assignments.clear();
  std::size_t found = 0;
  for (const auto& [key, k] : state.ranked) {
    if (found < wanted_) {
      assign(k);
      const auto palm = configurator_->estimate_palm_pose(state.assigned, state.configurator);
      if (!palm || !reachable(*palm)) continue;  // closed
      ++found;
    }
    candidate.open_assignments.push_back(k);  // reachable, or ranked below the ones tried
  }
  candidate.assignments_screened = true;
  return found > 0;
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

std::vector<std::shared_ptr<const PlannerStage>> reachable_stages(
    const PlanningContext& context, std::shared_ptr<const FaceSampler> sampler,
    const ArmScene& scene, std::shared_ptr<const CapabilityMap> capability) {
  if (!scene.arm) throw InputError("planning reachable grasps needs an arm");
  auto stages = standard_stages(context, std::move(sampler));
  if (capability) {
    // Found by type, not by name or position, so new standard prefilters stay in front of it.
    const auto quality = std::find_if(stages.begin(), stages.end(), [](const auto& stage) {
      return dynamic_cast<const QualityStage*>(stage.get()) != nullptr;
    });
    if (quality == stages.end()) throw Error("the standard pipeline has no quality stage");
    stages.insert(quality, std::make_shared<CapabilityFilterStage>(
                               std::move(capability), scene, context.configurator,
                               context.setup.assignment, context.finger_pairs));
  }
  stages.push_back(std::make_shared<ArmIkStage>(scene, context.hand));
  return stages;
}

void require_map_for_arm(const std::filesystem::path& path, const CapabilityMap& map,
                         const ArmModel& arm) {
  // The label is not compared (only the model hash and the chain's links are).
  require_same_arm(path, map.header(), ArmReachabilityOracle(arm, "").description());
}

double hand_reach(const HandModel& hand) {
  const Eigen::Vector3d mount = hand.mount_in_palm().translation();
  double reach = 0.0;
  for (std::size_t f = 0; f < hand.num_fingers(); ++f)
    reach = std::max(reach, (hand.reach_center(f) - mount).norm() + hand.reach_radius(f));
  return reach;
}

}  // namespace graspmap
