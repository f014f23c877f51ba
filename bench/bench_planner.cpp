// Planner benchmarks: whole plans of the hand-aware planner (default hand, 1 thread) with the
// library's ball tree (HandAwareOptions::library_tree) and with every library sample of a
// finger's window screened one by one. Both give the same grasps (the tests compare them
// attempt by attempt); the counters say so here too: attempts, mean quality and palm-pose
// clusters must be equal in the two rows of an object, only the time differs.
//
//   build/bin/bench_planner
#include <benchmark/benchmark.h>

#include <map>
#include <memory>
#include <string>
#include <utility>

#include "graspmap/mesh/builtin_objects.hpp"
#include "graspmap/planner/grasp_diversity.hpp"
#include "graspmap/planner/standard_planner.hpp"

namespace graspmap {
namespace {

const PlanningContext& context(const std::string& object, bool library_tree) {
  static std::map<std::pair<std::string, bool>, PlanningContext> contexts;
  const auto key = std::make_pair(object, library_tree);
  auto found = contexts.find(key);
  if (found == contexts.end()) {
    PlannerSetup setup;
    setup.sampling = ContactSampling::Hand;
    setup.hand_aware.library_tree = library_tree;
    setup.self_collision_check = true;  // as `graspmap plan` does by default
    found = contexts
                .emplace(key, PlanningContext::create(
                                  std::make_shared<const TriangleMesh>(make_builtin_object(object)),
                                  HandModel::load_named("default"), setup))
                .first;
  }
  return found->second;
}

void BM_HandAwarePlan(benchmark::State& state, const std::string& object, bool library_tree) {
  const PlanningContext& planning = context(object, library_tree);
  const GraspPlanner planner(standard_stages(planning));
  PlannerOptions options;
  options.count = static_cast<std::size_t>(state.range(0));
  options.seed = 1;
  options.threads = 1;
  PlanResult result;
  for (auto _ : state) result = planner.plan(options);
  const double grasps = static_cast<double>(result.grasps.size());
  state.counters["grasps"] = grasps;
  state.counters["attempts_per_grasp"] = static_cast<double>(result.attempts) / grasps;
  state.counters["mean_quality"] = result.mean_quality();
  state.counters["palm_pose_clusters"] =
      static_cast<double>(grasp_diversity(result.grasps).palm_pose_clusters);
  state.counters["ms_per_grasp"] = result.time_per_grasp_ms();
}

BENCHMARK_CAPTURE(BM_HandAwarePlan, martini_tree, std::string("martini"), true)->Arg(50);
BENCHMARK_CAPTURE(BM_HandAwarePlan, martini_scan, std::string("martini"), false)->Arg(50);
BENCHMARK_CAPTURE(BM_HandAwarePlan, mug_tree, std::string("mug"), true)->Arg(50);
BENCHMARK_CAPTURE(BM_HandAwarePlan, mug_scan, std::string("mug"), false)->Arg(50);
BENCHMARK_CAPTURE(BM_HandAwarePlan, sphere_tree, std::string("sphere"), true)->Arg(10);
BENCHMARK_CAPTURE(BM_HandAwarePlan, sphere_scan, std::string("sphere"), false)->Arg(10);
BENCHMARK_CAPTURE(BM_HandAwarePlan, banana_tree, std::string("banana"), true)->Arg(50);
BENCHMARK_CAPTURE(BM_HandAwarePlan, banana_scan, std::string("banana"), false)->Arg(50);

}  // namespace
}  // namespace graspmap

BENCHMARK_MAIN();
