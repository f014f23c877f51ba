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

/// The arm chain's link origins for the record's arm joints (base frame, base to tip).
std::vector<Eigen::Vector3d> arm_points(const GraspRecord& record, const KinematicChain& arm) {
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
  std::vector<Eigen::Vector3d> points;
  for (const auto& frame : frames) points.push_back(frame.translation());
  return points;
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
  if (arm && record.arm_joints) grasp.arm_points = arm_points(record, *arm);
  return grasp;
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
