#pragma once

#include <memory>

#include "graspmap/hand/hand_collision.hpp"
#include "graspmap/hand/hand_configurator.hpp"
#include "graspmap/hand/hand_model.hpp"
#include "graspmap/mesh/distance_field.hpp"
#include "graspmap/mesh/face_sampler.hpp"
#include "graspmap/mesh/surface_locator.hpp"
#include "graspmap/planner/grasp_planner.hpp"
#include "graspmap/planner/hand_aware_generation.hpp"
#include "graspmap/planner/planner_pipeline.hpp"
#include "graspmap/planner/stages.hpp"
#include "graspmap/wrench/object_wrench_space.hpp"
#include "graspmap/wrench/quality.hpp"

namespace graspmap {

/// Revision of the standard pipeline's behaviour: raised whenever a code change alters which
/// grasps it accepts for the same setup and seed (stage order, solver, filters), so caches of
/// planner output (grasp maps) notice the change. 2: finger-pair filter, ranked assignments,
/// block LM with stall detection. 3: the configurator's clearance phase. 4: one start per
/// assignment and four assignments (planner_configurator_options), hand-written small solves.
/// 5: the finger-finger collision check (PlannerSetup::self_collision_check).
inline constexpr int kPlannerRevision = 5;

/// The configurator's options as the planner uses them: one start pose per finger assignment
/// (the configurator's own default is 8). A generate-and-test planner does better to try more
/// assignments of a candidate and more candidates than to refine one assignment from many
/// starts: few of the candidates reaching the configuration yield a grasp, and most of those
/// succeed from the nearest start (docs/BENCHMARKS.md has the measurements).
ConfiguratorOptions planner_configurator_options();

/// Where the pipeline's contact sets come from.
enum class ContactSampling {
  Uniform,  ///< one face per finger from the face sampler: the paper's original planner
  Hand,     ///< HandAwareGenerationStage: an anchor contact and a posture that nearly fits
};
ContactSampling parse_contact_sampling(const std::string& name);  ///< "uniform" or "hand"
std::string to_string(ContactSampling sampling);

struct PlannerSetup;
/// The revision whose grasps `setup` gives: kPlannerRevision, or 4 without the finger-finger
/// check (the only change since), so caches of such setups stay valid.
int planner_revision(const PlannerSetup& setup);

/// Everything the paper's planner (section 2.1) is built from. Defaults are the paper's.
struct PlannerSetup {
  /// The paper's blind contact sampling by default (Tables 1 and 2 compare against it); the
  /// CLI's `plan` defaults to Hand, many times faster per grasp.
  ContactSampling sampling = ContactSampling::Uniform;
  HandAwareOptions hand_aware;  ///< used with ContactSampling::Hand
  FrictionModel friction;       ///< mu 0.5, 8-edge pyramids
  QualityMetric metric = QualityMetric::Ows;
  QualityBackend backend = QualityBackend::Fast;
  GwsNorm gws = GwsNorm::L1;     ///< the GWS of the quality (QualityOptions::gws)
  OwsOptions ows;                ///< 500 surface samples, friction-cone disturbances
  RobustnessOptions robustness;  ///< 3 mm, 4 samples
  ConfiguratorOptions configurator = planner_configurator_options();  ///< 2 mm, 1 start
  FingerAssignment assignment;           ///< which finger touches which contact
  FingerPairFilterOptions finger_pairs;  ///< mu and tolerance are taken from the above
  bool collision_check = true;
  /// With the collision check: links of different fingers must not intersect either
  /// (HandSelfCollision); the configurator then keeps them apart and the hand-aware sampler
  /// proposes them apart. Off by default for now: both samplers rarely find such grasps on
  /// objects large for the hand (the sphere), see docs/BENCHMARKS.md. Off gives the grasps of
  /// planner revision 4.
  bool self_collision_check = false;
  /// The object's signed distance field for the configurator's clearance phase (built when the
  /// collision check is on and configurator.clearance_iterations > 0).
  DistanceFieldOptions distance_field;
};

/// The quality evaluator's options for `setup` (friction, backend, GWS, the planner's metric).
QualityOptions planner_quality_options(const PlannerSetup& setup);

/// The immutable per-object, per-hand models the stages share (built once, reused by many
/// plans, e.g. the original and the grasp-map planner in one benchmark run).
struct PlanningContext {
  std::shared_ptr<const TriangleMesh> mesh;
  std::shared_ptr<const HandModel> hand;
  PlannerSetup setup;
  std::shared_ptr<const QualityEvaluator> evaluator;
  std::shared_ptr<const SurfaceLocator> locator;
  std::shared_ptr<const HandConfigurator> configurator;
  std::shared_ptr<const HandObjectCollision> collision;
  std::shared_ptr<const HandSelfCollision> self_collision;  ///< null when not checked
  std::shared_ptr<const FingerPairFilter> finger_pairs;     ///< ranks finger assignments
  /// The object's distance field: for the configurator's clearance phase and the hand-aware
  /// sampler (null when neither is used).
  std::shared_ptr<const SignedDistanceField> distance_field;

  /// Builds the OWS, the surface locator, the posture library, the collision model (hand shapes on
  /// the locator's faces) and the object's distance field.
  static PlanningContext create(std::shared_ptr<const TriangleMesh> mesh,
                                std::shared_ptr<const HandModel> hand, const PlannerSetup& setup);
};

/// The standard pipeline, by slot: generate (the uniform contact generator drawing faces from
/// `sampler`, uniform per face when null; with ContactSampling::Hand the hand-aware generator,
/// anchor faces from `sampler`), prefilter (cone angles), filter (force closure, robustness and,
/// for the uniform generator, the finger-pair tables; the hand-aware generator's contacts are
/// finger-ordered already), configure (the hand configuration, assignments ranked by the pair
/// filter, with `checks` and then the finger-finger and hand-object collision checks tested on
/// every converged configuration) and score (quality). Callers add their own stages by slot,
/// e.g. reachable_pipeline() a prefilter and an arm check.
PlannerPipeline standard_pipeline(const PlanningContext& context,
                                  std::shared_ptr<const FaceSampler> sampler = nullptr,
                                  ConfigurationChecks checks = {});

/// standard_pipeline(context, sampler, checks).stages().
std::vector<std::shared_ptr<const PlannerStage>> standard_stages(
    const PlanningContext& context, std::shared_ptr<const FaceSampler> sampler = nullptr,
    ConfigurationChecks checks = {});

}  // namespace graspmap
