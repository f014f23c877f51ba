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

ViewerGrasp viewer_grasp(const GraspRecord& record, const HandModel& hand) {
  return {record.attempt,        record.quality,
          record.robust_quality, record.max_fingertip_error,
          record.points,         record.normals,
          record.fingers,        hand_mesh(hand, configuration_from_record(record, hand))};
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
