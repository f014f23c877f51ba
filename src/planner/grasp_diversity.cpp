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

bool same_palm_pose_cluster(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b,
                            const DiversityOptions& options) {
  return (a.translation() - b.translation()).norm() <= options.position &&
         rotation_angle_between(a.linear(), b.linear()) <= options.angle;
}

std::vector<std::size_t> palm_pose_cluster_leaders(std::span<const Grasp> grasps,
                                                   const DiversityOptions& options) {
  std::vector<std::size_t> leaders;
  for (std::size_t g = 0; g < grasps.size(); ++g) {
    const Eigen::Isometry3d& palm = grasps[g].hand.palm_in_object;
    const bool joins = std::any_of(leaders.begin(), leaders.end(), [&](std::size_t leader) {
      return same_palm_pose_cluster(grasps[leader].hand.palm_in_object, palm, options);
    });
    if (!joins) leaders.push_back(g);
  }
  return leaders;
}

GraspDiversity grasp_diversity(std::span<const Grasp> grasps, const DiversityOptions& options) {
  GraspDiversity diversity;
  std::vector<std::size_t> faces;
  for (const Grasp& grasp : grasps)
    for (const Contact& contact : grasp.contacts) faces.push_back(contact.face);
  std::sort(faces.begin(), faces.end());
  diversity.palm_pose_clusters = palm_pose_cluster_leaders(grasps, options).size();
  diversity.distinct_faces =
      static_cast<std::size_t>(std::unique(faces.begin(), faces.end()) - faces.begin());
  return diversity;
}

double cluster_hit_share(std::span<const Grasp> reference, std::span<const Grasp> probe,
                         const DiversityOptions& options) {
  const std::vector<std::size_t> leaders = palm_pose_cluster_leaders(reference, options);
  if (leaders.empty()) return 0.0;
  const auto hit = std::count_if(leaders.begin(), leaders.end(), [&](std::size_t leader) {
    return std::any_of(probe.begin(), probe.end(), [&](const Grasp& grasp) {
      return same_palm_pose_cluster(reference[leader].hand.palm_in_object,
                                    grasp.hand.palm_in_object, options);
    });
  });
  return static_cast<double>(hit) / static_cast<double>(leaders.size());
}

double FamilyRecall::recall() const {
  return reference_share > 0.0 ? planner_share / reference_share : 0.0;
}

FamilyRecall family_recall(std::span<const Grasp> uniform, std::span<const Grasp> planner,
                           std::span<const Grasp> second_uniform, const DiversityOptions& options) {
  return {cluster_hit_share(uniform, planner, options),
          cluster_hit_share(uniform, second_uniform, options)};
}

}  // namespace graspmap
