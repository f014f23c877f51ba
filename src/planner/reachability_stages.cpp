#include "graspmap/planner/reachability_stages.hpp"

#include <algorithm>
#include <cmath>

#include "graspmap/capability/arm_reachability_oracle.hpp"
#include "graspmap/capability/map_file.hpp"
#include "graspmap/core/error.hpp"

namespace graspmap {

namespace {
struct ArmScratch final : StageScratch {
  IkScratch ik;
};
}  // namespace

CapabilityCheck::CapabilityCheck(std::shared_ptr<const CapabilityMap> map, ArmScene scene,
                                 std::shared_ptr<const HandModel> hand)
    : map_(std::move(map)), scene_(std::move(scene)), hand_(std::move(hand)) {
  if (!map_ || !hand_) throw InputError("the capability check needs a capability map and a hand");
}

ReachPrefilterStage::ReachPrefilterStage(std::shared_ptr<const CapabilityMap> map, ArmScene scene,
                                         const HandModel& hand,
                                         const Eigen::Vector3d& object_centre, double object_radius,
                                         double tolerance)
    : scene_(std::move(scene)) {
  if (!map) throw InputError("the reach prefilter needs a capability map");
  if (!(object_radius >= 0.0) || !std::isfinite(object_radius) || !(tolerance >= 0.0) ||
      !std::isfinite(tolerance))
    throw InputError("the reach prefilter needs a finite object radius and tolerance >= 0");
  reach_ = hand_reach(hand) + tolerance + scene_.flange_in_mount.translation().norm();
  const double edge = map->grid().edge();
  margin_ = 0.5 * edge + 0.5 * std::sqrt(3.0) * edge;
  // Any tested centroid lies within object_radius of the object's centre, and the voxels a
  // candidate can pass with within reach_ + margin_ of its centroid.
  const Eigen::Vector3d centre = scene_.object_in_base * object_centre;
  const double limit = object_radius + reach_ + margin_;
  for (std::size_t v = 0; v < map->size(); ++v) {
    if (map->shape(v).kind == ShapeKind::empty) continue;
    const Eigen::Vector3d c = map->grid().center(v);
    if ((c - centre).norm() <= limit) voxels_.push_back(c);
  }
  // Nearest first: at a reachable place the first voxel usually decides.
  std::sort(voxels_.begin(), voxels_.end(), [&](const auto& a, const auto& b) {
    return (a - centre).squaredNorm() < (b - centre).squaredNorm();
  });
}

bool ReachPrefilterStage::process(GraspCandidate& candidate, StageScratch*, Rng&) const {
  if (candidate.contacts.empty()) return false;
  Eigen::Vector3d g = Eigen::Vector3d::Zero();
  for (const Contact& c : candidate.contacts) g += c.point;
  g /= static_cast<double>(candidate.contacts.size());
  double spread = 0.0;  // mean squared distance from the centroid
  for (const Contact& c : candidate.contacts) spread += (c.point - g).squaredNorm();
  spread /= static_cast<double>(candidate.contacts.size());
  // mean_i |m - c_i|^2 = |m - g|^2 + spread <= reach^2 for a flange position m.
  if (spread > reach_ * reach_) return false;
  const double radius = std::sqrt(reach_ * reach_ - spread) + margin_;
  const double radius2 = radius * radius;
  const Eigen::Vector3d centroid = scene_.object_in_base * g;
  for (const Eigen::Vector3d& v : voxels_)
    if ((v - centroid).squaredNorm() <= radius2) return true;
  return false;
}

ArmIkStage::ArmIkStage(ArmScene scene, std::shared_ptr<const HandModel> hand,
                       std::shared_ptr<const CapabilityMap> audit)
    : scene_(std::move(scene)), hand_(std::move(hand)), audit_(std::move(audit)) {
  if (!scene_.arm || !hand_) throw InputError("the arm check needs an arm and a hand");
}

std::vector<std::string> ArmIkStage::counters() const {
  if (!audit_) return {};
  return {"capability_false_positive", "capability_false_negative"};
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
  const bool reached = candidate.arm_joints.has_value();
  if (audit_ && audit_->reachable(target) != reached) ++candidate.stage_counters[reached ? 1 : 0];
  return reached;
}

PlannerPipeline reachable_pipeline(const PlanningContext& context,
                                   std::shared_ptr<const FaceSampler> sampler,
                                   const ArmScene& scene,
                                   std::shared_ptr<const CapabilityMap> capability,
                                   std::shared_ptr<const CapabilityMap> audit) {
  if (!scene.arm) throw InputError("planning reachable grasps needs an arm");
  if (capability) audit = capability;
  ConfigurationChecks checks;
  if (capability)  // a voxel lookup: before the collision checks
    checks.push_back(std::make_shared<CapabilityCheck>(capability, scene, context.hand));
  PlannerPipeline pipeline = standard_pipeline(context, std::move(sampler), std::move(checks));
  if (capability)
    pipeline.prefilter(std::make_shared<ReachPrefilterStage>(
        std::move(capability), scene, *context.hand, context.mesh->center(), context.mesh->rho(),
        context.setup.configurator.position_tolerance));
  pipeline.check(std::make_shared<ArmIkStage>(scene, context.hand, std::move(audit)));
  return pipeline;
}

std::vector<std::shared_ptr<const PlannerStage>> reachable_stages(
    const PlanningContext& context, std::shared_ptr<const FaceSampler> sampler,
    const ArmScene& scene, std::shared_ptr<const CapabilityMap> capability,
    std::shared_ptr<const CapabilityMap> audit) {
  return reachable_pipeline(context, std::move(sampler), scene, std::move(capability),
                            std::move(audit))
      .stages();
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
