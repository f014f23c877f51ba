#include "graspmap/bench/planner_benchmark.hpp"

#include <cstdio>
#include <sstream>

#include "graspmap/bench/paper_figures.hpp"
#include "graspmap/core/timing.hpp"
#include "graspmap/mesh/mesh_io.hpp"
#include "graspmap/planner/grasp_io.hpp"

namespace graspmap {

std::vector<PlannerBenchmarkRow> run_planner_benchmark(const PlannerBenchmarkOptions& options) {
  const auto hand = HandModel::load_named(options.hand);
  std::vector<PlannerBenchmarkRow> rows;
  for (const std::string& object : options.objects) {
    const Stopwatch setup_clock;
    auto mesh = std::make_shared<const TriangleMesh>(load_object(object).mesh);
    const PlanningContext context = PlanningContext::create(mesh, hand, options.setup);
    const double setup_seconds = setup_clock.seconds();
    const GraspPlanner planner(standard_stages(context));
    for (int threads : options.threads) {
      PlannerOptions plan;
      plan.count = options.grasps;
      plan.seed = options.seed;
      plan.threads = threads;
      PlannerBenchmarkRow row;
      row.object = object;
      row.threads = threads;
      row.gws = options.setup.gws;
      row.ows = options.setup.ows.forces;
      row.setup_seconds = setup_seconds;
      row.result = planner.plan(plan);
      PaperFigures paper{};
      if (paper_table1(object, paper)) {
        row.paper_ms = paper.original_ms;
        row.paper_quality = paper.original_quality;
      }
      if (options.on_row) {
        char line[200];
        std::snprintf(line, sizeof line,
                      "%s, %d thread(s): %zu grasps, %.3f ms per grasp, mean quality %.4f",
                      object.c_str(), threads, row.result.grasps.size(),
                      row.result.time_per_grasp_ms(), row.result.mean_quality());
        options.on_row(line);
      }
      rows.push_back(std::move(row));
    }
  }
  return rows;
}

namespace {
/// The share of the funnel's stage time spent outside stage `name` (0 when nothing was timed):
/// what the time per grasp would be if that stage cost nothing, as a fraction of it.
double share_outside(const std::vector<StageCount>& funnel, const std::string& name) {
  double total = 0.0, inside = 0.0;
  for (const StageCount& stage : funnel) {
    total += stage.seconds;
    if (stage.stage == name) inside += stage.seconds;
  }
  return total > 0.0 ? (total - inside) / total : 0.0;
}
}  // namespace

std::string planner_benchmark_markdown(const std::vector<PlannerBenchmarkRow>& rows) {
  std::ostringstream out;
  char line[400];
  out << "| object | threads | grasps | ms per grasp | mean quality | attempts | setup s | "
         "paper ms | paper quality | faster than paper | ms per grasp outside the hand "
         "configuration |\n"
      << "|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& row : rows) {
    const double ms = row.result.time_per_grasp_ms();
    std::snprintf(line, sizeof line,
                  "| %s | %d | %zu | %.3f | %.4f | %llu | %.2f | %.0f | %.3f | %.2fx | %.3f |\n",
                  row.object.c_str(), row.threads, row.result.grasps.size(), ms,
                  row.result.mean_quality(), static_cast<unsigned long long>(row.result.attempts),
                  row.setup_seconds, row.paper_ms, row.paper_quality,
                  row.paper_ms > 0 && ms > 0 ? row.paper_ms / ms : 0.0,
                  ms * share_outside(row.result.funnel, "hand_configuration"));
    out << line;
  }
  for (const auto& row : rows) {
    out << "\nFunnel, " << row.object << ", " << row.threads << " thread(s):\n\n"
        << funnel_to_markdown(row.result.funnel);
  }
  return out.str();
}

}  // namespace graspmap
