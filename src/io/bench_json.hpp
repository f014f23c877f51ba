#pragma once

// The benchmarks' --out JSON (layouts in the README's `graspmap bench` sections). Internal
// (src/io, not installed), like grasp_json.hpp.

#include <vector>

#include <nlohmann/json.hpp>

#include "graspmap/bench/configurability_benchmark.hpp"
#include "graspmap/bench/diversity_comparison.hpp"
#include "graspmap/bench/planner_benchmark.hpp"
#include "graspmap/bench/pooled_placements.hpp"
#include "graspmap/bench/reachability_benchmark.hpp"
#include "graspmap/bench/sampler_benchmark.hpp"
#include "graspmap/bench/table1_benchmark.hpp"

namespace graspmap {

/// {"cluster_ratio", "family_recall", "family_recall_shares": {"improved", "second_original"}}
/// (family_recall null when undefined).
nlohmann::json diversity_comparison_json(const DiversityComparison& comparison);
nlohmann::json configurability_json(const ConfigurabilityResult& result);
nlohmann::json planner_benchmark_json(const std::vector<PlannerBenchmarkRow>& rows);
nlohmann::json sampler_benchmark_json(const std::vector<SamplerBenchmarkRow>& rows);
/// The grasp-map sampler's parameters, as the benches record them.
nlohmann::json sampler_options_json(const GraspMapSamplerOptions& sampler);
nlohmann::json table1_json(const std::vector<Table1Row>& rows, const Table1Options& options);
/// Table 2 and the sweep: the scene, the improved planner's sampler and one entry per placement.
nlohmann::json pooled_placements_json(const std::vector<PooledPlacement>& pooled);
nlohmann::json reachability_json(const std::vector<ReachabilityRow>& rows,
                                 const ReachabilityScene& scene,
                                 const GraspMapSamplerOptions& sampler);

}  // namespace graspmap
