// Capability-map benchmarks: the reachability query (the planner's prefilter, goal <= ~100 ns),
// the exact IK it replaces, and the two build steps (sampling one voxel, fitting one voxel).
#include <benchmark/benchmark.h>

#include <cstdlib>
#include <vector>

#include "graspmap/capability/arm_reachability_oracle.hpp"
#include "graspmap/capability/capability_map.hpp"
#include "graspmap/capability/map_evaluation.hpp"
#include "graspmap/capability/map_file.hpp"
#include "graspmap/capability/sphere_map_builder.hpp"
#include "graspmap/capability/sphere_sampling.hpp"

namespace graspmap {
namespace {

const ArmReachabilityOracle& arm() {
  static const ArmReachabilityOracle oracle(ArmModel::default_arm(), "default");
  return oracle;
}

/// The map under test: $GRASPMAP_CAPMAP if set, else the default arm at 5 cm with few points
/// (query cost depends on the grid, not on the points per sphere).
const CapabilityMap& map() {
  static const CapabilityMap loaded = [] {
    if (const char* path = std::getenv("GRASPMAP_CAPMAP")) return load_capability_map(path);
    MapSettings settings;
    settings.voxel_edge = 0.05;
    settings.points = 30;
    settings.rolls = 1;
    return CapabilityMap::fit(build_sphere_map(arm(), settings));
  }();
  return loaded;
}

/// Random tip frames uniform in the map's cube, as in capmap eval.
const std::vector<Eigen::Isometry3d>& frames() {
  static const std::vector<Eigen::Isometry3d> poses = [] {
    const VoxelGrid& grid = map().grid();
    Rng rng(2024);
    std::vector<Eigen::Isometry3d> out(1 << 16, Eigen::Isometry3d::Identity());
    for (auto& pose : out) {
      for (int c = 0; c < 3; ++c)
        pose.translation()[c] = grid.origin()[c] + grid.edge() * grid.dims()[c] * rng.uniform();
      pose.linear() = random_rotation(rng);
    }
    return out;
  }();
  return poses;
}

void BM_CapabilityQuery(benchmark::State& state) {
  const CapabilityMap& m = map();
  const auto& poses = frames();
  std::size_t i = 0;
  std::size_t reachable = 0;
  for (auto _ : state) {
    reachable += m.reachable(poses[i]);
    i = (i + 1) & (poses.size() - 1);
  }
  benchmark::DoNotOptimize(reachable);
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
}
BENCHMARK(BM_CapabilityQuery);

/// The single-voxel test (the query before the blend of neighbouring voxels).
void BM_CapabilityQueryInVoxel(benchmark::State& state) {
  const CapabilityMap& m = map();
  const auto& poses = frames();
  std::size_t i = 0;
  std::size_t reachable = 0;
  for (auto _ : state) {
    reachable += m.reachable_in_voxel(poses[i]);
    i = (i + 1) & (poses.size() - 1);
  }
  benchmark::DoNotOptimize(reachable);
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
}
BENCHMARK(BM_CapabilityQueryInVoxel);

void BM_CapabilityQueryHandFrame(benchmark::State& state) {
  Eigen::Isometry3d flange_in_hand = Eigen::Isometry3d::Identity();
  flange_in_hand.translate(Eigen::Vector3d(0.0, 0.0, -0.1));
  flange_in_hand.rotate(Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitX()));
  const HandReachabilityQuery query(map(), flange_in_hand);
  const auto& poses = frames();
  std::size_t i = 0;
  std::size_t reachable = 0;
  for (auto _ : state) {
    reachable += query.reachable(poses[i]);
    i = (i + 1) & (poses.size() - 1);
  }
  benchmark::DoNotOptimize(reachable);
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
}
BENCHMARK(BM_CapabilityQueryHandFrame);

void BM_ExactIkReachable(benchmark::State& state) {
  const auto& poses = frames();
  const ArmReachabilityOracle& oracle = arm();
  std::size_t i = 0;
  std::size_t reachable = 0;
  for (auto _ : state) {
    reachable += oracle.reachable(poses[i]);
    i = (i + 1) & (poses.size() - 1);
  }
  benchmark::DoNotOptimize(reachable);
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
}
BENCHMARK(BM_ExactIkReachable);

/// One build step: the 200 x 8 frames of a voxel in the middle of the workspace.
void BM_SampleVoxel(benchmark::State& state) {
  const MapHeader header = MapHeader::for_oracle(arm(), MapSettings{});
  const VoxelSampler sampler(header);
  const Eigen::Vector3d centre = arm().reach().center + Eigen::Vector3d(0.45, 0.1, 0.0);
  std::vector<std::uint64_t> bits(4);
  for (auto _ : state) benchmark::DoNotOptimize(sampler.sample(arm(), centre, bits));
}
BENCHMARK(BM_SampleVoxel)->Unit(benchmark::kMicrosecond);

/// The other build step: fitting the shapes of one such voxel.
void BM_FitVoxel(benchmark::State& state) {
  const MapHeader header = MapHeader::for_oracle(arm(), MapSettings{});
  const VoxelSampler sampler(header);
  const Eigen::Vector3d centre = arm().reach().center + Eigen::Vector3d(0.45, 0.1, 0.0);
  std::vector<std::uint64_t> bits(4);
  sampler.sample(arm(), centre, bits);
  const auto directions = golden_spiral_directions(200);
  std::vector<std::uint8_t> mask(200);
  for (std::size_t i = 0; i < 200; ++i) mask[i] = (bits[i / 64] >> (i % 64)) & 1u;
  for (auto _ : state) benchmark::DoNotOptimize(fit_shape(directions, mask));
}
BENCHMARK(BM_FitVoxel)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace graspmap

BENCHMARK_MAIN();
