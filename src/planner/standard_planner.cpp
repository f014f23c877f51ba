#include "graspmap/planner/standard_planner.hpp"

#include <algorithm>
#include <optional>

#include "graspmap/core/error.hpp"
#include "graspmap/core/setup_profile.hpp"
#include "graspmap/hand/clearance_proxies.hpp"

namespace graspmap {

ContactSampling parse_contact_sampling(const std::string& name) {
  if (name == "uniform") return ContactSampling::Uniform;
  if (name == "hand") return ContactSampling::Hand;
  throw InputError("unknown contact sampler '" + name + "' (use hand or uniform)");
}

std::string to_string(ContactSampling sampling) {
  return sampling == ContactSampling::Hand ? "hand" : "uniform";
}

ConfiguratorOptions planner_configurator_options() {
  ConfiguratorOptions options;
  options.starts = 1;
  return options;
}

QualityOptions planner_quality_options(const PlannerSetup& setup) {
  QualityOptions quality;
  quality.friction = setup.friction;
  quality.backend = setup.backend;
  quality.gws = setup.gws;
  quality.metrics.epsilon = setup.metric == QualityMetric::Epsilon;
  quality.metrics.ows = setup.metric == QualityMetric::Ows;
  return quality;
}

PlanningContext PlanningContext::create(std::shared_ptr<const TriangleMesh> mesh,
                                        std::shared_ptr<const HandModel> hand,
                                        const PlannerSetup& setup) {
  if (!mesh || !hand) throw InputError("planning needs an object mesh and a hand");
  setup.friction.validate();
  setup.hand_aware.validate();
  PlanningContext context;
  context.mesh = mesh;
  context.hand = hand;
  context.setup = setup;
  std::optional<SetupStep> step(std::in_place, "OWS samples");
  context.evaluator = std::make_shared<const QualityEvaluator>(
      QualityEvaluator::for_object(*mesh, planner_quality_options(setup), setup.ows));
  step.emplace("surface locator");
  context.locator = std::make_shared<const SurfaceLocator>(*mesh);
  step.reset();
  ConfiguratorOptions configurator = setup.configurator;
  configurator.mu = setup.friction.mu;
  // The configurator keeps fingers apart when the plan checks that they are.
  configurator.separate_fingers = setup.collision_check && setup.self_collision_check;
  const bool clearance = setup.collision_check && configurator.clearance_iterations > 0;
  if (clearance || setup.sampling == ContactSampling::Hand) {
    // The field is clamped at its band: a link proxy larger than the band would look cut into
    // the object wherever it is (the Allegro's palm proxies are 2 cm, the default band 1.5 cm),
    // so the band grows to cover the largest proxy, its margin and one node spacing.
    DistanceFieldOptions field = setup.distance_field;
    step.emplace("hand clearance proxies");  // reads the hand's link meshes
    double largest = 0.0;
    for (const ClearanceProxy& proxy : clearance_proxies(*hand))
      largest = std::max(largest, proxy.radius);
    if (largest > field.band) field.band = largest + configurator.clearance_margin + field.spacing;
    step.emplace("distance field");
    context.distance_field = std::make_shared<const SignedDistanceField>(*context.locator, field);
    step.reset();
  }
  step.emplace("hand configurator (posture library)");
  context.configurator = std::make_shared<const HandConfigurator>(
      hand, configurator, clearance ? context.distance_field : nullptr);
  FingerPairFilterOptions pairs = setup.finger_pairs;
  pairs.mu = setup.friction.mu;
  pairs.position_tolerance = configurator.position_tolerance;
  step.emplace("finger-pair tables");
  context.finger_pairs = std::make_shared<const FingerPairFilter>(*hand, pairs);
  if (setup.collision_check) {
    step.emplace("collision shapes");
    context.collision = std::make_shared<const HandObjectCollision>(hand, context.locator);
  }
  if (setup.collision_check && setup.self_collision_check) {
    step.emplace("self-collision shapes");
    context.self_collision = std::make_shared<const HandSelfCollision>(hand);
  }
  return context;
}

int planner_revision(const PlannerSetup& setup) {
  return setup.collision_check && setup.self_collision_check ? kPlannerRevision : 4;
}

PlannerPipeline standard_pipeline(const PlanningContext& context,
                                  std::shared_ptr<const FaceSampler> sampler,
                                  ConfigurationChecks checks) {
  if (!sampler) sampler = std::make_shared<const UniformFaceSampler>(*context.mesh);
  // The self-collision first: a few shape pairs, most a bounding-ball test apart.
  if (context.self_collision)
    checks.push_back(std::make_shared<SelfCollisionCheck>(context.self_collision));
  if (context.collision) checks.push_back(std::make_shared<CollisionCheck>(context.collision));
  const bool hand_aware = context.setup.sampling == ContactSampling::Hand;
  PlannerPipeline pipeline;
  if (hand_aware)
    pipeline.generate(std::make_shared<HandAwareGenerationStage>(
        context.mesh, context.locator, context.distance_field, std::move(sampler),
        context.configurator, *context.evaluator, context.setup.hand_aware));
  else
    pipeline.generate(std::make_shared<ContactGenerationStage>(context.mesh, std::move(sampler),
                                                               context.hand->num_fingers()));
  pipeline.prefilter(std::make_shared<ConeAnglePrefilterStage>(context.setup.friction.mu));
  pipeline.filter(std::make_shared<ForceClosureStage>(context.evaluator));
  // Robustness before hand configuration: it rejects a good share of the force-closure
  // candidates on thin rims (docs/BENCHMARKS.md), each of which would otherwise cost several
  // times its price in failed configurations.
  pipeline.filter(std::make_shared<RobustnessStage>(context.evaluator, context.locator,
                                                    context.setup.robustness));
  // The finger-pair tables last among the tests of the contacts: with the default hand they
  // rarely reject (what they are for is the open assignments the configuration ranks), and
  // they cost more than the force-closure test, which rejects most candidates on some objects.
  if (!hand_aware)
    pipeline.filter(
        std::make_shared<HandPairPrefilterStage>(context.finger_pairs, context.setup.assignment));
  // The collision checks run inside the configuration, so no collision stage follows it.
  pipeline.configure(std::make_shared<HandConfigurationStage>(
      context.configurator, context.setup.assignment, std::move(checks), context.finger_pairs));
  pipeline.score(std::make_shared<QualityStage>(context.evaluator, context.setup.metric));
  return pipeline;
}

std::vector<std::shared_ptr<const PlannerStage>> standard_stages(
    const PlanningContext& context, std::shared_ptr<const FaceSampler> sampler,
    ConfigurationChecks checks) {
  return standard_pipeline(context, std::move(sampler), std::move(checks)).stages();
}

}  // namespace graspmap
