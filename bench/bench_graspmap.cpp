// Grasp-map benchmarks: the biased sampler's draw (O(1), against the uniform sampler), building
// it (features, smoothing, alias table), and the measurement behind the theta defaults:
//   bench_graspmap --theta-sweep OBJECT [MAP_GRASPS [GRASPS [THREADS [CACHE_DIR]]]]
// builds (or takes from CACHE_DIR, default graspmap-cache, shared with `bench table1`) OBJECT's
// map with the original planner (seed 1), then plans GRASPS grasps (seed 2) with the uniform
// sampler and with the grasp-map sampler for a grid of settings (theta, floor, frequency
// feature), all in the same run, and prints time and attempts per grasp and mean quality of each
// as a Markdown table.
#include <benchmark/benchmark.h>

#include <algorithm>

#include <cstdlib>
#include <cstring>
#include <iomanip>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "graspmap/grasp_map/grasp_map.hpp"
#include "graspmap/grasp_map/grasp_map_builder.hpp"
#include "graspmap/grasp_map/grasp_map_cache.hpp"
#include "graspmap/grasp_map/grasp_map_sampler.hpp"
#include "graspmap/hand/hand_model.hpp"
#include "graspmap/mesh/builtin_objects.hpp"

namespace graspmap {
namespace {

/// A sphere of about `faces` triangles with a random grasp map (a quarter of the faces used).
struct Fixture {
  TriangleMesh mesh;
  GraspMap map;
};

const Fixture& fixture(int resolution) {
  static std::vector<std::pair<int, Fixture>> cache;
  for (const auto& [r, f] : cache)
    if (r == resolution) return f;
  TriangleMesh mesh = make_builtin_object("sphere", resolution);
  GraspMapParameters parameters;
  parameters.hand_name = "bench";
  GraspMap map(mesh, parameters);
  Rng rng(7);
  for (std::size_t g = 0; g < mesh.num_faces(); ++g) {
    const std::size_t faces[3] = {rng.below(mesh.num_faces() / 4), rng.below(mesh.num_faces()),
                                  rng.below(mesh.num_faces() / 4)};
    map.add_grasp(faces, rng.uniform());
  }
  cache.emplace_back(resolution, Fixture{std::move(mesh), std::move(map)});
  return cache.back().second;
}

void BM_GraspMapSamplerDraw(benchmark::State& state) {
  const Fixture& f = fixture(static_cast<int>(state.range(0)));
  const GraspMapSampler sampler(f.map, f.mesh);
  Rng rng(1);
  std::size_t sum = 0;
  for (auto _ : state) sum += sampler.sample(rng);
  benchmark::DoNotOptimize(sum);
  state.counters["faces"] = static_cast<double>(f.mesh.num_faces());
}
BENCHMARK(BM_GraspMapSamplerDraw)->Arg(16)->Arg(64)->Arg(256);

void BM_UniformSamplerDraw(benchmark::State& state) {
  const Fixture& f = fixture(static_cast<int>(state.range(0)));
  const UniformFaceSampler sampler(f.mesh);
  Rng rng(1);
  std::size_t sum = 0;
  for (auto _ : state) sum += sampler.sample(rng);
  benchmark::DoNotOptimize(sum);
  state.counters["faces"] = static_cast<double>(f.mesh.num_faces());
}
BENCHMARK(BM_UniformSamplerDraw)->Arg(16)->Arg(64)->Arg(256);

void BM_GraspMapSamplerBuild(benchmark::State& state) {
  const Fixture& f = fixture(static_cast<int>(state.range(0)));
  GraspMapSamplerOptions options;
  options.smoothing_rings = static_cast<int>(state.range(1));
  for (auto _ : state) {
    const GraspMapSampler sampler(f.map, f.mesh, options);
    benchmark::DoNotOptimize(sampler.probability(0));
  }
  state.counters["faces"] = static_cast<double>(f.mesh.num_faces());
}
BENCHMARK(BM_GraspMapSamplerBuild)
    ->Args({64, 0})
    ->Args({256, 0})
    ->Args({256, 1})
    ->Args({256, 2})
    ->Unit(benchmark::kMillisecond);

struct Row {
  std::string name;
  double ms_per_grasp = 0.0;
  double mean_quality = 0.0;
  double attempts_per_grasp = 0.0;
};

Row plan_with(const PlanningContext& context, std::shared_ptr<const FaceSampler> sampler,
              std::size_t grasps, int threads, const std::string& name) {
  const GraspPlanner planner(standard_stages(context, std::move(sampler)));
  PlannerOptions options;
  options.count = grasps;
  options.seed = 2;  // the map's seed is 1: the measured grasps are not the map's
  options.threads = threads;
  const PlanResult result = planner.plan(options);
  const double found = static_cast<double>(std::max<std::size_t>(1, result.grasps.size()));
  Row row{name, result.time_per_grasp_ms(), result.mean_quality(),
          static_cast<double>(result.attempts) / found};
  std::cerr << "  " << name << ": " << row.ms_per_grasp << " ms per grasp, "
            << row.attempts_per_grasp << " attempts per grasp, quality " << row.mean_quality
            << "\n";
  return row;
}

/// One sampler setting of the sweep.
struct Setting {
  double quality, frequency, mean, floor;
  FrequencyFeature feature;
  int rings = 0;
};

int theta_sweep(const std::string& object, std::size_t map_grasps, std::size_t grasps, int threads,
                const std::string& cache_dir) {
  auto mesh = std::make_shared<const TriangleMesh>(make_builtin_object(object));
  const PlanningContext context = PlanningContext::create(mesh, HandModel::load_default(), {});
  GraspMapBuildOptions build;
  build.grasps = map_grasps;
  build.threads = threads;
  GraspMapCacheInfo info;
  const GraspMap map = cached_grasp_map(context, build, cache_dir, object, &info);
  std::cerr << object << ": map of " << map.grasps() << " grasps, coverage " << map.coverage()
            << (info.built ? ", built " : ", cached ") << info.file << "\n";
  std::vector<Row> rows = {plan_with(context, nullptr, grasps, threads, "uniform")};
  constexpr FrequencyFeature kAbsolute = FrequencyFeature::Absolute;
  const std::vector<Setting> settings = {
      {0, 4, 0, 0.05, kAbsolute},   {4, 0, 0, 0.05, kAbsolute},
      {2, 2, 0, 0.05, kAbsolute},   {4, 4, 0, 0.05, kAbsolute},
      {8, 8, 0, 0.05, kAbsolute},   {4, 8, 0, 0.05, kAbsolute},
      {8, 4, 0, 0.05, kAbsolute},   {4, 4, 4, 0.05, kAbsolute},
      {2, 4, 4, 0.05, kAbsolute},   {4, 8, 4, 0.05, kAbsolute},
      {0, 4, 4, 0.05, kAbsolute},   {4, 4, 8, 0.05, kAbsolute},
      {8, 8, 8, 0.05, kAbsolute},   {4, 4, 4, 0.01, kAbsolute},
      {4, 4, 4, 0.2, kAbsolute},    {4, 4, 4, 0.05, FrequencyFeature::PerUnitArea},
      {4, 4, 4, 0.05, kAbsolute, 1}};
  for (const Setting& setting : settings) {
    GraspMapSamplerOptions options;
    options.theta_max_quality = setting.quality;
    options.theta_frequency = setting.frequency;
    options.theta_mean_quality = setting.mean;
    options.floor = setting.floor;
    options.frequency_feature = setting.feature;
    options.smoothing_rings = setting.rings;
    auto sampler = std::make_shared<const GraspMapSampler>(map, *mesh, options);
    std::ostringstream name;
    name << "q " << setting.quality << ", f " << setting.frequency << ", mean " << setting.mean
         << ", floor " << setting.floor
         << (setting.feature == FrequencyFeature::PerUnitArea ? ", per area" : "");
    if (setting.rings > 0) name << ", " << setting.rings << "-ring smoothing";
    rows.push_back(plan_with(context, sampler, grasps, threads, name.str()));
  }
  std::cout << "| " << object << " (" << map.grasps() << "-grasp map, " << grasps
            << " grasps, seed 2) | ms per grasp | attempts per grasp | mean quality | speed-up "
               "| attempt ratio | quality ratio |\n"
            << "|---|---|---|---|---|---|---|\n";
  for (const Row& row : rows)
    std::cout << std::fixed << std::setprecision(3) << "| " << row.name << " | " << row.ms_per_grasp
              << " | " << std::setprecision(1) << row.attempts_per_grasp << " | "
              << std::setprecision(4) << row.mean_quality << " | " << std::setprecision(2)
              << rows[0].ms_per_grasp / row.ms_per_grasp << "x | "
              << rows[0].attempts_per_grasp / row.attempts_per_grasp << "x | "
              << std::setprecision(3) << row.mean_quality / rows[0].mean_quality << " |\n";
  return 0;
}

}  // namespace
}  // namespace graspmap

int main(int argc, char** argv) {
  if (argc >= 3 && std::strcmp(argv[1], "--theta-sweep") == 0) {
    const std::size_t map_grasps = argc > 3 ? std::stoul(argv[3]) : 2000;
    const std::size_t grasps = argc > 4 ? std::stoul(argv[4]) : 200;
    const int threads = argc > 5 ? std::stoi(argv[5]) : 2;
    const std::string cache_dir = argc > 6 ? argv[6] : graspmap::kDefaultGraspMapCacheDir;
    return graspmap::theta_sweep(argv[2], map_grasps, grasps, threads, cache_dir);
  }
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
