// The grasp-map cache of the benchmarks: reuse, rebuild of damaged and stale files, the key.
#include "graspmap/grasp_map/grasp_map_cache.hpp"

#include <gtest/gtest.h>

#include <atomic>

#include "grasp_map_file_edits.hpp"
#include "graspmap/core/atomic_file.hpp"
#include "graspmap/core/cancelled.hpp"
#include "graspmap/core/error.hpp"
#include "graspmap/grasp_map/grasp_map_file.hpp"
#include "graspmap/hand/hand_model.hpp"
#include "graspmap/mesh/builtin_objects.hpp"
#include "test_support.hpp"

namespace graspmap {
namespace {

class GraspMapCacheTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    // The coarse sphere: the object whose grasps are cheapest to find.
    auto mesh = std::make_shared<const TriangleMesh>(make_builtin_object("sphere", 16));
    context_ = new PlanningContext(PlanningContext::create(mesh, HandModel::load_default(), {}));
  }
  static void TearDownTestSuite() { delete context_; }
  static GraspMapBuildOptions options(std::uint64_t seed) {
    GraspMapBuildOptions build;
    build.grasps = 1;
    build.seed = seed;
    build.threads = 2;
    return build;
  }
  static PlanningContext* context_;
};
PlanningContext* GraspMapCacheTest::context_ = nullptr;

TEST_F(GraspMapCacheTest, KeyHoldsWhatTheMapDependsOnButNotTheThreads) {
  const std::filesystem::path dir = "cache";
  const GraspMapBuildOptions base = options(1);
  const std::filesystem::path path = grasp_map_cache_path(*context_, base, dir, "sphere 16");
  EXPECT_EQ(path.parent_path(), dir);
  EXPECT_EQ(path.filename().string().substr(0, 10), "sphere_16-");
  EXPECT_EQ(path.extension(), ".h5");
  GraspMapBuildOptions other = base;
  other.threads = 1;
  EXPECT_EQ(grasp_map_cache_path(*context_, other, dir, "sphere 16"), path);
  other.seed = 2;
  EXPECT_NE(grasp_map_cache_path(*context_, other, dir, "sphere 16"), path);
  other = base;
  other.grasps += 1;
  EXPECT_NE(grasp_map_cache_path(*context_, other, dir, "sphere 16"), path);
  // A planner setting outside the map's own parameters (the robustness radius) changes the key.
  PlanningContext changed = *context_;
  changed.setup.robustness.radius *= 2.0;
  EXPECT_NE(grasp_map_cache_path(changed, base, dir, "sphere 16"), path);
  changed = *context_;
  changed.setup.finger_pairs.gap_cells += 1;
  EXPECT_NE(grasp_map_cache_path(changed, base, dir, "sphere 16"), path);
  changed = *context_;
  changed.setup.configurator.stall_ratio = 0.7;
  EXPECT_NE(grasp_map_cache_path(changed, base, dir, "sphere 16"), path);
  changed = *context_;
  changed.mesh = std::make_shared<const TriangleMesh>(make_builtin_object("sphere", 24));
  EXPECT_NE(grasp_map_cache_path(changed, base, dir, "sphere 16"), path);
  // With the hand-aware sampler every one of its options is in the key.
  PlanningContext hand = *context_;
  hand.setup.sampling = ContactSampling::Hand;
  const std::filesystem::path hand_path = grasp_map_cache_path(hand, base, dir, "sphere 16");
  EXPECT_NE(hand_path, path);
  const std::vector<std::function<void(HandAwareOptions&)>> edits = {
      [](HandAwareOptions& o) { o.anchor_tilt = 0.0; },
      [](HandAwareOptions& o) { o.anchor_workspace_density = false; },
      [](HandAwareOptions& o) { o.roll_bins = 0; },
      [](HandAwareOptions& o) { o.pilot_finger_order = false; },
      [](HandAwareOptions& o) { o.pad_cone_factor = 1.0; },
      [](HandAwareOptions& o) { o.anchor_pilot_quality = 1.0; },
      [](HandAwareOptions& o) { o.touch_tolerance *= 2.0; }};
  for (std::size_t i = 0; i < edits.size(); ++i) {
    changed = hand;
    edits[i](changed.setup.hand_aware);
    EXPECT_NE(grasp_map_cache_path(changed, base, dir, "sphere 16"), hand_path) << "edit " << i;
  }
}

