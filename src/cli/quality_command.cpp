// graspmap quality: force closure and quality measures of grasps read from a JSON file.
#include <memory>
#include <string>
#include <vector>

#include "cli_common.hpp"
#include "contacts_json.hpp"
#include "graspmap/core/error.hpp"
#include "graspmap/wrench/quality.hpp"

namespace graspmap::cli {

namespace {

struct QualityArgs {
  ObjectOptions object;
  std::string contacts;
  double mu = 0.5;
  int edges = 8;
  std::string backend = "fast";
  std::string gws = "l1";
  std::string ows = "cone";
  std::string metrics = "epsilon,ows";
  std::size_t ows_samples = 500;
  std::uint64_t seed = 1;
};

// The points' units are the mesh file's (--units/--scale); built-in objects are in metres.
double point_scale(const QualityArgs& args, const LoadedMesh& loaded) {
  if (loaded.source.rfind("builtin:", 0) == 0) return 1.0;
  if (!args.object.units.empty()) return unit_scale(args.object.units);
  return args.object.scale > 0.0 ? args.object.scale : 1.0;
}

nlohmann::json result_json(const QualityResult& r, const Metrics& metrics) {
  nlohmann::json line = {{"force_closure", r.force_closure}};
  if (metrics.epsilon) line["epsilon"] = r.epsilon;
  if (metrics.ows) line["ows"] = r.ows;
  if (metrics.volume) line["volume"] = r.volume;
  return line;
}

void run_quality(const QualityArgs& args) {
  const FrictionModel friction{.mu = args.mu, .edges = args.edges};
  friction.validate();
  const QualityOptions options{.friction = friction,
                               .backend = parse_backend(args.backend),
                               .metrics = Metrics::parse(args.metrics),
                               .gws = parse_gws(args.gws)};
  const LoadedMesh loaded = args.object.load();
  const auto grasps = read_contact_grasps(args.contacts, loaded.mesh, point_scale(args, loaded));
  const QualityEvaluator evaluator = QualityEvaluator::for_object(
      loaded.mesh, options,
      {.samples = args.ows_samples, .seed = args.seed, .forces = parse_ows_forces(args.ows)});
  note("quality: " + std::to_string(grasps.size()) + " grasps on " + loaded.source + " (" +
       args.backend + " backend, " + args.gws + " GWS, " + args.ows + " OWS)");
  QualityWorkspace workspace;
  for (const auto& contacts : grasps)
    print_json(result_json(evaluator.evaluate(contacts, workspace), options.metrics));
}

}  // namespace

void register_quality_command(CLI::App& app) {
  auto args = std::make_shared<QualityArgs>();
  CLI::App* quality = app.add_subcommand(
      "quality",
      "force closure, epsilon, OWS measure and GWS volume of grasps from a JSON file; prints one "
      "JSON line per grasp");
  args->object.add_to(*quality, ObjectOptions::Given::required);
  quality
      ->add_option("--contacts", args->contacts,
                   "JSON file {\"grasps\": [{\"points\": [[x,y,z], ...], \"normals\": [[x,y,z], "
                   "...]}, ...]}; points in the mesh's units, outward normals optional (taken from "
                   "the nearest face when missing)")
      ->required();
  quality->add_option("--mu", args->mu, "friction coefficient (>= 0)")->capture_default_str();
  quality->add_option("--edges", args->edges, "edges of the friction pyramid (>= 3)")
      ->capture_default_str();
  quality->add_option("--backend", args->backend, "fast or qhull (the reference)")
      ->capture_default_str();
  add_quality_convention_options(*quality, args->gws, args->ows);
  quality
      ->add_option("--metrics", args->metrics,
                   "comma-separated measures: epsilon, ows, volume (force_closure is always given)")
      ->capture_default_str();
  quality->add_option("--ows-samples", args->ows_samples, "surface samples of the OWS")
      ->capture_default_str()
      ->check(CLI::Range(1, 1000000));
  add_seed_option(*quality, args->seed, "seed of the OWS samples");
  quality->callback([args] { run_quality(*args); });
}

}  // namespace graspmap::cli
