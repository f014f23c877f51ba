// Grasp-map benchmarks: the biased sampler's draw (O(1), against the uniform sampler), building
// it (features, smoothing, alias table), and the measurement behind the theta defaults:
//   bench_graspmap --theta-sweep OBJECT [MAP_GRASPS [GRASPS [THREADS]]]
// builds OBJECT's map with the original planner (seed 1), then plans GRASPS grasps (seed 2)
// with the uniform sampler and with the grasp-map sampler for a grid of theta values, all in the
// same run, and prints time per grasp and mean quality of each as a Markdown table.
#include <benchmark/benchmark.h>

#include <cstdlib>
#include <cstring>
#include <iomanip>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "graspmap/graspmap/grasp_map.hpp"
#include "graspmap/graspmap/grasp_map_sampler.hpp"
#include "graspmap/mesh/builtin_objects.hpp"
#ifdef GRASPMAP_HAVE_MAP_BUILDER
#include "graspmap/graspmap/grasp_map_builder.hpp"
#include "graspmap/hand/hand_model.hpp"
#endif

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

#ifdef GRASPMAP_HAVE_MAP_BUILDER
struct Row {
  std::string name;
  double ms_per_grasp = 0.0;
  double mean_quality = 0.0;
};

Row plan_with(const PlanningContext& context, std::shared_ptr<const FaceSampler> sampler,
              std::size_t grasps, int threads, const std::string& name) {
  const GraspPlanner planner(standard_stages(context, std::move(sampler)));
  PlannerOptions options;
  options.count = grasps;
  options.seed = 2;
  options.threads = threads;
  const PlanResult result = planner.plan(options);
  return {name, result.time_per_grasp_ms(), result.mean_quality()};
}

int theta_sweep(const std::string& object, std::size_t map_grasps, std::size_t grasps,
                int threads) {
  auto mesh = std::make_shared<const TriangleMesh>(make_builtin_object(object));
  const PlanningContext context = PlanningContext::create(mesh, HandModel::load_default(), {});
  GraspMapBuildOptions build;
  build.grasps = map_grasps;
  build.threads = threads;
  const GraspMap map = build_grasp_map(context, build);
  std::cerr << object << ": map of " << map.grasps() << " grasps, coverage " << map.coverage()
            << "\n";
  std::vector<Row> rows = {plan_with(context, nullptr, grasps, threads, "uniform")};
  const std::vector<std::pair<double, double>> thetas = {{0, 4}, {4, 0}, {2, 2}, {4, 4}, {8, 8}};
  for (const auto& [quality, frequency] : thetas) {
    GraspMapSamplerOptions options;
    options.theta_max_quality = quality;
    options.theta_frequency = frequency;
    auto sampler = std::make_shared<const GraspMapSampler>(map, *mesh, options);
    std::ostringstream name;
    name << "theta_q " << quality << ", theta_f " << frequency;
    rows.push_back(plan_with(context, sampler, grasps, threads, name.str()));
    std::cerr << "  " << name.str() << " done\n";
  }
  std::cout << "| " << object << " (" << map_grasps << "-grasp map, " << grasps
            << " grasps, seed 2) | ms per grasp | mean quality | speed-up | quality ratio |\n"
            << "|---|---|---|---|---|\n";
  for (const Row& row : rows)
    std::cout << std::fixed << std::setprecision(3) << "| " << row.name << " | " << row.ms_per_grasp
              << " | " << row.mean_quality << " | " << rows[0].ms_per_grasp / row.ms_per_grasp
              << " | " << row.mean_quality / rows[0].mean_quality << " |\n";
  return 0;
}
#endif

}  // namespace
}  // namespace graspmap

int main(int argc, char** argv) {
  if (argc >= 3 && std::strcmp(argv[1], "--theta-sweep") == 0) {
#ifdef GRASPMAP_HAVE_MAP_BUILDER
    const std::size_t map_grasps = argc > 3 ? std::stoul(argv[3]) : 2000;
    const std::size_t grasps = argc > 4 ? std::stoul(argv[4]) : 200;
    const int threads = argc > 5 ? std::stoi(argv[5]) : 2;
    return graspmap::theta_sweep(argv[2], map_grasps, grasps, threads);
#else
    std::cerr << "bench_graspmap: --theta-sweep needs the planner module\n";
    return 1;
#endif
  }
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
