#include "graspmap/bench/reachability_benchmark.hpp"

#include <cmath>
#include <cstdio>
#include <numbers>
#include <sstream>

#include "graspmap/capability/arm_reachability_oracle.hpp"
#include "graspmap/capability/map_file.hpp"
#include "graspmap/capability/sphere_map_builder.hpp"
#include "graspmap/core/error.hpp"
#include "graspmap/core/pose.hpp"
#include "graspmap/core/timing.hpp"
#include "graspmap/grasp_map/grasp_map_cache.hpp"
#include "graspmap/grasp_map/grasp_map_sampler.hpp"
#include "graspmap/mesh/mesh_io.hpp"
#include "graspmap/planner/grasp_io.hpp"

namespace graspmap {

namespace {

void say(const ReachabilityBenchmarkOptions& options, const std::string& line) {
  if (options.on_progress) options.on_progress(line);
}

// The object's grasp map (cached_grasp_map: shared with `bench table1`, which uses the same
// convention): built from the original planner's grasps with seed S, while both measured
// planners run with seed S + 1, so the improved planner is not fed the very attempts it is timed
// on.
std::shared_ptr<const FaceSampler> grasp_map_sampler(const ReachabilityBenchmarkOptions& options,
                                                     const std::string& object,
                                                     const PlanningContext& context) {
  GraspMapBuildOptions build;
  build.grasps = options.map_grasps;
  build.seed = options.seed;
  build.threads = options.threads;
  GraspMapCacheInfo info;
  const GraspMap map = cached_grasp_map(context, build, options.cache_dir,
                                        std::filesystem::path(object).stem().string(), &info);
  if (info.built)
    say(options, object + ": built its grasp map (" + std::to_string(options.map_grasps) +
                     " grasps of the original planner, " + std::to_string(info.build_seconds) +
                     " s) into " + info.file.string());
  return std::make_shared<const GraspMapSampler>(map, *context.mesh, options.sampler);
}

ReachabilityScene prepare_scene(const ReachabilityBenchmarkOptions& options,
                                const HandModel& hand) {
  ReachabilityScene scene;
  scene.arm = options.arm ? options.arm : std::make_shared<const ArmModel>(ArmModel::default_arm());
  if (options.capmap.empty()) {
    scene.capability =
        cached_capability_map(options.cache_dir, *scene.arm, options.capmap_settings,
                              &scene.capability_file, options.on_progress, options.arm_label);
  } else {
    auto map = std::make_shared<const CapabilityMap>(load_capability_map(options.capmap));
    require_map_for_arm(options.capmap, *map, *scene.arm);
    scene.capability = std::move(map);
    scene.capability_file = options.capmap;
  }
  scene.hand_radius = hand_reach(hand);
  scene.centre = workspace_centre(*scene.capability, scene.hand_radius);
  return scene;
}

// One object's models: the planning context and its grasp-map sampler.
struct ObjectModels {
  std::string name;
  PlanningContext context;
  std::shared_ptr<const FaceSampler> sampler;
};

ObjectModels object_models(const ReachabilityBenchmarkOptions& options, const std::string& name,
                           const std::shared_ptr<const HandModel>& hand) {
  ObjectModels models;
  models.name = name;
  auto mesh = std::make_shared<const TriangleMesh>(load_object(name).mesh);
  models.context = PlanningContext::create(mesh, hand, options.setup);
  models.sampler = grasp_map_sampler(options, name, models.context);
  return models;
}

ReachabilityRow run_placement(const ReachabilityBenchmarkOptions& options,
                              const ReachabilityScene& scene, const ObjectModels& models,
                              const Eigen::Vector3d& position, double yaw) {
  ReachabilityRow row;
  row.object = models.name;
  row.yaw = yaw;
  row.distance_from_centre = (position - scene.centre.position).norm();
  row.mean_reachability = mean_reachability(*scene.capability, position, scene.hand_radius);
  row.object_in_base = object_pose_at(*models.context.mesh, position, yaw);
  row.centre_in_base = position;
  row.has_paper = paper_table2(models.name, row.paper);
  ArmScene arm;
  arm.arm = scene.arm;
  arm.object_in_base = row.object_in_base;

  PlannerOptions plan;
  plan.count = options.grasps_for(models.name);
  plan.seed = options.seed + 1;
  plan.threads = options.threads;
  plan.max_attempts = options.max_attempts;
  // The original planner knows nothing of the arm: its accepted grasps go through the same IK
  // check, and the unreachable ones are discarded (the paper's protocol).
  const GraspPlanner original(reachable_stages(models.context, nullptr, arm, {}, scene.capability));
  row.original = original.plan(plan);
  row.improved =
      GraspPlanner(reachable_stages(models.context, models.sampler, arm, {scene.capability}))
          .plan(plan);
  PlannerOptions second = plan;
  second.seed = options.seed + 2;
  row.second_original = original.plan(second);
  char line[300];
  std::snprintf(line, sizeof line,
                "%s at %.3f m from the centre, yaw %.0f deg: original %zu grasps %.2f ms each, "
                "improved %zu grasps %.2f ms each, speed-up %.2f, family recall %.2f",
                row.object.c_str(), row.distance_from_centre, yaw * 180.0 / std::numbers::pi,
                row.original.grasps.size(), row.original.time_per_grasp_ms(),
                row.improved.grasps.size(), row.improved.time_per_grasp_ms(), row.speedup(),
                row.diversity().recall.recall());
  say(options, line);
  return row;
}

std::string ms_text(const PlanResult& result, std::size_t wanted) {
  if (result.grasps.empty()) return "none";
  char text[64];
  std::snprintf(text, sizeof text, "%.2f%s", result.time_per_grasp_ms(),
                result.grasps.size() < wanted ? "*" : "");
  return text;
}

// The configured hands the arm's IK kept (its stage, "arm_ik"), of those it tested, and the
// share: "kept / tested (P %)". The counts show what the share hides: equal attempt counts of the
// original planner at two yaws are equal numbers of rejected hands, not the same hands.
std::string ik_kept_text(const PlanResult& result) {
  for (const StageCount& stage : result.funnel)
    if (stage.stage == "arm_ik") {
      char text[96];
      std::snprintf(
          text, sizeof text, "%llu / %llu (%.0f %%)", static_cast<unsigned long long>(stage.out),
          static_cast<unsigned long long>(stage.in),
          stage.in > 0 ? 100.0 * static_cast<double>(stage.out) / static_cast<double>(stage.in)
                       : 0.0);
      return text;
    }
  return "-";
}

// A hand-configuration counter of a run (0 when the run has none).
std::uint64_t configuration_counter(const PlanResult& result, const std::string& name) {
  for (const StageCount& stage : result.funnel)
    for (const StageCounter& counter : stage.counters)
      if (counter.name == name) return counter.count;
  return 0;
}

// The capability map against the arm's IK on the hands the IK tested (the arm_ik stage's audit
// counters): "false positives / false negatives of tested".
std::string audit_text(const PlanResult& result) {
  std::uint64_t tested = 0;
  for (const StageCount& stage : result.funnel)
    if (stage.stage == "arm_ik") tested = stage.in;
  char text[96];
  std::snprintf(
      text, sizeof text, "%llu / %llu of %llu",
      static_cast<unsigned long long>(configuration_counter(result, "capability_false_positive")),
      static_cast<unsigned long long>(configuration_counter(result, "capability_false_negative")),
      static_cast<unsigned long long>(tested));
  return text;
}

}  // namespace

double ReachabilityRow::speedup() const {
  if (original.grasps.empty() || improved.grasps.empty()) return 0.0;
  return original.time_per_grasp_ms() / improved.time_per_grasp_ms();
}

DiversityComparison ReachabilityRow::diversity() const {
  return compare_diversity(original, improved, second_original);
}

double ReachabilityRow::quality_ratio() const {
  if (original.grasps.empty() || improved.grasps.empty() || original.mean_quality() <= 0.0)
    return 0.0;
  return improved.mean_quality() / original.mean_quality();
}

std::shared_ptr<const CapabilityMap> cached_capability_map(
    const std::filesystem::path& cache_dir, const ArmModel& arm, const MapSettings& settings,
    std::filesystem::path* file, const std::function<void(const std::string&)>& on_progress,
    const std::string& arm_label) {
  settings.validate();
  const ArmReachabilityOracle oracle(arm, arm_label);
  char name[128];
  std::snprintf(name, sizeof name, "capmap-%s-%.4g-%d-%d.h5",
                oracle.description().model_hash.c_str(), settings.voxel_edge, settings.points,
                settings.rolls);
  const std::filesystem::path path = cache_dir / name;
  if (file) *file = path;
  const MapHeader expected = MapHeader::for_oracle(oracle, settings);
  if (std::filesystem::exists(path)) {
    auto map = std::make_shared<const CapabilityMap>(load_capability_map(path));
    const std::string difference = map->header().difference(expected);
    if (!difference.empty())
      throw FileError(path.string(), "is not the map this benchmark needs (" + difference +
                                         "); remove it to rebuild");
    return map;
  }
  if (on_progress)
    on_progress("building the capability map of the arm into " + path.string() +
                " (once; later runs load it)");
  std::filesystem::create_directories(cache_dir);
  BuildOptions build;
  build.checkpoint = path.string() + ".checkpoint";  // a killed build resumes
  const ReachabilitySphereMap spheres = build_sphere_map(oracle, settings, build);
  auto map = std::make_shared<const CapabilityMap>(CapabilityMap::fit(spheres));
  save_capability_file(path, spheres, *map);
  std::error_code ec;
  std::filesystem::remove(build.checkpoint, ec);
  return map;
}

std::vector<ReachabilityRow> run_table2(const ReachabilityBenchmarkOptions& options,
                                        ReachabilityScene* scene_out) {
  const auto hand = HandModel::load_named(options.hand);
  const ReachabilityScene scene = prepare_scene(options, *hand);
  std::vector<ReachabilityRow> rows;
  for (const std::string& object : options.objects) {
    const ObjectModels models = object_models(options, object, hand);
    rows.push_back(run_placement(options, scene, models, scene.centre.position, 0.0));
  }
  if (scene_out) *scene_out = scene;
  return rows;
}

std::vector<ReachabilityRow> run_sweep(const ReachabilityBenchmarkOptions& options,
                                       const SweepOptions& sweep, ReachabilityScene* scene_out) {
  if (sweep.positions < 1 || sweep.orientations < 1)
    throw InputError("the sweep needs at least one position and one orientation");
  const auto hand = HandModel::load_named(options.hand);
  const ReachabilityScene scene = prepare_scene(options, *hand);
  const WorkspacePoint border =
      workspace_border(*scene.capability, scene.centre, scene.hand_radius, sweep.border_fraction);
  const ObjectModels models = object_models(options, sweep.object, hand);
  std::vector<ReachabilityRow> rows;
  for (int i = 0; i < sweep.positions; ++i) {
    const double t = sweep.positions == 1 ? 0.0 : static_cast<double>(i) / (sweep.positions - 1);
    const Eigen::Vector3d position =
        scene.centre.position + t * (border.position - scene.centre.position);
    for (int j = 0; j < sweep.orientations; ++j) {
      const double yaw = 2.0 * std::numbers::pi * j / sweep.orientations;
      ReachabilityRow row = run_placement(options, scene, models, position, yaw);
      row.position = i;
      rows.push_back(std::move(row));
    }
  }
  if (scene_out) *scene_out = scene;
  return rows;
}

std::string table2_markdown(const std::vector<ReachabilityRow>& rows) {
  std::ostringstream out;
  char line[600];
  out << "| object | original ms | original quality | improved ms | improved quality | speed-up | "
         "quality ratio | paper original ms / quality | paper improved ms / quality | paper "
         "speed-up | paper quality ratio |\n"
      << "|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& row : rows) {
    const std::size_t wanted = std::max(row.original.grasps.size(), row.improved.grasps.size());
    const PaperFigures& p = row.paper;
    std::snprintf(line, sizeof line,
                  "| %s | %s | %.4f | %s | %.4f | %.2f | %.3f | %.0f / %.3f | %.0f / %.3f | %.2f | "
                  "%.3f |\n",
                  row.object.c_str(), ms_text(row.original, wanted).c_str(),
                  row.original.mean_quality(), ms_text(row.improved, wanted).c_str(),
                  row.improved.mean_quality(), row.speedup(), row.quality_ratio(), p.original_ms,
                  p.original_quality, p.improved_ms, p.improved_quality,
                  row.has_paper ? p.original_ms / p.improved_ms : 0.0,
                  row.has_paper ? p.improved_quality / p.original_quality : 0.0);
    out << line;
  }
  out << "\n(* fewer grasps than asked for within the attempt limit.)\n\n| object |"
      << diversity_header("original", "improved") << "\n|---|---|---|---|---|\n";
  for (const auto& row : rows)
    out << "| " << row.object << " |" << diversity_cells(row.diversity()) << "\n";
  out << "\n(Clusters: greedy palm-pose clusters, 2 cm and 30 degrees; faces: distinct contact "
         "faces; family recall: the share of the original planner's clusters the improved "
         "planner hits over the share the original planner's seed + 2 run hits.)\n\n"
      << "The capability map against the arm's IK on the configured hands the IK tested (false "
         "positives: the map says reachable, the IK finds no solution; false negatives: the "
         "other way round; the improved planner's hands all passed the map):\n\n"
      << "| object | original: map false positives / false negatives of tested | improved: "
         "map false positives / false negatives of tested |\n|---|---|---|\n";
  for (const auto& row : rows)
    out << "| " << row.object << " | " << audit_text(row.original) << " | "
        << audit_text(row.improved) << " |\n";
  for (const auto& row : rows)
    for (const auto* run : {&row.original, &row.improved}) {
      out << "\nFunnel, " << row.object << ", " << (run == &row.original ? "original" : "improved")
          << " (" << run->grasps.size() << " grasps, " << run->attempts << " attempts, "
          << run->seconds << " s):\n\n"
          << funnel_to_markdown(run->funnel);
    }
  return out.str();
}

