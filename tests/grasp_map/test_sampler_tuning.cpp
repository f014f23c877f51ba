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

/// The mug with the hand-aware sampler; with `finger_check`, the finger-finger check too, as
/// `plan` and `map tune` plan by default (the library's PlannerSetup leaves it off).
PlanningContext make_mug_context(bool finger_check) {
  PlannerSetup setup;
  setup.sampling = ContactSampling::Hand;
  setup.self_collision_check = finger_check;
  return PlanningContext::create(std::make_shared<const TriangleMesh>(make_builtin_object("mug")),
                                 HandModel::load_default(), setup);
}

/// The grasp map the tuning tests start from: 60 grasps of seed 5.
GraspMap make_mug_map(const PlanningContext& context) {
  GraspMapBuildOptions options;
  options.grasps = 60;
  options.seed = 5;
  return build_grasp_map(context, options);
}

const PlanningContext& mug_context() {
  static const PlanningContext context = make_mug_context(false);
  return context;
}

const GraspMap& mug_map() {
  static const GraspMap map = make_mug_map(mug_context());
  return map;
}

const PlanningContext& product_mug_context() {
  static const PlanningContext context = make_mug_context(true);
  return context;
}

const GraspMap& product_mug_map() {
  static const GraspMap map = make_mug_map(product_mug_context());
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
  options.training_seeds = 2;
  options.held_out_runs = 1;
  options.seed = 11;
  options.threads = threads;
  return options;
}

TEST(SamplerTuning, NewOptionsOutOfRangeAreRefused) {
  SamplerTuningOptions options = small_search(1);
  options.training_seeds = 0;
  EXPECT_THROW(tune_grasp_map_sampler(mug_context(), mug_map(), {}, options), InputError);
  options = small_search(1);
  options.cluster_margin = -0.01;
  EXPECT_THROW(tune_grasp_map_sampler(mug_context(), mug_map(), {}, options), InputError);
  options.cluster_margin = std::nan("");
  EXPECT_THROW(tune_grasp_map_sampler(mug_context(), mug_map(), {}, options), InputError);
  // 2 training seeds x (6 sets + the planner without the map) + 3 runs on the held-apart seed.
  EXPECT_EQ(small_search(1).planner_runs(), 2u * 7u + 3u);
}

/// A planner run made here by another path than the search's: a planner built directly from the
/// options (nullptr: without the map) on the seed, 8 grasps, 1 thread.
PlanResult rerun(const GraspMapSamplerOptions* sampler, std::uint64_t seed) {
  std::shared_ptr<const FaceSampler> faces;
  if (sampler)
    faces = std::make_shared<const GraspMapSampler>(mug_map(), *mug_context().mesh, *sampler);
  const GraspPlanner planner(standard_stages(mug_context(), std::move(faces)));
  PlannerOptions plan;
  plan.count = 8;
  plan.seed = seed;
  plan.threads = 1;
  return planner.plan(plan);
}

std::size_t ceil_fraction(double ratio, std::size_t clusters) {
  return static_cast<std::size_t>(std::ceil(ratio * static_cast<double>(clusters) - 1e-9));
}

