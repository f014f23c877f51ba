#pragma once

// The object, hand and planner set-up options shared by `plan` and `map build`, and their mapping
// onto PlannerSetup.

#include <memory>
#include <string>

#include <CLI/CLI.hpp>

#include "cli_common.hpp"
#include "graspmap/hand/hand_model.hpp"
#include "graspmap/mesh/triangle_mesh.hpp"
#include "graspmap/planner/standard_planner.hpp"

namespace graspmap::cli {

/// --object --units --scale --resolution, --hand, --sampler --touch-tolerance --finger-samples,
/// --metric --backend --gws --ows --mu --edges,
/// --robust-radius --robust-samples, --tolerance --estimate-tolerance --configurations,
/// --no-collision --self-collision/--no-self-collision.
struct PlannerSetupOptions {
  ObjectOptions object;
  std::string hand = "default";
  std::string metric = "ows";
  std::string backend = "fast";
  std::string sampler;  ///< "hand" or "uniform"; the command's default set by add_to
  std::string gws = "l1";
  std::string ows = "cone";
  bool no_collision = false;
  /// On for users (a grasp whose fingers intersect cannot be taken); the library's PlannerSetup
  /// keeps the paper's hand-object check only.
  bool self_collision = true;
  /// The numeric options are bound to these fields, so their defaults are the library's.
  PlannerSetup setup;

  /// `sampling` is the command's default --sampler (plan: hand; map build: uniform, the
  /// paper's).
  void add_to(CLI::App& command, ContactSampling sampling);
  /// The set-up the options describe; InputError naming the option for a value the option's own
  /// check cannot catch (--mu, --edges).
  PlannerSetup to_planner_setup() const;
  /// The object (repairs reported on stderr).
  std::shared_ptr<const TriangleMesh> load_object() const;
  std::shared_ptr<const HandModel> load_hand() const;
};

}  // namespace graspmap::cli
