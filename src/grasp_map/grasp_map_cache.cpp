#include "graspmap/grasp_map/grasp_map_cache.hpp"

#include <sstream>

#include "graspmap/core/error.hpp"
#include "graspmap/core/fnv1a.hpp"
#include "graspmap/core/timing.hpp"
#include "graspmap/core/work_group.hpp"
#include "graspmap/grasp_map/grasp_map_file.hpp"
#include "graspmap/planner/hand_aware_generation.hpp"

namespace graspmap {

namespace {

/// Why `map` is not the map `options` asks for, empty when it is.
std::string mismatch(const GraspMap& map, const PlanningContext& context,
                     const GraspMapBuildOptions& options) {
  try {
    check_grasp_map_context(map, context);
  } catch (const InputError& e) {
    return e.what();
  }
  if (map.runs().size() != 1)
    return "holds " + std::to_string(map.runs().size()) + " runs, not one";
  if (map.runs().front().seed != options.seed)
    return "holds seed " + std::to_string(map.runs().front().seed) + ", not " +
           std::to_string(options.seed);
  // Fewer grasps than asked is a run that hit its attempt limit: the same run again.
  if (map.grasps() > options.grasps)
    return "holds " + std::to_string(map.grasps()) + " grasps, not " +
           std::to_string(options.grasps);
  return {};
}

}  // namespace

std::string grasp_map_cache_key(const PlanningContext& context,
                                const GraspMapBuildOptions& options) {
  const PlannerSetup& s = context.setup;
  const GraspMapParameters p = grasp_map_parameters(context);
  std::ostringstream key;
  // Full precision: two settings that print alike must be alike.
  key.precision(17);
  key << "graspmap grasp-map cache 1\nmesh " << context.mesh->content_hash() << ' '
      << context.mesh->num_faces() << "\nhand " << p.hand_name << ' ' << p.hand_fingerprint
      << "\nfriction " << p.mu << ' ' << p.friction_edges << "\nmetric " << p.metric << "\nbackend "
      << to_string(s.backend) << "\nows " << s.ows.samples << ' ' << s.ows.seed << "\nrobustness "
      << s.robustness.radius << ' ' << s.robustness.samples << "\nconfigurator "
      << s.configurator.position_tolerance << ' ' << s.configurator.mu << ' '
      << s.configurator.max_iterations << ' ' << s.configurator.starts << ' '
      << s.configurator.direction_margin << ' ' << s.configurator.library_size << ' '
      << s.configurator.library_seed << ' ' << s.configurator.estimate_tolerance << ' '
      << s.configurator.stall_ratio << ' ' << s.configurator.clearance_margin << ' '
      << s.configurator.clearance_weight << ' ' << s.configurator.clearance_iterations
      << "\ndistance_field " << s.distance_field.spacing << ' ' << s.distance_field.band << ' '
      << s.distance_field.max_nodes << "\nfinger_pairs " << s.finger_pairs.postures_per_finger
      << ' ' << s.finger_pairs.distance_bin << ' ' << s.finger_pairs.angle_bin << ' '
      << s.finger_pairs.gap_cells << ' ' << s.finger_pairs.seed << "\nplanner_revision "
      << planner_revision(s) << "\nassignment " << s.assignment.search << ' '
      << s.assignment.max_search_fingers << ' ' << s.assignment.max_configurations << "\ncollision "
      << s.collision_check << "\ngrasps " << options.grasps << "\nseed " << options.seed
      << "\nmax_attempts " << options.max_attempts << '\n';
  // Only other conventions than l1 / cone extend the key, so that maps cached before the
  // conventions existed (all l1 / cone) keep their names and are reused.
  if (p.gws != "l1" || p.ows != "cone") key << "conventions " << p.gws << ' ' << p.ows << '\n';
  // Only the hand-aware sampler adds its line: keys (and cached files) of uniform maps stay
  // those of earlier versions.
  if (s.sampling == ContactSampling::Hand)
    key << "sampling hand " << s.hand_aware.touch_tolerance << ' ' << s.hand_aware.finger_samples
        << ' ' << s.hand_aware.contact_tries << ' ' << s.hand_aware.clearance_slack << ' '
        << s.hand_aware.anchor_fraction << ' ' << s.hand_aware.max_finger_samples << ' '
        << s.hand_aware.finger_gap << ' ' << s.hand_aware.fallback_touch_tolerance << ' '
        << s.hand_aware.fallback_min_share << ' ' << s.hand_aware.search_budget_gain << ' '
        << s.hand_aware.anchor_pilot_trials << ' ' << s.hand_aware.anchor_pilot_quality << ' '
        << s.hand_aware.pad_cone_factor << ' ' << s.hand_aware.pilot_finger_order << ' '
        << s.hand_aware.anchor_tilt << ' ' << s.hand_aware.anchor_workspace_density << ' '
        << s.hand_aware.roll_bins << "\nhand_sampler_revision " << kHandSamplerRevision << '\n';
  return key.str();
}

std::filesystem::path grasp_map_cache_path(const PlanningContext& context,
                                           const GraspMapBuildOptions& options,
                                           const std::filesystem::path& cache_dir,
                                           const std::string& label) {
  std::string name = label.empty() ? "map" : label;
  for (char& c : name) {
    const bool plain = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                       c == '.' || c == '_' || c == '-';
    if (!plain) c = '_';
  }
  return cache_dir / (name + "-" + hex16(fnv1a(grasp_map_cache_key(context, options))) + ".h5");
}

std::filesystem::path grasp_map_cache_checkpoint(const std::filesystem::path& file) {
  std::filesystem::path checkpoint = file;
  checkpoint += ".checkpoint";
  return checkpoint;
}

GraspMap cached_grasp_map(const PlanningContext& context, const GraspMapBuildOptions& options,
                          const std::filesystem::path& cache_dir, const std::string& label,
                          GraspMapCacheInfo* info) {
  GraspMapCacheInfo local;
  GraspMapCacheInfo& outcome = info ? *info : local;
  outcome = {};
  std::error_code ec;
  std::filesystem::create_directories(cache_dir, ec);
  if (ec || !std::filesystem::is_directory(cache_dir))
    throw FileError(cache_dir.string(), "cannot create the grasp-map cache folder" +
                                            (ec ? ": " + ec.message() : std::string()));
  outcome.file = grasp_map_cache_path(context, options, cache_dir, label);
  if (std::filesystem::exists(outcome.file, ec)) {
    try {
      // The cache folder holds maps graspmap wrote itself: one of an older build (a legacy
      // format) is upgraded in place rather than rebuilt, which can take hours.
      if (grasp_map_file_version(outcome.file) < kFirstFixedTextGraspMapVersion)
        outcome.upgraded_from = upgrade_grasp_map(outcome.file, outcome.file);
      GraspMap map = load_grasp_map(outcome.file);
      outcome.rebuild_reason = mismatch(map, context, options);
      if (outcome.rebuild_reason.empty()) return map;
    } catch (const Error& e) {
      // A damaged or truncated file (an interrupted copy, a full disk) is rebuilt, not fatal.
      outcome.rebuild_reason = e.what();
    }
  }
  // Checkpointed under the full key, so a build of hours survives the process (bench table1
  // with the paper's 20,000-grasp maps).
  GraspMapBuildOptions build = options;
  build.checkpoint = grasp_map_cache_checkpoint(outcome.file);
  build.checkpoint_key = grasp_map_cache_key(context, options);
  const Stopwatch clock;
  SingleProcess alone;
  GraspMapBuildReport report;
  GraspMap map = *build_grasp_map(context, build, alone, &report);
  outcome.build_seconds = clock.seconds();
  outcome.built = true;
  outcome.resumed_attempts = report.resumed_attempts;
  outcome.resumed_grasps = report.resumed_grasps;
  save_grasp_map(map, outcome.file);
  std::filesystem::remove(build.checkpoint, ec);
  return map;
}

}  // namespace graspmap
