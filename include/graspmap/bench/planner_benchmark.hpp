#pragma once

#include <functional>
#include <string>
#include <vector>

#include "graspmap/bench/benchmark_options.hpp"
#include "graspmap/bench/paper_figures.hpp"
#include "graspmap/planner/standard_planner.hpp"

namespace graspmap {

/// `seed` seeds the planner.
struct PlannerBenchmarkOptions : BenchmarkOptions {
  std::size_t grasps = 100;  ///< grasps per object and thread count
  std::vector<int> threads = {1, 2};
  /// Called with a line of progress for a person (object, threads, result).
  std::function<void(const std::string&)> on_row;
};

struct PlannerBenchmarkRow {
  std::string object;
  int threads = 1;
  double setup_seconds =
      0.0;  ///< OWS, locator, posture library, collision shapes (once per object)
  PlanResult result;
  double paper_ms = 0.0;  ///< the paper's Table 1 original-planner time (0 if none)
  double paper_quality = 0.0;
  GwsNorm gws = GwsNorm::L1;  ///< the quality's conventions (PlannerSetup)
  OwsForces ows = OwsForces::Cone;
};

/// The original planner (uniform face sampling, full pipeline) on each object with each thread
/// count: the planner's own benchmark and the baseline of Table 1.
std::vector<PlannerBenchmarkRow> run_planner_benchmark(const PlannerBenchmarkOptions& options);

/// A Markdown table: object, threads, grasps, ms per grasp, mean quality, attempts, the paper's
/// figures and the speed-up over them; then the funnel of every row.
std::string planner_benchmark_markdown(const std::vector<PlannerBenchmarkRow>& rows);

}  // namespace graspmap
