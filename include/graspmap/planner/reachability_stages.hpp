#pragma once

// Stages for a hand on an arm (the paper's section 3): an early palm-pose estimate, the
// capability-map filter that uses it, and the arm's inverse kinematics as the final check.

#include <filesystem>
#include <memory>
#include <vector>

#include "graspmap/capability/capability_map.hpp"
#include "graspmap/hand/hand_configuration.hpp"
#include "graspmap/kinematics/arm_model.hpp"
#include "graspmap/planner/stages.hpp"
#include "graspmap/planner/standard_planner.hpp"

namespace graspmap {

/// Where the object stands for the arm, and how the hand is mounted on the flange.
struct ArmScene {
  std::shared_ptr<const ArmModel> arm;
  Eigen::Isometry3d object_in_base = Eigen::Isometry3d::Identity();
  /// The arm flange's frame in the hand's mounting frame (identity: the mount is the flange).
  Eigen::Isometry3d flange_in_mount = Eigen::Isometry3d::Identity();

  /// The flange frame in the arm's base frame for a palm pose in the object frame.
  Eigen::Isometry3d flange_in_base(const Eigen::Isometry3d& palm_in_object,
                                   const HandModel& hand) const {
    return object_in_base * palm_in_object * hand.mount_in_palm() * flange_in_mount;
  }
};

/// The capability-map test in the fast prefilter (the paper's section 3.1.2). The hand pose is
/// not known yet, so it is estimated cheaply from the contacts (HandConfigurator::
/// estimate_palm_pose: posture-library alignment, no optimisation) for the finger assignments
/// still open (GraspCandidate::open_assignments after the hand prefilter, else all), in the order
/// the hand configuration ranks them (FingerPairFilter::score, ties in drawn order). Assignments
/// whose estimated flange frame the map says is unreachable are closed, until
/// `max_configurations` reachable ones are found: the hand configuration, which tries the
/// best-ranked open ones, then tries exactly those (lower-ranked assignments are left untested:
/// estimating all 24 of a 4-finger hand would cost as much as the quality test). A candidate
/// with no reachable assignment is rejected. After a PalmEstimateStage (candidate.palm_estimate
/// set, assignment fixed) only that estimate is tested. It only filters: grasps it passes are
/// still checked by ArmIkStage.
class CapabilityFilterStage final : public PlannerStage {
 public:
  /// `pairs` ranks the assignments (null: drawn order), as for HandConfigurationStage.
  CapabilityFilterStage(std::shared_ptr<const CapabilityMap> map, ArmScene scene,
                        std::shared_ptr<const HandConfigurator> configurator,
                        FingerAssignment assignment = {},
                        std::shared_ptr<const FingerPairFilter> pairs = nullptr);
  std::string name() const override { return "capability"; }
  std::unique_ptr<StageScratch> make_scratch() const override;
  bool process(GraspCandidate& candidate, StageScratch* scratch, Rng&) const override;

 private:
  bool reachable(const Eigen::Isometry3d& palm_in_object) const {
    return map_->reachable(scene_.flange_in_base(palm_in_object, configurator_->hand()));
  }

  std::shared_ptr<const CapabilityMap> map_;
  ArmScene scene_;
  std::shared_ptr<const HandConfigurator> configurator_;
  std::shared_ptr<const FingerPairFilter> pairs_;
  std::size_t wanted_;  ///< reachable assignments to find (max_configurations)
  std::vector<std::vector<std::size_t>> assignments_;
};

/// The arm's inverse kinematics for the configured hand pose: the grasp is kept only with arm
/// joint angles that put the flange where the hand needs it.
class ArmIkStage final : public PlannerStage {
 public:
  ArmIkStage(ArmScene scene, std::shared_ptr<const HandModel> hand);
  std::string name() const override { return "arm_ik"; }
  std::unique_ptr<StageScratch> make_scratch() const override;
  bool process(GraspCandidate& candidate, StageScratch* scratch, Rng& rng) const override;

 private:
  ArmScene scene_;
  std::shared_ptr<const HandModel> hand_;
};

/// The standard stages for a hand on an arm: with a capability map, the CapabilityFilterStage
/// goes right before the quality stage, i.e. at the end of the cheap prefilters (the paper's
/// "fast prefiltering"); without one, every grasp still reaches the arm check. The ArmIkStage
/// always comes last, so every grasp returned has verified arm joint angles. InputError if
/// `scene` has no arm.
std::vector<std::shared_ptr<const PlannerStage>> reachable_stages(
    const PlanningContext& context, std::shared_ptr<const FaceSampler> sampler,
    const ArmScene& scene, std::shared_ptr<const CapabilityMap> capability);

/// FileError unless `map` (read from `path`) was built for `arm`'s chain and model.
void require_map_for_arm(const std::filesystem::path& path, const CapabilityMap& map,
                         const ArmModel& arm);

/// A bound on the distance from the hand's mounting frame (the flange) to any point a fingertip
/// can touch: what the capability filter's frames can be away from the object's contacts.
double hand_reach(const HandModel& hand);

}  // namespace graspmap
