#include <gtest/gtest.h>

#include "graspmap/core/error.hpp"
#include "graspmap/hand/hand_collision.hpp"
#include "graspmap/mesh/builtin_objects.hpp"
#include "graspmap/planner/standard_planner.hpp"
#include "test_support.hpp"

namespace graspmap {
namespace {

// Contact sets the hand can reach on the mug (configured without the collision check) are
// configured again with the collision check as the accept callback, once without and once with
// the clearance phase. On thin-walled objects most first solutions cut into the walls; the
// clearance phase must turn some of them into collision-free hands, and every hand it returns
// must pass the exact (FCL) check.
TEST(ClearancePhase, FreesHandsThatCutIntoTheMug) {
  const auto mesh = std::make_shared<const TriangleMesh>(make_builtin_object("mug"));
  const auto hand = HandModel::load_default();
  PlannerSetup free_setup;
  free_setup.collision_check = false;
  const PlanningContext free_context = PlanningContext::create(mesh, hand, free_setup);
  PlannerOptions options;
  options.count = 120;  // also under the sanitizers: fewer leave too few collision-free hands
  options.seed = 9;
  options.threads = 2;
  const PlanResult reachable = GraspPlanner(standard_stages(free_context)).plan(options);
  ASSERT_EQ(reachable.grasps.size(), options.count);

  const HandObjectCollision collision(hand, *mesh);
  const auto field = std::make_shared<const SignedDistanceField>(*mesh);
  const HandConfigurator plain(hand, free_setup.configurator);
  const HandConfigurator clearing(hand, free_setup.configurator, field);
  ConfiguratorScratch scratch;
  CollisionScratch collision_scratch;
  const auto collision_free = [&](const HandConfiguration& configuration) {
    return !collision.in_collision(configuration, collision_scratch);
  };
  int plain_free = 0, clearing_free = 0, first_colliding = 0;
  for (const Grasp& grasp : reachable.grasps) {
    if (collision.in_collision(grasp.hand, collision_scratch)) ++first_colliding;
    Rng rng_plain(grasp.attempt), rng_clearing(grasp.attempt);
    if (plain.configure(grasp.contacts, scratch, rng_plain, collision_free)) ++plain_free;
    if (const auto configured =
            clearing.configure(grasp.contacts, scratch, rng_clearing, collision_free)) {
      ++clearing_free;
      EXPECT_FALSE(collision.in_collision(*configured, collision_scratch));
      EXPECT_LE(configured->max_position_error, free_setup.configurator.position_tolerance);
    }
  }
  // The premise: most reachable contact sets' first hands collide with the mug.
  EXPECT_GT(first_colliding, static_cast<int>(options.count) / 2);
  EXPECT_GT(clearing_free, plain_free)
      << "without " << plain_free << ", with " << clearing_free << " of " << options.count;
}

TEST(ClearancePhase, OptionsAreValidated) {
  const auto hand = HandModel::load_default();
  ConfiguratorOptions options;
  options.clearance_margin = -0.001;
  EXPECT_THROW(HandConfigurator(hand, options), InputError);
  options = {};
  options.clearance_weight = 0.0;
  EXPECT_THROW(HandConfigurator(hand, options), InputError);
  options = {};
  options.clearance_iterations = -1;
  EXPECT_THROW(HandConfigurator(hand, options), InputError);
}

}  // namespace
}  // namespace graspmap
