// Sphere maps built by several ranks (threads standing in for MPI processes): the map of one
// process, also when resumed under another number of ranks.
#include <gtest/gtest.h>

#include <optional>

#include "capability_fixtures.hpp"
#include "graspmap/capability/sphere_map_builder.hpp"
#include "test_support.hpp"
#include "thread_ranks.hpp"

namespace graspmap {
namespace {

MapSettings coarse_settings() {
  MapSettings settings;
  settings.voxel_edge = 0.1;
  settings.points = 100;
  settings.rolls = 4;
  return settings;
}

/// Rank 0's map and report of a build over `ranks` thread ranks.
std::pair<ReachabilitySphereMap, BuildReport> on_ranks(int ranks, const ReachabilityOracle& oracle,
                                                       const BuildOptions& options) {
  test::ThreadRanks group(ranks);
  std::optional<ReachabilitySphereMap> map;
  BuildReport report;
  group.run([&](WorkGroup& rank) {
    BuildReport mine;
    std::optional<ReachabilitySphereMap> built =
        build_sphere_map(oracle, coarse_settings(), options, rank, &mine);
    EXPECT_EQ(built.has_value(), rank.coordinator());
    if (built) {
      map = std::move(built);
      report = mine;
    }
  });
  return {std::move(*map), report};
}

TEST(DistributedSphereMapBuild, ThreeRanksBuildTheMapOfOneProcess) {
  const auto oracle = test::tilted_cone_oracle();
  BuildReport alone_report;
  const ReachabilitySphereMap alone =
      build_sphere_map(oracle, coarse_settings(), {}, &alone_report);
  BuildOptions options;
  options.threads = 1;
  const auto [three, report] = on_ranks(3, oracle, options);
  EXPECT_TRUE(three == alone);
  EXPECT_EQ(report.sampled_voxels, alone_report.sampled_voxels);
  EXPECT_EQ(report.oracle_calls, alone_report.oracle_calls);
  EXPECT_FALSE(report.interrupted);
}

TEST(DistributedSphereMapBuild, AStoppedBuildResumesUnderAnotherNumberOfRanks) {
  const auto oracle = test::tilted_cone_oracle();
  const auto dir = test::temp_dir("distributed-resume");
  BuildReport full;
  const ReachabilitySphereMap uninterrupted =
      build_sphere_map(oracle, coarse_settings(), {}, &full);

  BuildOptions options;
  options.threads = 1;
  options.checkpoint = dir / "arm.h5.checkpoint";
  options.stop_requested = [&](std::size_t done) { return done >= full.sampled_voxels / 3; };
  const auto [partial, first] = on_ranks(3, oracle, options);
  EXPECT_TRUE(first.interrupted);
  EXPECT_FALSE(partial.complete());
  ASSERT_TRUE(std::filesystem::exists(options.checkpoint));

  options.stop_requested = nullptr;
  const auto [resumed, second] = on_ranks(2, oracle, options);
  EXPECT_FALSE(second.interrupted);
  EXPECT_GE(second.resumed_voxels, full.sampled_voxels / 3);
  EXPECT_EQ(second.resumed_voxels + second.sampled_voxels, full.sampled_voxels);
  EXPECT_TRUE(resumed == uninterrupted);
  // The one-process builder resumes the same checkpoint format.
  BuildReport third;
  EXPECT_TRUE(build_sphere_map(oracle, coarse_settings(), options, &third) == uninterrupted);
}

}  // namespace
}  // namespace graspmap