/// The search's own bookkeeping, checked against runs made here by another path: the recorded
/// attempts and clusters, the floors, feasibility, pooling and the best.
TEST(SamplerTuning, TrialsAreWhatThePlannerGivesAndTheBestIsTheBestFeasible) {
  const GraspMapSamplerOptions start;
  SamplerTuningOptions options = small_search(2);
  std::size_t progress_calls = 0, progress_total = 0;
  options.on_progress = [&](std::size_t done, std::size_t total) {
    EXPECT_EQ(done, progress_calls + 1);
    progress_calls = done;
    progress_total = total;
  };
  const SamplerTuningResult result =
      tune_grasp_map_sampler(mug_context(), mug_map(), start, options);
  EXPECT_EQ(progress_calls, options.planner_runs());
  EXPECT_EQ(progress_total, options.planner_runs());

  // The planner without the map on training seeds 11 and 12, and the search floor there:
  // (0.8 + 0.05) of its clusters.
  ASSERT_EQ(result.without_map_training.size(), 2u);
  ASSERT_EQ(result.min_clusters_training.size(), 2u);
  for (std::size_t k = 0; k < 2; ++k) {
    const SamplerTrial& without = result.without_map_training[k];
    EXPECT_EQ(without.seed, 11u + k);
    const PlanResult again = rerun(nullptr, 11 + k);
    EXPECT_EQ(without.attempts, again.attempts);
    EXPECT_EQ(without.palm_pose_clusters, grasp_diversity(again.grasps).palm_pose_clusters);
    EXPECT_EQ(result.min_clusters_training[k], ceil_fraction(0.85, without.palm_pose_clusters));
  }

  ASSERT_EQ(result.candidates.size(), 6u);
  EXPECT_EQ(result.candidates.front().options, start) << "the search opens with the start itself";
  const SamplerCandidate* best = nullptr;
  std::size_t feasible_count = 0;
  for (const SamplerCandidate& candidate : result.candidates) {
    EXPECT_NO_THROW(candidate.options.validate());
    ASSERT_EQ(candidate.runs.size(), 2u);
    bool feasible = true;
    std::uint64_t attempts = 0, grasps = 0;
    for (std::size_t k = 0; k < 2; ++k) {
      const SamplerTrial& run = candidate.runs[k];
      EXPECT_EQ(run.seed, 11u + k);
      EXPECT_EQ(run.options, candidate.options);
      feasible = feasible && run.complete && run.grasps == 8 &&
                 run.palm_pose_clusters >= result.min_clusters_training[k];
      attempts += run.attempts;
      grasps += run.grasps;
    }
    EXPECT_EQ(candidate.feasible, feasible);
    feasible_count += feasible ? 1 : 0;
    EXPECT_DOUBLE_EQ(candidate.attempts_per_grasp(),
                     static_cast<double>(attempts) / static_cast<double>(grasps))
        << "attempts pooled over the training seeds";
    if (feasible && (!best || candidate.attempts_per_grasp() < best->attempts_per_grasp()))
      best = &candidate;
  }
  ASSERT_NE(best, nullptr) << "the start itself should be feasible on the mug";
  EXPECT_EQ(result.best, best->options);

  // Re-run the best on both training seeds independently: the recorded attempts and clusters.
  for (std::size_t k = 0; k < 2; ++k) {
    const PlanResult again = rerun(&result.best, 11 + k);
    EXPECT_EQ(again.attempts, best->runs[k].attempts) << k;
    EXPECT_EQ(grasp_diversity(again.grasps).palm_pose_clusters, best->runs[k].palm_pose_clusters)
        << k;
  }

  // Held apart: the seed after the training seeds, with the floor itself (0.8, no margin).
  ASSERT_EQ(result.held_out.size(), 1u);
  const SamplerTuningResult::HeldOut& held = result.held_out[0];
  EXPECT_EQ(held.without_map.seed, 13u);
  EXPECT_EQ(held.start.seed, 13u);
  EXPECT_EQ(held.best.seed, 13u);
  EXPECT_EQ(held.min_clusters, ceil_fraction(0.8, held.without_map.palm_pose_clusters));
  const PlanResult held_best = rerun(&result.best, 13);
  EXPECT_EQ(held.best.attempts, held_best.attempts);
  EXPECT_EQ(held.start.attempts, rerun(&start, 13).attempts);
  EXPECT_EQ(result.improved, held.best.complete &&
                                 held.best.palm_pose_clusters >= held.min_clusters &&
                                 result.best_held_out_attempts_per_grasp() <
                                     result.start_held_out_attempts_per_grasp());
}

/// Runs that cannot complete (a few dozen attempts for 8 grasps, fewer than any set needs) make
/// no set feasible: the start stays the best, although other sets found their few grasps in fewer
/// attempts each, and nothing is stored. The search floor is capped at all of the planner without
/// the map's clusters however large the margin. The first attempt limit (of a few, all too small
/// for 8 grasps) at which some set beats the start is the case looked at: which limit reaches it
/// depends on the sampler's draws, not on the rule tested.
TEST(SamplerTuning, NoFeasibleSetKeepsTheStart) {
  GraspMapSamplerOptions start;
  start.theta_max_quality = 3.0;  // not the defaults, so that "the start" is told apart
  for (const std::uint64_t max_attempts : {20u, 30u, 40u, 60u}) {
    SCOPED_TRACE("max_attempts " + std::to_string(max_attempts));
    SamplerTuningOptions options = small_search(1);
    options.max_attempts = max_attempts;
    options.min_cluster_ratio = 1.0;
    options.cluster_margin = 0.5;
    const SamplerTuningResult result =
        tune_grasp_map_sampler(mug_context(), mug_map(), start, options);
    for (std::size_t k = 0; k < 2; ++k)
      EXPECT_EQ(result.min_clusters_training[k], result.without_map_training[k].palm_pose_clusters);
    ASSERT_EQ(result.candidates.size(), 6u);
    bool a_set_beat_the_start = false;
    for (const SamplerCandidate& candidate : result.candidates) {
      EXPECT_FALSE(candidate.feasible);
      a_set_beat_the_start = a_set_beat_the_start || candidate.attempts_per_grasp() <
                                                         result.candidates[0].attempts_per_grasp();
    }
    if (!a_set_beat_the_start) continue;
    EXPECT_EQ(result.best, start);
    EXPECT_FALSE(result.improved);
    return;
  }
  FAIL() << "the case (an infeasible set with fewer attempts per grasp than the start) is not "
            "reached at any of the limits: test is void";
}

