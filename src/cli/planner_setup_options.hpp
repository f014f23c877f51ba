#pragma once

// The object, hand and planner set-up options shared by `plan` and `map build`, and their mapping
// onto PlannerSetup.

#include <memory>
#include <optional>
#include <string>

#include <CLI/CLI.hpp>

#include <nlohmann/json.hpp>
#include "cli_common.hpp"

#include "graspmap/hand/hand_model.hpp"
#include "graspmap/mesh/mesh_simplification.hpp"
#include "graspmap/mesh/triangle_mesh.hpp"
#include "graspmap/planner/standard_planner.hpp"

namespace graspmap::cli {

/// The object as loaded and the mesh the planner searches: the same, or with --simplify /
/// --simplify-error a simplified copy whose grasps are re-verified on the original.
struct PlanningObject {
  std::shared_ptr<const TriangleMesh> original;
  std::shared_ptr<const TriangleMesh> planned;
  /// The simplification's figures (its `mesh` left empty: `planned` holds it), when simplified.
  std::optional<SimplifiedMesh> simplified;

  /// --stats' "simplify" object: faces before and after, deviation, the simplifier's estimate.
  nlohmann::json stats() const;
};

/// --object --units --scale --resolution, --hand, --sampler --touch-tolerance --finger-samples,
/// --metric --backend --gws --ows --mu --edges,
/// --robust-radius --robust-samples, --tolerance --estimate-tolerance --configurations,
/// --no-collision --self-collision/--no-self-collision, --simplify --simplify-error.
struct PlannerSetupOptions {
  ObjectOptions object;
  std::string hand = "default";
  std::string metric = "ows";
  std::string backend = "fast";
  std::string sampler;  ///< "hand" or "uniform"; the command's default set by add_to
  std::string gws = "l1";
  std::string ows = "cone";
  bool no_collision = false;
  bool fixed_finger_order =
      false;  ///< --fixed-finger-order: HandAwareOptions::pilot_finger_order off
  bool joint_space_anchors =
      false;  ///< --joint-space-anchors: HandAwareOptions::anchor_workspace_density off
  /// On for users (a grasp whose fingers intersect cannot be taken); the library's PlannerSetup
  /// keeps the paper's hand-object check only.
  bool self_collision = true;
  /// --simplify FACES and --simplify-error METRES (0 = not given).
  SimplifyOptions simplify;
  /// The numeric options are bound to these fields, so their defaults are the library's.
  PlannerSetup setup;

  /// `sampling` is the command's default --sampler (plan: hand; map build: uniform, the
  /// paper's).
  void add_to(CLI::App& command, ContactSampling sampling);
  /// The set-up the options describe; InputError naming the option for a value the option's own
  /// check cannot catch (--mu, --edges).
  PlannerSetup to_planner_setup() const;
  /// The object (repairs reported on stderr) and, with --simplify, its simplified copy (its
  /// figures reported on stderr); InputError when the copy cannot be made as asked.
  PlanningObject load_planning_object() const;
  /// load_planning_object().planned: the mesh planned on.
  std::shared_ptr<const TriangleMesh> load_object() const;
  std::shared_ptr<const HandModel> load_hand() const;
};

}  // namespace graspmap::cli
