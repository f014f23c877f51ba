// graspmap bench ...: the paper's experiments, reproducible from the command line.
#include <memory>
#include <sstream>

#include "bench_json.hpp"
#include "cli_common.hpp"
#include "graspmap/bench/configurability_benchmark.hpp"
#include "graspmap/bench/paper_figures.hpp"
#include "graspmap/bench/planner_benchmark.hpp"
#include "graspmap/bench/sampler_benchmark.hpp"
#include "graspmap/core/error.hpp"
#include "graspmap_cli.hpp"

namespace graspmap::cli {

namespace {

/// The options every `bench` command of this file shares: --objects and --hand (added first),
/// --seed and --out (added last).
struct BenchArgs {
  std::vector<std::string> objects = paper_objects();
  std::string hand = "default";
  std::uint64_t seed = 1;
  std::string out;

  void add_object_options(CLI::App& command, const std::string& objects_help) {
    add_objects_option(command, objects, objects_help);
    add_hand_option(command, hand);
  }
  void add_run_options(CLI::App& command, const std::string& seed_help,
                       const std::string& out_help) {
    add_seed_option(command, seed, seed_help);
    add_out_option(command, out, out_help);
  }
};

struct PlannerBenchArgs : BenchArgs {
  std::size_t grasps = 100;
  std::vector<int> threads = {1, 2};
  std::string gws = "l1";
  std::string ows = "cone";
};

struct ConfigurabilityArgs : BenchArgs {
  std::size_t candidates = 300;
  int starts = 8;
};

struct SamplerBenchArgs : BenchArgs {
  std::size_t grasps = 100;
  int threads = 1;
  bool self_collision = true;
};

void register_samplers_command(CLI::App& bench) {
  auto args = std::make_shared<SamplerBenchArgs>();
  CLI::App* command = bench.add_subcommand(
      "samplers",
      "the uniform (original) and the hand-aware contact sampler on the same objects: time and "
      "attempts per grasp, quality quartiles, diversity");
  args->add_object_options(*command,
                           "objects: built-in names or mesh files, a file's units or factor to "
                           "metres after a colon (scan.obj:cm, part.stl:mm, bunny.obj:0.07)");
  command->add_option("--grasps", args->grasps, "grasps per object and sampler")
      ->check(CLI::Range(1, 1000000))
      ->capture_default_str();
  add_threads_option(*command, args->threads, "worker threads", Threads::at_least_one);
  args->add_run_options(*command, "random seed", "write the rows as JSON to this file");
  command
      ->add_flag("--self-collision,!--no-self-collision", args->self_collision,
                 "both samplers reject grasps whose fingers intersect (as `plan` does by "
                 "default)")
      ->capture_default_str();
  command->callback([args] {
    SamplerBenchmarkOptions options;
    options.setup.self_collision_check = args->self_collision;
    options.objects = args->objects;
    options.hand = args->hand;
    options.grasps = args->grasps;
    options.threads = args->threads;
    options.seed = args->seed;
    options.on_row = [](const std::string& line) { note(line); };
    const auto rows = run_sampler_benchmark(options);
    std::cout << sampler_benchmark_markdown(rows) << std::flush;
    if (!args->out.empty()) write_json(args->out, sampler_benchmark_json(rows));
  });
}

void register_configurability_command(CLI::App& bench) {
  auto args = std::make_shared<ConfigurabilityArgs>();
  CLI::App* command = bench.add_subcommand(
      "configurability",
      "how many of the original planner's candidates any hand configuration could configure "
      "(every finger assignment from several starts) and how many pair tables could reject");
  args->add_object_options(*command, "objects (built-in names or mesh files)");
  command
      ->add_option("--candidates", args->candidates,
                   "candidates reaching the hand configuration to examine per object")
      ->check(CLI::Range(1, 1000000))
      ->capture_default_str();
  command->add_option("--starts", args->starts, "library starts per assignment (exhaustive)")
      ->check(CLI::Range(1, 4096))
      ->capture_default_str();
  args->add_run_options(*command, "random seed (the planner's attempts)",
                        "write the results as JSON to this file");
  command->callback([args] {
    std::vector<ConfigurabilityResult> results;
    nlohmann::json rows = nlohmann::json::array();
    for (const std::string& object : args->objects) {
      ConfigurabilityOptions options;
      options.object = object;
      options.hand = args->hand;
      options.candidates = args->candidates;
      options.starts = args->starts;
      options.seed = args->seed;
      options.on_progress = [](const std::string& line) { note(line); };
      results.push_back(run_configurability_benchmark(options));
      rows.push_back(configurability_json(results.back()));
    }
    std::cout << configurability_markdown(results) << std::flush;
    if (!args->out.empty()) write_json(args->out, rows);
  });
}

}  // namespace

void register_bench_commands(CLI::App& app) {
  CLI::App* bench = app.add_subcommand("bench", "the paper's experiments as benchmarks");
  bench->require_subcommand(1);
  register_bench_table1_command(*bench);
  register_bench_reachability_commands(*bench);
  register_configurability_command(*bench);
  register_samplers_command(*bench);

  auto args = std::make_shared<PlannerBenchArgs>();
  CLI::App* planner = bench->add_subcommand(
      "planner", "the original planner on the paper's objects: time per grasp, quality, funnel");
  args->add_object_options(*planner, "objects (built-in names or mesh files)");
  planner->add_option("--grasps", args->grasps, "grasps per object and thread count")
      ->check(CLI::Range(1, 1000000))
      ->capture_default_str();
  add_threads_option(*planner, args->threads, "thread counts to run", Threads::at_least_one);
  add_quality_convention_options(*planner, args->gws, args->ows);
  args->add_run_options(*planner, "random seed", "write the rows as JSON to this file");
  planner->callback([args] {
    PlannerBenchmarkOptions options;
    options.objects = args->objects;
    options.hand = args->hand;
    options.grasps = args->grasps;
    options.threads = args->threads;
    options.seed = args->seed;
    options.setup.gws = parse_gws(args->gws);
    options.setup.ows.forces = parse_ows_forces(args->ows);
    options.on_row = [](const std::string& line) { note(line); };
    const auto rows = run_planner_benchmark(options);
    std::cout << planner_benchmark_markdown(rows) << std::flush;
    if (!args->out.empty()) write_json(args->out, planner_benchmark_json(rows));
  });
}

}  // namespace graspmap::cli
