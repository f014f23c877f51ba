// graspmap bench ...: the paper's experiments, reproducible from the command line.
#include <memory>
#include <sstream>

#include "cli_common.hpp"
#include "graspmap/bench/planner_benchmark.hpp"
#include "graspmap/core/error.hpp"
#include "graspmap_cli.hpp"

namespace graspmap::cli {

namespace {

struct PlannerBenchArgs {
  std::vector<std::string> objects = {"sphere", "banana", "martini", "mug"};
  std::string hand = "default";
  std::size_t grasps = 100;
  std::vector<int> threads = {1, 2};
  std::uint64_t seed = 1;
  std::string out;
};

}  // namespace

void register_bench_commands(CLI::App& app) {
  CLI::App* bench = app.add_subcommand("bench", "the paper's experiments as benchmarks");
  bench->require_subcommand(1);
  register_table1_command(*bench);
  register_reachability_bench_commands(*bench);

  auto args = std::make_shared<PlannerBenchArgs>();
  CLI::App* planner = bench->add_subcommand(
      "planner", "the original planner on the paper's objects: time per grasp, quality, funnel");
  planner->add_option("--objects", args->objects, "objects (built-in names or mesh files)")
      ->capture_default_str();
  planner->add_option("--hand", args->hand, "default, allegro or a descriptor")
      ->capture_default_str();
  planner->add_option("--grasps", args->grasps, "grasps per object and thread count")
      ->check(CLI::Range(1, 1000000))
      ->capture_default_str();
  planner->add_option("--threads", args->threads, "thread counts to run")->capture_default_str();
  planner->add_option("--seed", args->seed, "random seed")->capture_default_str();
  planner->add_option("--out", args->out, "write the rows as JSON to this file");
  planner->callback([args] {
    PlannerBenchmarkOptions options;
    options.objects = args->objects;
    options.hand = args->hand;
    options.grasps = args->grasps;
    options.threads = args->threads;
    options.seed = args->seed;
    for (int t : options.threads)
      if (t < 1) throw InputError("--threads: thread counts must be at least 1");
    options.on_row = [](const std::string& line) { note(line); };
    const auto rows = run_planner_benchmark(options);
    std::cout << planner_benchmark_markdown(rows) << std::flush;
    if (!args->out.empty()) write_json(args->out, planner_benchmark_json(rows));
  });
}

}  // namespace graspmap::cli
