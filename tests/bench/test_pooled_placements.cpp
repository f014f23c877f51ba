#include "graspmap/bench/pooled_placements.hpp"

#include <gtest/gtest.h>

#include "graspmap/core/error.hpp"

namespace graspmap {
namespace {

PlanResult run_of(std::vector<double> qualities, std::uint64_t attempts, double seconds) {
  PlanResult result;
  for (double q : qualities) {
    Grasp g;
    g.quality = q;
    result.grasps.push_back(g);
  }
  result.attempts = attempts;
  result.seconds = seconds;
  return result;
}

ReachabilityRow row(int position, double yaw, PlanResult original, PlanResult improved) {
  ReachabilityRow r;
  r.object = "mug";
  r.position = position;
  r.yaw = yaw;
  r.distance_from_centre = 0.1 * position;
  r.original = std::move(original);
  r.improved = std::move(improved);
  r.second_original = r.original;
  return r;
}

// Placement 0, by hand:
//   run 1: original 0.02, 0.04 (mean 0.03), 100 attempts, 2 s; improved 0.03, 0.03, 10, 0.5 s.
//   run 2: original 0.03, 0.03, 300 attempts, 4 s; improved 0.024, 0.024, 30, 1.5 s.
// Per run: quality ratios 1.0 and 0.8, speed-ups (2/2)/(0.5/2) = 4 and (4/2)/(1.5/2) = 8/3.
// Pooled: improved (0.06 + 0.048) / 4 = 0.027 over original 0.12 / 4 = 0.03 -> 0.9; attempts
// (400 / 4) / (40 / 4) = 10; seconds (6 / 4) / (2 / 4) = 3. Resampling two runs gives 1.0 (both
// run 1), 0.8 (both run 2) or 0.9, a quarter of the time each extreme: the 5th and 95th
// percentiles are 0.8 and 1.0.
// Placement 1 weighs the runs by their grasps: improved 0.05 (1 grasp) and 0.01 x 3 -> 0.08 / 4
// = 0.02, not the runs' mean of means 0.03; originals 0.02 -> ratio 1.
std::vector<std::vector<ReachabilityRow>> two_runs() {
  return {{row(0, 0.0, run_of({0.02, 0.04}, 100, 2.0), run_of({0.03, 0.03}, 10, 0.5)),
           row(1, 1.5, run_of({0.02}, 50, 1.0), run_of({0.05}, 5, 0.1))},
          {row(0, 0.0, run_of({0.03, 0.03}, 300, 4.0), run_of({0.024, 0.024}, 30, 1.5)),
           row(1, 1.5, run_of({0.02}, 50, 1.0), run_of({0.01, 0.01, 0.01}, 5, 0.1))}};
}

TEST(PooledPlacements, RatiosOfAllTheRunsGraspsByHand) {
  const std::vector<PooledPlacement> pooled = pool_placements(two_runs());
  ASSERT_EQ(pooled.size(), 2u);
  const PooledPlacement& p = pooled[0];
  EXPECT_EQ(p.runs, 2u);
  EXPECT_EQ(p.original_grasps, 4u);
  EXPECT_EQ(p.improved_grasps, 4u);
  EXPECT_NEAR(p.original_mean_quality, 0.03, 1e-15);
  EXPECT_NEAR(p.improved_mean_quality, 0.027, 1e-15);
  EXPECT_NEAR(p.quality_ratio, 0.9, 1e-12);
  EXPECT_NEAR(p.min_run_quality_ratio, 0.8, 1e-12);
  EXPECT_NEAR(p.attempt_ratio, 10.0, 1e-12);
  EXPECT_NEAR(p.speedup, 3.0, 1e-12);
  EXPECT_NEAR(p.min_run_speedup, 8.0 / 3.0, 1e-12);
  EXPECT_NEAR(p.quality_ratio_low, 0.8, 1e-12);
  EXPECT_NEAR(p.quality_ratio_high, 1.0, 1e-12);
  EXPECT_DOUBLE_EQ(p.cluster_ratio, 1.0);  // identical palm poses: one cluster each

  const PooledPlacement& weighted = pooled[1];
  EXPECT_EQ(weighted.improved_grasps, 4u);
  EXPECT_NEAR(weighted.improved_mean_quality, 0.02, 1e-15);
  EXPECT_NEAR(weighted.quality_ratio, 1.0, 1e-12);
  EXPECT_NEAR(weighted.min_run_quality_ratio, 0.5, 1e-12);
  EXPECT_LE(weighted.quality_ratio_low, weighted.quality_ratio_high);
}

TEST(PooledPlacements, OneRunIsThatRunAndTheIntervalIsItsRatio) {
  const auto runs = two_runs();
  const std::vector<PooledPlacement> pooled = pool_placements({runs[1]});
  EXPECT_NEAR(pooled[0].quality_ratio, 0.8, 1e-12);
  EXPECT_EQ(pooled[0].quality_ratio_low, pooled[0].quality_ratio);
  EXPECT_EQ(pooled[0].quality_ratio_high, pooled[0].quality_ratio);
  EXPECT_NEAR(pooled[0].speedup, runs[1][0].speedup(), 1e-12);
}

TEST(PooledPlacements, TheIntervalIsAFunctionOfTheRuns) {
  const auto a = pool_placements(two_runs());
  const auto b = pool_placements(two_runs());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].quality_ratio_low, b[i].quality_ratio_low);
    EXPECT_EQ(a[i].quality_ratio_high, b[i].quality_ratio_high);
  }
}

TEST(PooledPlacements, APlannerWithoutGraspsLeavesTheRatiosZero) {
  auto runs = two_runs();
  for (auto& run : runs) run[0].improved = run_of({}, 1000, 9.0);
  const auto pooled = pool_placements(runs);
  EXPECT_EQ(pooled[0].quality_ratio, 0.0);
  EXPECT_EQ(pooled[0].attempt_ratio, 0.0);
  EXPECT_EQ(pooled[0].speedup, 0.0);
}

TEST(PooledPlacements, RefusesRunsOfOtherPlacements) {
  EXPECT_THROW(pool_placements({}), InputError);
  auto runs = two_runs();
  runs[1].pop_back();
  EXPECT_THROW(pool_placements(runs), InputError);
  runs = two_runs();
  runs[1][1].yaw = 3.0;
  EXPECT_THROW(pool_placements(runs), InputError);
  runs = two_runs();
  runs[1][0].object = "martini";
  EXPECT_THROW(pool_placements(runs), InputError);
}

}  // namespace
}  // namespace graspmap
