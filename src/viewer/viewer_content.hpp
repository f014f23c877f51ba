#pragma once

// What a viewer page shows (graspmap view), gathered from the library's objects and files. The
// page writer (viewer_page.hpp) only encodes it; the CLI only parses options and calls these.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <array>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <nlohmann/json.hpp>

#include "grasp_json.hpp"
#include "graspmap/capability/capability_map.hpp"
#include "graspmap/capability/glyph_export.hpp"
#include "graspmap/grasp_map/grasp_map.hpp"
#include "graspmap/hand/hand_configuration.hpp"
#include "graspmap/hand/hand_model.hpp"
#include "graspmap/mesh/triangle_mesh.hpp"

namespace graspmap {

/// One per-face value of the object (a grasp-map attribute), shown as a colour scale.
struct ViewerAttribute {
  std::string name;
  std::vector<double> values;  ///< one per face of the object
};

/// A grasp as the page shows it: its hand posed by forward kinematics, contacts and qualities.
struct ViewerGrasp {
  std::uint64_t attempt = 0;
  double quality = 0.0;
  double robust_quality = 0.0;
  double max_fingertip_error = 0.0;
  std::vector<Eigen::Vector3d> points;   ///< contact points, object frame
  std::vector<Eigen::Vector3d> normals;  ///< outward unit normals at the contacts
  std::vector<std::string> fingers;
  TriangleMesh hand;  ///< every link with geometry in the grasp's configuration, object frame
  /// With an arm: the frames of the arm chain's links (KinematicChain::path_links, base to tip)
  /// in its IK configuration for the grasp, in the arm's base frame; empty without. The page
  /// poses ViewerArm's link meshes by them, or for an arm without link geometry draws a stick
  /// figure through their origins.
  std::vector<Eigen::Isometry3d> arm_frames;
};

/// One link of an arm chain's path with geometry, meshed once in its own frame.
struct ViewerArmLink {
  std::string name;
  std::size_t path_index = 0;  ///< into KinematicChain::path_links (and ViewerGrasp::arm_frames)
  TriangleMesh mesh;
};

/// An arm as the page draws it for each grasp planned for it.
struct ViewerArm {
  std::vector<ViewerArmLink> links;
  /// Links drawn from their collision geometry, or not at all, because their visual meshes
  /// did not load: one line each, for the caller to show.
  std::vector<std::string> warnings;
};

/// Each path link of `arm` with geometry: its URDF visual geometry, else (none, or a mesh that
/// does not load: a package path left unresolved, a format the mesh reader refuses) its
/// collision geometry, else none (a warning).
ViewerArm viewer_arm(const KinematicChain& arm);

/// The capability map as the page shows it: the glyphs of `capmap export` (arm base frame), one
/// per non-empty voxel, which the page draws as instances of a unit shape per kind, and each
/// glyph's colour for each colouring ("shape", "sfe", "index").
struct ViewerCapability {
  std::vector<GlyphInstance> glyphs;
  double radius = 0.0;  ///< glyph radius (m): GlyphOptions::scale of the voxel edge
  int segments = 8;     ///< around each cone, cylinder and band
  std::vector<std::pair<std::string, std::vector<std::array<std::uint8_t, 3>>>> colourings;
};

/// capability_glyph_instances of the map, its glyph radius and the three colourings.
ViewerCapability viewer_capability(const CapabilityMap& map);

struct ViewerContent {
  std::string title = "graspmap";
  std::optional<TriangleMesh> object;
  std::vector<ViewerAttribute> attributes;  ///< each with one value per face of `object`
  std::string attribute;                    ///< the one shown first (empty: the first)
  std::vector<ViewerGrasp> grasps;          ///< any order: the page lists them by quality
  double mu = 0.5;                          ///< friction coefficient of the cones drawn
  std::string hand_name;
  nlohmann::json stats;  ///< plan --stats object (its "funnel" is charted), or null
  std::optional<ViewerCapability> capability;
  /// The arm's link geometry, drawn in each grasp's arm_frames; none (or no link with
  /// geometry): the stick figure through the frames' origins.
  std::optional<ViewerArm> arm;
  /// Where the object (and its grasps) sit in the arm's base frame; none: the object frame is
  /// the scene's.
  std::optional<Eigen::Isometry3d> object_in_base;
};

/// The hand configuration a grasps.jsonl line describes: its palm pose and, per finger, the
/// finger chain's variables looked up by joint name. InputError naming the joint when the line
/// lacks one of the hand's finger joints (a grasp of another hand).
HandConfiguration configuration_from_record(const GraspRecord& record, const HandModel& hand);

/// The record with its hand meshed in its configuration (hand_mesh, the scene export's path)
/// and, with `arm` and a record planned for it ("arm_joints"), the arm's link frames by forward
/// kinematics. InputError naming a joint the record lacks.
ViewerGrasp viewer_grasp(const GraspRecord& record, const HandModel& hand,
                         const KinematicChain* arm = nullptr);

/// The grasp map's per-face attributes, named as `map export --attribute` names them:
/// frequency, mean, max, min (qualities) and probability (the grasp-map sampler's face
/// distribution with the map's tuned options, else the defaults).
std::vector<ViewerAttribute> grasp_map_attributes(const GraspMap& map, const TriangleMesh& mesh);

/// The attribute names grasp_map_attributes gives, in its order.
const std::vector<std::string>& grasp_map_attribute_names();

}  // namespace graspmap