// One sequence, so the few planner runs it needs are shared: build, reuse, upgrade of a legacy
// file in place, rebuild after damage (a flipped byte; truncation takes the same path, see the
// file tests) and after a stale file (another seed's map under this key).
TEST_F(GraspMapCacheTest, BuildsOnceThenReusesAndRebuildsDamagedOrStaleFiles) {
  const std::filesystem::path dir = test::temp_dir("graspmap_cache") / "maps";
  const GraspMapBuildOptions build = options(21);
  GraspMapCacheInfo info;
  const GraspMap first = cached_grasp_map(*context_, build, dir, "sphere", &info);
  EXPECT_TRUE(info.built);
  EXPECT_TRUE(info.rebuild_reason.empty());
  EXPECT_EQ(info.file, grasp_map_cache_path(*context_, build, dir, "sphere"));
  ASSERT_TRUE(std::filesystem::exists(info.file));
  EXPECT_EQ(first.grasps(), build.grasps);
  ASSERT_EQ(first.runs().size(), 1u);
  EXPECT_EQ(first.runs()[0].seed, 21u);
  EXPECT_TRUE(load_grasp_map(info.file, *context_->mesh) == first);

  const GraspMap reused = cached_grasp_map(*context_, build, dir, "sphere", &info);
  EXPECT_FALSE(info.built);
  EXPECT_EQ(info.build_seconds, 0.0);
  EXPECT_TRUE(reused == first);
  EXPECT_EQ(info.upgraded_from, 0);

  // A map an older graspmap cached (format 4, variable-length strings) is upgraded, not rebuilt.
  test::make_legacy(info.file, 4);
  EXPECT_TRUE(cached_grasp_map(*context_, build, dir, "sphere", &info) == first);
  EXPECT_FALSE(info.built);
  EXPECT_EQ(info.upgraded_from, 4);
  EXPECT_EQ(grasp_map_file_version(info.file), kGraspMapFormatVersion);

  const std::string bytes = read_file(info.file);
  std::string damaged = bytes;
  damaged[damaged.size() / 2] = static_cast<char>(damaged[damaged.size() / 2] ^ 0x20);
  test::write_bytes(info.file, damaged);
  EXPECT_TRUE(cached_grasp_map(*context_, build, dir, "sphere", &info) == first);
  EXPECT_TRUE(info.built);
  EXPECT_NE(info.rebuild_reason.find("corrupted"), std::string::npos) << info.rebuild_reason;
  EXPECT_TRUE(load_grasp_map(info.file, *context_->mesh) == first);  // and it was stored again

  GraspMap stale(*context_->mesh, grasp_map_parameters(*context_));
  stale.add_run({22, 10});
  save_grasp_map(stale, info.file);
  EXPECT_TRUE(cached_grasp_map(*context_, build, dir, "sphere", &info) == first);
  EXPECT_TRUE(info.built);
  EXPECT_NE(info.rebuild_reason.find("seed 22"), std::string::npos) << info.rebuild_reason;

  // The cache folder must be a folder.
  test::write_bytes(dir.parent_path() / "file", "x");
  EXPECT_THROW(cached_grasp_map(*context_, build, dir.parent_path() / "file", "sphere"), FileError);
}

// A build of hours (the paper's 20,000-grasp maps) must survive its process: a stopped build
// leaves its checkpoint beside the cache file, the next call resumes it and stores the same map
// as an uninterrupted build, then removes the checkpoint. A checkpoint of another key (here
// another seed's, renamed) is not resumed.
TEST_F(GraspMapCacheTest, AStoppedBuildResumesFromItsCheckpointToTheSameMap) {
  const std::filesystem::path dir = test::temp_dir("graspmap_cache_resume") / "maps";
  GraspMapBuildOptions build = options(31);
  build.grasps = 12;
  const GraspMap uninterrupted = build_grasp_map(*context_, build);

  GraspMapBuildOptions first = build;
  first.checkpoint_seconds = 0.0;  // after every round
  std::atomic<bool> stop{false};
  first.on_progress = [&](std::size_t found, std::uint64_t) {
    if (found >= 4) stop = true;
  };
  first.stop_requested = [&] { return stop.load(); };
  const std::filesystem::path file = grasp_map_cache_path(*context_, build, dir, "sphere");
  const std::filesystem::path checkpoint = grasp_map_cache_checkpoint(file);
  EXPECT_EQ(checkpoint.string(), file.string() + ".checkpoint");
  EXPECT_THROW(cached_grasp_map(*context_, first, dir, "sphere"), Cancelled);
  EXPECT_FALSE(std::filesystem::exists(file));
  ASSERT_TRUE(std::filesystem::exists(checkpoint));

  GraspMapCacheInfo info;
  EXPECT_TRUE(cached_grasp_map(*context_, build, dir, "sphere", &info) == uninterrupted);
  EXPECT_TRUE(info.built);
  EXPECT_GT(info.resumed_attempts, 0u);
  EXPECT_GE(info.resumed_grasps, 4u);
  EXPECT_FALSE(std::filesystem::exists(checkpoint));
  EXPECT_TRUE(load_grasp_map(file, *context_->mesh) == uninterrupted);

  // Another seed's checkpoint under this file's name: started afresh, still the right map.
  GraspMapBuildOptions seed32 = first;
  seed32.seed = 32;
  stop = false;
  EXPECT_THROW(cached_grasp_map(*context_, seed32, dir, "sphere"), Cancelled);
  const std::filesystem::path other =
      grasp_map_cache_checkpoint(grasp_map_cache_path(*context_, seed32, dir, "sphere"));
  ASSERT_TRUE(std::filesystem::exists(other));
  std::filesystem::remove(file);
  std::filesystem::rename(other, checkpoint);
  EXPECT_TRUE(cached_grasp_map(*context_, build, dir, "sphere", &info) == uninterrupted);
  EXPECT_EQ(info.resumed_attempts, 0u);
  EXPECT_FALSE(std::filesystem::exists(checkpoint));
}

}  // namespace
}  // namespace graspmap
