// graspmap map build | tune | info | export | merge | upgrade
#include <algorithm>
#include <cmath>
#include <memory>
#include <optional>
#include <sstream>

#include "cli_common.hpp"
#include "graspmap/core/cancelled.hpp"
#include "graspmap/core/error.hpp"
#include "graspmap/core/fnv1a.hpp"
#include "graspmap/core/progress.hpp"
#include "graspmap/grasp_map/grasp_map.hpp"
#include "graspmap/grasp_map/grasp_map_builder.hpp"
#include "graspmap/grasp_map/grasp_map_file.hpp"
#include "graspmap/grasp_map/grasp_map_sampler.hpp"
#include "graspmap/grasp_map/sampler_tuning.hpp"
#include "graspmap/mesh/mesh_io.hpp"
#include "graspmap_cli.hpp"
#include "planner_setup_options.hpp"

namespace graspmap::cli {

void SamplerArgs::add_to(CLI::App& command) {
  given_.clear();
  given_.push_back(command
                       .add_option("--theta-quality", options.theta_max_quality,
                                   "grasp-map sampler: weight of the face's maximum quality")
                       ->capture_default_str());
  given_.push_back(command
                       .add_option("--theta-frequency", options.theta_frequency,
                                   "grasp-map sampler: weight of the face's grasp frequency")
                       ->capture_default_str());
  given_.push_back(command
                       .add_option("--theta-mean", options.theta_mean_quality,
                                   "grasp-map sampler: weight of the face's mean quality")
                       ->capture_default_str());
  given_.push_back(
      command
          .add_option("--frequency-feature", frequency_feature,
                      "grasp-map sampler: frequency as absolute counts or per unit area")
          ->check(CLI::IsMember({"absolute", "per-area"}))
          ->capture_default_str());
  given_.push_back(command
                       .add_option("--floor", options.floor,
                                   "grasp-map sampler: probability spread uniformly over all faces")
                       ->check(finite_range(0.0, 1.0))
                       ->capture_default_str());
  given_.push_back(
      command
          .add_option("--min-perplexity", options.min_perplexity,
                      "grasp-map sampler: the distribution's perplexity (exp entropy) stays at "
                      "least this fraction of the faces (tempered when more concentrated; 0 = off)")
          ->check(finite_range(0.0, 1.0))
          ->capture_default_str());
  given_.push_back(
      command
          .add_option("--smoothing", options.smoothing_rings,
                      "grasp-map sampler: average the features over this many rings of faces")
          ->check(CLI::Range(0, 64))
          ->capture_default_str());
  given_.push_back(
      command
          .add_option("--min-support-perplexity", options.min_support_perplexity,
                      "grasp-map sampler: the perplexity also stays at least this fraction of the "
                      "faces the map has grasps on (binds on large maps; 0 = off)")
          ->check(finite_range(0.0, 1.0))
          ->capture_default_str());
}

GraspMapSamplerOptions SamplerArgs::resolved(
    const std::optional<GraspMapSamplerOptions>& stored) const {
  GraspMapSamplerChoice choice;
  choice.given = options;
  choice.given.frequency_feature =
      frequency_feature == "per-area" ? FrequencyFeature::PerUnitArea : FrequencyFeature::Absolute;
  // given_ holds the options in the order of the fields (add_to), bit i for the i-th.
  for (std::size_t i = 0; i < given_.size(); ++i)
    if (given_[i]->count() > 0) choice.set |= 1u << i;
  return choice.resolved(stored);
}

namespace {

nlohmann::json sampler_json(const GraspMapSamplerOptions& o) {
  return {{"theta_quality", o.theta_max_quality},
          {"theta_frequency", o.theta_frequency},
          {"theta_mean", o.theta_mean_quality},
          {"frequency_feature",
           o.frequency_feature == FrequencyFeature::PerUnitArea ? "per-area" : "absolute"},
          {"floor", o.floor},
          {"min_perplexity", o.min_perplexity},
          {"smoothing", o.smoothing_rings},
          {"min_support_perplexity", o.min_support_perplexity}};
}

nlohmann::json map_info(const GraspMap& map) {
  const auto& frequency = map.frequency();
  const std::uint64_t most = *std::max_element(frequency.begin(), frequency.end());
  const auto with_candidates =
      std::count_if(map.face_candidates().begin(), map.face_candidates().end(),
                    [](std::uint64_t n) { return n > 0; });
  const GraspMapParameters& p = map.parameters();
  nlohmann::json runs = nlohmann::json::array();
  for (const GraspMapRun& run : map.runs())
    runs.push_back({{"seed", run.seed},
                    {"attempts", run.attempts},
                    {"grasps", run.grasps},
                    {"learning", run.learning}});
  return {{"format_version", kGraspMapFormatVersion},
          {"faces", map.num_faces()},
          {"grasps", map.grasps()},
          {"learned_grasps", map.learned_grasps()},
          {"candidates", map.candidates()},
          {"attempts", map.attempts()},
          {"coverage", map.coverage()},
          {"candidate_coverage",
           static_cast<double>(with_candidates) / static_cast<double>(map.num_faces())},
          {"max_face_frequency", most},
          {"max_quality", *std::max_element(map.max_quality().begin(), map.max_quality().end())},
          {"mesh_hash", hex16(map.mesh_hash())},
          {"simplified_from",
           map.simplified_from()
               ? nlohmann::json{{"mesh_hash", hex16(map.simplified_from()->mesh_hash)},
                                {"faces", map.simplified_from()->num_faces}}
               : nlohmann::json(nullptr)},
          {"parameters",
           {{"hand", p.hand_name},
            {"hand_fingerprint", hex16(p.hand_fingerprint)},
            {"mu", p.mu},
            {"friction_edges", p.friction_edges},
            {"metric", p.metric},
            {"gws", p.gws},
            {"ows", p.ows}}},
          {"runs", runs},
          {"tuned_sampler",
           map.tuned_sampler() ? sampler_json(*map.tuned_sampler()) : nlohmann::json(nullptr)}};
}

/// Per labelled part of the mesh: grasps and candidates per unit area and the part's success
/// ratio (the paper's observation on the mug: handle and inside rarely take part in grasps).
nlohmann::json part_statistics(const GraspMap& map, const TriangleMesh& mesh) {
  nlohmann::json parts = nlohmann::json::object();
  for (std::size_t p = 0; p < mesh.part_names().size(); ++p) {
    double area = 0.0, grasps = 0.0, candidates = 0.0;
    std::size_t faces = 0;
    for (std::size_t f = 0; f < mesh.num_faces(); ++f) {
      if (mesh.face_part(f) != p) continue;
      ++faces;
      area += mesh.area(f);
      grasps += static_cast<double>(map.frequency()[f]);
      candidates += static_cast<double>(map.face_candidates()[f]);
    }
    if (faces == 0) continue;
    parts[mesh.part_names()[p]] = {{"faces", faces},
                                   {"area", area},
                                   {"grasp_contacts", grasps},
                                   {"grasps_per_m2", grasps / area},
                                   {"candidates_per_m2", candidates / area},
                                   {"success_ratio", candidates > 0 ? grasps / candidates : 0.0}};
  }
  return parts;
}

struct InfoArgs {
  std::string map;
  ObjectOptions object;
};

void run_info(const InfoArgs& args) {
  if (args.object.object.empty()) {
    print_json(map_info(load_grasp_map(args.map)));
    return;
  }
  const LoadedMesh loaded = args.object.load();
  const GraspMap map = load_grasp_map(args.map, loaded.mesh);
  nlohmann::json info = map_info(map);
  info["parts"] = part_statistics(map, loaded.mesh);
  print_json(info);
}

struct ExportArgs {
  std::string map;
  ObjectOptions object;
  std::string attribute = "frequency";
  std::string out;
  SamplerArgs sampler;
};

std::vector<double> attribute_values(const GraspMap& map, const TriangleMesh& mesh,
                                     const ExportArgs& args) {
  if (args.attribute == "frequency") return {map.frequency().begin(), map.frequency().end()};
  if (args.attribute == "mean") return map.mean_quality();
  if (args.attribute == "max") return map.max_quality();
  if (args.attribute == "min") return map.min_quality();
  return grasp_map_probabilities(map, mesh, args.sampler.resolved());
}

/// Grey per face as in the paper's Fig. 3: dark = low, light = high (0 .. the largest value).
std::vector<std::array<std::uint8_t, 3>> grey_colors(const std::vector<double>& values) {
  const double top = *std::max_element(values.begin(), values.end());
  std::vector<std::array<std::uint8_t, 3>> colors;
  colors.reserve(values.size());
  for (double value : values) {
    const double level = top > 0.0 ? std::clamp(value / top, 0.0, 1.0) : 0.0;
    const auto grey = static_cast<std::uint8_t>(std::lround(40.0 + 215.0 * level));
    colors.push_back({grey, grey, grey});
  }
  return colors;
}

void run_export(const ExportArgs& args) {
  const LoadedMesh loaded = args.object.load();
  const GraspMap map = load_grasp_map(args.map, loaded.mesh);
  const std::vector<double> values = attribute_values(map, loaded.mesh, args);
  FaceAttributes attributes;
  attributes.colors = grey_colors(values);
  const std::string property = args.attribute == "frequency" || args.attribute == "probability"
                                   ? args.attribute
                                   : args.attribute + "_quality";
  attributes.scalars.emplace_back(property, values);
  save_mesh(loaded.mesh, args.out, attributes);
  note("wrote " + args.out + " (" + std::to_string(values.size()) + " faces, face property " +
       property + ")");
}

struct BuildArgs {
  PlannerSetupOptions setup;
  std::size_t grasps = 20000;
  std::uint64_t seed = 1;
  int threads = 0;
  std::uint64_t max_attempts = 0;
  double checkpoint_seconds = 30.0;
  std::string out;
};

/// The build's options that decide its grasps, as CLI11 writes them (one `name=value` line
/// each), without those that do not: a checkpoint resumes only a build of the same key. Generic
/// over the options, so one added to the planner set-up later is part of the key too.
std::string checkpoint_key(const CLI::App& build) {
  static const std::vector<std::string> kNotInKey = {"out", "threads", "grasps", "max-attempts",
                                                     "checkpoint-seconds"};
  std::istringstream lines(build.config_to_str(true, false));
  std::string key;
  for (std::string line; std::getline(lines, line);) {
    const std::string name = line.substr(0, line.find('='));
    if (std::find(kNotInKey.begin(), kNotInKey.end(), name) == kNotInKey.end()) key += line + '\n';
  }
  return key;
}

void run_build(const BuildArgs& args, const std::string& key) {
  const PlannerSetup setup = args.setup.to_planner_setup();
  // With --simplify the map is per face of the simplified copy, and says so in its file.
  const PlanningObject object = args.setup.load_planning_object();
  const PlanningContext context =
      PlanningContext::create(object.planned, args.setup.load_hand(), setup);
  WorkGroup& group = work_group();
  GraspMapBuildOptions options;
  options.grasps = args.grasps;
  options.seed = args.seed;
  options.threads = args.threads;
  options.max_attempts = args.max_attempts;
  options.checkpoint = args.out + ".checkpoint";
  options.checkpoint_seconds = args.checkpoint_seconds;
  options.checkpoint_key = key;
  options.stop_requested = stop_signalled;
  ProgressBar progress("grasp map", args.grasps,
                       group.coordinator() && ProgressBar::stderr_is_terminal());
  options.on_progress = [&](std::size_t found, std::uint64_t) { progress.set(found); };
  GraspMapBuildReport report;
  std::optional<GraspMap> built;
  try {
    const StopOnSignal stop_on_signal;
    built = build_grasp_map(context, options, group, &report);
  } catch (const Cancelled&) {
    throw Error("build interrupted; progress saved in " + options.checkpoint.string() +
                ", rerun the same command to resume");
  }
  progress.finish();
  if (!built) return;  // another rank: rank 0 writes the map
  GraspMap& map = *built;
  if (object.simplified)
    map.set_simplified_from(
        SimplifiedFrom{object.simplified->original_hash, object.simplified->original_faces});
  save_grasp_map(map, args.out);
  std::error_code ec;
  std::filesystem::remove(options.checkpoint, ec);
  if (map.grasps() < args.grasps)
    note("graspmap: only " + std::to_string(map.grasps()) + " of " + std::to_string(args.grasps) +
         " grasps within --max-attempts; the map holds those");
  nlohmann::json info = map_info(map);
  if (report.resumed_attempts > 0)
    info["resumed"] = {{"attempts", report.resumed_attempts}, {"grasps", report.resumed_grasps}};
  if (group.size() > 1)
    info["distributed"] = {{"ranks", report.ranks},
                           {"rounds", report.rounds},
                           {"attempts_run", report.attempts_run},
                           {"broadcast_bytes", report.traffic.broadcast_bytes},
                           {"gathered_bytes", report.traffic.gathered_bytes}};
  print_json(info);
}

}  // namespace

void PlanMapArgs::add_to(CLI::App& command) {
  CLI::Option* map_option =
      command.add_option("--map", map,
                         "grasp map (HDF5, `map build`) of this object and planner set-up: draw "
                         "contact faces from its biased distribution instead of uniformly");
  command
      .add_flag("--learn", learn,
                "update --map with every candidate drawn and grasp accepted while planning "
                "(between rounds: the same grasps for any --threads) and write it back; a "
                "missing map file starts empty")
      ->needs(map_option);
  command
      .add_option("--checkpoint", checkpoint,
                  "with --learn: also write the map after every this many new grasps (0 = only "
                  "at the end)")
      ->capture_default_str();
  sampler.add_to(command);
}

std::shared_ptr<const FaceSampler> PlanMapArgs::face_sampler(const PlanningContext& context) const {
  if (map.empty()) return nullptr;
  const GraspMap loaded = load_grasp_map_for(map, context);
  return std::make_shared<const GraspMapSampler>(loaded, *context.mesh,
                                                 sampler.resolved(loaded.tuned_sampler()));
}

std::unique_ptr<OnlineGraspMap> PlanMapArgs::online_map(const PlanningContext& context,
                                                        std::uint64_t seed) const {
  if (!learn) return nullptr;
  return open_online_grasp_map(map, context, seed, checkpoint,
                               [this](const std::optional<GraspMapSamplerOptions>& tuned) {
                                 return sampler.resolved(tuned);
                               });
}

namespace {

void add_build_command(CLI::App& map_command) {
  auto args = std::make_shared<BuildArgs>();
  CLI::App* build = map_command.add_subcommand(
      "build",
      "plan grasps (by default with the paper's original, uniform planner) and store their "
      "grasp map (resumes from OUT.checkpoint if present; under mpirun or srun the ranks share "
      "the attempts)");
  args->setup.add_to(*build, ContactSampling::Uniform);
  build->add_option("--grasps", args->grasps, "accepted grasps folded into the map")
      ->check(CLI::Range(1, 100000000))
      ->capture_default_str();
  add_seed_option(*build, args->seed, "planner seed (a map holds each seed once)");
  add_threads_option(*build, args->threads, "worker threads (0 = all cores)");
  build
      ->add_option("--max-attempts", args->max_attempts,
                   "give up after this many attempts (0 = the planner's default)")
      ->capture_default_str();
  build
      ->add_option("--checkpoint-seconds", args->checkpoint_seconds,
                   "seconds between checkpoints in OUT.checkpoint (a rerun resumes from it)")
      ->check(finite_range(0.01, 1e6))
      ->capture_default_str();
  add_out_option(*build, args->out, "grasp map file (HDF5)")->required();
  build->callback([args, build] { run_build(*args, checkpoint_key(*build)); });
}

struct TuneArgs {
  std::string map;
  PlannerSetupOptions setup;
  SamplerArgs sampler;
  SamplerTuningOptions tuning;
  std::string out;
};

nlohmann::json trial_json(const SamplerTrial& trial) {
  return {{"seed", trial.seed},
          {"grasps", trial.grasps},
          {"attempts", trial.attempts},
          {"attempts_per_grasp",
           trial.grasps > 0 ? nlohmann::json(trial.attempts_per_grasp()) : nlohmann::json(nullptr)},
          {"palm_pose_clusters", trial.palm_pose_clusters},
          {"mean_quality", trial.mean_quality},
          {"complete", trial.complete}};
}

void run_tune(const TuneArgs& args) {
  const PlannerSetup setup = args.setup.to_planner_setup();
  const auto mesh = args.setup.load_object();
  const PlanningContext context = PlanningContext::create(mesh, args.setup.load_hand(), setup);
  GraspMap map = load_grasp_map_for(args.map, context);
  const GraspMapSamplerOptions start = args.sampler.resolved(map.tuned_sampler());
  SamplerTuningOptions tuning = args.tuning;
  ProgressBar progress("tuning", tuning.planner_runs());
  tuning.on_progress = [&](std::size_t done, std::size_t) { progress.set(done); };
  const SamplerTuningResult result = tune_grasp_map_sampler(context, map, start, tuning);
  progress.finish();
  const auto runs_json = [](const std::vector<SamplerTrial>& runs) {
    nlohmann::json list = nlohmann::json::array();
    for (const SamplerTrial& run : runs) list.push_back(trial_json(run));
    return list;
  };
  nlohmann::json candidates = nlohmann::json::array();
  for (const SamplerCandidate& candidate : result.candidates) {
    const double per_grasp = candidate.attempts_per_grasp();
    candidates.push_back(
        {{"sampler", sampler_json(candidate.options)},
         {"attempts_per_grasp", std::isfinite(per_grasp) ? nlohmann::json(per_grasp) : nullptr},
         {"feasible", candidate.feasible},
         {"runs", runs_json(candidate.runs)}});
  }
  nlohmann::json held_out = nlohmann::json::array();
  for (const SamplerTuningResult::HeldOut& run : result.held_out)
    held_out.push_back({{"without_map", trial_json(run.without_map)},
                        {"start", trial_json(run.start)},
                        {"best", trial_json(run.best)},
                        {"min_clusters", run.min_clusters}});
  const std::string out = args.out.empty() ? args.map : args.out;
  if (result.improved) {
    map.set_tuned_sampler(result.best);
    save_grasp_map(map, out);
    note("graspmap: stored the tuned sampler parameters in " + out);
  } else {
    note("graspmap: the best parameters were not stored: " + result.why_not_improved() + "; " +
         out + (args.out.empty() ? " left unchanged" : " not written"));
  }
  print_json({{"method", "cross-entropy"},
              {"start", sampler_json(result.start)},
              {"best", sampler_json(result.best)},
              {"stored", result.improved},
              {"training",
               {{"without_map", runs_json(result.without_map_training)},
                {"min_clusters", result.min_clusters_training}}},
              {"held_out",
               {{"start_attempts_per_grasp", result.start_held_out_attempts_per_grasp()},
                {"best_attempts_per_grasp", result.best_held_out_attempts_per_grasp()},
                {"runs", held_out}}},
              {"candidates", candidates}});
}

void add_tune_command(CLI::App& map_command) {
  auto args = std::make_shared<TuneArgs>();
  CLI::App* tune = map_command.add_subcommand(
      "tune",
      "search the grasp-map sampler's parameters for the fewest attempts per grasp with the "
      "grasps kept diverse (cross-entropy method), and store them in the map");
  tune->add_option("map", args->map, "grasp map file (HDF5) of --object")->required();
  args->setup.add_to(*tune, ContactSampling::Hand);
  args->sampler.add_to(*tune);
  tune->add_option("--budget", args->tuning.evaluations,
                   "parameter sets the search evaluates (each on every training seed)")
      ->check(CLI::Range(1, 100000))
      ->capture_default_str();
  tune->add_option("--population", args->tuning.population, "parameter sets per iteration")
      ->check(CLI::Range(2, 1000))
      ->capture_default_str();
  tune->add_option("--grasps", args->tuning.grasps, "grasps per planner run")
      ->check(CLI::Range(1, 100000))
      ->capture_default_str();
  tune->add_option("--min-cluster-ratio", args->tuning.min_cluster_ratio,
                   "diversity floor: palm-pose clusters at least this fraction of the planner's "
                   "without the map, in as many grasps")
      ->check(finite_range(0.0, 1.0))
      ->capture_default_str();
  add_seed_option(*tune, args->tuning.seed,
                  "first training seed of the search (the training seeds are seed ... seed + "
                  "training-seeds - 1, the held-apart seeds the next ones)");
  tune->add_option("--training-seeds", args->tuning.training_seeds,
                   "seeds every parameter set runs on (attempts per grasp pooled over them)")
      ->check(CLI::Range(1, 1000))
      ->capture_default_str();
  tune->add_option("--cluster-margin", args->tuning.cluster_margin,
                   "the search's diversity floor is --min-cluster-ratio plus this margin (the "
                   "held-apart check uses the ratio itself)")
      ->check(finite_range(0.0, 1.0))
      ->capture_default_str();
  add_threads_option(*tune, args->tuning.threads, "worker threads per planner run (0 = all cores)");
  tune->add_option("--max-attempts", args->tuning.max_attempts,
                   "attempts per planner run before it counts as incomplete (0 = the planner's "
                   "default)")
      ->capture_default_str();
  tune->add_option("--held-out", args->tuning.held_out_runs,
                   "runs on held-apart seeds (after the training seeds) comparing the start and "
                   "the best")
      ->check(CLI::Range(1, 1000))
      ->capture_default_str();
  tune->add_option("--out", args->out, "write the tuned map here instead of over MAP");
  tune->callback([args] { run_tune(*args); });
}

struct UpgradeArgs {
  std::string map;
  std::string out;
};

void add_upgrade_command(CLI::App& map_command) {
  auto args = std::make_shared<UpgradeArgs>();
  CLI::App* upgrade = map_command.add_subcommand(
      "upgrade",
      "rewrite a grasp map of an older format (1-4, which other commands refuse) in the current "
      "one; the map stays the same. Only for a file you trust: HDF5 reads the old format's "
      "strings unchecked");
  upgrade->add_option("map", args->map, "grasp map file (HDF5) of any format version")->required();
  upgrade->add_option("out", args->out, "upgraded grasp map file (may be MAP itself)")->required();
  upgrade->callback([args] {
    const int from = upgrade_grasp_map(args->map, args->out);
    note("graspmap: wrote " + args->out + " (format version " + std::to_string(from) + " -> " +
         std::to_string(kGraspMapFormatVersion) + ")");
    print_json(map_info(load_grasp_map(args->out)));
  });
}

}  // namespace

void register_map_commands(CLI::App& app) {
  CLI::App* map = app.add_subcommand("map", "object-specific grasp maps (per-face statistics)");
  map->require_subcommand(1);

  add_build_command(*map);
  add_tune_command(*map);
  add_upgrade_command(*map);

  auto info_args = std::make_shared<InfoArgs>();
  CLI::App* info = map->add_subcommand(
      "info",
      "print a grasp map's summary as JSON (faces, grasps, coverage, parameters; per part with "
      "--object)");
  info->add_option("map", info_args->map, "grasp map file (HDF5)")->required();
  info_args->object.add_to(*info, ObjectOptions::Given::optional,
                           "the map's object: adds statistics per labelled part");
  info->callback([info_args] { run_info(*info_args); });

  auto export_args = std::make_shared<ExportArgs>();
  CLI::App* exporter = map->add_subcommand(
      "export", "write the object as PLY with one grasp-map attribute per face (grey and value)");
  exporter->add_option("map", export_args->map, "grasp map file (HDF5)")->required();
  export_args->object.add_to(*exporter, ObjectOptions::Given::required);
  exporter->add_option("--attribute", export_args->attribute, "per-face value shown")
      ->check(CLI::IsMember({"frequency", "mean", "max", "min", "probability"}))
      ->capture_default_str();
  add_out_option(*exporter, export_args->out, "output PLY file")->required();
  export_args->sampler.add_to(*exporter);
  exporter->callback([export_args] { run_export(*export_args); });

  struct MergeArgs {
    std::vector<std::string> maps;
    std::string out;
  };
  auto merge_args = std::make_shared<MergeArgs>();
  CLI::App* merge = map->add_subcommand(
      "merge", "merge grasp maps of the same object and parameters built with different seeds");
  merge->add_option("maps", merge_args->maps, "grasp map files (HDF5)")
      ->required()
      ->expected(2, -1);
  add_out_option(*merge, merge_args->out, "merged grasp map file")->required();
  merge->callback([merge_args] {
    GraspMap merged = load_grasp_map(merge_args->maps.front());
    for (std::size_t i = 1; i < merge_args->maps.size(); ++i) {
      try {
        merged.merge(load_grasp_map(merge_args->maps[i]));
      } catch (const FileError&) {
        throw;
      } catch (const InputError& e) {
        throw FileError(merge_args->maps[i], e.what());
      }
    }
    save_grasp_map(merged, merge_args->out);
    print_json(map_info(merged));
  });
}

}  // namespace graspmap::cli
