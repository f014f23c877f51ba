// graspmap view: the interactive viewer page (the library's src/viewer writes it).
#include <memory>

#include "arm_scene_options.hpp"
#include "cli_common.hpp"
#include "grasp_json.hpp"
#include "graspmap/core/atomic_file.hpp"
#include "graspmap/core/error.hpp"
#include "graspmap/grasp_map/grasp_map_file.hpp"
#include "graspmap/hand/hand_model.hpp"
#include "graspmap/wrench/contact.hpp"
#include "graspmap_cli.hpp"
#include "viewer_content.hpp"
#include "viewer_page.hpp"

namespace graspmap::cli {

namespace {

struct ViewArgs {
  ObjectOptions object;
  std::string grasps;
  std::string hand = "default";
  std::string map;
  std::string attribute = "frequency";
  std::string stats;
  double mu = FrictionModel{}.mu;
  ArmSceneOptions arm_scene;
  std::string out;
};

nlohmann::json read_stats(const std::string& path) {
  try {
    nlohmann::json stats = nlohmann::json::parse(read_file(path));
    if (!stats.is_object()) throw FileError(path, "not a JSON object (plan --stats writes one)");
    return stats;
  } catch (const nlohmann::json::exception& e) {
    throw FileError(path, std::string("malformed JSON: ") + e.what());
  }
}

void run_view(const ViewArgs& args) {
  if (!args.map.empty() && args.object.object.empty())
    throw InputError("--map needs the map's --object");
  if (args.object.object.empty() && args.grasps.empty() && args.stats.empty() &&
      args.arm_scene.capmap.empty())
    throw InputError("nothing to show: give --object, --grasps, --stats or --capmap");
  ViewerContent content;
  content.mu = args.mu;
  if (!args.object.object.empty()) {
    content.title = args.object.object;
    content.object = args.object.load().mesh;
  }
  if (!args.map.empty()) {
    content.attributes =
        grasp_map_attributes(load_grasp_map(args.map, *content.object), *content.object);
    content.attribute = args.attribute;
  }
  const std::optional<LoadedArmScene> arm_scene = args.arm_scene.load();
  const KinematicChain* arm = nullptr;
  if (arm_scene) {
    content.object_in_base = arm_scene->scene.object_in_base;
    arm = &arm_scene->scene.arm->chain();
    if (!args.grasps.empty()) {
      content.arm = viewer_arm(*arm);
      for (const std::string& warning : content.arm->warnings)
        note("graspmap: warning: " + warning);
    }
    if (arm_scene->capability) content.capability = viewer_capability(*arm_scene->capability);
  }
  if (!args.grasps.empty()) {
    const auto hand = HandModel::load_named(args.hand);
    content.hand_name = hand->name();
    for (const GraspRecord& record : read_grasp_records(args.grasps))
      content.grasps.push_back(viewer_grasp(record, *hand, arm));
    if (content.title == "graspmap") content.title = args.grasps;
  }
  if (!args.stats.empty()) content.stats = read_stats(args.stats);
  write_viewer_page(args.out, content);
  print_json({{"out", args.out},
              {"grasps", content.grasps.size()},
              {"attributes", content.attributes.size()},
              {"faces", content.object ? content.object->num_faces() : 0},
              {"glyphs", content.capability ? content.capability->glyphs.size() : 0}});
}

}  // namespace

void register_view_command(CLI::App& app) {
  auto args = std::make_shared<ViewArgs>();
  CLI::App* view = app.add_subcommand(
      "view",
      "write an interactive 3-D viewer page (one HTML file, works offline) of an "
      "object, its grasp map, planned grasps and the planner's funnel");
  args->object.add_to(*view, ObjectOptions::Given::optional,
                      "object shown (built-in or mesh file)");
  view->add_option("--grasps", args->grasps, "grasps.jsonl (plan --out) to list and show");
  add_hand_option(*view, args->hand);
  view->add_option("--map", args->map, "grasp map (HDF5) of --object: every attribute embedded");
  view->add_option("--attribute", args->attribute, "grasp-map attribute shown first")
      ->check(CLI::IsMember(grasp_map_attribute_names()))
      ->capture_default_str();
  view->add_option("--stats", args->stats, "plan --stats JSON: its funnel as a bar chart");
  view->add_option("--mu", args->mu, "friction coefficient of the cones drawn")
      ->check(finite_range(0.0, 100.0))
      ->capture_default_str();
  args->arm_scene.add_to(*view);
  // The shared options' help speaks of planning; here they only place and draw.
  view->get_option("--arm")->description(
      "the arm of --capmap and of the grasps (their arm_joints drawn): default (the shipped "
      "iiwa 14) or a URDF file");
  view->get_option("--capmap")
      ->description(
          "capability map (capmap build) drawn as glyphs in the arm's base frame (needs "
          "--object-pose)");
  add_out_option(*view, args->out, "output HTML file")->required();
  view->callback([args] { run_view(*args); });
}

}  // namespace graspmap::cli