// The reason `map tune` prints when it stores nothing follows `improved`'s three conditions, in
// their order, on results built by hand.
TEST(SamplerTuning, WhyTheBestWasNotStoredNamesTheConditionItFailed) {
  auto trial = [](std::uint64_t seed, std::size_t grasps, std::uint64_t attempts,
                  std::size_t clusters, bool complete) {
    SamplerTrial t;
    t.seed = seed;
    t.grasps = grasps;
    t.attempts = attempts;
    t.palm_pose_clusters = clusters;
    t.complete = complete;
    return t;
  };
  SamplerTuningResult result;
  result.held_out.push_back(
      {trial(4, 50, 900, 45, true), trial(4, 50, 400, 44, true), trial(4, 50, 420, 40, true), 36});
  result.held_out.push_back(
      {trial(5, 50, 800, 48, true), trial(5, 50, 300, 47, true), trial(5, 50, 380, 41, true), 39});
  // Both runs above their floors, 800 / 100 attempts per grasp against the start's 700 / 100.
  EXPECT_EQ(result.why_not_improved(),
            "it needed 8.00 attempts per grasp against the start's 7.00 on the held-apart seeds");
  result.held_out[1].best.palm_pose_clusters = 38;
  EXPECT_EQ(result.why_not_improved(),
            "its grasps on held-apart seed 5 made 38 palm-pose clusters, under the diversity "
            "floor of 39 (--min-cluster-ratio)");
  result.held_out[0].best = trial(4, 12, 5000, 12, false);
  EXPECT_EQ(result.why_not_improved(),
            "its run on held-apart seed 4 found only 12 grasps within the attempt limit");
  result.improved = true;
  EXPECT_EQ(result.why_not_improved(), "");
}

TEST(SamplerTuning, SameSearchForAnyThreadCount) {
  const SamplerTuningResult one =
      tune_grasp_map_sampler(mug_context(), mug_map(), {}, small_search(1));
  const SamplerTuningResult two =
      tune_grasp_map_sampler(mug_context(), mug_map(), {}, small_search(2));
  ASSERT_EQ(one.candidates.size(), two.candidates.size());
  for (std::size_t i = 0; i < one.candidates.size(); ++i) {
    EXPECT_EQ(one.candidates[i].options, two.candidates[i].options) << i;
    ASSERT_EQ(one.candidates[i].runs.size(), two.candidates[i].runs.size()) << i;
    for (std::size_t k = 0; k < one.candidates[i].runs.size(); ++k)
      EXPECT_EQ(one.candidates[i].runs[k].attempts, two.candidates[i].runs[k].attempts) << i;
    EXPECT_EQ(one.candidates[i].feasible, two.candidates[i].feasible) << i;
  }
  EXPECT_EQ(one.best, two.best);
}

/// The test: tuning beats the hand-set defaults on the mug on held-apart seeds without
/// breaking the diversity floor (a fixed-seed run; the figures at scale are in BENCHMARKS). The
/// same counts under the sanitizers (3 training seeds: three times the runs of the one-seed
/// search, which took about a minute there): a smaller search is another search. The mug is
/// planned as `map tune` plans it (finger-finger check on). Without that check, since the anchor
/// pilot weighs postures by their proposals' quality, the defaults take 11.4 attempts per grasp
/// on the held-apart seeds and this small search's best 12.1, which the tuner rightly does not
/// store (`map tune ... --no-self-collision`, docs/BENCHMARKS.md "Session 17").
TEST(SamplerTuning, BeatsTheDefaultsOnTheMugOnHeldApartSeeds) {
  SamplerTuningOptions options;
  options.evaluations = 24;
  options.population = 8;
  options.grasps = 30;
  options.training_seeds = 3;
  options.cluster_margin = 0.05;
  options.held_out_runs = 2;
  options.seed = 1;
  const SamplerTuningResult result =
      tune_grasp_map_sampler(product_mug_context(), product_mug_map(), {}, options);
  for (const auto& run : result.held_out) {
    EXPECT_TRUE(run.best.complete);
    EXPECT_GE(run.best.palm_pose_clusters, run.min_clusters);
  }
  EXPECT_LT(result.best_held_out_attempts_per_grasp(), result.start_held_out_attempts_per_grasp());
  EXPECT_TRUE(result.improved);
}

}  // namespace
}  // namespace graspmap
