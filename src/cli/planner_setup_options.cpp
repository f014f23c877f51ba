#include "planner_setup_options.hpp"

#include "cli_common.hpp"

#include <cmath>
#include <sstream>
#include <string>

#include "graspmap/core/error.hpp"
#include "graspmap/core/setup_profile.hpp"

namespace graspmap::cli {

void PlannerSetupOptions::add_to(CLI::App& command, ContactSampling sampling) {
  object.add_to(command, ObjectOptions::Given::required);
  add_hand_option(command, hand);
  sampler = to_string(sampling);
  command
      .add_option("--sampler", sampler,
                  "contact sets: hand (an anchor contact and a hand posture that nearly takes "
                  "it) or uniform (one face per finger, blind to the hand: the paper's original "
                  "planner)")
      ->check(CLI::IsMember({"hand", "uniform"}))
      ->capture_default_str();
  // The hand sampler's options: each a bounded value shown with its default.
  const auto hand_sampler_option = [&command](const std::string& name, auto& value,
                                              const std::string& help, const auto& check) {
    command.add_option(name, value, "hand sampler: " + help)->check(check)->capture_default_str();
  };
  hand_sampler_option("--touch-tolerance", setup.hand_aware.touch_tolerance,
                      "a finger's library sample touches the surface when its "
                      "fingertip is within this distance (m) of it",
                      finite_range(1e-4, 0.05));
  hand_sampler_option("--fallback-touch-tolerance", setup.hand_aware.fallback_touch_tolerance,
                      "a finger with no library sample within --touch-tolerance takes "
                      "one within this distance (m) instead (0: none)",
                      finite_range(0.0, 0.05));
  hand_sampler_option("--fallback-min-share", setup.hand_aware.fallback_min_share,
                      "the fallback tolerance is dropped when fewer than this share of "
                      "the anchor pilot's proposals needed it (0: always kept)",
                      finite_range(0.0, 1.0));
  hand_sampler_option("--search-budget-gain", setup.hand_aware.search_budget_gain,
                      "after the anchor pilot a finger's search is cut to the library "
                      "windows giving the most proposals per screened window when that beats the "
                      "whole search by this factor (0: never cut)",
                      finite_range(0.0, 10.0));
  hand_sampler_option("--finger-samples", setup.hand_aware.finger_samples,
                      "library samples searched per finger and proposal", CLI::Range(1, 1000000));
  hand_sampler_option("--anchor-pilot", setup.hand_aware.anchor_pilot_trials,
                      "trial placements per anchor posture on the object before "
                      "planning; postures that give proposals are drawn more often (0: uniform)",
                      CLI::Range(0, 1000));
  hand_sampler_option("--anchor-pilot-quality", setup.hand_aware.anchor_pilot_quality,
                      "the pilot also favours postures whose trial proposals grasp "
                      "well, by (their mean quality / the mean) to this power (0: proposals only)",
                      finite_range(0.0, 8.0));
  hand_sampler_option("--anchor-fraction", setup.hand_aware.anchor_fraction,
                      "anchor postures are this best-opposed fraction of the library "
                      "postures that are grasps in themselves (1 = all)",
                      finite_range(1e-3, 1.0));
  hand_sampler_option("--pad-cone-factor", setup.hand_aware.pad_cone_factor,
                      "a finger's pad may push within the friction cone widened by "
                      "this factor on mu (1 = the cone itself); force closure uses the true mu",
                      finite_range(1.0, 4.0));
  hand_sampler_option("--anchor-tilt", setup.hand_aware.anchor_tilt,
                      "the anchor's pad pushes along the inward normal tilted uniformly within "
                      "this fraction of the friction cone's half-angle (0: along the normal)",
                      finite_range(0.0, 1.0));
  hand_sampler_option("--roll-bins", setup.hand_aware.roll_bins,
                      "the palm's roll about the anchor normal is drawn from this many bins "
                      "about the object's long axis, weighed by the anchor pilot (0: uniform)",
                      CLI::Range(0, 360));
  command.add_flag("--fixed-finger-order", fixed_finger_order,
                   "hand sampler: the fingers search for contacts in the hand's order, not the "
                   "anchor pilot's (the fingers that most often find none first)");
  command.add_flag("--joint-space-anchors", joint_space_anchors,
                   "hand sampler: anchors drawn per library posture, not uniformly over the "
                   "anchor fingertip's workspace (which spares the curled fingers' pinches)");
  command.add_option("--metric", metric, "grasp quality: ows (object wrench space) or epsilon")
      ->check(CLI::IsMember({"ows", "epsilon"}))
      ->capture_default_str();
  command.add_option("--backend", backend, "quality backend: fast or qhull")
      ->check(CLI::IsMember({"fast", "qhull"}))
      ->capture_default_str();
  add_quality_convention_options(command, gws, ows);
  command.add_option("--mu", setup.friction.mu, "friction coefficient")->capture_default_str();
  command.add_option("--edges", setup.friction.edges, "friction pyramid edges")
      ->capture_default_str();
  command
      .add_option("--robust-radius", setup.robustness.radius,
                  "contacts must stay force closure when moved this far (m)")
      ->check(finite_range(0.0, 0.05))
      ->capture_default_str();
  command.add_option("--robust-samples", setup.robustness.samples, "perturbed contact sets tried")
      ->check(CLI::Range(0, 100))
      ->capture_default_str();
  command
      .add_option("--tolerance", setup.configurator.position_tolerance,
                  "fingertip-to-contact tolerance (m)")
      ->check(finite_range(1e-6, 0.05))
      ->capture_default_str();
  command
      .add_option("--estimate-tolerance", setup.configurator.estimate_tolerance,
                  "skip the hand configuration when no posture of the hand's library aligns "
                  "with the contacts within this RMS distance (m)")
      ->check(finite_range(1e-4, 1.0))
      ->capture_default_str();
  command
      .add_option("--configurations", setup.assignment.max_configurations,
                  "finger assignments configured in full per candidate")
      ->check(CLI::Range(1, 24))
      ->capture_default_str();
  command
      .add_option("--starts", setup.configurator.starts,
                  "start poses the hand configuration refines per finger assignment")
      ->check(CLI::Range(1, 32))
      ->capture_default_str();
  command
      .add_option("--clearance-iterations", setup.configurator.clearance_iterations,
                  "refinement iterations that push a configured hand's links out of the object "
                  "(0 = no clearance phase)")
      ->check(CLI::Range(0, 1000))
      ->capture_default_str();
  command
      .add_option("--simplify", simplify.target_faces,
                  "plan on a copy of the object simplified to this many faces (at least 4, "
                  "fewer than the object has); grasps are re-verified on the original")
      ->check(CLI::Range(std::size_t{4}, std::size_t{1} << 32));
  command
      .add_option("--simplify-error", simplify.max_error,
                  "plan on a copy of the object simplified until the next edge collapse would "
                  "move its surface more than this (m, the simplifier's estimate); with "
                  "--simplify, whichever is reached first")
      ->check(finite_range(1e-9, 1.0));
  command.add_flag("--no-collision", no_collision,
                   "skip the hand-object and finger-finger collision checks");
  command
      .add_flag("--self-collision,!--no-self-collision", self_collision,
                "reject grasps whose fingers intersect each other (on by default; "
                "--no-self-collision checks the hand against the object only, as the paper's "
                "planner and the library's PlannerSetup default do)")
      ->capture_default_str();
}

PlannerSetup PlannerSetupOptions::to_planner_setup() const {
  const double mu = setup.friction.mu;
  if (mu < 0.0 || !std::isfinite(mu)) throw InputError("--mu must be >= 0");
  if (setup.friction.edges < 3) throw InputError("--edges must be at least 3");
  PlannerSetup resolved = setup;
  resolved.metric = parse_quality_metric(metric);
  resolved.backend = parse_backend(backend);
  resolved.sampling = parse_contact_sampling(sampler);
  resolved.gws = parse_gws(gws);
  resolved.ows.forces = parse_ows_forces(ows);
  resolved.collision_check = !no_collision;
  resolved.hand_aware.pilot_finger_order = !fixed_finger_order;
  resolved.hand_aware.anchor_workspace_density = !joint_space_anchors;
  resolved.self_collision_check = self_collision;
  return resolved;
}

nlohmann::json PlanningObject::stats() const {
  if (!simplified) return nullptr;
  return {{"original_faces", simplified->original_faces},
          {"faces", planned->num_faces()},
          {"max_deviation_m", simplified->max_deviation},
          {"estimated_error_m", simplified->estimated_error}};
}

PlanningObject PlannerSetupOptions::load_planning_object() const {
  PlanningObject loaded;
  loaded.original = std::make_shared<const TriangleMesh>(object.load().mesh);
  loaded.planned = loaded.original;
  if (simplify.target_faces == 0 && simplify.max_error == 0.0) return loaded;
  const SetupStep step("simplification");
  SimplifiedMesh simplified;
  try {
    simplified = simplify_mesh(*loaded.original, simplify);
  } catch (const InputError& error) {
    throw InputError(std::string(simplify.target_faces ? "--simplify: " : "--simplify-error: ") +
                     error.what());
  }
  loaded.planned = std::make_shared<const TriangleMesh>(std::move(simplified.mesh));
  simplified.mesh = TriangleMesh();
  loaded.simplified = std::move(simplified);
  std::ostringstream message;
  message << "simplified " << loaded.simplified->original_faces << " faces to "
          << loaded.planned->num_faces() << " (largest deviation "
          << loaded.simplified->max_deviation * 1e3 << " mm)";
  note(message.str());
  return loaded;
}

std::shared_ptr<const TriangleMesh> PlannerSetupOptions::load_object() const {
  return load_planning_object().planned;
}

std::shared_ptr<const HandModel> PlannerSetupOptions::load_hand() const {
  return HandModel::load_named(hand);
}

}  // namespace graspmap::cli
