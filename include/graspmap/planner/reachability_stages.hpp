#pragma once

// Stages for a hand on an arm (the paper's section 3): an early palm-pose estimate, the
// capability-map filter that uses it, and the arm's inverse kinematics as the final check.

#include <memory>

#include "graspmap/capability/capability_map.hpp"
#include "graspmap/hand/hand_configuration.hpp"
#include "graspmap/kinematics/arm_model.hpp"
#include "graspmap/planner/stages.hpp"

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

/// The capability-map test of the estimated palm pose (after PalmEstimateStage). It only filters:
/// grasps it passes are still checked by ArmIkStage.
class CapabilityFilterStage final : public PlannerStage {
 public:
  CapabilityFilterStage(std::shared_ptr<const CapabilityMap> map, ArmScene scene,
                        std::shared_ptr<const HandModel> hand);
  std::string name() const override { return "capability"; }
  bool process(GraspCandidate& candidate, StageScratch*, Rng&) const override;

 private:
  std::shared_ptr<const CapabilityMap> map_;
  ArmScene scene_;
  std::shared_ptr<const HandModel> hand_;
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

}  // namespace graspmap
