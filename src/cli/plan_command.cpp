// graspmap plan: the generate-and-test grasp planner.
#include <memory>
#include <sstream>
#include <thread>

#include "arm_scene_options.hpp"
#include "cli_common.hpp"
#include "grasp_json.hpp"
#include "graspmap/core/atomic_file.hpp"
#include "graspmap/core/error.hpp"
#include "graspmap/core/progress.hpp"
#include "graspmap/core/setup_profile.hpp"
#include "graspmap/hand/scene_export.hpp"
#include "graspmap/planner/original_surface.hpp"
#include "graspmap/planner/reachability_stages.hpp"
#include "graspmap/planner/standard_planner.hpp"
#include "graspmap_cli.hpp"
#include "planner_setup_options.hpp"

namespace graspmap::cli {

namespace {

/// Exit status when fewer grasps than requested were found within --max-attempts.
constexpr int kExitIncomplete = 4;

struct PlanArgs {
  PlannerSetupOptions setup;
  std::size_t count = 10;
  std::uint64_t seed = 1;
  int threads = 0;
  std::uint64_t max_attempts = 0;
  std::string out;
  std::string stats;
  std::string export_scene;
  std::size_t export_count = 3;
  PlanMapArgs map;
  ArmSceneOptions arm_scene;
};

/// Candidates the stage `name` saw and did not pass (0 when the funnel has no such stage).
std::uint64_t rejected_by(const PlanResult& result, const std::string& name) {
  for (const StageCount& stage : result.funnel)
    if (stage.stage == name) return stage.in - stage.out;
  return 0;
}

void run_plan(const PlanArgs& args) {
  // A learning map is per face of the copy the search runs on, but the grasps the planner
  // returns have been moved to the original's faces: they cannot be folded into it.
  if (args.map.learn && (args.setup.simplify.target_faces > 0 || args.setup.simplify.max_error > 0))
    throw InputError(
        "--learn cannot be combined with --simplify or --simplify-error (the map is per face of "
        "the simplified copy, the re-verified grasps lie on the original); build the map with "
        "map build --simplify instead");
  const Stopwatch setup_clock;
  const double setup_cpu_start = process_cpu_seconds();
  const PlannerSetup setup = args.setup.to_planner_setup();
  const PlanningObject object = args.setup.load_planning_object();
  const std::shared_ptr<const TriangleMesh>& mesh = object.original;
  std::optional<SetupStep> step(std::in_place, "hand model");
  const auto hand = args.setup.load_hand();
  step.emplace("arm scene");
  const std::optional<LoadedArmScene> arm_scene = args.arm_scene.load();
  step.reset();
  const PlanningContext context = PlanningContext::create(object.planned, hand, setup);
  // Planned on a simplified copy: the grasps are moved to the original and tested there.
  std::optional<OriginalSurface> original;
  if (object.simplified) original = OriginalSurface::create(object.original, hand, setup);
  step.emplace("face sampler and pipeline");
  const std::unique_ptr<OnlineGraspMap> learning = args.map.online_map(context, args.seed);
  const auto sampler = learning ? learning->sampler() : args.map.face_sampler(context);
  PlannerPipeline pipeline =
      arm_scene ? reachable_pipeline(context, sampler, arm_scene->scene, arm_scene->capability)
                : standard_pipeline(context, sampler);
  if (original) pipeline.score(std::make_shared<OriginalSurfaceStage>(*original, hand, setup));
  const GraspPlanner planner(pipeline);
  step.reset();
  const double setup_seconds = setup_clock.seconds();
  const double setup_cpu_seconds = process_cpu_seconds() - setup_cpu_start;

  PlannerOptions options;
  options.count = args.count;
  options.seed = args.seed;
  options.threads = args.threads;
  options.max_attempts = args.max_attempts;
  ProgressBar progress("planning", args.count);
  options.on_progress = [&](std::size_t found, std::uint64_t) { progress.set(found); };
  if (learning) options.on_round = [&](const PlannerRound& round) { learning->learn(round); };
  const PlanResult result = planner.plan(options);
  progress.finish();
  if (learning) {
    const GraspMap learned = learning->finish();
    note("learned: " + args.map.map + " now holds " + std::to_string(learned.grasps()) +
         " grasps (" + std::to_string(learned.learned_grasps()) + " from learning runs)");
  }

  const std::string lines =
      grasps_to_jsonl(result.grasps, *hand, arm_scene ? &arm_scene->scene.arm->chain() : nullptr);
  if (args.out.empty() || args.out == "-")
    std::cout << lines << std::flush;
  else
    write_text_atomically(args.out, lines);
  if (!args.stats.empty()) {
    nlohmann::json stats = plan_stats_to_json(result);
    stats["setup_seconds"] = setup_seconds;
    stats["setup_cpu_seconds"] = setup_cpu_seconds;
    stats["peak_rss_mb"] = SetupProfile::peak_rss_mb();
    stats["setup_steps"] = setup_steps_to_json(SetupProfile::steps());
    if (object.simplified) {
      nlohmann::json simplify = object.stats();
      simplify["rejected"] = rejected_by(result, "original_surface");
      stats["simplify"] = simplify;
    }
    write_json(args.stats, stats);
  }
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
  // Out of attempts without a grasp: say so when the object's size alone explains it.
  if (result.exhausted && result.grasps.empty()) {
    if (const std::string hint = object_size_mismatch(*hand, *mesh); !hint.empty())
      note("graspmap: " + hint);
  }
  if (result.exhausted && arm_scene && result.grasps.empty()) {
    note("graspmap: no reachable grasp in " + std::to_string(result.attempts) +
         " attempts (--max-attempts): the object at --object-pose is likely out of the arm's "
         "reach");
    throw ExitStatus{kExitIncomplete};
  }
  if (result.exhausted) {
    note(
        "graspmap: no more attempts (--max-attempts): the hand may be unable to grasp this "
        "object, or raise --max-attempts");
    throw ExitStatus{kExitIncomplete};
  }
}

}  // namespace

void register_plan_command(CLI::App& app) {
  auto args = std::make_shared<PlanArgs>();
  CLI::App* plan = app.add_subcommand(
      "plan", "plan force-closure precision grasps for a hand on an object (JSON Lines out)");
  args->setup.add_to(*plan, ContactSampling::Hand);
  plan->add_option("--count", args->count, "grasps to find")
      ->check(CLI::Range(1, 10000000))
      ->capture_default_str();
  add_seed_option(*plan, args->seed);
  add_threads_option(*plan, args->threads, "worker threads (0 = all cores)");
  plan->add_option("--max-attempts", args->max_attempts,
                   "give up after this many attempts (0 = max(200000, 20000 * count))")
      ->capture_default_str();
  args->arm_scene.add_to(*plan);
  add_out_option(*plan, args->out, "grasps as JSON Lines (default: stdout)");
  plan->add_option("--stats", args->stats, "timing, mean quality and the stage funnel as JSON");
  plan->add_option("--export-scene", args->export_scene,
                   "PLY with the object and the hand in the first grasps' configurations");
  plan->add_option("--export-count", args->export_count, "grasps shown by --export-scene")
      ->capture_default_str();
  args->map.add_to(*plan);
  plan->callback([args] { run_plan(*args); });
}

}  // namespace graspmap::cli
