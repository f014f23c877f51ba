// graspmap bench table2 | sweep: reachable grasps, original vs improved planner.
#include <functional>
#include <memory>
#include <optional>
#include <utility>

#include "arm_options.hpp"
#include "bench_json.hpp"
#include "bench_plots.hpp"
#include "cli_common.hpp"
#include "graspmap/bench/reachability_benchmark.hpp"
#include "graspmap/core/atomic_file.hpp"
#include "graspmap/core/error.hpp"
#include "graspmap_cli.hpp"

namespace graspmap::cli {

namespace {

struct ReachabilityBenchArgs {
  ReachabilityBenchmarkOptions options;
  ArmOptions arm;
  std::string cache_dir = kDefaultGraspMapCacheDir;
  std::string capmap;
  std::string out;
  std::string markdown;
  std::string heatmap;
  PlotOption plot;
  SweepOptions sweep;
  std::vector<std::string> object_grasps;  ///< NAME=N
  SamplerArgs sampler;
  int repeats = 1;  ///< runs with seeds seed, seed + 2, ..., pooled
};

// "NAME=N" with N >= 1, else nothing.
std::optional<std::pair<std::string, std::size_t>> parse_object_grasps(const std::string& text) {
  const auto equals = text.rfind('=');
  if (equals == std::string::npos || equals == 0 || equals + 1 == text.size()) return std::nullopt;
  const std::string digits = text.substr(equals + 1);
  if (digits.size() > 9 || digits.find_first_not_of("0123456789") != std::string::npos)
    return std::nullopt;
  const std::size_t n = std::stoul(digits);
  if (n < 1) return std::nullopt;
  return std::make_pair(text.substr(0, equals), n);
}

// The options both commands share.
void add_common(CLI::App& command, ReachabilityBenchArgs& args, std::size_t default_grasps) {
  args.options.grasps = default_grasps;
  add_hand_option(command, args.options.hand);
  command.add_option("--grasps", args.options.grasps, "reachable grasps per planner and placement")
      ->check(CLI::Range(1, 1000000))
      ->capture_default_str();
  command
      .add_option("--object-grasps", args.object_grasps,
                  "per-object grasp counts overriding --grasps, as NAME=N (e.g. sphere=300)")
      ->check([](const std::string& text) {
        return parse_object_grasps(text) ? std::string() : "expected NAME=N with N >= 1";
      });
  add_seed_option(command, args.options.seed);
  command
      .add_option("--repeats", args.repeats,
                  "run N times, with seeds SEED, SEED + 2, ... (maps and planners of each run "
                  "seeded as one run's), and pool each placement's grasps over the runs")
      ->check(CLI::Range(1, 1000))
      ->capture_default_str();
  add_threads_option(command, args.options.threads, "worker threads (0 = all cores)");
  command
      .add_option("--max-attempts", args.options.max_attempts,
                  "attempts per planner and placement before giving up (0 = the planner's "
                  "default)")
      ->capture_default_str();
  command
      .add_option("--cache-dir", args.cache_dir,
                  "where the capability map and the grasp maps are kept between runs")
      ->capture_default_str();
  args.arm.add_to(command,
                  "arm the objects are put in front of: default (the shipped iiwa 14) or a URDF "
                  "file (with --base and --tip); the workspace centre is taken from its own "
                  "capability map");
  command.add_option("--capmap", args.capmap,
                     "use this capability map of the arm instead of the cached one");
  command
      .add_option("--voxel", args.options.capmap_settings.voxel_edge,
                  "voxel edge of the cached capability map (m)")
      ->capture_default_str();
  command
      .add_option("--map-grasps", args.options.map_grasps,
                  "original-planner grasps in each object's grasp map (built once, cached)")
      ->check(CLI::Range(1, 10000000))
      ->capture_default_str();
  args.sampler.add_to(command);
  add_out_option(command, args.out, "write the results as JSON to this file");
  command.add_option("--markdown", args.markdown, "also write the Markdown tables to this file");
}

// The output files are checked before the run, which can take hours.
void check_targets(const ReachabilityBenchArgs& args) {
  if (args.repeats > 1 && (!args.heatmap.empty() || !args.plot.path.empty()))
    throw InputError("--heatmap and --plot draw one run; leave them out with --repeats " +
                     std::to_string(args.repeats));
  for (const std::string& path : {args.out, args.markdown, args.heatmap})
    if (!path.empty() && path != "-") require_writable_target(path);
  args.plot.check_target();
}

void prepare(ReachabilityBenchArgs& args) {
  args.options.arm = std::make_shared<const ArmModel>(args.arm.load());
  args.options.arm_label = args.arm.arm;
  args.options.cache_dir = args.cache_dir;
  args.options.capmap = args.capmap;
  args.options.sampler = args.sampler.resolved();
  for (const std::string& text : args.object_grasps) {
    const auto entry = parse_object_grasps(text);  // checked by the option's validator
    args.options.object_grasps[entry->first] = entry->second;
  }
  args.options.on_progress = [](const std::string& line) { note(line); };
}

void write_outputs(const ReachabilityBenchArgs& args, const std::string& markdown,
                   const std::vector<ReachabilityRow>& rows, const ReachabilityScene& scene,
                   PlotPage (*plot)(const nlohmann::json&)) {
  std::cout << markdown << std::flush;
  if (!args.markdown.empty()) write_text_atomically(args.markdown, markdown);
  const nlohmann::json json = reachability_json(rows, scene, args.options.sampler);
  if (!args.out.empty()) write_json(args.out, json);
  args.plot.write(plot(json));
}

/// `run(options)` once per seed of --repeats, then the runs' tables, the pooled table and one
/// JSON document {"runs": [...], "pooled": [...]}. One run writes exactly what it always did.
void run_repeated(ReachabilityBenchArgs& args,
                  const std::function<std::vector<ReachabilityRow>(
                      const ReachabilityBenchmarkOptions&, ReachabilityScene*)>& run,
                  std::string (*markdown)(const std::vector<ReachabilityRow>&),
                  PlotPage (*plot)(const nlohmann::json&)) {
  if (args.repeats == 1) {
    ReachabilityScene scene;
    const auto rows = run(args.options, &scene);
    if (!args.heatmap.empty()) write_text_atomically(args.heatmap, sweep_csv(rows));
    write_outputs(args, markdown(rows), rows, scene, plot);
    return;
  }
  std::vector<std::vector<ReachabilityRow>> runs;
  nlohmann::json run_json = nlohmann::json::array();
  std::string text;
  ReachabilityBenchmarkOptions options = args.options;
  for (int r = 0; r < args.repeats; ++r) {
    options.seed = args.options.seed + 2 * static_cast<std::uint64_t>(r);
    note("run " + std::to_string(r + 1) + " of " + std::to_string(args.repeats) + ", seed " +
         std::to_string(options.seed));
    ReachabilityScene scene;
    runs.push_back(run(options, &scene));
    nlohmann::json json = reachability_json(runs.back(), scene, options.sampler);
    json["seed"] = options.seed;
    run_json.push_back(std::move(json));
    text += "Seed " + std::to_string(options.seed) + ":\n\n" + markdown(runs.back()) + "\n";
  }
  const std::vector<PooledPlacement> pooled = pool_placements(runs);
  text += "Pooled over " + std::to_string(args.repeats) + " runs:\n\n" + pooled_markdown(pooled);
  std::cout << text << std::flush;
  if (!args.markdown.empty()) write_text_atomically(args.markdown, text);
  if (!args.out.empty())
    write_json(args.out, {{"runs", run_json}, {"pooled", pooled_placements_json(pooled)}});
}

}  // namespace

void register_bench_reachability_commands(CLI::App& bench) {
  auto table2 = std::make_shared<ReachabilityBenchArgs>();
  CLI::App* t2 = bench.add_subcommand(
      "table2",
      "the paper's Table 2: time per reachable grasp, original vs grasp map + capability map, "
      "objects at the centre of the arm's workspace");
  add_common(*t2, *table2, 1000);
  add_objects_option(*t2, table2->options.objects, "objects (built-in names or mesh files)");
  table2->plot.add_to(*t2,
                      "also draw the results as a page (HTML): bars of ms per reachable grasp, "
                      "quality and speed-up beside the paper's");
  t2->callback([table2] {
    check_targets(*table2);
    prepare(*table2);
    run_repeated(
        *table2,
        [](const ReachabilityBenchmarkOptions& options, ReachabilityScene* scene) {
          return run_table2(options, scene);
        },
        table2_markdown, table2_plot);
  });

  auto sweep = std::make_shared<ReachabilityBenchArgs>();
  CLI::App* sw = bench.add_subcommand(
      "sweep",
      "speed-up of the improved planner over positions from the workspace centre to its border "
      "and rotations about the vertical axis");
  add_common(*sw, *sweep, 100);
  sw->add_option("--object", sweep->sweep.object, "built-in name or mesh file")
      ->capture_default_str();
  sw->add_option("--positions", sweep->sweep.positions, "positions, centre to border")
      ->check(CLI::Range(1, 1000))
      ->capture_default_str();
  sw->add_option("--orientations", sweep->sweep.orientations,
                 "rotations about the vertical axis, evenly over a full turn")
      ->check(CLI::Range(1, 360))
      ->capture_default_str();
  sw->add_option("--border-fraction", sweep->sweep.border_fraction,
                 "the border is where the mean reachability index around the object falls "
                 "below this fraction of the centre's")
      ->check(finite_range(0.01, 0.99))
      ->capture_default_str();
  sw->add_option("--heatmap", sweep->heatmap, "speed-up per placement as CSV (x,y,z,yaw,...)");
  sweep->plot.add_to(*sw, "also draw the speed-up per placement as a heat map page (HTML)");
  sw->callback([sweep] {
    check_targets(*sweep);
    prepare(*sweep);
    const SweepOptions placements = sweep->sweep;
    run_repeated(
        *sweep,
        [placements](const ReachabilityBenchmarkOptions& options, ReachabilityScene* scene) {
          return run_sweep(options, placements, scene);
        },
        sweep_markdown, sweep_plot);
  });
}

}  // namespace graspmap::cli
