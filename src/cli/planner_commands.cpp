// graspmap plan: the generate-and-test grasp planner.
#include <memory>
#include <sstream>
#include <thread>

#include "arm_scene_options.hpp"
#include "cli_common.hpp"
#include "graspmap/core/atomic_file.hpp"
#include "graspmap/core/error.hpp"
#include "graspmap/core/progress.hpp"
#include "graspmap/hand/scene_export.hpp"
#include "graspmap/planner/grasp_io.hpp"
#include "graspmap/planner/standard_planner.hpp"
#include "graspmap_cli.hpp"

namespace graspmap::cli {

namespace {

/// Exit status when fewer grasps than requested were found within --max-attempts.
constexpr int kExitIncomplete = 4;

struct PlanArgs {
  ObjectOptions object;
  std::string hand = "default";
  std::size_t count = 10;
  std::uint64_t seed = 1;
  int threads = 0;
  std::string metric = "ows";
  std::string backend = "fast";
  double mu = 0.5;
  int edges = 8;
  std::uint64_t max_attempts = 0;
  double robust_radius = 0.003;
  int robust_samples = 4;
  double tolerance = 0.002;
  double estimate_tolerance = 0.03;
  int configurations = 3;
  bool no_collision = false;
  std::string out;
  std::string stats;
  std::string export_scene;
  std::size_t export_count = 3;
  PlanMapArgs map;
  ArmSceneOptions arm_scene;
};

void run_plan(const PlanArgs& args) {
  if (args.mu < 0.0 || !std::isfinite(args.mu)) throw InputError("--mu must be >= 0");
  if (args.edges < 3) throw InputError("--edges must be at least 3");
  auto mesh = std::make_shared<const TriangleMesh>(args.object.load().mesh);
  auto hand = HandModel::load_named(args.hand);

  PlannerSetup setup;
  setup.friction = {args.mu, args.edges};
  setup.metric = parse_quality_metric(args.metric);
  setup.backend = parse_backend(args.backend);
  setup.robustness = {args.robust_radius, args.robust_samples};
  setup.configurator.position_tolerance = args.tolerance;
  setup.configurator.estimate_tolerance = args.estimate_tolerance;
  setup.assignment.max_configurations = args.configurations;
  setup.collision_check = !args.no_collision;
  const std::optional<LoadedArmScene> arm_scene = args.arm_scene.load();
  const PlanningContext context = PlanningContext::create(mesh, hand, setup);
  const auto sampler = args.map.face_sampler(context);
  const GraspPlanner planner(
      arm_scene ? reachable_stages(context, sampler, arm_scene->scene, arm_scene->capability)
                : standard_stages(context, sampler));

  PlannerOptions options;
  options.count = args.count;
  options.seed = args.seed;
  options.threads = args.threads;
  options.max_attempts = args.max_attempts;
  ProgressBar progress("planning", args.count);
  options.on_progress = [&](std::size_t found, std::uint64_t) { progress.set(found); };
  const PlanResult result = planner.plan(options);
  progress.finish();

  std::ostringstream lines;
  for (const Grasp& grasp : result.grasps)
    lines
        << grasp_to_json(grasp, *hand, arm_scene ? &arm_scene->scene.arm->chain() : nullptr).dump()
        << '\n';
  if (args.out.empty() || args.out == "-")
    std::cout << lines.str() << std::flush;
  else
    write_text_atomically(args.out, lines.str());
  if (!args.stats.empty()) write_json(args.stats, plan_stats_to_json(result));
  if (!args.export_scene.empty()) {
    std::vector<HandConfiguration> shown;
    for (std::size_t i = 0; i < result.grasps.size() && i < args.export_count; ++i)
      shown.push_back(result.grasps[i].hand);
    export_scene(args.export_scene, *mesh, *hand, shown);
  }
  std::ostringstream summary;
  summary << "found " << result.grasps.size() << " of " << args.count << " grasps in "
          << result.attempts << " attempts, " << result.seconds << " s";
  if (!result.grasps.empty()) summary << " (" << result.time_per_grasp_ms() << " ms per grasp)";
  note(summary.str());
  if (result.exhausted && arm_scene && result.grasps.empty()) {
    note("graspmap: no reachable grasp in " + std::to_string(result.attempts) +
         " attempts (--max-attempts): the object at --object-pose is likely out of the arm's "
         "reach");
    throw ExitStatus(kExitIncomplete);
  }
  if (result.exhausted) {
    note(
        "graspmap: no more attempts (--max-attempts): the hand may be unable to grasp this "
        "object, or raise --max-attempts");
    throw ExitStatus(kExitIncomplete);
  }
}

}  // namespace

void register_planner_commands(CLI::App& app) {
  auto args = std::make_shared<PlanArgs>();
  CLI::App* plan = app.add_subcommand(
      "plan", "plan force-closure precision grasps for a hand on an object (JSON Lines out)");
  args->object.add_to(*plan, false);
  plan->add_option("--hand", args->hand, "default, allegro, or a hand descriptor JSON file")
      ->capture_default_str();
  plan->add_option("--count", args->count, "grasps to find")
      ->check(CLI::Range(1, 10000000))
      ->capture_default_str();
  plan->add_option("--seed", args->seed, "random seed")->capture_default_str();
  plan->add_option("--threads", args->threads, "worker threads (0 = all cores)")
      ->check(CLI::Range(0, 1024))
      ->capture_default_str();
  plan->add_option("--metric", args->metric, "grasp quality: ows (object wrench space) or epsilon")
      ->check(CLI::IsMember({"ows", "epsilon"}))
      ->capture_default_str();
  plan->add_option("--backend", args->backend, "quality backend: fast or qhull")
      ->check(CLI::IsMember({"fast", "qhull"}))
      ->capture_default_str();
  plan->add_option("--mu", args->mu, "friction coefficient")->capture_default_str();
  plan->add_option("--edges", args->edges, "friction pyramid edges")->capture_default_str();
  plan->add_option("--max-attempts", args->max_attempts,
                   "give up after this many attempts (0 = max(200000, 20000 * count))")
      ->capture_default_str();
  plan->add_option("--robust-radius", args->robust_radius,
                   "contacts must stay force closure when moved this far (m)")
      ->check(CLI::Range(0.0, 0.05))
      ->capture_default_str();
  plan->add_option("--robust-samples", args->robust_samples, "perturbed contact sets tried")
      ->check(CLI::Range(0, 100))
      ->capture_default_str();
  plan->add_option("--tolerance", args->tolerance, "fingertip-to-contact tolerance (m)")
      ->check(CLI::Range(1e-6, 0.05))
      ->capture_default_str();
  plan->add_option("--estimate-tolerance", args->estimate_tolerance,
                   "skip the hand configuration when no posture of the hand's library aligns "
                   "with the contacts within this RMS distance (m)")
      ->check(CLI::Range(1e-4, 1.0))
      ->capture_default_str();
  plan->add_option("--configurations", args->configurations,
                   "finger assignments configured in full per candidate")
      ->check(CLI::Range(1, 24))
      ->capture_default_str();
  args->arm_scene.add_to(*plan);
  plan->add_flag("--no-collision", args->no_collision, "skip the hand-object collision check");
  plan->add_option("--out", args->out, "grasps as JSON Lines (default: stdout)");
  plan->add_option("--stats", args->stats, "timing, mean quality and the stage funnel as JSON");
  plan->add_option("--export-scene", args->export_scene,
                   "PLY with the object and the hand in the first grasps' configurations");
  plan->add_option("--export-count", args->export_count, "grasps shown by --export-scene")
      ->capture_default_str();
  args->map.add_to(*plan);
  plan->callback([args] { run_plan(*args); });
}

}  // namespace graspmap::cli
