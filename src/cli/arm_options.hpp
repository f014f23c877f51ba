#pragma once

// --arm default|URDF --base LINK --tip LINK: how every command (arm, capmap, plan) names an arm.

#include <string>

#include <CLI/CLI.hpp>

#include "graspmap/kinematics/arm_model.hpp"

namespace graspmap::cli {

struct ArmOptions {
  std::string arm = "default";  ///< "default" (the shipped iiwa 14) or a URDF file
  std::string base;
  std::string tip;

  /// Adds --arm (described by `arm_help`), --base and --tip to `command`.
  void add_to(CLI::App& command,
              const std::string& arm_help = "arm: default (the shipped iiwa 14) or a URDF file");
  /// The arm the options name: "default" (then --base and --tip must be empty or the default
  /// arm's links) or a URDF file (then both links are required). InputError otherwise.
  ArmModel load() const;
};

}  // namespace graspmap::cli
