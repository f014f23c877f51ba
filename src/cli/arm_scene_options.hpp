#pragma once

// The options that put the object in front of an arm (plan --arm --capmap --object-pose), kept
// apart from the planner's own options so several commands can share them.

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "arm_options.hpp"
#include "graspmap/planner/reachability_stages.hpp"

namespace graspmap::cli {

/// An arm scene as loaded from the command line.
struct LoadedArmScene {
  ArmScene scene;
  std::shared_ptr<const CapabilityMap> capability;  ///< null without --capmap
};

/// --arm default|URDF --base LINK --tip LINK --capmap ARM.h5 --object-pose x y z qx qy qz qw
struct ArmSceneOptions {
  /// --arm empty: no arm (unless --capmap or --object-pose asks for one, then the default arm).
  ArmOptions arm{.arm = "", .base = "", .tip = ""};
  std::string capmap;
  std::vector<double> object_pose;

  void add_to(CLI::App& command);
  /// True when any of the options was given.
  bool active() const { return !arm.arm.empty() || !capmap.empty() || !object_pose.empty(); }
  /// The scene, or nullopt when no option was given. InputError without --object-pose (there is
  /// no sensible default place for the object), for a bad pose or arm; FileError when the map is
  /// unreadable or was built for another arm.
  std::optional<LoadedArmScene> load() const;
};

}  // namespace graspmap::cli
