// graspmap.Planner, PlanResult, Grasp and read_grasps: the `plan` command as a class.
#include <memory>
#include <string>
#include <vector>

#include "bindings.hpp"
#include "grasp_json.hpp"
#include "graspmap/capability/map_file.hpp"
#include "graspmap/core/atomic_file.hpp"
#include "graspmap/core/error.hpp"
#include "graspmap/grasp_map/grasp_map_builder.hpp"
#include "graspmap/grasp_map/grasp_map_sampler.hpp"
#include "graspmap/grasp_map/online_grasp_map.hpp"
#include "graspmap/hand/scene_export.hpp"
#include "graspmap/planner/reachability_stages.hpp"
#include "graspmap/planner/standard_planner.hpp"

namespace graspmap::python {

namespace {

struct Planner {
  std::shared_ptr<const HandModel> hand;
  std::shared_ptr<const ArmModel> arm;          ///< null without an arm
  std::shared_ptr<const GraspPlanner> planner;  ///< null when learning (one per plan call)
  std::shared_ptr<const TriangleMesh> mesh;
  // What a learning planner (learn=True) builds its pipeline from on every plan() call: the map
  // file learns as that call's seed plans (`plan --map FILE --learn`).
  PlanningContext context;
  std::optional<ArmScene> scene;
  std::shared_ptr<const CapabilityMap> capability;
  std::string map_file;
  GraspMapSamplerChoice map_sampler;
  bool learn = false;
  std::uint64_t checkpoint = 50;

