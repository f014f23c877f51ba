#include "graspmap/planner/grasp_diversity.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

namespace graspmap {

double rotation_angle_between(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b) {
  // trace(R) = 1 + 2 cos(angle) for the relative rotation R = a^T b.
  const double cosine = 0.5 * ((a.transpose() * b).trace() - 1.0);
  return std::acos(std::clamp(cosine, -1.0, 1.0));
}

GraspDiversity grasp_diversity(std::span<const Grasp> grasps, const DiversityOptions& options) {
  GraspDiversity diversity;
  std::vector<const Eigen::Isometry3d*> leaders;  // each cluster's first palm pose
  std::vector<std::size_t> faces;
  for (const Grasp& grasp : grasps) {
    const Eigen::Isometry3d& palm = grasp.hand.palm_in_object;
    const bool joins = std::any_of(leaders.begin(), leaders.end(), [&](const auto* leader) {
      return (leader->translation() - palm.translation()).norm() <= options.position &&
             rotation_angle_between(leader->linear(), palm.linear()) <= options.angle;
    });
    if (!joins) leaders.push_back(&palm);
    for (const Contact& contact : grasp.contacts) faces.push_back(contact.face);
  }
  std::sort(faces.begin(), faces.end());
  diversity.palm_pose_clusters = leaders.size();
  diversity.distinct_faces =
      static_cast<std::size_t>(std::unique(faces.begin(), faces.end()) - faces.begin());
  return diversity;
}

}  // namespace graspmap
