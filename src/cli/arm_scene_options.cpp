#include "arm_scene_options.hpp"

#include "graspmap/capability/map_file.hpp"
#include "graspmap/core/error.hpp"
#include "graspmap/core/pose.hpp"

namespace graspmap::cli {

void ArmSceneOptions::add_to(CLI::App& command) {
  arm.add_to(command,
             "plan reachable grasps for a hand on this arm: default (the shipped iiwa 14) or a "
             "URDF file");
  command.add_option("--capmap", capmap,
                     "capability map of the arm (capmap build): rejects configured hands whose "
                     "pose it says the arm cannot reach (the configurator then tries other "
                     "solutions), and candidates out of reach before quality evaluation");
  command
      .add_option("--object-pose", object_pose,
                  "the object's pose in the arm's base frame: x y z qx qy qz qw")
      ->expected(7);
}

std::optional<LoadedArmScene> ArmSceneOptions::load() const {
  if (!active()) return std::nullopt;
  if (object_pose.empty())
    throw InputError(
        "--arm and --capmap need --object-pose x y z qx qy qz qw (the object in the "
        "arm's base frame)");
  LoadedArmScene loaded;
  try {
    loaded.scene.object_in_base = pose_from_xyz_quat(object_pose);
  } catch (const InputError& e) {
    throw InputError(std::string("--object-pose: ") + e.what());
  }
  ArmOptions chosen = arm;
  if (chosen.arm.empty()) chosen.arm = "default";
  loaded.scene.arm = std::make_shared<const ArmModel>(chosen.load());
  if (!capmap.empty()) {
    auto map = std::make_shared<const CapabilityMap>(load_capability_map(capmap));
    require_map_for_arm(capmap, *map, *loaded.scene.arm);
    loaded.capability = std::move(map);
  }
  return loaded;
}

}  // namespace graspmap::cli
