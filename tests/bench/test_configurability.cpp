// The configurability benchmark: the exhaustive search finds every candidate the planner
// configured, and every hand it reports passes the planner tests' independent re-verification.
#include "graspmap/bench/configurability_benchmark.hpp"

#include <gtest/gtest.h>

#include "grasp_verifier.hpp"
#include "graspmap/core/error.hpp"
#include "graspmap/mesh/mesh_io.hpp"
#include "test_support.hpp"

namespace graspmap {
namespace {

TEST(Configurability, ExhaustiveSearchContainsThePlannersHandsAndTheyVerify) {
  ConfigurabilityOptions options;
  options.object = "sphere";
  options.candidates = test::scaled_count(60, 3);
  options.starts = 2;
  const ConfigurabilityResult result = run_configurability_benchmark(options);
  ASSERT_EQ(result.candidates, options.candidates);
  EXPECT_EQ(result.assignments, 24u);
  EXPECT_GE(result.attempts, result.candidates);
  // The exhaustive search repeats the planner's starts, so it loses none of its hands.
  EXPECT_EQ(result.planner_only, 0u);
  EXPECT_GE(result.exhaustive_configured, result.planner_configured);
  EXPECT_GT(result.exhaustive_configured, 0u) << "the sphere has configurable candidates";
  EXPECT_GE(result.exhaustive_successes, result.exhaustive_configured);
  EXPECT_EQ(result.exhaustive_calls, result.candidates * result.assignments);
  EXPECT_LE(result.strict_pairs_admitted, result.candidates);
  ASSERT_EQ(result.configured_hands.size(), result.exhaustive_configured);

  const auto mesh = std::make_shared<const TriangleMesh>(load_object("sphere").mesh);
  const auto hand = HandModel::load_default();
  const PlanningContext context = PlanningContext::create(mesh, hand, options.setup);
  const QualityEvaluator reference = test::reference_evaluator(context);
  QualityWorkspace workspace;
  for (std::size_t k = 0; k < result.configured_hands.size(); ++k) {
    Grasp grasp;
    grasp.contacts = result.configured_contacts[k];
    grasp.hand = result.configured_hands[k];
    // Quality is not what this benchmark measures: take the reference's value so that the
    // verifier checks force closure, the fingertips, the joint limits and the collisions.
    grasp.quality = reference.evaluate(grasp.contacts, workspace).ows;
    grasp.robust_quality = grasp.quality;
    test::verify_grasp(grasp, *mesh, *hand, reference, *context.locator, {});
  }
}

TEST(Configurability, OutOfRangeOptionsAreRefused) {
  ConfigurabilityOptions options;
  options.candidates = 0;
  EXPECT_THROW(options.validate(), InputError);
  options.candidates = 10;
  options.starts = 0;
  EXPECT_THROW(options.validate(), InputError);
  options.starts = 1;
  options.object = "no_such_object.ply";
  EXPECT_THROW(run_configurability_benchmark(options), Error);
}

}  // namespace
}  // namespace graspmap
