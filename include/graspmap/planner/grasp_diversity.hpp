#pragma once

// How many different grasps a plan found: a faster sampler that finds the same few grasps again
// is not faster, so every speed figure stands beside these.

#include <cstddef>
#include <numbers>
#include <span>
#include <vector>

#include "graspmap/planner/grasp_candidate.hpp"

namespace graspmap {

struct DiversityOptions {
  double position = 0.02;                          ///< m between palm positions of one cluster
  double angle = 30.0 * std::numbers::pi / 180.0;  ///< rad between palm orientations
};

struct GraspDiversity {
  /// Greedy clusters of the palm poses in grasp order: a grasp opens a new cluster unless some
  /// cluster's first grasp is within `position` and `angle` of its palm pose. Order-dependent
  /// but deterministic, like the grasps themselves.
  std::size_t palm_pose_clusters = 0;
  std::size_t distinct_faces = 0;  ///< faces touched by at least one contact of any grasp
};

GraspDiversity grasp_diversity(std::span<const Grasp> grasps, const DiversityOptions& options = {});

/// The indices (into `grasps`) of each palm-pose cluster's first grasp, in grasp order: the
/// clusters of GraspDiversity::palm_pose_clusters.
std::vector<std::size_t> palm_pose_cluster_leaders(std::span<const Grasp> grasps,
                                                   const DiversityOptions& options = {});

/// Whether the palm poses `a` and `b` are within `options.position` and `options.angle`.
bool same_palm_pose_cluster(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b,
                            const DiversityOptions& options = {});

/// The share of `reference`'s palm-pose clusters that `probe` hits: a cluster is hit when some
/// grasp of `probe` is within the cluster tolerances of the cluster's first grasp (the test that
/// would have put it into the cluster). 0 when `reference` has no grasp.
double cluster_hit_share(std::span<const Grasp> reference, std::span<const Grasp> probe,
                         const DiversityOptions& options = {});

/// Family recall of a planner against the uniform planner: the share of the uniform run's
/// clusters that `planner`'s grasps hit, divided by the share that a second uniform run
/// (another seed, as many grasps) hits. 1 means `planner` explores the uniform planner's grasp
/// families as well as the uniform planner itself does; the division corrects for the grasp
/// space being so large that two uniform runs share few clusters.
struct FamilyRecall {
  double planner_share = 0.0;    ///< cluster_hit_share(uniform, planner)
  double reference_share = 0.0;  ///< cluster_hit_share(uniform, second_uniform)
  /// planner_share / reference_share; 0 (undefined) when the second uniform run hits none.
  double recall() const;
};
FamilyRecall family_recall(std::span<const Grasp> uniform, std::span<const Grasp> planner,
                           std::span<const Grasp> second_uniform,
                           const DiversityOptions& options = {});

/// The angle (rad) of the rotation between two orientations.
double rotation_angle_between(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b);

}  // namespace graspmap
