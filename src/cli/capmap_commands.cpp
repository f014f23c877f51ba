// graspmap capmap build | info | query | eval | export
#include <atomic>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <memory>
#include <numbers>
#include <optional>

#include "arm_options.hpp"
#include "cli_common.hpp"
#include "graspmap/capability/arm_reachability_oracle.hpp"
#include "graspmap/capability/capability_map.hpp"
#include "graspmap/capability/glyph_export.hpp"
#include "graspmap/capability/map_evaluation.hpp"
#include "graspmap/capability/map_file.hpp"
#include "graspmap/capability/sphere_map_builder.hpp"
#include "graspmap/core/error.hpp"
#include "graspmap/core/pose.hpp"
#include "graspmap/core/progress.hpp"
#include "graspmap/core/timing.hpp"
#include "reachability_slice.hpp"

namespace graspmap::cli {

namespace {

/// --arm --base --tip (the CLI's ArmOptions) and --solver: the arm and IK a capability command
/// decides reachability with.
struct ArmSolverOptions {
  ArmOptions arm;
  std::string solver = "auto";

  void add_to(CLI::App& command, bool from_map) {
    arm.add_to(command, from_map ? "arm to check against: default or a URDF file (default: the "
                                   "arm the map was built for)"
                                 : "arm: default (the shipped iiwa 14) or a URDF file");
    command
        .add_option("--solver", solver,
                    from_map ? "IK to check against: auto, analytic, numeric or numeric-cold "
                               "(default: the solver the map was built with)"
                             : "IK deciding reachability: auto (analytic when the arm has one, "
                               "else numeric; the default), analytic, numeric (warm-started "
                               "from neighbouring points and an FK seed table) or numeric-cold "
                               "(1 + 30 starts per frame, as before)")
        ->check(CLI::IsMember({"auto", "analytic", "numeric", "numeric-cold"}));
  }

