#pragma once

// Stages for a hand on an arm (the paper's section 3): the capability map as a conservative
// prefilter and as a check of each configured hand, and the arm's inverse kinematics as the
// final check.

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

/// The capability map's test of a configured hand, made inside the hand configuration (a
/// ConfigurationCheck) where the palm pose is known: the flange frame of the converged palm
/// (ArmScene::flange_in_base) must be reachable according to the map (a voxel lookup). A
/// configuration it rejects lets the configurator try its next start and the stage its next finger
/// assignment. It only filters: grasps it passes are still checked by ArmIkStage.
class CapabilityCheck final : public ConfigurationCheck {
 public:
  CapabilityCheck(std::shared_ptr<const CapabilityMap> map, ArmScene scene,
                  std::shared_ptr<const HandModel> hand);
  std::string name() const override { return "capability"; }
  bool accept(const HandConfiguration& configuration, StageScratch*) const override {
    return map_->reachable(scene_.flange_in_base(configuration.palm_in_object, *hand_));
  }

 private:
  std::shared_ptr<const CapabilityMap> map_;
  ArmScene scene_;
  std::shared_ptr<const HandModel> hand_;
};

/// The capability map in the fast prefilter, before quality evaluation: a conservative,
/// position-only test of the contacts. Whatever the hand's posture, its flange lies within
/// `reach` = hand_reach() + the configurator's tolerance + |flange_in_mount| of every contact,
/// so in the intersection of those balls, which lies in the ball about the contacts' centroid g
/// of radius sqrt(reach^2 - s^2) (s^2 the contacts' mean squared distance from g). The map looks
/// a flange frame up in the voxel containing p + (edge/2) z; the candidate is rejected when no
/// voxel with any reachable direction has its centre within that radius + edge/2 + the voxel's
/// half diagonal of g. So it never rejects a candidate that has a configuration the map (and
/// hence the CapabilityCheck) would accept; it removes candidates only where the object's whole
/// surroundings are out of the arm's reach. The nonempty voxels near the object are listed once
/// at construction (the scene is fixed), so a test scans a short list.
class ReachPrefilterStage final : public PlannerStage {
 public:
  /// `object_radius`: bounds the distance of any contact from `object_centre` (object frame).
  /// `tolerance`: how far a contact may be from the fingertip point (the configurator's).
  ReachPrefilterStage(std::shared_ptr<const CapabilityMap> map, ArmScene scene,
                      const HandModel& hand, const Eigen::Vector3d& object_centre,
                      double object_radius, double tolerance);
  std::string name() const override { return "prefilter_reach"; }
  bool process(GraspCandidate& candidate, StageScratch*, Rng&) const override;
  /// Nonempty voxels within reach of the object (none: every candidate is rejected).
  std::size_t candidate_voxels() const { return voxels_.size(); }

 private:
  ArmScene scene_;
  double reach_;                         ///< bound on the flange's distance from any contact
  double margin_;                        ///< edge/2 (query offset) + the voxel's half diagonal
  std::vector<Eigen::Vector3d> voxels_;  ///< centres of nonempty voxels near the object, base
};

/// The arm's inverse kinematics for the configured hand pose: the grasp is kept only with arm
/// joint angles that put the flange where the hand needs it. With an `audit` map, it also counts
/// where that capability map disagrees with the IK on the hands it tests (counters
/// "capability_false_positive": the map says reachable, the IK finds no solution;
/// "capability_false_negative": the other way round); the audit changes no result.
class ArmIkStage final : public PlannerStage {
 public:
  ArmIkStage(ArmScene scene, std::shared_ptr<const HandModel> hand,
             std::shared_ptr<const CapabilityMap> audit = nullptr);
  std::string name() const override { return "arm_ik"; }
  std::vector<std::string> counters() const override;
  std::unique_ptr<StageScratch> make_scratch() const override;
  bool process(GraspCandidate& candidate, StageScratch* scratch, Rng& rng) const override;

 private:
  ArmScene scene_;
  std::shared_ptr<const HandModel> hand_;
  std::shared_ptr<const CapabilityMap> audit_;
};

/// The standard pipeline for a hand on an arm: with a capability map, the ReachPrefilterStage
/// in the prefilter slot (the paper's "fast prefiltering", before force closure) and the
/// CapabilityCheck inside the hand configuration, before its collision checks; without one,
/// every grasp still reaches the arm check. The ArmIkStage takes the check slot, so every grasp
/// returned has verified arm joint angles; it audits `capability` (or, without one, `audit`:
/// e.g. the map the original planner is compared against) against the IK. InputError if `scene`
/// has no arm.
PlannerPipeline reachable_pipeline(const PlanningContext& context,
                                   std::shared_ptr<const FaceSampler> sampler,
                                   const ArmScene& scene,
                                   std::shared_ptr<const CapabilityMap> capability,
                                   std::shared_ptr<const CapabilityMap> audit = nullptr);

/// reachable_pipeline(...).stages().
std::vector<std::shared_ptr<const PlannerStage>> reachable_stages(
    const PlanningContext& context, std::shared_ptr<const FaceSampler> sampler,
    const ArmScene& scene, std::shared_ptr<const CapabilityMap> capability,
    std::shared_ptr<const CapabilityMap> audit = nullptr);

/// FileError unless `map` (read from `path`) was built for `arm`'s chain and model.
void require_map_for_arm(const std::filesystem::path& path, const CapabilityMap& map,
                         const ArmModel& arm);

/// A bound on the distance from the hand's mounting frame (the flange) to any point a fingertip
/// can touch: what the capability filter's frames can be away from the object's contacts.
double hand_reach(const HandModel& hand);

}  // namespace graspmap