  GraspPlanner pipeline(std::shared_ptr<const FaceSampler> sampler) const {
    return GraspPlanner(scene ? reachable_stages(context, sampler, *scene, capability)
                              : standard_stages(context, sampler));
  }
};

struct Result {
  PlanResult result;
  std::shared_ptr<const TriangleMesh> mesh;
  std::shared_ptr<const HandModel> hand;
  std::shared_ptr<const ArmModel> arm;
  std::vector<GraspRecord> grasps;  ///< what result.to_jsonl writes, read back
};

py::dict named(const std::vector<std::pair<std::string, double>>& values) {
  py::dict out;
  for (const auto& [name, value] : values) out[py::str(name)] = value;
  return out;
}

py::array_t<double> pose_array(const std::array<double, 7>& pose) {
  return copy_array(pose.data(), {7});
}

Result plan(const Planner& planner, std::size_t count, std::uint64_t seed, int threads,
            std::uint64_t max_attempts, const py::object& progress_callback) {
  if (count < 1 || count > 10000000) throw py::value_error("count must be in [1, 10000000]");
  if (threads < 0 || threads > 1024) throw py::value_error("threads must be in [0, 1024]");
  LongCall call(progress_callback);
  PlannerOptions options;
  options.count = count;
  call.configure(options, seed, threads, max_attempts);
  Result out;
  out.mesh = planner.mesh;
  out.hand = planner.hand;
  out.arm = planner.arm;
  if (planner.learn) {
    call.run([&] {
      const std::unique_ptr<OnlineGraspMap> learning =
          open_online_grasp_map(planner.map_file, planner.context, seed, planner.checkpoint,
                                [&](const std::optional<GraspMapSamplerOptions>& tuned) {
                                  return planner.map_sampler.resolved(tuned);
                                });
      options.on_round = [&](const PlannerRound& round) { learning->learn(round); };
      out.result = planner.pipeline(learning->sampler()).plan(options);
      learning->finish();
    });
  } else {
    call.run([&] { out.result = planner.planner->plan(options); });
  }
  const KinematicChain* chain = out.arm ? &out.arm->chain() : nullptr;
  for (const Grasp& grasp : out.result.grasps)
    out.grasps.push_back(grasp_record_from_json(grasp_to_json(grasp, *out.hand, chain)));
  return out;
}

std::shared_ptr<Planner> make_planner(std::shared_ptr<TriangleMesh> mesh, const py::object& hand,
                                      const py::kwargs& kwargs) {
  if (!mesh) throw py::type_error("Planner needs a graspmap.Mesh");
  Options options(kwargs, "Planner()");
  // The CLI's `plan` defaults: the hand-aware sampler and the finger-finger check.
  const PlannerSetup setup = planner_setup(options, ContactSampling::Hand, true);
  const std::string map_file = options.text("map", "");
  const GraspMapSamplerChoice map_sampler = grasp_map_sampler_choice(options);
  const bool learn = options.flag("learn", false);
  const auto checkpoint =
      static_cast<std::uint64_t>(options.integer("checkpoint", 50, 0, 1000000000));
  if (learn && map_file.empty())
    throw py::value_error(
        "learn=True needs map= (the map file to learn into; a missing file "
        "starts empty)");
  const std::string arm_name = options.text("arm", "");
  const std::string base = options.text("base", ""), tip = options.text("tip", "");
  const std::string capmap = options.text("capmap", "");
  const py::object object_pose = options.object("object_pose");
  options.finish();

  auto planner = std::make_shared<Planner>();
  planner->mesh = mesh;
  planner->hand = hand_from_python(hand);
  planner->map_file = map_file;
  planner->map_sampler = map_sampler;
  planner->learn = learn;
  planner->checkpoint = checkpoint;
  std::optional<ArmScene>& scene = planner->scene;
  std::shared_ptr<const CapabilityMap>& capability = planner->capability;
  if (!arm_name.empty() || !capmap.empty() || !object_pose.is_none() || !base.empty() ||
      !tip.empty()) {
    if (object_pose.is_none())
      throw py::value_error(
          "arm and capmap need object_pose=[x, y, z, qx, qy, qz, qw] (the object in the arm's "
          "base frame)");
    scene.emplace();
    scene->object_in_base = pose_from_python(object_pose, "object_pose");
    planner->arm = std::make_shared<const ArmModel>(
        load_arm(arm_name.empty() ? "default" : arm_name, base, tip));
    scene->arm = planner->arm;
    if (!capmap.empty()) {
      auto loaded = std::make_shared<const CapabilityMap>(load_capability_map(capmap));
      require_map_for_arm(capmap, *loaded, *planner->arm);
      capability = std::move(loaded);
    }
  }
  py::gil_scoped_release release;  // building the context (OWS, distance field) takes a while
  planner->context = PlanningContext::create(planner->mesh, planner->hand, setup);
  if (learn) return planner;
  std::shared_ptr<const FaceSampler> sampler;
  if (!map_file.empty()) {
    const GraspMap map = load_grasp_map_for(map_file, planner->context);
    sampler = std::make_shared<const GraspMapSampler>(map, *planner->mesh,
                                                      map_sampler.resolved(map.tuned_sampler()));
  }
  planner->planner = std::make_shared<const GraspPlanner>(planner->pipeline(sampler));
  return planner;
}

}  // namespace

PlannerSetup planner_setup(Options& options, ContactSampling sampling, bool self_collision) {
  PlannerSetup setup;
  setup.sampling = parse_contact_sampling(options.text("sampler", to_string(sampling)));
  HandAwareOptions& hand_aware = setup.hand_aware;
  hand_aware.touch_tolerance =
      options.real("touch_tolerance", hand_aware.touch_tolerance, 1e-4, 0.05);
  hand_aware.fallback_touch_tolerance =
      options.real("fallback_touch_tolerance", hand_aware.fallback_touch_tolerance, 0.0, 0.05);
  hand_aware.fallback_min_share =
      options.real("fallback_min_share", hand_aware.fallback_min_share, 0.0, 1.0);
  hand_aware.search_budget_gain =
      options.real("search_budget_gain", hand_aware.search_budget_gain, 0.0, 10.0);
  hand_aware.finger_samples = static_cast<std::size_t>(options.integer(
      "finger_samples", static_cast<long long>(hand_aware.finger_samples), 1, 1000000));
  hand_aware.anchor_fraction =
      options.real("anchor_fraction", hand_aware.anchor_fraction, 1e-3, 1.0);
  hand_aware.anchor_pilot_trials = static_cast<std::size_t>(options.integer(
      "anchor_pilot", static_cast<long long>(hand_aware.anchor_pilot_trials), 0, 1000));
  hand_aware.anchor_pilot_quality =
      options.real("anchor_pilot_quality", hand_aware.anchor_pilot_quality, 0.0, 8.0);
  hand_aware.pad_cone_factor =
      options.real("pad_cone_factor", hand_aware.pad_cone_factor, 1.0, 4.0);
  hand_aware.pilot_finger_order = !options.flag("fixed_finger_order", false);
  hand_aware.anchor_workspace_density = !options.flag("joint_space_anchors", false);
  hand_aware.anchor_tilt = options.real("anchor_tilt", hand_aware.anchor_tilt, 0.0, 1.0);
  hand_aware.roll_bins = static_cast<std::size_t>(
      options.integer("roll_bins", static_cast<long long>(hand_aware.roll_bins), 0, 360));
  setup.metric = parse_quality_metric(options.text("metric", "ows"));
  setup.backend = parse_backend(options.text("backend", "fast"));
  setup.gws = parse_gws(options.text("gws", "l1"));
  setup.ows.forces = parse_ows_forces(options.text("ows", "cone"));
  setup.friction.mu = options.real("mu", setup.friction.mu, 0.0, 1e6);
  setup.friction.edges = static_cast<int>(options.integer("edges", setup.friction.edges, 3, 1024));
  setup.robustness.radius = options.real("robust_radius", setup.robustness.radius, 0.0, 0.05);
  setup.robustness.samples =
      static_cast<int>(options.integer("robust_samples", setup.robustness.samples, 0, 100));
  ConfiguratorOptions& configurator = setup.configurator;
  configurator.position_tolerance =
      options.real("tolerance", configurator.position_tolerance, 1e-6, 0.05);
  configurator.estimate_tolerance =
      options.real("estimate_tolerance", configurator.estimate_tolerance, 1e-4, 1.0);
  setup.assignment.max_configurations = static_cast<int>(
      options.integer("configurations", setup.assignment.max_configurations, 1, 24));
  configurator.starts = static_cast<int>(options.integer("starts", configurator.starts, 1, 32));
  configurator.clearance_iterations = static_cast<int>(
      options.integer("clearance_iterations", configurator.clearance_iterations, 0, 1000));
  setup.collision_check = options.flag("collision", true);
  setup.self_collision_check = options.flag("self_collision", self_collision);
  return setup;
}

GraspMapSamplerChoice grasp_map_sampler_choice(Options& options) {
  GraspMapSamplerChoice choice;
  using Field = GraspMapSamplerChoice::Field;
  for (const auto& [name, field] : {std::pair{"theta_quality", Field::theta_max_quality},
                                    {"theta_frequency", Field::theta_frequency},
                                    {"theta_mean", Field::theta_mean_quality},
                                    {"frequency_feature", Field::frequency_feature},
                                    {"floor", Field::floor},
                                    {"min_perplexity", Field::min_perplexity},
                                    {"smoothing", Field::smoothing_rings},
                                    {"min_support_perplexity", Field::min_support_perplexity}})
    if (options.has(name)) choice.set |= field;
  GraspMapSamplerOptions& s = choice.given;
  s.theta_max_quality = options.real("theta_quality", s.theta_max_quality, -1e9, 1e9);
  s.theta_frequency = options.real("theta_frequency", s.theta_frequency, -1e9, 1e9);
  s.theta_mean_quality = options.real("theta_mean", s.theta_mean_quality, -1e9, 1e9);
  const std::string feature = options.text("frequency_feature", "absolute");
  if (feature != "absolute" && feature != "per-area")
    throw py::value_error("frequency_feature must be 'absolute' or 'per-area', not '" + feature +
                          "'");
  s.frequency_feature =
      feature == "per-area" ? FrequencyFeature::PerUnitArea : FrequencyFeature::Absolute;
  s.floor = options.real("floor", s.floor, 0.0, 1.0);
  s.min_perplexity = options.real("min_perplexity", s.min_perplexity, 0.0, 1.0);
  s.smoothing_rings = static_cast<int>(options.integer("smoothing", s.smoothing_rings, 0, 64));
  s.min_support_perplexity =
      options.real("min_support_perplexity", s.min_support_perplexity, 0.0, 1.0);
  s.validate();
  return choice;
}

void bind_planner(py::module_& m) {
  py::class_<GraspRecord>(m, "Grasp", R"doc(
One planned grasp, as a line of the CLI's grasps.jsonl holds it (object frame, metres, radians).
)doc")
      .def_property_readonly(
          "points", [](const GraspRecord& g) { return vectors_array(g.points); },
          "k x 3 contact points, contact i touched by finger i")
      .def_property_readonly(
          "normals", [](const GraspRecord& g) { return vectors_array(g.normals); },
          "k x 3 outward surface normals at the contacts")
      .def_property_readonly(
          "faces",
          [](const GraspRecord& g) {
            return copy_array(g.faces.data(), {static_cast<py::ssize_t>(g.faces.size())});
          },
          "k mesh faces of the contacts")
      .def_readonly("fingers", &GraspRecord::fingers, "finger names, one per contact")
      .def_property_readonly(
          "palm_pose", [](const GraspRecord& g) { return pose_array(g.palm_pose); },
          "palm pose [x, y, z, qx, qy, qz, qw] in the object frame")
      .def_property_readonly(
          "joints", [](const GraspRecord& g) { return named(g.joints); },
          "finger joint angles by joint name")
      .def_readonly("quality", &GraspRecord::quality, "the planner's metric (ows or epsilon)")
      .def_readonly("robust_quality", &GraspRecord::robust_quality,
                    "the metric's minimum over perturbed contacts")
      .def_readonly("attempt", &GraspRecord::attempt, "the attempt (random stream) it came from")
      .def_readonly("max_fingertip_error", &GraspRecord::max_fingertip_error,
                    "largest fingertip-to-contact distance of the configured hand (m)")
      .def_property_readonly(
          "arm_joints",
          [](const GraspRecord& g) -> py::object {
            return g.arm_joints ? py::object(named(*g.arm_joints)) : py::object(py::none());
          },
          "arm joint angles by name when planned on an arm, else None")
      .def_property_readonly(
          "flange_pose",
          [](const GraspRecord& g) -> py::object {
            return g.flange_pose ? py::object(pose_array(*g.flange_pose)) : py::object(py::none());
          },
          "the arm flange's pose [x, y, z, qx, qy, qz, qw] in the arm's base frame, or None")
      .def_property_readonly(
          "funnel", [](const GraspRecord& g) { return json_to_python(g.funnel); },
          "per stage: attempts in and out since the previous grasp")
      .def("__repr__", [](const GraspRecord& g) {
        return "<graspmap.Grasp attempt " + std::to_string(g.attempt) + ", quality " +
               std::to_string(g.quality) + ">";
      });

  py::class_<Result>(m, "PlanResult", "What Planner.plan found: grasps and statistics.")
      .def_readonly("grasps", &Result::grasps, "the grasps, in attempt order (list of Grasp)")
      .def_property_readonly(
          "stats", [](const Result& r) { return json_to_python(plan_stats_to_json(r.result)); },
          "the CLI's --stats dict: grasps, seconds, time_per_grasp_ms, mean_quality, diversity, "
          "attempts, attempts_run, exhausted, funnel")
      .def_property_readonly(
          "exhausted", [](const Result& r) { return r.result.exhausted; },
          "fewer grasps than asked for within max_attempts")
      .def_property_readonly("attempts", [](const Result& r) { return r.result.attempts; })
      .def_property_readonly("seconds", [](const Result& r) { return r.result.seconds; })
      .def(
          "to_jsonl",
          [](const Result& r, const std::filesystem::path& path) {
            write_text_atomically(
                path, grasps_to_jsonl(r.result.grasps, *r.hand, r.arm ? &r.arm->chain() : nullptr));
          },
          py::arg("path"),
          "Writes the grasps as JSON Lines, exactly as `graspmap plan --out` does (atomically).")
      .def(
          "export_scene",
          [](const Result& r, const std::filesystem::path& path, std::size_t export_count) {
            std::vector<HandConfiguration> shown;
            for (std::size_t i = 0; i < r.result.grasps.size() && i < export_count; ++i)
              shown.push_back(r.result.grasps[i].hand);
            export_scene(path, *r.mesh, *r.hand, shown);
          },
          py::arg("path"), py::arg("export_count") = 3,
          "Writes a PLY of the object and the hand in the first ``export_count`` grasps' "
          "configurations (one coloured part per grasp link), as `graspmap plan --export-scene "
          "PATH --export-count N` does (atomically).")
      .def("__len__", [](const Result& r) { return r.grasps.size(); })
      .def("__repr__", [](const Result& r) {
        return "<graspmap.PlanResult " + std::to_string(r.grasps.size()) + " grasps in " +
               std::to_string(r.result.attempts) + " attempts>";
      });

  py::class_<Planner, std::shared_ptr<Planner>>(m, "Planner", R"doc(
The generate-and-test grasp planner of ``graspmap plan``, set up once for an object and a hand.

``Planner(mesh, hand="default", **options)``: ``hand`` is "default", "allegro", a hand
descriptor path or a ``Hand``. Every option of ``graspmap plan`` is a keyword (dashes become
underscores), with the CLI's defaults:

- contact sampling: ``sampler`` ("hand" or "uniform"), ``touch_tolerance``, ``finger_samples``,
  ``anchor_pilot``, ``anchor_pilot_quality``, ``anchor_fraction``, ``pad_cone_factor``,
  ``fixed_finger_order``, ``anchor_tilt``, ``joint_space_anchors``, ``roll_bins``;
- quality: ``metric`` ("ows" or "epsilon"), ``backend`` ("fast" or "qhull"), ``gws`` ("l1" or
  "linf"), ``ows`` ("cone" or "normal"), ``mu``, ``edges``, ``robust_radius``,
  ``robust_samples``;
- hand configuration: ``tolerance``, ``estimate_tolerance``, ``configurations``, ``starts``,
  ``clearance_iterations``, ``collision`` (False = the CLI's --no-collision),
  ``self_collision``;
- grasp map: ``map`` (a map file) with ``theta_quality``, ``theta_frequency``, ``theta_mean``,
  ``frequency_feature``, ``floor``, ``min_perplexity``, ``smoothing``,
  ``min_support_perplexity`` (given ones override the parameters ``map tune`` stored in the map); ``learn=True`` (``--learn``) updates the map with
  every candidate drawn and grasp accepted while each ``plan()`` call plans (between rounds: the
  same grasps for any thread count) and writes it back to ``map`` (a missing file starts empty;
  a seed the map already holds is refused: learn with another), also every ``checkpoint``
  (``--checkpoint``, default 50; 0 = only at the end) new grasps;
- arm: ``arm`` ("default" or a URDF), ``base``, ``tip``, ``capmap`` (a capability map file) and
  ``object_pose`` (the object in the arm's base frame: [x, y, z, qx, qy, qz, qw] or 4 x 4).

ValueError for a bad value, FileNotFoundError / OSError for a missing or unusable file.
)doc")
      .def(py::init(&make_planner), py::arg("mesh"), py::arg("hand") = "default")
      .def("plan", &plan, py::arg("count") = 10, py::arg("seed") = 1, py::arg("threads") = 0,
           py::arg("max_attempts") = 0, py::arg("progress") = py::none(), R"doc(
Plans ``count`` grasps with random ``seed`` on ``threads`` threads (0 = all cores) and returns a
PlanResult. The grasps depend only on the seed and options, never on the thread count, and are
those of ``graspmap plan`` with the same options. ``max_attempts`` 0 = max(200000, 20000 *
count). ``progress(grasps_found, attempts)`` is called on the calling thread as planning goes
on. The GIL is released while planning; Ctrl-C raises KeyboardInterrupt within a fraction of a
second.
)doc")
      .def_property_readonly(
          "hand", [](const Planner& p) { return std::const_pointer_cast<HandModel>(p.hand); });

  m.def(
      "read_grasps", [](const std::filesystem::path& path) { return read_grasp_records(path); },
      py::arg("path"),
      "The grasps of a grasps.jsonl file (graspmap plan --out, PlanResult.to_jsonl).");
}

}  // namespace graspmap::python