  ArmReachabilityOracle oracle() const {
    return ArmReachabilityOracle(arm.load(), arm.arm,
                                 ArmReachabilityOracle::choice_from_name(solver));
  }
};

/// A tip frame whose z axis is off the last joint's axis gives a poor map (the map rolls the tip
/// about z): the user learns it before a build of minutes, with the fix.
void warn_about_tip_frame(const KinematicChain& chain) {
  const double offset = tip_roll_axis_offset(chain);
  if (offset <= kTipRollAxisTolerance) return;
  char degrees[32];
  std::snprintf(degrees, sizeof degrees, "%.1f", offset * 180.0 / std::numbers::pi);
  note("graspmap: warning: the z axis of the tip frame '" + chain.tip_link() + "' is " + degrees +
       " degrees off the axis of the arm's last joint; the map rolls the tip about its z axis, so "
       "it samples the arm's rolls poorly and answers less accurately (pick a tip link whose z "
       "runs along the last joint, such as ROS-Industrial's tool0, or add a fixed frame that "
       "does)");
}

nlohmann::json vector_json(const Eigen::Vector3d& v) {
  return {v.x(), v.y(), v.z()};
}

nlohmann::json shape_counts(const CapabilityMap& map) {
  nlohmann::json counts = nlohmann::json::object();
  for (ShapeKind kind : {ShapeKind::empty, ShapeKind::sphere, ShapeKind::cone, ShapeKind::cylinder,
                         ShapeKind::band}) {
    std::size_t n = 0;
    for (const Shape& shape : map.shapes()) n += shape.kind == kind;
    counts[shape_name(kind)] = n;
  }
  return counts;
}

nlohmann::json header_json(const MapHeader& header) {
  return {{"arm", header.arm.arm},
          {"base_link", header.arm.base_link},
          {"tip_link", header.arm.tip_link},
          {"arm_model_hash", header.arm.model_hash},
          {"solver", header.arm.solver},
          {"voxel_size", header.grid.edge()},
          {"points", header.points},
          {"rolls", header.rolls},
          {"grid_origin", vector_json(header.grid.origin())},
          {"grid_dims", header.grid.dims()},
          {"voxels", header.grid.size()},
          {"reach_center", vector_json(header.reach.center)},
          {"reach_radius", header.reach.radius},
          {"tcp_convention", header.tcp_convention}};
}

nlohmann::json counts_json(const AgreementCounts& counts) {
  return {{"samples", counts.samples},
          {"agreement", counts.agreement()},
          {"false_positives", counts.false_positive_rate()},
          {"false_negatives", counts.false_negative_rate()},
          {"ik_reachable", counts.fraction(counts.ik_reachable)},
          {"second_look", counts.fraction(counts.second_look)}};
}

nlohmann::json bits_json(const SphereBitCounts& counts) {
  return {{"voxels", counts.voxels},          {"points", counts.total()},
          {"agreement", counts.agreement()},  {"both", counts.both},
          {"neither", counts.neither},        {"only_first", counts.only_first},
          {"only_second", counts.only_second}};
}

/// The arm a map is checked against: --arm if given, else the one recorded in the map.
ArmReachabilityOracle oracle_for_map(const ArmSolverOptions& options, const std::string& path,
                                     const MapHeader& header) {
  ArmSolverOptions chosen = options;
  // Without --solver: the solver the map was built with (numeric for numeric maps).
  if (chosen.solver.empty())
    chosen.solver = ArmReachabilityOracle::choice_for_map_solver(header.arm.solver);
  if (chosen.arm.arm.empty()) {
    chosen.arm.arm = header.arm.arm;
    if (chosen.arm.arm != "default") {
      if (chosen.arm.base.empty()) chosen.arm.base = header.arm.base_link;
      if (chosen.arm.tip.empty()) chosen.arm.tip = header.arm.tip_link;
    }
  }
  ArmReachabilityOracle oracle = chosen.oracle();
  require_same_arm(path, header, oracle.description());
  return oracle;
}

void register_build(CLI::App& capmap) {
  struct Args {
    ArmSolverOptions arm;
    MapSettings settings;
    int threads = 0;
    double checkpoint_seconds = 30.0;
    bool progress = false;
    std::size_t estimate_voxels = 0;
    std::string compare_solver;
    std::string out;
  };
  auto args = std::make_shared<Args>();
  CLI::App* build = capmap.add_subcommand(
      "build", "build the capability map of an arm (resumes from OUT.checkpoint if present)");
  args->arm.add_to(*build, false);
  build->add_option("--voxel", args->settings.voxel_edge, "voxel edge in metres (default 0.05)");
  build->add_option("--points", args->settings.points,
                    "points per reachability sphere (default 200)");
  build->add_option("--rolls", args->settings.rolls,
                    "TCP rotations about the approach axis (default 8)");
  add_threads_option(*build, args->threads, "build threads (0 = all cores)");
  build
      ->add_option("--checkpoint-seconds", args->checkpoint_seconds,
                   "seconds between checkpoints (default 30)")
      ->check(finite_range(0.01, 1e6));
  build->add_flag("--progress", args->progress,
                  "draw the progress bar even when stderr is not a terminal");
  CLI::Option* out =
      add_out_option(*build, args->out, "output map file (HDF5; required unless --estimate)");
  build
      ->add_option("--estimate", args->estimate_voxels,
                   "time N voxels drawn at random among those inside the reach and extrapolate "
                   "the build's sampling time; writes no map")
      ->check(CLI::PositiveNumber)
      ->excludes(out);
  build
      ->add_option("--compare-solver", args->compare_solver,
                   "with --estimate: also sample the timed voxels with this solver (auto, "
                   "analytic, numeric or numeric-cold; untimed) and compare the bits per (voxel, "
                   "sphere point)")
      ->check(CLI::IsMember({"auto", "analytic", "numeric", "numeric-cold"}));
  build->callback([args] {
    args->settings.validate();
    if (!args->compare_solver.empty() && args->estimate_voxels == 0)
      throw InputError("--compare-solver needs --estimate N");
    const ArmReachabilityOracle oracle = args->arm.oracle();
    warn_about_tip_frame(oracle.arm().chain());
    if (args->estimate_voxels > 0) {
      std::optional<ArmReachabilityOracle> reference;
      if (!args->compare_solver.empty()) {
        ArmSolverOptions other = args->arm;
        other.solver = args->compare_solver;
        reference.emplace(other.oracle());
      }
      const BuildEstimate estimate =
          estimate_build(oracle, args->settings, args->estimate_voxels, 1, args->threads,
                         reference ? &*reference : nullptr);
      nlohmann::json figures = {{"arm", oracle.description().arm},
                                {"solver", oracle.description().solver},
                                {"voxels_inside_reach", estimate.voxels_to_sample},
                                {"voxels_timed", estimate.voxels_timed},
                                {"ik_calls", estimate.oracle_calls},
                                {"threads", estimate.threads},
                                {"seconds", estimate.seconds},
                                {"cpu_seconds", estimate.cpu_seconds},
                                {"extrapolated_sampling_seconds", estimate.extrapolated_seconds()},
                                {"extrapolated_sampling_seconds_on_idle_cores",
                                 estimate.extrapolated_cpu_seconds_per_thread()}};
      if (reference) {
        figures["compared_with"] = reference->description().solver;
        figures["bits"] = bits_json(estimate.against_reference);
      }
      print_json(figures);
      return;
    }
    if (args->out.empty()) throw InputError("capmap build needs --out FILE (or --estimate N)");
    BuildOptions options;
    options.threads = args->threads;
    options.checkpoint = args->out + ".checkpoint";
    options.checkpoint_seconds = args->checkpoint_seconds;
    options.progress = args->progress || ProgressBar::stderr_is_terminal();
    options.stop_requested = [](std::size_t) { return stop_signalled(); };
    BuildReport report;
    ReachabilitySphereMap spheres;
    WorkGroup& group = work_group();
    {
      const StopOnSignal stop_on_signal;
      if (group.size() == 1) {
        spheres = build_sphere_map(oracle, args->settings, options, &report);
      } else {
        std::optional<ReachabilitySphereMap> built =
            build_sphere_map(oracle, args->settings, options, group, &report);
        if (!built) return;  // another rank: rank 0 fits and writes the map
        spheres = std::move(*built);
      }
    }
    if (report.interrupted)
      throw Error("build interrupted; progress saved in " + options.checkpoint.string() +
                  ", rerun the same command to resume");
    Stopwatch fit_clock;
    const CapabilityMap map = CapabilityMap::fit(spheres, args->threads);
    const double fit_seconds = fit_clock.seconds();
    save_capability_file(args->out, spheres, map);
    std::error_code ec;
    std::filesystem::remove(options.checkpoint, ec);
    nlohmann::json result = {{"out", args->out},
                             {"arm", header_json(map.header())},
                             {"voxels_sampled", report.sampled_voxels},
                             {"voxels_resumed", report.resumed_voxels},
                             {"voxels_outside_reach", report.skipped_voxels},
                             {"ik_calls", report.oracle_calls},
                             {"threads", resolve_thread_count(args->threads)},
                             {"sampling_seconds", report.seconds},
                             {"fitting_seconds", fit_seconds},
                             {"mean_sfe", map.mean_sfe()},
                             {"nonempty_voxels", map.nonempty_voxels()},
                             {"shapes", shape_counts(map)}};
    if (group.size() > 1)
      result["distributed"] = {{"ranks", group.size()},
                               {"broadcast_bytes", group.traffic().broadcast_bytes},
                               {"gathered_bytes", group.traffic().gathered_bytes}};
    print_json(result);
  });
}

void register_info(CLI::App& capmap) {
  auto path = std::make_shared<std::string>();
  CLI::App* info = capmap.add_subcommand("info", "describe a capability map file");
  info->add_option("map", *path, "capability map (HDF5)")->required();
  info->callback([path] {
    const CapabilityMap map = load_capability_map(*path);
    nlohmann::json out = header_json(map.header());
    out["file"] = *path;
    out["mean_sfe"] = map.mean_sfe();
    out["nonempty_voxels"] = map.nonempty_voxels();
    out["shapes"] = shape_counts(map);
    const std::int64_t best = map.most_reachable_voxel();
    if (best >= 0) {
      const auto v = static_cast<std::size_t>(best);
      out["most_reachable_voxel"] = {{"voxel", best},
                                     {"center", vector_json(map.grid().center(v))},
                                     {"reachability_index", map.reachability_index(v)}};
    }
    print_json(out);
  });
}

void register_query(CLI::App& capmap) {
  struct Args {
    std::string path;
    std::vector<double> pose;
    std::vector<double> flange_in_hand;
  };
  auto args = std::make_shared<Args>();
  CLI::App* query = capmap.add_subcommand("query", "is a frame reachable according to the map?");
  query->add_option("map", args->path, "capability map (HDF5)")->required();
  query
      ->add_option("--pose", args->pose,
                   "frame in the arm's base frame: x y z qx qy qz qw (the flange frame, or the "
                   "hand frame with --flange-in-hand)")
      ->expected(7)
      ->required();
  query
      ->add_option("--flange-in-hand", args->flange_in_hand,
                   "fixed pose of the arm's flange in the hand frame: x y z qx qy qz qw")
      ->expected(7);
  query->callback([args] {
    const CapabilityMap map = load_capability_map(args->path);
    Eigen::Isometry3d flange_in_hand = Eigen::Isometry3d::Identity();
    if (!args->flange_in_hand.empty()) flange_in_hand = pose_from_xyz_quat(args->flange_in_hand);
    const HandReachabilityQuery hand_query(map, flange_in_hand);
    const CapabilityAnswer answer = hand_query.query(pose_from_xyz_quat(args->pose));
    nlohmann::json out = {{"reachable", answer.reachable}, {"voxel", answer.voxel}};
    if (answer.voxel >= 0) {
      const auto v = static_cast<std::size_t>(answer.voxel);
      const Shape& shape = map.shape(v);
      out["voxel_center"] = vector_json(map.grid().center(v));
      out["shape"] = {{"type", shape_name(shape.kind)},
                      {"axis", vector_json(shape.axis)},
                      {"angle_deg", shape.angle * 180.0 / std::numbers::pi}};
      out["cosine"] = answer.cosine;
      out["reachability_index"] = map.reachability_index(v);
      out["sfe"] = map.sfe(v);
    } else {
      out["shape"] = {{"type", "outside the map"}};
    }
    print_json(out);
  });
}

void register_eval(CLI::App& capmap) {
  struct Args {
    std::string path;
    ArmSolverOptions arm;
    std::uint64_t samples = 1000000;
    std::uint64_t seed = 1;
    int threads = 0;
    bool breakdown = false;
  };
  auto args = std::make_shared<Args>();
  args->arm.arm.arm.clear();
  args->arm.solver.clear();
  CLI::App* eval = capmap.add_subcommand(
      "eval", "agreement of the map with exact IK over random frames in the map's cube");
  eval->add_option("map", args->path, "capability map (HDF5)")->required();
  args->arm.add_to(*eval, true);
  eval->add_option("--samples", args->samples, "random frames (default 1000000)")
      ->check(CLI::PositiveNumber);
  add_seed_option(*eval, args->seed);
  add_threads_option(*eval, args->threads, "threads (0 = all cores)");
  eval->add_flag("--breakdown", args->breakdown,
                 "also measure each error source's share inside the reach sphere (rolls, "
                 "voxel position, directions, shape fit, blend of neighbouring voxels; up to 2 x "
                 "rolls + 1 IK calls a frame)");
  eval->callback([args] {
    const CapabilityMap map = load_capability_map(args->path);
    const ArmReachabilityOracle oracle = oracle_for_map(args->arm, args->path, map.header());
    const MapEvaluation result =
        evaluate_map(map, oracle, args->samples, args->seed, args->threads);
    const AgreementCounts& inside = result.reach_sphere;
    nlohmann::json out = {{"map", args->path},
                          {"solver", oracle.description().solver},
                          {"solver_exact", oracle.solver().exact()},
                          {"voxel_size", map.grid().edge()},
                          {"seed", args->seed},
                          {"headline",
                           {{"region", "inside the reach sphere"},
                            {"agreement", inside.agreement()},
                            {"false_positives", inside.false_positive_rate()},
                            {"false_negatives", inside.false_negative_rate()}}},
                          {"cube", counts_json(result.cube)},
                          {"inside_reach_sphere", counts_json(inside)},
                          {"seconds", result.seconds}};
    if (args->breakdown) {
      const ReachabilitySphereMap spheres = load_sphere_map(args->path);
      const ErrorBreakdown sources =
          evaluate_error_sources(map, spheres, oracle, args->samples, args->seed, args->threads);
      static constexpr const char* kStages[] = {"exact",      "rolls", "position",
                                                "directions", "fit",   "blend"};
      nlohmann::json stages = nlohmann::json::array();
      for (std::size_t k = 0; k < ErrorBreakdown::kStages; ++k) {
        nlohmann::json stage = counts_json(sources.stage[k]);
        stage["stage"] = kStages[k];
        if (k > 0) {
          stage["step_changed"] = 1.0 - sources.step[k].agreement();
          stage["step_turned_reachable"] = sources.step[k].false_positive_rate();
          stage["step_turned_unreachable"] = sources.step[k].false_negative_rate();
        }
        stages.push_back(stage);
      }
      out["error_sources"] = {{"stages", stages}, {"seconds", sources.seconds}};
    }
    print_json(out);
  });
}

void register_compare(CLI::App& capmap) {
  struct Args {
    std::string first;
    std::string second;
  };
  auto args = std::make_shared<Args>();
  CLI::App* compare = capmap.add_subcommand(
      "compare",
      "compare two maps of the same grid point by point (e.g. numeric against analytic)");
  compare->add_option("first", args->first, "capability map (HDF5)")->required();
  compare->add_option("second", args->second, "capability map of the same grid (HDF5)")->required();
  compare->callback([args] {
    const ReachabilitySphereMap first = load_sphere_map(args->first);
    const ReachabilitySphereMap second = load_sphere_map(args->second);
    print_json({{"first", {{"file", args->first}, {"solver", first.header().arm.solver}}},
                {"second", {{"file", args->second}, {"solver", second.header().arm.solver}}},
                {"bits", bits_json(compare_sphere_maps(first, second))}});
  });
}

void register_export(CLI::App& capmap) {
  struct Args {
    std::string path, what = "shapes", out;
    bool cubes = false;
    PlotOption plot;
    std::string slice_axis = "z";
    std::optional<double> slice_at;
  };
  auto args = std::make_shared<Args>();
  CLI::App* exporter = capmap.add_subcommand(
      "export",
      "write the map as a PLY mesh: one glyph per voxel (paper Fig. 5 and 7); with --what index "
      "--plot, a plane of the reachability index as a page");
  exporter->add_option("map", args->path, "capability map (HDF5)")->required();
  exporter->add_option("--what", args->what, "colour by: shapes, sfe or index (default shapes)")
      ->check(CLI::IsMember({"shapes", "sfe", "index"}));
  exporter->add_flag("--cubes", args->cubes, "a cube per voxel instead of its shape (Fig. 7)");
  add_out_option(*exporter, args->out, "output mesh (.ply keeps the colours)");
  args->plot.add_to(*exporter,
                    "draw a plane of the reachability index as a heat map page (HTML; needs "
                    "--what index)");
  exporter->add_option("--slice-axis", args->slice_axis, "the plotted plane is normal to x, y or z")
      ->check(CLI::IsMember({"x", "y", "z"}))
      ->capture_default_str();
  exporter
      ->add_option("--slice-at", args->slice_at,
                   "the plane's coordinate on that axis (m, base frame; default: through the most "
                   "reachable voxel)")
      ->check(finite_range(-1e6, 1e6));
  exporter->callback([args] {
    if (args->out.empty() && args->plot.path.empty())
      throw InputError("capmap export: give --out MESH.ply, --plot PAGE.html or both");
    if (!args->plot.path.empty() && args->what != "index")
      throw InputError("capmap export: --plot draws the reachability index: add --what index");
    args->plot.check_target();
    const CapabilityMap map = load_capability_map(args->path);
    nlohmann::json report = {{"voxels", map.nonempty_voxels()}};
    if (!args->out.empty()) {
      GlyphOptions options;
      options.colouring = glyph_colouring_from_name(args->what);
      options.cubes = args->cubes;
      FaceAttributes attributes;
      const TriangleMesh mesh = capability_glyphs(map, options, attributes);
      save_mesh(mesh, args->out, attributes);
      report["out"] = args->out;
      report["triangles"] = mesh.num_faces();
    }
    if (!args->plot.path.empty()) {
      const ReachabilitySlice slice{static_cast<int>(args->slice_axis[0] - 'x'), args->slice_at};
      args->plot.write(reachability_slice_plot(map, slice, args->path));
      report["plot"] = args->plot.path;
    }
    print_json(report);
  });
}

}  // namespace

void register_capmap_commands(CLI::App& app) {
  CLI::App* capmap = app.add_subcommand("capmap", "capability maps of robot arms");
  capmap->require_subcommand(1);
  register_build(*capmap);
  register_info(*capmap);
  register_query(*capmap);
  register_eval(*capmap);
  register_compare(*capmap);
  register_export(*capmap);
}

}  // namespace graspmap::cli
