#include "graspmap/bench/table1_benchmark.hpp"

#include <cmath>
#include <cstdio>
#include <cstring>
#include <sstream>

#include "graspmap/core/error.hpp"
#include "graspmap/mesh/mesh_io.hpp"

namespace graspmap {

namespace {

double attempts_per_grasp(const PlanResult& result) {
  return result.grasps.empty()
             ? 0.0
             : static_cast<double>(result.attempts) / static_cast<double>(result.grasps.size());
}

PlanResult run_planner(const PlanningContext& context, std::shared_ptr<const FaceSampler> sampler,
                       const Table1Options& options, const std::string& task,
                       std::uint64_t seed_offset = 1) {
  const GraspPlanner planner(standard_stages(context, std::move(sampler)));
  PlannerOptions plan;
  plan.count = options.grasps;
  plan.seed = options.seed + seed_offset;
  plan.threads = options.threads;
  plan.stop_requested = options.stop_requested;
  if (options.on_progress)
    plan.on_progress = [&](std::size_t found, std::uint64_t) {
      options.on_progress(task, found, options.grasps);
    };
  return planner.plan(plan);
}

std::string result_line(const std::string& what, const PlanResult& result) {
  char line[240];
  std::snprintf(line, sizeof line,
                "%s: %zu grasps in %llu attempts, %.2f ms per grasp, mean quality %.4f%s",
                what.c_str(), result.grasps.size(),
                static_cast<unsigned long long>(result.attempts), result.time_per_grasp_ms(),
                result.mean_quality(), result.exhausted ? " (attempt limit reached)" : "");
  return line;
}

}  // namespace

double Table1Row::speedup() const {
  return positive_ratio(original.time_per_grasp_ms(), with_map.time_per_grasp_ms());
}
double Table1Row::quality_ratio() const {
  return positive_ratio(with_map.mean_quality(), original.mean_quality());
}
double Table1Row::attempt_ratio() const {
  return positive_ratio(attempts_per_grasp(original), attempts_per_grasp(with_map));
}
DiversityComparison Table1Row::diversity() const {
  return compare_diversity(original, with_map, second_original);
}

std::vector<Table1Row> run_table1_benchmark(const Table1Options& options) {
  if (options.grasps == 0 || options.map_grasps == 0)
    throw InputError("Table 1 needs at least one grasp per map and per planner");
  options.sampler.validate();
  const auto hand = HandModel::load_named(options.hand);
  const auto note = [&](const std::string& line) {
    if (options.on_note) options.on_note(line);
  };
  std::vector<Table1Row> rows;
  for (const std::string& object : options.objects) {
    auto mesh = std::make_shared<const TriangleMesh>(load_object(object).mesh);
    const PlanningContext context = PlanningContext::create(mesh, hand, options.setup);
    Table1Row row;
    row.object = object;
    row.faces = mesh->num_faces();

    GraspMapBuildOptions build;
    build.grasps = options.map_grasps;
    build.seed = options.seed;
    build.threads = options.threads;
    build.stop_requested = options.stop_requested;
    const std::string map_task = object + ": grasp map";
    if (options.on_progress)
      build.on_progress = [&](std::size_t found, std::uint64_t) {
        options.on_progress(map_task, found, options.map_grasps);
      };
    // The file's name, not its folders, labels the cache file of an object given as a mesh file.
    const std::string label = std::filesystem::path(object).stem().string();
    const std::filesystem::path file =
        grasp_map_cache_path(context, build, options.cache_dir, label);
    note(object + ": grasp map " + file.string() + " (" + std::to_string(options.map_grasps) +
         " grasps, seed " + std::to_string(options.seed) + ")");
    const GraspMap map = cached_grasp_map(context, build, options.cache_dir, label, &row.map_file);
    if (!row.map_file.rebuild_reason.empty())
      note(object + ": rebuilt the cached map: " + row.map_file.rebuild_reason);
    char built[160];
    std::snprintf(built, sizeof built, ": built the map in %.1f s", row.map_file.build_seconds);
    if (row.map_file.resumed_attempts > 0)
      std::snprintf(built + std::strlen(built), sizeof built - std::strlen(built),
                    " (resumed from its checkpoint at %zu grasps, %llu attempts)",
                    row.map_file.resumed_grasps,
                    static_cast<unsigned long long>(row.map_file.resumed_attempts));
    note(object + (row.map_file.built ? built : ": reused the cached map"));
    row.map_grasps = map.grasps();
    row.map_attempts = map.attempts();
    row.map_coverage = map.coverage();

    row.original = run_planner(context, nullptr, options, object + ": original");
    note(result_line(object + ", original planner", row.original));
    row.with_map =
        run_planner(context, std::make_shared<const GraspMapSampler>(map, *mesh, options.sampler),
                    options, object + ": grasp map planner");
    note(result_line(object + ", grasp-map planner", row.with_map));
    row.second_original =
        run_planner(context, nullptr, options, object + ": original, seed + 2", 2);
    note(result_line(object + ", original planner with seed + 2 (for the family recall)",
                     row.second_original));
    row.has_paper = paper_table1(object, row.paper);
    rows.push_back(std::move(row));
  }
  return rows;
}

std::string table1_markdown(const std::vector<Table1Row>& rows, const Table1Options& options) {
  std::ostringstream out;
  char line[512];
  out << "Table 1: " << options.grasps << " grasps per planner and object, maps of "
      << options.map_grasps << " grasps (seed " << options.seed << "; planners seed "
      << options.seed + 1 << "), " << options.threads << " thread(s), hand " << options.hand
      << ", quality " << to_string(options.setup.metric) << " (" << to_string(options.setup.gws)
      << " GWS, " << to_string(options.setup.ows.forces) << " OWS).\n\n"
      << "| object | original ms/grasp | original quality | grasp map ms/grasp | grasp map "
         "quality | speed-up | quality ratio | paper: original ms, quality | paper: grasp map "
         "ms, quality | paper speed-up | paper quality ratio |\n"
      << "|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const Table1Row& row : rows) {
    std::snprintf(line, sizeof line, "| %s | %.2f | %.4f | %.2f | %.4f | %.2fx | %.3f |",
                  row.object.c_str(), row.original.time_per_grasp_ms(), row.original.mean_quality(),
                  row.with_map.time_per_grasp_ms(), row.with_map.mean_quality(), row.speedup(),
                  row.quality_ratio());
    out << line;
    if (row.has_paper) {
      const PaperFigures& p = row.paper;
      std::snprintf(line, sizeof line, " %.0f, %.3f | %.0f, %.3f | %.2fx | %.3f |\n", p.original_ms,
                    p.original_quality, p.improved_ms, p.improved_quality, p.speedup(),
                    p.quality_ratio());
      out << line;
    } else {
      out << " | | | |\n";
    }
  }
  out << "\n| object | faces | map grasps | map attempts | map coverage | map | original "
         "attempts/grasp | grasp map attempts/grasp | attempt ratio |\n"
      << "|---|---|---|---|---|---|---|---|---|\n";
  for (const Table1Row& row : rows) {
    std::snprintf(line, sizeof line,
                  "| %s | %zu | %llu | %llu | %.3f | %s | %.1f | %.1f | %.2fx |\n",
                  row.object.c_str(), row.faces, static_cast<unsigned long long>(row.map_grasps),
                  static_cast<unsigned long long>(row.map_attempts), row.map_coverage,
                  row.map_file.built ? "built" : "cached", attempts_per_grasp(row.original),
                  attempts_per_grasp(row.with_map), row.attempt_ratio());
    out << line;
  }
  out << "\n| object |" << diversity_header("original", "grasp map")
      << " original (seed + 2) clusters / faces |\n|---|---|---|---|---|---|\n";
  for (const Table1Row& row : rows) {
    const GraspDiversity second = grasp_diversity(row.second_original.grasps);
    out << "| " << row.object << " |" << diversity_cells(row.diversity()) << " "
        << second.palm_pose_clusters << " / " << second.distinct_faces << " |\n";
  }
  out << "\n(Clusters: greedy palm-pose clusters, 2 cm and 30 degrees; faces: distinct contact "
         "faces; cluster ratio: grasp map over original clusters; family recall: the share of "
         "the original planner's clusters the grasp-map planner hits over the share its seed + 2 "
         "run hits.)\n";
  return out.str();
}

}  // namespace graspmap
