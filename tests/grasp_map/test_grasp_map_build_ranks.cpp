// Grasp maps built by several ranks (threads standing in for MPI processes) and resumed from a
// checkpoint: the same map as one uninterrupted process.
#include <gtest/gtest.h>

#include <atomic>
#include <optional>

#include "graspmap/core/atomic_file.hpp"
#include "graspmap/core/cancelled.hpp"
#include "graspmap/grasp_map/grasp_map_builder.hpp"
#include "graspmap/hand/hand_model.hpp"
#include "graspmap/mesh/builtin_objects.hpp"
#include "test_support.hpp"
#include "thread_ranks.hpp"

namespace graspmap {
namespace {

class GraspMapRanksTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    auto mesh = std::make_shared<const TriangleMesh>(make_builtin_object("mug"));
    context_ = new PlanningContext(PlanningContext::create(mesh, HandModel::load_default(), {}));
  }
  static void TearDownTestSuite() { delete context_; }

  static GraspMapBuildOptions options(std::size_t grasps) {
    GraspMapBuildOptions o;
    o.grasps = grasps;
    o.seed = 4;
    o.threads = 1;
    return o;
  }
  /// Rank 0's map of a build over `ranks` thread ranks.
  static GraspMap on_ranks(int ranks, const GraspMapBuildOptions& o,
                           GraspMapBuildReport* report = nullptr) {
    test::ThreadRanks group(ranks);
    std::optional<GraspMap> map;
    group.run([&](WorkGroup& rank) {
      GraspMapBuildReport mine;
      std::optional<GraspMap> built = build_grasp_map(*context_, o, rank, &mine);
      EXPECT_EQ(built.has_value(), rank.coordinator());
      if (built) {
        map = std::move(built);
        if (report) *report = mine;
      }
    });
    return *map;
  }
  static PlanningContext* context_;
};
PlanningContext* GraspMapRanksTest::context_ = nullptr;

TEST_F(GraspMapRanksTest, ThreeRanksBuildTheMapOfOneProcess) {
  const GraspMap alone = build_grasp_map(*context_, options(12));
  GraspMapBuildReport report;
  const GraspMap three = on_ranks(3, options(12), &report);
  EXPECT_TRUE(three == alone);
  EXPECT_EQ(three.grasps(), 12u);
  EXPECT_EQ(report.ranks, 3);
  // Every round ran on all three ranks: at least the attempts the map counts.
  EXPECT_GE(report.attempts_run, alone.attempts());
}

TEST_F(GraspMapRanksTest, AnInterruptedBuildResumesUnderAnotherNumberOfRanks) {
  const auto dir = test::temp_dir("map-build-resume");
  const GraspMap uninterrupted = build_grasp_map(*context_, options(12));

  GraspMapBuildOptions first = options(12);
  first.checkpoint = dir / "mug.h5.checkpoint";
  first.checkpoint_seconds = 0.0;  // after every round
  first.checkpoint_key = "uniform";
  std::atomic<bool> stop{false};
  first.on_progress = [&](std::size_t found, std::uint64_t) {
    if (found >= 4) stop = true;
  };
  first.stop_requested = [&] { return stop.load(); };
  EXPECT_THROW(build_grasp_map(*context_, first), Cancelled);
  ASSERT_TRUE(std::filesystem::exists(first.checkpoint));

  GraspMapBuildOptions second = first;
  second.on_progress = nullptr;
  second.stop_requested = nullptr;
  GraspMapBuildReport report;
  EXPECT_TRUE(on_ranks(2, second, &report) == uninterrupted);
  EXPECT_GT(report.resumed_attempts, 0u);
  EXPECT_GE(report.resumed_grasps, 4u);
  EXPECT_LT(report.attempts_run, uninterrupted.attempts());

  // The same checkpoint serves a smaller map (its first grasps) ...
  GraspMapBuildOptions fewer = second;
  fewer.grasps = 3;
  EXPECT_TRUE(build_grasp_map(*context_, fewer) == build_grasp_map(*context_, options(3)));
  // ... but not a build of another set-up or seed: that one starts afresh.
  GraspMapBuildOptions other = second;
  other.checkpoint_key = "hand";
  other.grasps = 2;  // enough to see it did not resume
  SingleProcess alone;
  build_grasp_map(*context_, other, alone, &report);
  EXPECT_EQ(report.resumed_attempts, 0u);
}

TEST_F(GraspMapRanksTest, ABrokenCheckpointIsIgnored) {
  const auto dir = test::temp_dir("map-build-broken");
  GraspMapBuildOptions o = options(3);
  o.checkpoint = dir / "mug.h5.checkpoint";
  write_text_atomically(o.checkpoint, "graspmap map build checkpoint 1\ntruncated");
  SingleProcess alone;
  GraspMapBuildReport report;
  EXPECT_TRUE(*build_grasp_map(*context_, o, alone, &report) ==
              build_grasp_map(*context_, options(3)));
  EXPECT_EQ(report.resumed_attempts, 0u);
}

}  // namespace
}  // namespace graspmap
