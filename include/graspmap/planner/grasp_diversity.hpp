#pragma once

// How many different grasps a plan found: a faster sampler that finds the same few grasps again
// is not faster, so every speed figure stands beside these.

#include <cstddef>
#include <numbers>
#include <span>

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

/// The angle (rad) of the rotation between two orientations.
double rotation_angle_between(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b);

}  // namespace graspmap
