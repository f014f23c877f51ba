#include "viewer_content.hpp"

#include <algorithm>

#include "graspmap/core/error.hpp"
#include "graspmap/core/pose.hpp"
#include "graspmap/grasp_map/grasp_map_sampler.hpp"
#include "graspmap/hand/scene_export.hpp"

namespace graspmap {

HandConfiguration configuration_from_record(const GraspRecord& record, const HandModel& hand) {
  HandConfiguration configuration;
  const auto& p = record.palm_pose;
  configuration.palm_in_object = pose_from_xyz_quat(p);
  for (const Finger& finger : hand.fingers()) {
    const std::vector<std::string> names = finger.chain.variable_names();
    JointVector q(finger.chain.dof());
    for (int i = 0; i < finger.chain.dof(); ++i) {
      const auto& name = names[static_cast<std::size_t>(i)];
      const auto at = std::find_if(record.joints.begin(), record.joints.end(),
                                   [&](const auto& joint) { return joint.first == name; });
      if (at == record.joints.end())
        throw InputError("the grasp (attempt " + std::to_string(record.attempt) +
                         ") has no joint " + name + " of the hand " + hand.name() +
                         ": planned with another hand? (--hand)");
      q[i] = at->second;
    }
    configuration.finger_joints.push_back(q);
  }
  configuration.fingertip_points = record.points;
  configuration.max_position_error = record.max_fingertip_error;
  return configuration;
}

namespace {

/// The arm chain's link frames for the record's arm joints (base frame, base to tip).
std::vector<Eigen::Isometry3d> arm_frames(const GraspRecord& record, const KinematicChain& arm) {
  const std::vector<std::string> names = arm.variable_names();
  JointVector q(arm.dof());
  for (int i = 0; i < arm.dof(); ++i) {
    const auto& name = names[static_cast<std::size_t>(i)];
    const auto at = std::find_if(record.arm_joints->begin(), record.arm_joints->end(),
                                 [&](const auto& joint) { return joint.first == name; });
    if (at == record.arm_joints->end())
      throw InputError("the grasp (attempt " + std::to_string(record.attempt) +
                       ") has no arm joint " + name + ": planned for another arm? (--arm)");
    q[i] = at->second;
  }
  std::vector<Eigen::Isometry3d> frames;
  arm.forward_links(q, frames);
  return frames;
}

/// The link's shapes meshed, or why not.
std::optional<TriangleMesh> try_link_mesh(const std::vector<LinkShape>& shapes, std::string& why) {
  if (shapes.empty()) return std::nullopt;
  try {
    return link_geometry_mesh(shapes);
  } catch (const Error& e) {
    why = e.what();
    return std::nullopt;
  }
}

}  // namespace

ViewerGrasp viewer_grasp(const GraspRecord& record, const HandModel& hand,
                         const KinematicChain* arm) {
  ViewerGrasp grasp{record.attempt,
                    record.quality,
                    record.robust_quality,
                    record.max_fingertip_error,
                    record.points,
                    record.normals,
                    record.fingers,
                    hand_mesh(hand, configuration_from_record(record, hand)),
                    {}};
  if (arm && record.arm_joints) grasp.arm_frames = arm_frames(record, *arm);
  return grasp;
}

ViewerArm viewer_arm(const KinematicChain& arm) {
  ViewerArm shown;
  const KinematicModel& model = arm.model();
  // A URDF without its visual meshes (a description package installed without them) would
  // give one warning per link: those drawn from their collision geometry share one line.
  std::vector<std::string> from_collision;
  std::string first_problem;
  for (std::size_t i = 0; i < arm.path_links().size(); ++i) {
    const Link& link = model.links()[model.link_index(arm.path_links()[i])];
    std::string visual_problem, collision_problem;
    std::optional<TriangleMesh> mesh = try_link_mesh(link.visual, visual_problem);
    if (!mesh) mesh = try_link_mesh(link.collision, collision_problem);
    if (mesh && !visual_problem.empty()) {
      from_collision.push_back(link.name);
      if (first_problem.empty()) first_problem = visual_problem;
    } else if (!mesh && !(visual_problem.empty() && collision_problem.empty())) {
      shown.warnings.push_back(
          "arm link " + link.name + " is not drawn: its geometry did not load (" +
          (visual_problem.empty() ? collision_problem : visual_problem + "; " + collision_problem) +
          ")");
    }
    if (mesh) shown.links.push_back({link.name, i, std::move(*mesh)});
  }
  if (!from_collision.empty()) {
    std::string names;
    for (const std::string& name : from_collision) names += (names.empty() ? "" : ", ") + name;
    shown.warnings.insert(shown.warnings.begin(),
                          "the visual geometry of arm link" +
                              std::string(from_collision.size() > 1 ? "s " : " ") + names +
                              " did not load (" + first_problem +
                              (from_collision.size() > 1 ? ", and so on" : "") +
                              "): drawn from the collision geometry");
  }
  return shown;
}

ViewerCapability viewer_capability(const CapabilityMap& map) {
  ViewerCapability capability;
  capability.glyphs = capability_glyph_instances(map);
  if (capability.glyphs.empty())
    throw InputError("the capability map has no reachable voxel to show");
  capability.radius = GlyphOptions{}.scale * map.grid().edge();
  // 8 segments, not capmap export's 12: a third fewer triangles to draw (docs/BENCHMARKS.md,
  // "viewer page": in software WebGL drawing the glyphs is most of the load time).
  capability.segments = 8;
  const std::pair<const char*, GlyphColouring> colourings[] = {{"shape", GlyphColouring::shape},
                                                               {"sfe", GlyphColouring::sfe},
                                                               {"index", GlyphColouring::index}};
  for (const auto& [name, colouring] : colourings) {
    std::vector<std::array<std::uint8_t, 3>> colours;
    colours.reserve(capability.glyphs.size());
    for (const GlyphInstance& glyph : capability.glyphs)
      colours.push_back(glyph_colour(map, glyph.voxel, colouring));
    capability.colourings.emplace_back(name, std::move(colours));
  }
  return capability;
}

const std::vector<std::string>& grasp_map_attribute_names() {
  static const std::vector<std::string> names{"frequency", "mean", "max", "min", "probability"};
  return names;
}

std::vector<ViewerAttribute> grasp_map_attributes(const GraspMap& map, const TriangleMesh& mesh) {
  if (map.num_faces() != mesh.num_faces())
    throw InputError("the grasp map has " + std::to_string(map.num_faces()) +
                     " faces, the object " + std::to_string(mesh.num_faces()));
  std::vector<ViewerAttribute> attributes;
  attributes.push_back({"frequency", {map.frequency().begin(), map.frequency().end()}});
  attributes.push_back({"mean", map.mean_quality()});
  attributes.push_back({"max", map.max_quality()});
  attributes.push_back({"min", map.min_quality()});
  attributes.push_back(
      {"probability",
       grasp_map_probabilities(map, mesh, map.tuned_sampler().value_or(GraspMapSamplerOptions{}))});
  return attributes;
}

}  // namespace graspmap
