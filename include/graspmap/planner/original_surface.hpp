#pragma once

// Planning on a simplified copy of a mesh (mesh/mesh_simplification.hpp) and reporting grasps on
// the original: the last stage of such a plan moves every contact onto the original surface and
// tests the grasp again there.

#include <memory>
#include <string>
#include <vector>

#include "graspmap/hand/hand_collision.hpp"
#include "graspmap/hand/hand_model.hpp"
#include "graspmap/mesh/surface_locator.hpp"
#include "graspmap/planner/planner_stage.hpp"
#include "graspmap/planner/stages.hpp"
#include "graspmap/planner/standard_planner.hpp"
#include "graspmap/wrench/quality.hpp"

namespace graspmap {

/// The models of the original mesh that the re-verification needs, built like a
/// PlanningContext's (same quality options, OWS, collision model) but without the posture
/// library, the finger-pair tables or the distance field, which only the search needs: the
/// cost of the set-up on the original stays linear in its faces.
struct OriginalSurface {
  std::shared_ptr<const TriangleMesh> mesh;
  std::shared_ptr<const QualityEvaluator> evaluator;
  std::shared_ptr<const SurfaceLocator> locator;
  std::shared_ptr<const HandObjectCollision> collision;  ///< null when setup.collision_check is off

  static OriginalSurface create(std::shared_ptr<const TriangleMesh> mesh,
                                std::shared_ptr<const HandModel> hand, const PlannerSetup& setup);
};

/// Score slot, after the quality (add it last): the grasp found on the simplified copy, moved to
/// the original and accepted only if it holds there. Each contact goes to the point of the
/// original surface nearest to where its fingertip sphere touches the copy, with that face's
/// normal; then, in this order (the first failure rejects and is
/// counted):
///  - "fingertip_rejected": the sphere (its centre by the finger chains' forward kinematics)
///    does not touch its new contact within the configurator's
///    position_tolerance (centre - radius * normal against the contact, the configurator's own
///    rule), or its pad leaves the friction cone of the original normal;
///  - "force_closure_rejected", "robustness_rejected": force closure of the moved contacts, and
///    of the robustness stage's perturbed sets on the original surface (same options);
///  - "collision_rejected": the hand against the original mesh (fingertip patches at the moved
///    contacts excepted), when the plan checks collisions.
/// The accepted grasp's contacts, fingertip points and quality (`quality`, `robust_quality`) are
/// the original's: what the planner reports is true of the original mesh.
class OriginalSurfaceStage final : public PlannerStage {
 public:
  OriginalSurfaceStage(OriginalSurface original, std::shared_ptr<const HandModel> hand,
                       const PlannerSetup& setup);
  std::string name() const override { return "original_surface"; }
  std::unique_ptr<StageScratch> make_scratch() const override;
  std::vector<std::string> counters() const override;
  bool process(GraspCandidate& candidate, StageScratch* scratch, Rng& rng) const override;

 private:
  bool fingertips_touch(GraspCandidate& candidate) const;

  OriginalSurface original_;
  std::shared_ptr<const HandModel> hand_;
  double position_tolerance_;
  double cone_angle_;
  ForceClosureStage force_closure_;
  RobustnessStage robustness_;
  QualityStage quality_;
};

}  // namespace graspmap
