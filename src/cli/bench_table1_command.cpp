// graspmap bench table1: the paper's Table 1 (original vs grasp-map planner).
#include <memory>

#include "bench_json.hpp"
#include "bench_plots.hpp"
#include "cli_common.hpp"
#include "graspmap/bench/table1_benchmark.hpp"
#include "graspmap/core/cancelled.hpp"
#include "graspmap/core/error.hpp"
#include "graspmap/core/progress.hpp"
#include "graspmap_cli.hpp"

namespace graspmap::cli {

namespace {

struct Table1Args {
  Table1Options options;
  std::string gws = "l1";
  std::string ows = "cone";
  std::string cache_dir = kDefaultGraspMapCacheDir;
  std::string out;
  PlotOption plot;
  SamplerArgs sampler;
};

/// One progress bar per task (a map build, a planner run), replaced when the task changes.
class TaskProgress {
 public:
  void update(const std::string& task, std::size_t done, std::size_t total) {
    if (task != task_) {
      if (bar_) bar_->finish();
      bar_ = std::make_unique<ProgressBar>(task, total);
      task_ = task;
    }
    bar_->set(done);
  }
  void finish() {
    if (bar_) bar_->finish();
    bar_.reset();
    task_.clear();
  }

 private:
  std::string task_;
  std::unique_ptr<ProgressBar> bar_;
};

void run_table1(Table1Args& args) {
  args.plot.check_target();
  Table1Options options = args.options;
  options.cache_dir = args.cache_dir;
  options.sampler = args.sampler.resolved();
  options.setup.gws = parse_gws(args.gws);
  options.setup.ows.forces = parse_ows_forces(args.ows);
  TaskProgress progress;
  options.on_progress = [&](const std::string& task, std::size_t done, std::size_t total) {
    progress.update(task, done, total);
  };
  options.on_note = [&](const std::string& line) {
    progress.finish();
    note(line);
  };
  options.stop_requested = stop_signalled;
  std::vector<Table1Row> rows;
  try {
    // Ctrl-C or SIGTERM: a map build writes a last checkpoint (beside its cache file) and stops.
    const StopOnSignal stop_on_signal;
    rows = run_table1_benchmark(options);
  } catch (const Cancelled&) {
    progress.finish();
    throw Error(
        "bench table1 interrupted; a map build's progress is kept beside its cache file "
        "in " +
        args.cache_dir + ", rerun the same command to resume");
  }
  progress.finish();
  std::cout << table1_markdown(rows, options) << std::flush;
  const nlohmann::json json = table1_json(rows, options);
  if (!args.out.empty()) write_json(args.out, json);
  args.plot.write(table1_plot(json));
}

}  // namespace

void register_bench_table1_command(CLI::App& bench) {
  auto args = std::make_shared<Table1Args>();
  Table1Options& o = args->options;
  CLI::App* table1 = bench.add_subcommand(
      "table1",
      "the paper's Table 1: time per grasp and mean quality of the original and the grasp-map "
      "planner per object, maps built once and cached");
  add_objects_option(*table1, o.objects, "objects (built-in names or mesh files)");
  add_hand_option(*table1, o.hand);
  table1->add_option("--map-grasps", o.map_grasps, "original-planner grasps per grasp map")
      ->check(CLI::Range(1, 100000000))
      ->capture_default_str();
  table1->add_option("--grasps", o.grasps, "grasps measured per object and planner")
      ->check(CLI::Range(1, 10000000))
      ->capture_default_str();
  add_seed_option(*table1, o.seed, "map seed; the measured planners use seed + 1");
  add_threads_option(*table1, o.threads, "worker threads", Threads::at_least_one);
  table1->add_option("--cache-dir", args->cache_dir, "folder of cached grasp maps")
      ->capture_default_str();
  add_out_option(*table1, args->out, "write the results as JSON to this file");
  args->plot.add_to(*table1,
                    "also draw them as a page (HTML): bars of ms per grasp, quality and speed-up "
                    "beside the paper's");
  add_quality_convention_options(*table1, args->gws, args->ows);
  args->sampler.add_to(*table1);
  table1->callback([args] { run_table1(*args); });
}

}  // namespace graspmap::cli
