// Learned sampler weights (`map tune`, tune_grasp_map_sampler) and tuned parameters in map files.
#include "graspmap/grasp_map/sampler_tuning.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "graspmap/core/error.hpp"
#include "graspmap/grasp_map/grasp_map_builder.hpp"
#include "graspmap/grasp_map/grasp_map_file.hpp"
#include "graspmap/grasp_map/grasp_map_sampler.hpp"
#include "graspmap/mesh/builtin_objects.hpp"
#include "graspmap/planner/grasp_diversity.hpp"
#include "graspmap_fixtures.hpp"
#include "test_support.hpp"

namespace graspmap {
namespace {

namespace fs = std::filesystem;

/// The mug with the hand-aware sampler, as `plan` and `map tune` plan by default.
const PlanningContext& mug_context() {
  static const PlanningContext context = [] {
    PlannerSetup setup;
    setup.sampling = ContactSampling::Hand;
    return PlanningContext::create(std::make_shared<const TriangleMesh>(make_builtin_object("mug")),
                                   HandModel::load_default(), setup);
  }();
  return context;
}

const GraspMap& mug_map() {
  static const GraspMap map = [] {
    GraspMapBuildOptions options;
    options.grasps = 60;
    options.seed = 5;
    return build_grasp_map(mug_context(), options);
  }();
  return map;
}

GraspMapSamplerOptions tuned_example() {
  GraspMapSamplerOptions o;
  o.theta_max_quality = 13.5;
  o.theta_frequency = 0.25;
  o.theta_mean_quality = 6.125;
  o.frequency_feature = FrequencyFeature::PerUnitArea;
  o.floor = 0.0625;
  o.min_perplexity = 0.3;
  o.smoothing_rings = 2;
  return o;
}

TEST(TunedSamplerFile, RoundTripsAndMergeDropsIt) {
  const TriangleMesh mesh = test::grid_mesh(6);
  GraspMap map = test::random_map(mesh, 20, 3);
  const fs::path dir = test::temp_dir("tuned_sampler_file");
  save_grasp_map(map, dir / "plain.h5");
  EXPECT_FALSE(load_grasp_map(dir / "plain.h5").tuned_sampler().has_value());

  map.set_tuned_sampler(tuned_example());
  save_grasp_map(map, dir / "tuned.h5");
  const GraspMap loaded = load_grasp_map(dir / "tuned.h5");
  ASSERT_TRUE(loaded.tuned_sampler().has_value());
  EXPECT_EQ(*loaded.tuned_sampler(), tuned_example());
  EXPECT_EQ(loaded, map);

  GraspMap merged = loaded;
  merged.merge(test::random_map(mesh, 10, 77));
  EXPECT_FALSE(merged.tuned_sampler().has_value())
      << "a merge changes the statistics the parameters were tuned on";
}

TEST(TunedSamplerFile, InvalidParametersAreRefused) {
  const TriangleMesh mesh = test::grid_mesh(4);
  GraspMap map = test::random_map(mesh, 5, 1);
  GraspMapSamplerOptions bad = tuned_example();
  bad.theta_frequency = std::nan("");
  EXPECT_THROW(map.set_tuned_sampler(bad), InputError);
  bad = tuned_example();
  bad.floor = 1.5;
  EXPECT_THROW(map.set_tuned_sampler(bad), InputError);
  EXPECT_FALSE(map.tuned_sampler().has_value());
}

TEST(SamplerTuning, OptionsOutOfRangeAreRefused) {
  const GraspMapSamplerOptions start;
  SamplerTuningOptions options;
  options.evaluations = 0;
  EXPECT_THROW(tune_grasp_map_sampler(mug_context(), mug_map(), start, options), InputError);
  options = {};
  options.population = 1;
  EXPECT_THROW(tune_grasp_map_sampler(mug_context(), mug_map(), start, options), InputError);
  options = {};
  options.min_cluster_ratio = std::nan("");
  EXPECT_THROW(tune_grasp_map_sampler(mug_context(), mug_map(), start, options), InputError);
  const GraspMap other = test::random_map(test::grid_mesh(3), 4, 1);
  EXPECT_THROW(tune_grasp_map_sampler(mug_context(), other, start, {}), InputError);
}

SamplerTuningOptions small_search(int threads) {
  SamplerTuningOptions options;
  options.evaluations = 6;
  options.population = 3;
  options.grasps = 8;
  options.held_out_runs = 1;
  options.seed = 11;
  options.threads = threads;
  return options;
}

/// The search's own bookkeeping, checked against runs made here by another path (a planner
/// built directly from the trial's options on the trial's seed).
TEST(SamplerTuning, TrialsAreWhatThePlannerGivesAndTheBestIsTheBestFeasible) {
  const GraspMapSamplerOptions start;
  const SamplerTuningResult result =
      tune_grasp_map_sampler(mug_context(), mug_map(), start, small_search(2));
  ASSERT_EQ(result.trials.size(), 6u);
  EXPECT_EQ(result.trials.front().options, start) << "the search opens with the start itself";
  EXPECT_EQ(
      result.min_clusters_training,
      static_cast<std::size_t>(std::ceil(0.8 * result.uniform_training.palm_pose_clusters - 1e-9)));
  const auto feasible = [&](const SamplerTrial& t) {
    return t.complete && t.palm_pose_clusters >= result.min_clusters_training;
  };
  const SamplerTrial* best = nullptr;
  for (const SamplerTrial& trial : result.trials) {
    EXPECT_EQ(trial.seed, 11u);
    EXPECT_NO_THROW(trial.options.validate());
    if (feasible(trial) && (!best || trial.attempts_per_grasp() < best->attempts_per_grasp()))
      best = &trial;
  }
  ASSERT_NE(best, nullptr) << "the start itself should be feasible on the mug";
  EXPECT_EQ(result.best, best->options);

  // Re-run the best on the training seed independently.
  const GraspPlanner planner(standard_stages(
      mug_context(),
      std::make_shared<const GraspMapSampler>(mug_map(), *mug_context().mesh, result.best)));
  PlannerOptions plan;
  plan.count = 8;
  plan.seed = 11;
  plan.threads = 1;
  const PlanResult again = planner.plan(plan);
  EXPECT_EQ(again.attempts, best->attempts);
  EXPECT_EQ(grasp_diversity(again.grasps).palm_pose_clusters, best->palm_pose_clusters);

  ASSERT_EQ(result.held_out.size(), 1u);
  EXPECT_EQ(result.held_out[0].start.seed, 12u);
  EXPECT_EQ(
      result.improved,
      result.held_out[0].best.complete &&
          result.held_out[0].best.palm_pose_clusters >= result.held_out[0].min_clusters &&
          result.best_held_out_attempts_per_grasp() < result.start_held_out_attempts_per_grasp());
}

TEST(SamplerTuning, SameSearchForAnyThreadCount) {
  const SamplerTuningResult one =
      tune_grasp_map_sampler(mug_context(), mug_map(), {}, small_search(1));
  const SamplerTuningResult two =
      tune_grasp_map_sampler(mug_context(), mug_map(), {}, small_search(2));
  ASSERT_EQ(one.trials.size(), two.trials.size());
  for (std::size_t i = 0; i < one.trials.size(); ++i) {
    EXPECT_EQ(one.trials[i].options, two.trials[i].options) << i;
    EXPECT_EQ(one.trials[i].attempts, two.trials[i].attempts) << i;
  }
  EXPECT_EQ(one.best, two.best);
}

/// The test: tuning beats the hand-set defaults on the mug on held-apart seeds without
/// breaking the diversity floor (a fixed-seed run; the figures at scale are in BENCHMARKS). The
/// same counts under the sanitizers (about a minute there): a smaller search is another search.
TEST(SamplerTuning, BeatsTheDefaultsOnTheMugOnHeldApartSeeds) {
  SamplerTuningOptions options;
  options.evaluations = 24;
  options.population = 8;
  options.grasps = 30;
  options.held_out_runs = 2;
  options.seed = 1;
  const SamplerTuningResult result = tune_grasp_map_sampler(mug_context(), mug_map(), {}, options);
  for (const auto& run : result.held_out) {
    EXPECT_TRUE(run.best.complete);
    EXPECT_GE(run.best.palm_pose_clusters, run.min_clusters);
  }
  EXPECT_LT(result.best_held_out_attempts_per_grasp(), result.start_held_out_attempts_per_grasp());
  EXPECT_TRUE(result.improved);
}

}  // namespace
}  // namespace graspmap