std::string sweep_markdown(const std::vector<ReachabilityRow>& rows) {
  std::ostringstream out;
  char line[600];
  out << "| position | distance from centre (m) | mean reachability | yaw (deg) | original ms | "
         "improved ms | speed-up | quality ratio | original: IK kept | original: map false "
         "positives / negatives | improved: capability rejected / lost | improved: IK kept |"
      << diversity_header("original", "improved") << "\n"
      << "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& row : rows) {
    const std::size_t wanted = std::max(row.original.grasps.size(), row.improved.grasps.size());
    std::snprintf(
        line, sizeof line,
        "| %d | %.3f | %.1f | %.0f | %s | %s | %.2f | %.3f | %s | %s | %llu / %llu | %s |%s\n",
        row.position, row.distance_from_centre, row.mean_reachability,
        row.yaw * 180.0 / std::numbers::pi, ms_text(row.original, wanted).c_str(),
        ms_text(row.improved, wanted).c_str(), row.speedup(), row.quality_ratio(),
        ik_kept_text(row.original).c_str(), audit_text(row.original).c_str(),
        static_cast<unsigned long long>(configuration_counter(row.improved, "capability_rejected")),
        static_cast<unsigned long long>(configuration_counter(row.improved, "capability_lost")),
        ik_kept_text(row.improved).c_str(), diversity_cells(row.diversity()).c_str());
    out << line;
  }
  out << "\n(* fewer grasps than asked for within the attempt limit; speed-up 0: a planner found "
         "none. IK kept: the configured hands the arm's IK accepted / tested (share); map false "
         "positives / negatives: of those hands, the ones the capability map calls reachable "
         "that the IK does not reach, and the other way round; capability "
         "rejected: "
         "configured hands the map rejected inside the hand configuration, lost: candidates "
         "left without a configuration after such a rejection.)\n";
  return out.str();
}

std::string sweep_csv(const std::vector<ReachabilityRow>& rows) {
  std::ostringstream out;
  out << "x,y,z,yaw_deg,distance_m,mean_reachability,original_ms,improved_ms,speedup\n";
  char line[300];
  for (const auto& row : rows) {
    const Eigen::Vector3d& p = row.centre_in_base;
    std::snprintf(
        line, sizeof line, "%.4f,%.4f,%.4f,%.1f,%.4f,%.2f,%.4f,%.4f,%.4f\n", p.x(), p.y(), p.z(),
        row.yaw * 180.0 / std::numbers::pi, row.distance_from_centre, row.mean_reachability,
        row.original.grasps.empty() ? 0.0 : row.original.time_per_grasp_ms(),
        row.improved.grasps.empty() ? 0.0 : row.improved.time_per_grasp_ms(), row.speedup());
    out << line;
  }
  return out.str();
}

}  // namespace graspmap
