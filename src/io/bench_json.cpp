#include "bench_json.hpp"

#include <cmath>

#include "grasp_json.hpp"
#include "graspmap/core/pose.hpp"

namespace graspmap {

namespace {
/// A ratio that exists (finite and positive), else null.
nlohmann::json number_or_null(double value) {
  return std::isfinite(value) && value > 0.0 ? nlohmann::json(value) : nlohmann::json(nullptr);
}
}  // namespace

nlohmann::json diversity_comparison_json(const DiversityComparison& c) {
  return {{"cluster_ratio", c.cluster_ratio()},
          {"family_recall", c.recall.reference_share > 0.0 ? nlohmann::json(c.recall.recall())
                                                           : nlohmann::json(nullptr)},
          {"family_recall_shares",
           {{"improved", c.recall.planner_share}, {"second_original", c.recall.reference_share}}}};
}

nlohmann::json configurability_json(const ConfigurabilityResult& r) {
  return {{"object", r.object},
          {"hand", r.hand},
          {"starts", r.starts},
          {"assignments", r.assignments},
          {"attempts", r.attempts},
          {"candidates", r.candidates},
          {"planner_configured", r.planner_configured},
          {"exhaustive_configured", r.exhaustive_configured},
          {"planner_only", r.planner_only},
          {"exhaustive_calls", r.exhaustive_calls},
          {"exhaustive_successes", r.exhaustive_successes},
          {"strict_pairs_admitted", r.strict_pairs_admitted},
          {"strict_pairs_lost", r.strict_pairs_lost},
          {"planner_seconds", r.planner_seconds},
          {"exhaustive_seconds", r.exhaustive_seconds}};
}

nlohmann::json planner_benchmark_json(const std::vector<PlannerBenchmarkRow>& rows) {
  nlohmann::json json = nlohmann::json::array();
  for (const auto& row : rows) {
    nlohmann::json entry = plan_stats_to_json(row.result);
    entry["object"] = row.object;
    entry["threads"] = row.threads;
    entry["setup_seconds"] = row.setup_seconds;
    entry["paper_ms"] = row.paper_ms;
    entry["paper_quality"] = row.paper_quality;
    entry["gws"] = to_string(row.gws);
    entry["ows"] = to_string(row.ows);
    json.push_back(entry);
  }
  return json;
}

nlohmann::json sampler_benchmark_json(const std::vector<SamplerBenchmarkRow>& rows) {
  nlohmann::json json = nlohmann::json::array();
  for (const auto& row : rows) {
    nlohmann::json entry = plan_stats_to_json(row.result);
    entry["object"] = row.object;
    entry["sampler"] = to_string(row.sampler);
    entry["self_collision_check"] = row.self_collision;
    entry["setup_seconds"] = row.setup_seconds;
    entry["attempts_per_grasp"] = row.attempts_per_grasp();
    entry["configured_yield"] = row.configured_yield;
    entry["quality_quartiles"] = {
        {"q25", row.quartiles.q25}, {"median", row.quartiles.median}, {"q75", row.quartiles.q75}};
    json.push_back(entry);
  }
  return json;
}

nlohmann::json sampler_options_json(const GraspMapSamplerOptions& s) {
  return {{"theta_max_quality", s.theta_max_quality},
          {"theta_frequency", s.theta_frequency},
          {"theta_mean_quality", s.theta_mean_quality},
          {"frequency_feature",
           s.frequency_feature == FrequencyFeature::PerUnitArea ? "per-area" : "absolute"},
          {"floor", s.floor},
          {"min_perplexity", s.min_perplexity},
          {"smoothing_rings", s.smoothing_rings},
          {"min_support_perplexity", s.min_support_perplexity}};
}

nlohmann::json table1_json(const std::vector<Table1Row>& rows, const Table1Options& options) {
  nlohmann::json json = {{"options",
                          {{"objects", options.objects},
                           {"hand", options.hand},
                           {"map_grasps", options.map_grasps},
                           {"grasps", options.grasps},
                           {"map_seed", options.seed},
                           {"planner_seed", options.seed + 1},
                           {"second_original_seed", options.seed + 2},
                           {"threads", options.threads},
                           {"metric", to_string(options.setup.metric)},
                           {"gws", to_string(options.setup.gws)},
                           {"ows", to_string(options.setup.ows.forces)},
                           {"cache_dir", options.cache_dir.string()},
                           {"sampler", sampler_options_json(options.sampler)}}},
                         {"rows", nlohmann::json::array()}};
  for (const Table1Row& row : rows) {
    nlohmann::json entry = {{"object", row.object},
                            {"faces", row.faces},
                            {"map",
                             {{"file", row.map_file.file.string()},
                              {"built", row.map_file.built},
                              {"rebuild_reason", row.map_file.rebuild_reason},
                              {"build_seconds", row.map_file.build_seconds},
                              {"resumed_attempts", row.map_file.resumed_attempts},
                              {"resumed_grasps", row.map_file.resumed_grasps},
                              {"grasps", row.map_grasps},
                              {"attempts", row.map_attempts},
                              {"coverage", row.map_coverage}}},
                            {"original", plan_stats_to_json(row.original)},
                            {"grasp_map", plan_stats_to_json(row.with_map)},
                            {"second_original", plan_stats_to_json(row.second_original)},
                            {"diversity", diversity_comparison_json(row.diversity())},
                            {"speedup", row.speedup()},
                            {"quality_ratio", row.quality_ratio()},
                            {"attempt_ratio", row.attempt_ratio()}};
    if (row.has_paper)
      entry["paper"] = {{"original_ms", row.paper.original_ms},
                        {"original_quality", row.paper.original_quality},
                        {"grasp_map_ms", row.paper.improved_ms},
                        {"grasp_map_quality", row.paper.improved_quality},
                        {"speedup", row.paper.speedup()},
                        {"quality_ratio", row.paper.quality_ratio()}};
    json["rows"].push_back(entry);
  }
  return json;
}

nlohmann::json pooled_placements_json(const std::vector<PooledPlacement>& pooled) {
  nlohmann::json json = nlohmann::json::array();
  for (const PooledPlacement& p : pooled)
    json.push_back({{"object", p.object},
                    {"position_index", p.position},
                    {"yaw", p.yaw},
                    {"distance_from_centre", p.distance_from_centre},
                    {"runs", p.runs},
                    {"original_grasps", p.original_grasps},
                    {"improved_grasps", p.improved_grasps},
                    {"original_mean_quality", p.original_mean_quality},
                    {"improved_mean_quality", p.improved_mean_quality},
                    {"quality_ratio", p.quality_ratio},
                    {"quality_ratio_interval", {p.quality_ratio_low, p.quality_ratio_high}},
                    {"min_run_quality_ratio", p.min_run_quality_ratio},
                    {"attempt_ratio", p.attempt_ratio},
                    {"speedup", p.speedup},
                    {"min_run_speedup", p.min_run_speedup},
                    {"cluster_ratio", p.cluster_ratio}});
  return json;
}

nlohmann::json reachability_json(const std::vector<ReachabilityRow>& rows,
                                 const ReachabilityScene& scene,
                                 const GraspMapSamplerOptions& sampler) {
  nlohmann::json placements = nlohmann::json::array();
  for (const auto& row : rows) {
    nlohmann::json entry = {{"object", row.object},
                            {"object_pose", pose_to_xyz_quat(row.object_in_base)},
                            {"position_index", row.position},
                            {"yaw", row.yaw},
                            {"distance_from_centre", row.distance_from_centre},
                            {"mean_reachability", row.mean_reachability},
                            {"original", plan_stats_to_json(row.original)},
                            {"improved", plan_stats_to_json(row.improved)},
                            {"second_original", plan_stats_to_json(row.second_original)},
                            {"diversity", diversity_comparison_json(row.diversity())},
                            {"speedup", number_or_null(row.speedup())},
                            {"quality_ratio", number_or_null(row.quality_ratio())}};
    if (row.has_paper)
      entry["paper"] = {{"original_ms", row.paper.original_ms},
                        {"original_quality", row.paper.original_quality},
                        {"improved_ms", row.paper.improved_ms},
                        {"improved_quality", row.paper.improved_quality},
                        {"speedup", row.paper.speedup()}};
    placements.push_back(entry);
  }
  const Eigen::Vector3d& c = scene.centre.position;
  return {{"capability_map", scene.capability_file.string()},
          {"voxel_size", scene.capability ? scene.capability->grid().edge() : 0.0},
          {"hand_reach", scene.hand_radius},
          {"workspace_centre", {c.x(), c.y(), c.z()}},
          {"workspace_centre_mean_reachability", scene.centre.mean_index},
          {"sampler", sampler_options_json(sampler)},
          {"placements", placements}};
}

}  // namespace graspmap
